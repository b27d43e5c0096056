# The synthetic scans of tests/data/scans/ are what tools/make-test-scans writes, byte for byte
# (label "scans"): the script is run into the build folder and every file compared. Skipped,
# with a message, without a Python 3 interpreter.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "Scan reproduction test skipped: no Python 3 interpreter")
  return()
endif()
add_test(NAME scans.reproducible
  COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DSCRIPT=${CMAKE_SOURCE_DIR}/tools/make-test-scans
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/scans-regenerated -DREFERENCE=${CMAKE_CURRENT_SOURCE_DIR}/data/scans
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/compare_scans.cmake)
set_tests_properties(scans.reproducible PROPERTIES LABELS "scans")
