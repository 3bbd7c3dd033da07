# MPI (Debian libopenmpi-dev) and IceT for data-parallel rendering (src/dist, issue 15).
# IceT is not packaged on its own in Debian: scripts/setup.d/icet.sh unpacks its two libraries
# and headers from ParaView's .deb files into VOLCAST_ICET_ROOT (no install, no dependencies).
# Sets VOLCAST_WITH_MPI and, when on, the imported target volcast_icet (IceT + MPI::MPI_CXX).
set(VOLCAST_ICET_ROOT "$ENV{HOME}/.cache/volcast/icet" CACHE PATH
    "IceT unpacked by scripts/setup.d/icet.sh (lib/ and include/)")
set(VOLCAST_WITH_MPI OFF)
if(NOT VOLCAST_MPI STREQUAL "OFF")
  set(MPI_CXX_SKIP_MPICXX TRUE)  # the C API only (the C++ bindings are deprecated)
  find_package(MPI COMPONENTS CXX QUIET)
  find_path(VOLCAST_ICET_INCLUDE IceTMPI.h PATHS ${VOLCAST_ICET_ROOT}/include NO_DEFAULT_PATH)
  find_library(VOLCAST_ICET_CORE_LIB NAMES vtkIceTCore-pv5.11 PATHS ${VOLCAST_ICET_ROOT}/lib
               NO_DEFAULT_PATH)
  find_library(VOLCAST_ICET_MPI_LIB NAMES vtkIceTMPI-pv5.11 PATHS ${VOLCAST_ICET_ROOT}/lib
               NO_DEFAULT_PATH)
  set(_missing "")
  if(NOT MPI_CXX_FOUND)
    list(APPEND _missing "MPI (apt-get install libopenmpi-dev openmpi-bin)")
  endif()
  if(NOT VOLCAST_ICET_INCLUDE OR NOT VOLCAST_ICET_CORE_LIB OR NOT VOLCAST_ICET_MPI_LIB)
    list(APPEND _missing "IceT in ${VOLCAST_ICET_ROOT} (bash scripts/setup.sh unpacks it)")
  endif()
  if(_missing)
    if(VOLCAST_MPI STREQUAL "ON")
      message(FATAL_ERROR "volcast: VOLCAST_MPI=ON but missing: ${_missing}")
    endif()
    message(STATUS "volcast: MPI rendering OFF (missing: ${_missing})")
  else()
    set(VOLCAST_WITH_MPI ON)
    add_library(volcast_icet INTERFACE IMPORTED)
    set_target_properties(volcast_icet PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${VOLCAST_ICET_INCLUDE}"
      INTERFACE_LINK_LIBRARIES "${VOLCAST_ICET_MPI_LIB};${VOLCAST_ICET_CORE_LIB};MPI::MPI_CXX")
    find_program(VOLCAST_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
    message(STATUS "volcast: MPI rendering ON (MPI ${MPI_CXX_VERSION}; IceT "
                   "${VOLCAST_ICET_ROOT}; launcher ${VOLCAST_MPIEXEC})")
  endif()
endif()
