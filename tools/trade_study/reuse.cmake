# Rewrites the trade-off study from the committed docs/trade-offs/runs.csv (PROGRAM --reuse, which
# runs nothing when the CSV has every run) into OUT, and fails unless the CSV and every plot-data
# file come out byte for byte as committed in DOCS: the page's numbers are the CSV's, and a
# --reuse rewrite loses no digit. (The page itself differs in its --reuse path and lacks the
# stability section that scripts/trade_study.sh appends, so it is not compared.)
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${PROGRAM}" --reuse "${DOCS}/trade-offs/runs.csv" --out "${OUT}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "trade_study --reuse: exit code ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
if(err MATCHES "\\[[0-9]+/[0-9]+\\]")
  message(FATAL_ERROR "trade_study --reuse ran a simulation: the committed runs.csv lacks a run\n${err}")
endif()
file(GLOB committed RELATIVE "${DOCS}/trade-offs" "${DOCS}/trade-offs/*.dat")
list(APPEND committed runs.csv)
list(LENGTH committed n)
if(n LESS 10)
  message(FATAL_ERROR "expected the study's CSV and plot data in ${DOCS}/trade-offs, found: ${committed}")
endif()
foreach(name IN LISTS committed)
  execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${DOCS}/trade-offs/${name}" "${OUT}/trade-offs/${name}"
    RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "trade_study --reuse: ${OUT}/trade-offs/${name} differs from ${DOCS}/trade-offs/${name}")
  endif()
endforeach()
message(STATUS "trade_study --reuse: ${n} files as committed")
