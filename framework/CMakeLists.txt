# The framework: object model, scene loading, mechanics interfaces and algorithms.
# Knows nothing of any one model (no breast here).
file(GLOB_RECURSE SUTURA_FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sutura_framework STATIC ${SUTURA_FRAMEWORK_SOURCES})
target_include_directories(sutura_framework PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(sutura_framework PUBLIC Eigen3::Eigen tinyxml2::tinyxml2 OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
