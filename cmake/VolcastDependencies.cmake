# Required libraries come from Debian -dev packages (scripts/setup.sh installs them).
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Parsers of hostile input we do not write ourselves: XML (VTI) and zip (zip'd DICOM series).
# libzip by header and library: Debian's libzip CMake package names tools (zipcmp, ...) that the
# -dev package does not install.
find_package(pugixml REQUIRED)
find_path(VOLCAST_LIBZIP_INCLUDE zip.h REQUIRED)
find_library(VOLCAST_LIBZIP_LIB zip REQUIRED)
add_library(volcast_libzip INTERFACE IMPORTED)
set_target_properties(volcast_libzip PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${VOLCAST_LIBZIP_INCLUDE}"
                                                INTERFACE_LINK_LIBRARIES "${VOLCAST_LIBZIP_LIB}")
find_package(CLI11 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()
find_package(Threads REQUIRED)
# Google Highway (Debian libhwy-dev): the CPU fast path's portable SIMD with runtime dispatch.
find_package(hwy REQUIRED)
# oneTBB (Debian libtbb-dev): the fast path's tile scheduling (work stealing).
find_package(TBB REQUIRED)

if(VOLCAST_BUILD_TESTS)
  if(VOLCAST_GTEST_SOURCE_DIR)
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
    add_subdirectory(${VOLCAST_GTEST_SOURCE_DIR} ${CMAKE_BINARY_DIR}/_gtest EXCLUDE_FROM_ALL)
    add_library(GTest::gtest ALIAS gtest)
    add_library(GTest::gtest_main ALIAS gtest_main)
  else()
    find_package(GTest REQUIRED)
  endif()
  include(GoogleTest)
endif()
