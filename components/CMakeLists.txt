# Built-in component libraries. Components register themselves with the factory from
# static registrars, so the archive is linked whole into every program that uses it.
file(GLOB_RECURSE SUTURA_COMPONENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sutura_components_archive STATIC ${SUTURA_COMPONENT_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
set_target_properties(sutura_components_archive PROPERTIES LINKER_LANGUAGE CXX)
target_link_libraries(sutura_components_archive PUBLIC sutura_framework
  SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared
  SuiteSparse::cholmod SuiteSparse::klu PRIVATE Hypre::HYPRE sutura_warnings)
target_include_directories(sutura_components_archive PUBLIC ${SUITESPARSE_INCLUDE_DIR})
# What programs and tests link: every registrar kept.
add_library(sutura_components INTERFACE)
target_link_libraries(sutura_components INTERFACE
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,sutura_components_archive>")
