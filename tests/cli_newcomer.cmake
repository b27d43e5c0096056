# Command-line checks of what a newcomer meets first (label "cli").
if(NOT TARGET sutura)
  return()
endif()
# The README's override example works as written.
sutura_cli_test(readme.set_example EXIT 0 ARGS "check|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--set|gravity/tissue.youngModulus=2000"
  TEXT "block")
# A type name where the component's name belongs: the message names the component.
sutura_cli_test(set.type_name EXIT 1 ARGS "check|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--set|gravity/NeoHookean.youngModulus=2000"
  TEXT "the NeoHookean there is named 'tissue': --set gravity/tissue.youngModulus=2000")
# `sutura components` mentions Node and Include: help knows them.
sutura_cli_test(help.node EXIT 0 ARGS "help|Node" TEXT "Node: a group of components")
sutura_cli_test(help.include EXIT 0 ARGS "help|Include" TEXT "relative to the including file")
# sutura-study: help after the subcommand; a missing scene fails before any run, writing no
# report; reports default to out/studies/, not the tracked docs/studies/.
if(TARGET sutura-study)
  function(sutura_study_test name)
    cmake_parse_arguments(T "" "EXIT;ARGS;TEXT;MISSING" "" ${ARGN})
    set(defs -DPROGRAM=$<TARGET_FILE:sutura-study> "-DARGS=${T_ARGS}" -DEXPECT_EXIT=${T_EXIT}
      -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} "-DEXPECT_TEXT=${T_TEXT}")
    if(T_MISSING)
      list(APPEND defs -DEXPECT_MISSING=${T_MISSING})
    endif()
    add_test(NAME cli.study.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_and_check.cmake)
    set_tests_properties(cli.study.${name} PROPERTIES LABELS "cli" TIMEOUT 60)
  endfunction()
  sutura_study_test(help EXIT 0 ARGS "convergence|--help" TEXT "default out/studies/<study>.md")
  sutura_study_test(missing_scene EXIT 1 ARGS "symmetry|no_such_scene.xml|--out|${SUTURA_CLI_OUT}/study/symmetry.md"
    TEXT "scene not found: no_such_scene.xml" MISSING ${SUTURA_CLI_OUT}/study/symmetry.md)
  # A grade below 1 would coarsen the singular lines: refused as a usage error, before any run.
  sutura_study_test(gmsh_grade_below_one EXIT 2 ARGS "families|--gmsh-grade|0.5|--out|${SUTURA_CLI_OUT}/study/families.md"
    TEXT "--gmsh-grade: must be at least 1" MISSING ${SUTURA_CLI_OUT}/study/families.md)
  sutura_study_test(rim_grading_below_one EXIT 2 ARGS "families|--rim-grading|0.9|--out|${SUTURA_CLI_OUT}/study/families.md"
    TEXT "--rim-grading: must be at least 1" MISSING ${SUTURA_CLI_OUT}/study/families.md)
  sutura_study_test(gmsh_grade_not_a_number EXIT 2 ARGS "families|--gmsh-grade|x3|--out|${SUTURA_CLI_OUT}/study/families.md"
    TEXT "--gmsh-grade: 'x3' is not a number > 0" MISSING ${SUTURA_CLI_OUT}/study/families.md)
endif()
