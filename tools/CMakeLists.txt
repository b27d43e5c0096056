file(GLOB SUTURA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(SUTURA_CLI_SOURCES)
  add_executable(sutura ${SUTURA_CLI_SOURCES})
  target_link_libraries(sutura PRIVATE sutura_components sutura_warnings)
  set_target_properties(sutura PROPERTIES ENABLE_EXPORTS ON)  # plugins resolve framework symbols from here
endif()

# Studies of the breast model (mesh convergence, symmetry, incision sweeps): tools/study/,
# outputs under docs/studies/. Not part of ctest.
# The studies' pieces are a library (tests/unit/study tests some of them), the program its main.
file(GLOB SUTURA_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study/*.cpp)
list(REMOVE_ITEM SUTURA_STUDY_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/study/main.cpp)
if(SUTURA_STUDY_SOURCES)
  add_library(sutura_study STATIC ${SUTURA_STUDY_SOURCES})
  target_link_libraries(sutura_study PUBLIC sutura_components PRIVATE sutura_warnings)
  target_include_directories(sutura_study PUBLIC ${CMAKE_SOURCE_DIR})
  target_compile_definitions(sutura_study PRIVATE SUTURA_BINARY_DIR="${CMAKE_BINARY_DIR}")  # study-meshes/
  add_executable(sutura-study ${CMAKE_CURRENT_SOURCE_DIR}/study/main.cpp)
  target_link_libraries(sutura-study PRIVATE sutura_study sutura_warnings)
endif()
