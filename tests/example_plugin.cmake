# The example component library (tests/plugins/example): built as lib/libsutura_example.so
# next to bin/, where <RequiredPlugin name="sutura_example"/> finds it. Programs that load it
# export their symbols (ENABLE_EXPORTS): the plugin uses the framework of the program.
add_library(sutura_example MODULE ${CMAKE_CURRENT_SOURCE_DIR}/plugins/example/ExamplePlugin.cpp)
target_include_directories(sutura_example PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(sutura_example PRIVATE Eigen3::Eigen sutura_warnings)
foreach(program test_required_plugin test_scene_loader test_untrusted_input)
  if(TARGET ${program})
    set_target_properties(${program} PROPERTIES ENABLE_EXPORTS ON)
    add_dependencies(${program} sutura_example)
  endif()
endforeach()
