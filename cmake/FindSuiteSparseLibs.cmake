# Debian's SuiteSparse 5.x ships no CMake package: find the pieces we use by hand.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(KLU_LIBRARY klu)
find_library(AMD_LIBRARY amd)
find_library(COLAMD_LIBRARY colamd)
find_library(BTF_LIBRARY btf)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparseLibs DEFAULT_MSG SUITESPARSE_INCLUDE_DIR
  CHOLMOD_LIBRARY KLU_LIBRARY AMD_LIBRARY COLAMD_LIBRARY BTF_LIBRARY SUITESPARSECONFIG_LIBRARY)
if(SuiteSparseLibs_FOUND AND NOT TARGET SuiteSparse::cholmod)
  add_library(SuiteSparse::config UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::config PROPERTIES IMPORTED_LOCATION ${SUITESPARSECONFIG_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${SUITESPARSE_INCLUDE_DIR})
  foreach(lib AMD COLAMD BTF)
    string(TOLOWER ${lib} name)
    add_library(SuiteSparse::${name} UNKNOWN IMPORTED)
    set_target_properties(SuiteSparse::${name} PROPERTIES IMPORTED_LOCATION ${${lib}_LIBRARY}
      INTERFACE_LINK_LIBRARIES SuiteSparse::config)
  endforeach()
  add_library(SuiteSparse::cholmod UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::cholmod PROPERTIES IMPORTED_LOCATION ${CHOLMOD_LIBRARY}
    INTERFACE_LINK_LIBRARIES "SuiteSparse::amd;SuiteSparse::colamd;SuiteSparse::config")
  add_library(SuiteSparse::klu UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::klu PROPERTIES IMPORTED_LOCATION ${KLU_LIBRARY}
    INTERFACE_LINK_LIBRARIES "SuiteSparse::amd;SuiteSparse::colamd;SuiteSparse::btf;SuiteSparse::config")
endif()
