# An out-of-tree consumer of the installed C++ package (.ci/steps/package.sh builds it):
#   cmake -S examples/cpp -B build-consumer -DCMAKE_PREFIX_PATH=/where/volcast/is/installed
cmake_minimum_required(VERSION 3.20)
project(volcast_consumer LANGUAGES CXX)
find_package(volcast 0.1 CONFIG REQUIRED)
add_executable(render_file render_file.cpp)
target_link_libraries(render_file PRIVATE volcast::volcast)
# distributed.h: run under mpirun (a build without MPI says so when it starts).
add_executable(render_distributed render_distributed.cpp)
target_link_libraries(render_distributed PRIVATE volcast::volcast)
