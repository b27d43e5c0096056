# The peer benchmark's scripts (bench/peers/: FEniCSx, optional, never run by ctest) at least
# parse: a syntax check with the project's Python (no dolfinx needed, nothing written).
if(SUTURA_PYTHON)
  set(SUTURA_PEERS_SCRIPTS ${CMAKE_SOURCE_DIR}/bench/peers/fenics_cap.py ${CMAKE_SOURCE_DIR}/bench/peers/compare.py
    ${CMAKE_SOURCE_DIR}/bench/peers/run)
  add_test(NAME peers.scripts_parse
    COMMAND ${SUTURA_PYTHON} -c "import ast, sys; [ast.parse(open(f).read(), f) for f in sys.argv[1:]]"
    ${SUTURA_PEERS_SCRIPTS})
  set_tests_properties(peers.scripts_parse PROPERTIES LABELS "bench")
endif()
