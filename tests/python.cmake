# Python tests (label "python"): the module `sutura` (python/), every output file read back
# by VTK and meshio (and ParaView's PVD reader when pvpython is installed), report.html drawn
# by headless Chromium, the docs/ example. One ctest per tests/python/test_*.py, run with
# the Python the module is built for. Skipped, with a message, without the module or pytest.
if(NOT SUTURA_PYTHON_BUILT OR NOT TARGET sutura)
  message(STATUS "Python tests skipped: the module sutura is not built")
  return()
endif()
execute_process(COMMAND ${SUTURA_PYTHON} -c "import pytest, numpy" RESULT_VARIABLE SUTURA_HAVE_PYTEST
  OUTPUT_QUIET ERROR_QUIET)
if(NOT SUTURA_HAVE_PYTEST EQUAL 0)
  message(STATUS "Python tests skipped: ${SUTURA_PYTHON} has no pytest or numpy (tools/test installs them)")
  return()
endif()
find_program(SUTURA_PVPYTHON NAMES pvpython pvbatch pvbatch3.11)
find_program(SUTURA_CHROMIUM NAMES chromium chromium-browser)
foreach(v SUTURA_PVPYTHON SUTURA_CHROMIUM)
  if(NOT ${v})
    set(${v} "")  # the tests that need it are skipped
  endif()
endforeach()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python-tmp)
file(GLOB SUTURA_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(t ${SUTURA_PYTHON_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME python.${name}
    COMMAND ${SUTURA_PYTHON} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python-tmp/${name} ${t})
  set_tests_properties(python.${name} PROPERTIES LABELS "python" TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${SUTURA_PYTHON_DIR};SUTURA_PROGRAM=$<TARGET_FILE:sutura>;SUTURA_SOURCE_DIR=${CMAKE_SOURCE_DIR};SUTURA_PVPYTHON=${SUTURA_PVPYTHON};SUTURA_CHROMIUM=${SUTURA_CHROMIUM};MPLBACKEND=Agg;OMP_NUM_THREADS=1")
endforeach()
