# No #include crosses a layer the wrong way (tools/check-layers holds the allowed table).
add_test(NAME layers.includes COMMAND ${CMAKE_SOURCE_DIR}/tools/check-layers)
set_tests_properties(layers.includes PROPERTIES LABELS "format")
