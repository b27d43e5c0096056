# The Python module `sutura` (pybind11): load a scene, override fields, run it, read the
# results as numpy arrays and dicts. Built against Debian's /usr/bin/python3 when present
# (its numpy, pytest, matplotlib, VTK and meshio are Debian packages), else the Python CMake
# finds. Importable from the build tree (PYTHONPATH=build/python) and installable
# (cmake --install build: into that Python's platform site-packages).
if(NOT DEFINED SUTURA_PYTHON)
  if(EXISTS /usr/bin/python3)
    set(SUTURA_PYTHON /usr/bin/python3)
  else()
    find_program(SUTURA_PYTHON python3)
  endif()
endif()
set(SUTURA_PYTHON "${SUTURA_PYTHON}" CACHE FILEPATH "Python the module `sutura` is built for")
set(Python_EXECUTABLE "${SUTURA_PYTHON}")
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the Python module sutura is not built (tools/test installs pybind11-dev)")
  return()
endif()

# NO_EXTRAS: no link-time optimisation of the whole component archive (slow links, same code).
pybind11_add_module(sutura_python NO_EXTRAS ${CMAKE_CURRENT_SOURCE_DIR}/SuturaModule.cpp)
target_link_libraries(sutura_python PRIVATE sutura_components)
set_target_properties(sutura_python PROPERTIES OUTPUT_NAME sutura
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
set(SUTURA_PYTHON_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
set(SUTURA_PYTHON_BUILT ON PARENT_SCOPE)

execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
  OUTPUT_VARIABLE SUTURA_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(SUTURA_PYTHON_INSTALL_DIR "${SUTURA_PYTHON_SITE}" CACHE PATH "Where cmake --install puts the module sutura")
install(TARGETS sutura_python LIBRARY DESTINATION "${SUTURA_PYTHON_INSTALL_DIR}")
message(STATUS "Python module sutura: built for ${Python_EXECUTABLE} (${Python_VERSION}), installs into ${SUTURA_PYTHON_INSTALL_DIR}")
