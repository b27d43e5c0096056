cmake_minimum_required(VERSION 3.24)
project(sutura VERSION 0.1.0 LANGUAGES C CXX)

# Release unless told otherwise: users run real simulations with this build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# No a*b + c contracted into a fused multiply-add (ISO mode's default, stated here because
# results depend on it): the lane kernels run the scalar kernels' operations in the same order
# and must give the same bits (docs/architecture.md, "Fourth round").
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(SUTURA_BUILD_TESTS "Build the unit and scene tests" ON)
option(SUTURA_BUILD_BENCH "Build the benchmark programs" ON)
option(SUTURA_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

option(SUTURA_WERROR "Treat compiler warnings as errors (tools/test and CI turn it on)" OFF)

# The warnings of our own targets: linked PRIVATE to each of them (never to what they export),
# so that warnings stay ours and do not leak into a user's build of a plugin.
add_library(sutura_warnings INTERFACE)
target_compile_options(sutura_warnings INTERFACE -Wall -Wextra)
# GCC 12 reports -Wrestrict on plain std::string concatenation inlined from libstdc++
# (GCC bug 105329, a false positive); it would hide real warnings in the noise.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(sutura_warnings INTERFACE -Wno-restrict)
endif()
if(SUTURA_WERROR)
  target_compile_options(sutura_warnings INTERFACE -Werror)
endif()
if(SUTURA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
find_package(SUNDIALS REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(SuiteSparseLibs REQUIRED)
find_package(Hypre REQUIRED)

add_compile_definitions(SUTURA_VERSION="${PROJECT_VERSION}"
                        SUTURA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_subdirectory(framework)
add_subdirectory(components)
add_subdirectory(tools)
add_subdirectory(python)

if(SUTURA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SUTURA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
