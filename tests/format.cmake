# The tree follows .clang-format (tools/check-format; `tools/check-format --fix` mends it).
add_test(NAME format.clang_format COMMAND ${CMAKE_SOURCE_DIR}/tools/check-format)
set_tests_properties(format.clang_format PROPERTIES LABELS "format")
