# Command-line tests (label "cli"): every bad scene exits 1 naming file:line, usage errors
# exit 2, a run writes its folder atomically, a run that does not converge exits 3.
if(NOT TARGET sutura)
  return()
endif()
set(SUTURA_SCENES ${CMAKE_CURRENT_SOURCE_DIR}/data/scenes)
set(SUTURA_CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
set(SUTURA_SOURCE_SCENES ${CMAKE_SOURCE_DIR}/scenes)

# sutura_cli_test(NAME EXIT CODE ARGS a|b|c [TEXT t] [REGEX r] [FROM scene] [EXISTS f] [MISSING d] [CLEAN d]
#                 [FILE f [FILE_TEXT t1|t2] [FILE_REGEX r] [FILE_LACKS r]])   (tests/cli/run_and_check.cmake)
function(sutura_cli_test name)
  cmake_parse_arguments(T "" "EXIT;ARGS;TEXT;REGEX;FROM;EXISTS;MISSING;CLEAN;FILE;FILE_TEXT;FILE_REGEX;FILE_LACKS" "" ${ARGN})
  set(defs -DPROGRAM=$<TARGET_FILE:sutura> "-DARGS=${T_ARGS}" -DEXPECT_EXIT=${T_EXIT} -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR})
  foreach(key TEXT REGEX)
    if(DEFINED T_${key})
      list(APPEND defs "-DEXPECT_${key}=${T_${key}}")
    endif()
  endforeach()
  if(T_FROM)
    list(APPEND defs "-DEXPECT_FROM=${T_FROM}")
  endif()
  if(T_EXISTS)
    list(APPEND defs "-DEXPECT_EXISTS=${T_EXISTS}")
  endif()
  if(T_MISSING)
    list(APPEND defs "-DEXPECT_MISSING=${T_MISSING}")
  endif()
  if(T_CLEAN)
    list(APPEND defs "-DCLEAN=${T_CLEAN}")
  endif()
  if(T_FILE)
    list(APPEND defs "-DEXPECT_FILE=${T_FILE}")
  endif()
  foreach(key FILE_TEXT FILE_REGEX FILE_LACKS)
    if(DEFINED T_${key})
      list(APPEND defs "-D${key}=${T_${key}}")
    endif()
  endforeach()
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_and_check.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli" TIMEOUT 150)
endfunction()

# Every bad scene: `check` and `run` exit 1 with NAME.xml:LINE and the expected text; a run
# leaves no results folder behind.
file(GLOB SUTURA_BAD_SCENES CONFIGURE_DEPENDS ${SUTURA_SCENES}/bad/*.xml)
foreach(scene ${SUTURA_BAD_SCENES})
  get_filename_component(stem ${scene} NAME_WE)
  sutura_cli_test(bad.check.${stem} EXIT 1 ARGS "check|${scene}" FROM ${scene})
  sutura_cli_test(bad.run.${stem} EXIT 1 ARGS "run|${scene}|--out|${SUTURA_CLI_OUT}/bad_${stem}" FROM ${scene}
    CLEAN ${SUTURA_CLI_OUT}/bad_${stem} MISSING ${SUTURA_CLI_OUT}/bad_${stem})
endforeach()
sutura_cli_test(bad.missing_file EXIT 1 ARGS "check|${SUTURA_SCENES}/bad/does_not_exist.xml" TEXT "does_not_exist.xml' does not exist")

# --set naming nothing, or giving a bad value.
sutura_cli_test(set.no_node EXIT 1 ARGS "check|${SUTURA_SCENES}/plugin_example.xml|--set|stag/copy.value=1"
  TEXT "--set 'stag/copy.value=1': no node 'stag' in the root node (did you mean stage?)")
sutura_cli_test(set.no_component EXIT 1 ARGS "check|${SUTURA_SCENES}/plugin_example.xml|--set|stage/cop.value=1"
  TEXT "no component 'cop' in node /stage (did you mean copy?)")
sutura_cli_test(set.no_field EXIT 1 ARGS "check|${SUTURA_SCENES}/plugin_example.xml|--set=out.valu=1"
  TEXT "has no field 'valu' (did you mean value?)")
sutura_cli_test(set.bad_value EXIT 1 ARGS "check|${SUTURA_SCENES}/plugin_example.xml|--set|out.value=1e-3x"
  TEXT "field 'value': '1e-3x' is not a number")
sutura_cli_test(set.malformed EXIT 1 ARGS "check|${SUTURA_SCENES}/plugin_example.xml|--set|value" TEXT "the form is --set")

# Usage errors.
sutura_cli_test(usage.no_command EXIT 2 ARGS "" TEXT "see sutura --help")
sutura_cli_test(usage.unknown_command EXIT 2 ARGS "frobnicate" TEXT "unknown command 'frobnicate'")
sutura_cli_test(usage.unknown_option EXIT 2 ARGS "run|--bogus" TEXT "unknown option '--bogus'")
sutura_cli_test(usage.check_without_scene EXIT 2 ARGS "check" TEXT "which scene?")
sutura_cli_test(usage.two_scenes EXIT 2 ARGS "check|a.xml|b.xml" TEXT "one scene at a time")
sutura_cli_test(usage.set_without_value EXIT 2 ARGS "check|a.xml|--set" TEXT "--set needs a value")
sutura_cli_test(usage.help_unknown EXIT 2 ARGS "help|MechanicalStat" TEXT "did you mean MechanicalState")

# Information.
sutura_cli_test(help EXIT 0 ARGS "--help" TEXT "exit codes")
sutura_cli_test(version EXIT 0 ARGS "--version" REGEX "^sutura [0-9]+\\.[0-9]+")
sutura_cli_test(components EXIT 0 ARGS "components" TEXT "RequiredPlugin")
sutura_cli_test(components.plugin EXIT 0 ARGS "components|--plugin|sutura_example" TEXT "[plugin sutura_example]")
sutura_cli_test(help.component EXIT 0 ARGS "help|MechanicalState" TEXT "mesh  (link to MeshProvider, required)")
# An enumeration field lists its words and its default.
sutura_cli_test(help.enumeration EXIT 0 ARGS "help|KinsolSolver" TEXT "strategy  (one of linesearch|none|energy|picard|fixedpoint|trustregion, default energy)")
sutura_cli_test(help.plugin_component EXIT 0 ARGS "help|ExampleOutput|--plugin|sutura_example" TEXT "value  (number, m, default 1, >= 0)")

# Good scenes.
sutura_cli_test(check.plugin EXIT 0 ARGS "check|${SUTURA_SCENES}/plugin_example.xml" TEXT "parsed, linked and initialised")
sutura_cli_test(check.include EXIT 0 ARGS "check|${SUTURA_SCENES}/include_main.xml" TEXT "ExampleOutput 'part'")
# The region report of `sutura check`: each deliberate mistake of region_shapes.msh named.
sutura_cli_test(check.region_report.plane EXIT 0 ARGS "check|${SUTURA_SCENES}/region_report.xml"
  TEXT "the rest nodes of region 'top' are up to 0.001 m from the plane")
sutura_cli_test(check.region_report.chains EXIT 0 ARGS "check|${SUTURA_SCENES}/region_report.xml"
  REGEX "warning: corner: curve, 18 edges, length 3 m, not a chain.*warning: twoEdges: curve, 12 edges, length 2 m, 2 chains")
sutura_cli_test(check.region_report.inward EXIT 0 ARGS "check|${SUTURA_SCENES}/region_report.xml"
  TEXT "bottom: surface, 90 triangles, area 1 m^2, 90 on the boundary (90 listed facing inward, turned outward)")
sutura_cli_test(check.region_report.uncovered EXIT 0 ARGS "check|${SUTURA_SCENES}/region_report.xml"
  REGEX "boundary: 552 triangles, 360 in no named surface region")
sutura_cli_test(check.region_report.duplicates EXIT 0
  ARGS "check|${SUTURA_SCENES}/region_report.xml|--set|mesh.file=${CMAKE_CURRENT_SOURCE_DIR}/data/meshes/regions/duplicate_nodes.msh|--set|stage/base.region=all|--set|stage/lid.region=all"
  TEXT "nodes at the same position as another node")
# The plugin's outputs: `copy` reads out.value through its link (3.25, set on the command
# line), `out` writes it twice (repeat="2"); quadratic mode squares it.
sutura_cli_test(run.plugin EXIT 0 ARGS "run|${SUTURA_SCENES}/plugin_example.xml|--out|${SUTURA_CLI_OUT}/plugin|--set|out.value=3.25"
  CLEAN ${SUTURA_CLI_OUT}/plugin FILE ${SUTURA_CLI_OUT}/plugin/copy.txt FILE_REGEX "^3.25[\r\n]+other /out[\r\n]*$")
sutura_cli_test(run.plugin_repeat EXIT 0 ARGS "run|${SUTURA_SCENES}/plugin_example.xml|--out|${SUTURA_CLI_OUT}/plugin_repeat|--set|out.value=3.25"
  CLEAN ${SUTURA_CLI_OUT}/plugin_repeat FILE ${SUTURA_CLI_OUT}/plugin_repeat/out.txt FILE_REGEX "^3.25[\r\n]+3.25[\r\n]*$")
sutura_cli_test(run.plugin_quadratic EXIT 0
  ARGS "run|${SUTURA_SCENES}/plugin_example.xml|--out|${SUTURA_CLI_OUT}/plugin_quadratic|--set|out.value=3.25|--set|stage/copy.mode=quadratic"
  CLEAN ${SUTURA_CLI_OUT}/plugin_quadratic FILE ${SUTURA_CLI_OUT}/plugin_quadratic/copy.txt FILE_REGEX "^10.5625[\r\n]+other /out")
sutura_cli_test(run.default_out EXIT 0 ARGS "run|${SUTURA_SCENES}/include_main.xml"
  CLEAN ${CMAKE_CURRENT_BINARY_DIR}/out/include_main EXISTS ${CMAKE_CURRENT_BINARY_DIR}/out/include_main/run.json)
sutura_cli_test(run.not_converged EXIT 3 ARGS "run|${SUTURA_SCENES}/not_converged.xml|--out|${SUTURA_CLI_OUT}/not_converged"
  TEXT "not converged" CLEAN ${SUTURA_CLI_OUT}/not_converged EXISTS ${SUTURA_CLI_OUT}/not_converged/out.txt
  FILE ${SUTURA_CLI_OUT}/not_converged/run.json FILE_TEXT "\"converged\": false|/out: ExampleOutput was told not to converge")
sutura_cli_test(run.refuses_foreign_folder EXIT 1 ARGS "run|${SUTURA_SCENES}/plugin_example.xml|--out|${SUTURA_SCENES}/bad"
  TEXT "was not written by sutura")

# Real solvers that cannot finish: exit 3, the last state written and marked.
# The VTU (ascii, so that numbers can be read) says converged 0 and why, and holds no NaN
# or inf token; the pictures carry the NOT CONVERGED banner, run.json "converged": false.
set(sutura_no_nan "[ \t\r\n>]-?([Nn][Aa][Nn]|[Ii][Nn][Ff])")
set(sutura_vtu_not_converged "Name=\"converged\"[^>]*>[ \t\r\n]*0[ \t\r\n]*<")
sutura_cli_test(run.solver_hits_max_iterations EXIT 3
  ARGS "run|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--set|gravity/solver.maxIterations=1|--set|vtu.encoding=ascii|--out|${SUTURA_CLI_OUT}/max_iterations"
  TEXT "NOT CONVERGED" CLEAN ${SUTURA_CLI_OUT}/max_iterations
  FILE ${SUTURA_CLI_OUT}/max_iterations/gravity.vtu FILE_REGEX "${sutura_vtu_not_converged}" FILE_LACKS "${sutura_no_nan}")
sutura_cli_test(run.solver_hits_max_iterations.picture EXIT 3
  ARGS "run|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--set|gravity/solver.maxIterations=1|--out|${SUTURA_CLI_OUT}/max_iterations_svg"
  CLEAN ${SUTURA_CLI_OUT}/max_iterations_svg FILE ${SUTURA_CLI_OUT}/max_iterations_svg/gravity_frontal.svg
  FILE_REGEX "NOT CONVERGED<.*KIN_MAXITER_REACHED")
sutura_cli_test(run.solver_hits_max_iterations.run_json EXIT 3
  ARGS "run|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--set|gravity/solver.maxIterations=1|--out|${SUTURA_CLI_OUT}/max_iterations_json"
  CLEAN ${SUTURA_CLI_OUT}/max_iterations_json FILE ${SUTURA_CLI_OUT}/max_iterations_json/run.json
  FILE_TEXT "\"converged\": false|/gravity/state: not converged (KIN_MAXITER_REACHED)")
sutura_cli_test(run.inverted_start EXIT 3
  ARGS "run|${SUTURA_SCENES}/inverted_start.xml|--set|VtuExporter.encoding=ascii|--out|${SUTURA_CLI_OUT}/inverted_start"
  TEXT "inverts elements" CLEAN ${SUTURA_CLI_OUT}/inverted_start
  FILE ${SUTURA_CLI_OUT}/inverted_start/squash.vtu FILE_REGEX "${sutura_vtu_not_converged}" FILE_LACKS "${sutura_no_nan}")

# A run on a scan writes each skin node's signed distance to the scan as a point array of the
# skin file and its range over the skin in metrics.json (and the summary), and the skin in the
# scan's frame as STL, PLY (with the distance) and OBJ.
sutura_cli_test(scan.signed_distance EXIT 0 ARGS "run|${SUTURA_SOURCE_SCENES}/reduction_from_scan.xml|--out|${SUTURA_CLI_OUT}/scan_distance"
  REGEX "signedDistanceToScan on 'skin' from -[0-9.]+ mm to [0-9.]+ mm"
  CLEAN ${SUTURA_CLI_OUT}/scan_distance FILE ${SUTURA_CLI_OUT}/scan_distance/gravity_skin.vtu FILE_TEXT "Name=\"signedDistanceToScan\"")
sutura_cli_test(scan.signed_distance_range EXIT 0 ARGS "run|${SUTURA_SOURCE_SCENES}/reduction_from_scan.xml|--out|${SUTURA_CLI_OUT}/scan_distance_range"
  CLEAN ${SUTURA_CLI_OUT}/scan_distance_range FILE ${SUTURA_CLI_OUT}/scan_distance_range/metrics.json
  FILE_REGEX "\"skinFields\": {[^}]*\"signedDistanceToScan\": {[^}]*\"min\": -0\\.0[0-9]+")
sutura_cli_test(scan.surface_ply EXIT 0 ARGS "run|${SUTURA_SOURCE_SCENES}/reduction_from_scan.xml|--out|${SUTURA_CLI_OUT}/scan_ply"
  EXISTS ${SUTURA_CLI_OUT}/scan_ply/gravity_skin_scan.obj
  CLEAN ${SUTURA_CLI_OUT}/scan_ply FILE ${SUTURA_CLI_OUT}/scan_ply/gravity_skin_scan.ply
  FILE_TEXT "format binary_little_endian 1.0|property float signed_distance_to_scan")
sutura_cli_test(scan.unknown_surface_format EXIT 1
  ARGS "run|${SUTURA_SOURCE_SCENES}/reduction_from_scan.xml|--set|gravityScan.format=stl vtk|--out|${SUTURA_CLI_OUT}/scan_bad_format"
  TEXT "unknown format 'vtk' (allowed: stl, ply, obj)" CLEAN ${SUTURA_CLI_OUT}/scan_bad_format MISSING ${SUTURA_CLI_OUT}/scan_bad_format)

# Grid sequencing (--coarse): the stages are solved on a coarser mesh first, and the fine
# stages start from those solutions; run.json records the levels. A bad level names itself;
# a level whose mesh is not of the same body is refused before the fine solve, and nothing
# is written.
sutura_cli_test(run.coarse_level EXIT 0
  ARGS "run|${SUTURA_SOURCE_SCENES}/reduction_symmetric.xml|--set|breast.resolution=8|--coarse|breast.resolution=4|--out|${SUTURA_CLI_OUT}/coarse_level"
  TEXT "2 stage(s) start from coarse level 1 (breast.resolution=4)" CLEAN ${SUTURA_CLI_OUT}/coarse_level
  FILE ${SUTURA_CLI_OUT}/coarse_level/run.json FILE_TEXT "\"coarseLevels\"|\"breast.resolution=4\"|\"converged\": true")
sutura_cli_test(run.coarse_two_levels EXIT 0
  ARGS "run|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--coarse|block.divisions=1 1 1|--coarse=block.divisions=2 2 2|--out|${SUTURA_CLI_OUT}/coarse_two_levels"
  TEXT "coarse level 2 (block.divisions=2 2 2): solving its stages first" CLEAN ${SUTURA_CLI_OUT}/coarse_two_levels
  FILE ${SUTURA_CLI_OUT}/coarse_two_levels/run.json FILE_TEXT "\"block.divisions=1 1 1\"|\"block.divisions=2 2 2\"")
sutura_cli_test(run.coarse_bad_override EXIT 1
  ARGS "run|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--coarse|block.divison=1 1 1|--out|${SUTURA_CLI_OUT}/coarse_bad"
  TEXT "coarse level 1 (block.divison=1 1 1): --set 'block.divison=1 1 1': " MISSING ${SUTURA_CLI_OUT}/coarse_bad)
sutura_cli_test(run.coarse_other_body EXIT 1
  ARGS "run|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--coarse|block.size=0.02 0.02 0.02|--out|${SUTURA_CLI_OUT}/coarse_other"
  TEXT "cannot start from the coarse level: rest node" MISSING ${SUTURA_CLI_OUT}/coarse_other)
sutura_cli_test(run.coarse_empty EXIT 2 ARGS "run|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--coarse=" TEXT "--coarse needs PATH.FIELD=VALUE")
# --coarse auto: the generated meshes at half their resolution (resolutionLeft too); a scene
# whose meshes are read from files cannot say what is coarser.
sutura_cli_test(run.coarse_auto EXIT 0
  ARGS "run|${SUTURA_SOURCE_SCENES}/reduction_asymmetric_nonmatching.xml|--set|breast.resolution=8|--set|breast.resolutionLeft=16|--coarse|auto|--out|${SUTURA_CLI_OUT}/coarse_auto"
  TEXT "2 stage(s) start from coarse level 1 (breast.resolution=4;breast.resolutionLeft=8)" CLEAN ${SUTURA_CLI_OUT}/coarse_auto)
sutura_cli_test(run.coarse_auto_from_files EXIT 1
  ARGS "run|${SUTURA_SOURCE_SCENES}/reduction_symmetric_gmsh.xml|--coarse|auto|--out|${SUTURA_CLI_OUT}/coarse_auto_files"
  TEXT "coarse level 'auto': no mesh of this scene can build its body coarser" MISSING ${SUTURA_CLI_OUT}/coarse_auto_files)
# Without --coarse, a stage of at least 20000 tetrahedra (kDefaultCoarseTetrahedra) starts
# from the automatic level; --coarse none keeps it on its own guess; a smaller scene says nothing.
sutura_cli_test(run.coarse_by_default EXIT 0
  ARGS "run|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--set|block.divisions=15 15 15|--out|${SUTURA_CLI_OUT}/coarse_default"
  TEXT "stage gravity has 20250 tetrahedra (at least 20000): its stages are solved first on a coarser mesh of the same body (block.divisions=8 8 8)"
  CLEAN ${SUTURA_CLI_OUT}/coarse_default
  FILE ${SUTURA_CLI_OUT}/coarse_default/run.json FILE_TEXT "\"block.divisions=8 8 8\"|\"coarseLevelsFrom\": \"default\"")
sutura_cli_test(check.coarse_by_default EXIT 0
  ARGS "check|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--set|block.divisions=15 15 15"
  TEXT "run: stage gravity has 20250 tetrahedra (at least 20000): its stages are solved first")
sutura_cli_test(run.coarse_none EXIT 0
  ARGS "run|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--set|block.divisions=15 15 15|--coarse|none|--out|${SUTURA_CLI_OUT}/coarse_none"
  CLEAN ${SUTURA_CLI_OUT}/coarse_none
  FILE ${SUTURA_CLI_OUT}/coarse_none/run.json FILE_TEXT "\"coarseLevels\": []" FILE_LACKS "divisions=8")
sutura_cli_test(run.coarse_none_alone EXIT 2
  ARGS "run|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--coarse|none|--coarse|block.divisions=1 1 1" TEXT "--coarse none stands alone")
sutura_cli_test(run.coarse_auto_alone EXIT 2
  ARGS "run|${SUTURA_SOURCE_SCENES}/reduction_symmetric.xml|--coarse|auto|--coarse|breast.resolution=3" TEXT "--coarse auto stands alone")
