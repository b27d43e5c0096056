# Hypre (BoomerAMG) from Debian's libhypre-dev, built with MPI (OpenMPI): Hypre::HYPRE.
find_package(MPI REQUIRED COMPONENTS C)
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
find_library(HYPRE_LIBRARY HYPRE)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Hypre DEFAULT_MSG HYPRE_INCLUDE_DIR HYPRE_LIBRARY)
if(Hypre_FOUND AND NOT TARGET Hypre::HYPRE)
  add_library(Hypre::HYPRE UNKNOWN IMPORTED)
  set_target_properties(Hypre::HYPRE PROPERTIES IMPORTED_LOCATION ${HYPRE_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${HYPRE_INCLUDE_DIR} INTERFACE_LINK_LIBRARIES MPI::MPI_C)
endif()
