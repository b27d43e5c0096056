# The hostile-input suite (label "hostile"): tests/hostile/test_hostile.cpp runs the sutura
# program on hostile scenes, meshes, lists and folders in sandboxes, under a timeout and an
# address-space limit. One ctest test per case.
if(NOT TARGET sutura)
  return()
endif()
add_executable(test_hostile ${CMAKE_CURRENT_SOURCE_DIR}/hostile/test_hostile.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/hostile/HostileRunner.cpp)
target_link_libraries(test_hostile PRIVATE GTest::gtest GTest::gtest_main sutura_warnings)
target_compile_definitions(test_hostile PRIVATE SUTURA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SUTURA_BINARY_DIR="${CMAKE_BINARY_DIR}"
  # A shared library that is no sutura plugin (for the entry-point check before dlopen).
  SUTURA_OTHER_LIBRARY="$<TARGET_FILE:tinyxml2::tinyxml2>")
add_dependencies(test_hostile sutura sutura_example)
gtest_discover_tests(test_hostile DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "hostile" TIMEOUT 120)
