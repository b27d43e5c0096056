# Scene regression tests: one ctest test per scene of tests/regression.list, running
# `sutura regress NAME`. Quick scenes (label regression-quick) run by default; full ones
# (label regression-full) only with -DSUTURA_REGRESSION_FULL=ON, then `ctest -L regression-full`.
option(SUTURA_REGRESSION_FULL "Also run the slow (suite full) scene regression tests" OFF)
set(SUTURA_REGRESSION_LIST ${CMAKE_CURRENT_SOURCE_DIR}/regression.list)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SUTURA_REGRESSION_LIST})

if(TARGET sutura AND EXISTS ${SUTURA_REGRESSION_LIST})
  file(STRINGS ${SUTURA_REGRESSION_LIST} sutura_regression_lines)
  set(sutura_regression_names "")
  set(sutura_regression_current "")
  foreach(line IN LISTS sutura_regression_lines)
    string(REGEX REPLACE "#.*$" "" line "${line}")
    if(line MATCHES "^[ \t]*scene[ \t]+([^ \t]+)")
      set(sutura_regression_current ${CMAKE_MATCH_1})
      list(APPEND sutura_regression_names ${sutura_regression_current})
      set(sutura_regression_suite_${sutura_regression_current} quick)
    elseif(line MATCHES "^[ \t]*exclude[ \t]")
      set(sutura_regression_current "")
    elseif(line MATCHES "^[ \t]*suite[ \t]+([a-z]+)" AND sutura_regression_current)
      set(sutura_regression_suite_${sutura_regression_current} ${CMAKE_MATCH_1})
    endif()
  endforeach()
  foreach(name IN LISTS sutura_regression_names)
    set(suite ${sutura_regression_suite_${name}})
    add_test(NAME regression.${name}
             COMMAND $<TARGET_FILE:sutura> regress --list ${SUTURA_REGRESSION_LIST} ${name}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    if(suite STREQUAL "full")
      set_tests_properties(regression.${name} PROPERTIES LABELS "regression-full" TIMEOUT 900)
      if(NOT SUTURA_REGRESSION_FULL)
        set_tests_properties(regression.${name} PROPERTIES DISABLED TRUE)
      endif()
    else()
      set_tests_properties(regression.${name} PROPERTIES LABELS "regression-quick" TIMEOUT 120)
    endif()
  endforeach()
endif()

# The command-line test of the mechanism runs the program: build it first.
if(TARGET test_regress_command AND TARGET sutura)
  add_dependencies(test_regress_command sutura)
endif()
