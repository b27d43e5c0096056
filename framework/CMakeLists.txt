# The framework: object model, scene loading, mechanics interfaces and algorithms.
# Knows nothing of any one model (no breast here). One library per layer, each linking only
# the layers it may use (docs/architecture.md, "Layers"); tools/check-layers, a ctest test,
# refuses an #include that crosses a layer the wrong way.
#
#   base        Types.h, Error.h, printable text, input-file limits, memory budget
#   core        object model: Component, Data, Link, Node, Factory, Messages, scene loader
#   mechanics   meshes, energy terms, constraint algebra, reduced system, stage solve
#   io          file formats (VTU, SVG, JSON)
#   stage       MechanicalState: a node's stage, gathered from the scene and solved
#   regression  scene snapshots and their comparison with references
function(sutura_framework_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "DEPENDS")
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(sutura_${name} STATIC ${sources})
  target_link_libraries(sutura_${name} PUBLIC ${arg_DEPENDS} PRIVATE sutura_warnings)
endfunction()

file(GLOB_RECURSE SUTURA_BASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/base/*.cpp)
add_library(sutura_base STATIC ${SUTURA_BASE_SOURCES})
target_include_directories(sutura_base PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(sutura_base PUBLIC Eigen3::Eigen PRIVATE sutura_warnings)

sutura_framework_layer(core DEPENDS sutura_base tinyxml2::tinyxml2 ${CMAKE_DL_LIBS})
sutura_framework_layer(mechanics DEPENDS sutura_base tinyxml2::tinyxml2 OpenMP::OpenMP_CXX)
sutura_framework_layer(io DEPENDS sutura_base)
sutura_framework_layer(stage DEPENDS sutura_core sutura_mechanics)
sutura_framework_layer(regression DEPENDS sutura_core sutura_mechanics sutura_io sutura_stage)

# The whole framework, for what sits above it (components, tools, tests).
add_library(sutura_framework INTERFACE)
target_link_libraries(sutura_framework INTERFACE sutura_core sutura_mechanics sutura_io sutura_stage
  sutura_regression)
