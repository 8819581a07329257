# Runs the VTK writer (floe_vtk_write) into a fresh directory, then reads its files back with
# VTK's own reader (vtk_readback.py). cmake -DWRITER=... -DPYTHON=... -DSCRIPT=... -DWORK=... -P
foreach(var IN ITEMS WRITER PYTHON SCRIPT WORK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "vtk_readback.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${WRITER}" "${WORK}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${WRITER} ${WORK} failed: ${rc}")
endif()
execute_process(COMMAND "${PYTHON}" "${SCRIPT}" "${WORK}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PYTHON} ${SCRIPT} ${WORK} failed: ${rc}")
endif()
