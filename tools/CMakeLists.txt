file(GLOB SUTURA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(SUTURA_CLI_SOURCES)
  add_executable(sutura ${SUTURA_CLI_SOURCES})
  target_link_libraries(sutura PRIVATE sutura_components)
  set_target_properties(sutura PROPERTIES ENABLE_EXPORTS ON)  # plugins resolve framework symbols from here
endif()
