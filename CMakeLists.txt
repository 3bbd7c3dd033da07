cmake_minimum_required(VERSION 3.25)
project(volcast VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries also go into libvolcast.so (package/) and the Python module (python/):
# position-independent code everywhere. GCC would then keep every exported function
# interposable (no inlining within a file); nothing here relies on interposition.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU>:-fno-semantic-interposition>)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(VolcastOptions)
include(VolcastWarnings)
include(VolcastSanitizers)
include(VolcastDependencies)
include(VolcastCuda)
include(VolcastMpi)

enable_testing()

add_subdirectory(src)
add_subdirectory(testing)
# Optional parts that live outside src/ (each switches itself off when its libraries are missing).
foreach(part web python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
add_subdirectory(apps/volcast)
# libvolcast.so, install rules, the exported CMake package and the pkg-config file.
if(VOLCAST_INSTALL)
  add_subdirectory(package)
endif()
if(VOLCAST_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(VOLCAST_BUILD_BENCH)
  add_subdirectory(bench)
endif()

message(STATUS "volcast: CUDA toolchain ${VOLCAST_HAVE_CUDA}, CUDA backend ${VOLCAST_WITH_CUDA}")
message(STATUS "volcast: MPI rendering ${VOLCAST_WITH_MPI}")
