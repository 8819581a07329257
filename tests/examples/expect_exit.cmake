# Runs PROGRAM with ARGS (comma-separated, so ctest passes them as one word) and fails unless it exits with EXPECT and, for a non-zero
# EXPECT, prints exactly one line on stderr that starts with "error: ".
string(REPLACE "," ";" ARGS "${ARGS}")
execute_process(COMMAND "${PROGRAM}" ${ARGS}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "${EXPECT}")
  message(FATAL_ERROR "${PROGRAM} ${ARGS}: exit code ${rc}, expected ${EXPECT}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT EXPECT STREQUAL "0")
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines lines)
  if(NOT lines EQUAL 1 OR NOT err MATCHES "^error: ")
    message(FATAL_ERROR "${PROGRAM} ${ARGS}: expected one 'error: ...' line on stderr, got:\n${err}")
  endif()
endif()
