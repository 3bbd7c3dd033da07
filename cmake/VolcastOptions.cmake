# User-facing switches. Optional parts turn themselves off when their library is missing.
set(VOLCAST_CUDA "AUTO" CACHE STRING "Build the CUDA backend: AUTO (when nvcc is found), ON, OFF")
set_property(CACHE VOLCAST_CUDA PROPERTY STRINGS AUTO ON OFF)
option(VOLCAST_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(VOLCAST_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VOLCAST_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VOLCAST_BUILD_BENCH "Build the benchmark programs" ON)
# Where a machine has GoogleTest only as source (the GPU machine, or Debian's /usr/src/googletest).
set(VOLCAST_GTEST_SOURCE_DIR "" CACHE PATH "Build GoogleTest from this source tree instead of find_package")
set(VOLCAST_PYTHON "AUTO" CACHE STRING
    "Build the Python module: AUTO (when Python 3, pybind11 and NumPy are found), ON, OFF")
set_property(CACHE VOLCAST_PYTHON PROPERTY STRINGS AUTO ON OFF)
option(VOLCAST_INSTALL "Build libvolcast.so with install rules and the exported CMake package" ON)
set(VOLCAST_MPI "AUTO" CACHE STRING
    "Data-parallel rendering over MPI with IceT compositing: AUTO (when MPI and IceT are found), ON, OFF")
set_property(CACHE VOLCAST_MPI PROPERTY STRINGS AUTO ON OFF)
set(VOLCAST_VIDEO "AUTO" CACHE STRING
    "MP4 movies through FFmpeg's libraries: AUTO (when found), OFF (animate writes PNG sequences only)")
set_property(CACHE VOLCAST_VIDEO PROPERTY STRINGS AUTO OFF)
