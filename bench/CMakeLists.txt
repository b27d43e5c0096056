# Benchmark programs: each bench/*.cpp is one program printing its figures. Never run by ctest.
file(GLOB SUTURA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${SUTURA_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sutura_components benchmark::benchmark sutura_warnings)
endforeach()
