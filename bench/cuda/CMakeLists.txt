# CUDA benchmarks (included by bench/CMakeLists.txt when the CUDA backend is built).
add_library(volcast_bench_ceiling STATIC texture_ceiling.cu)
target_include_directories(volcast_bench_ceiling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(volcast_bench_ceiling PUBLIC volcast_cuda PRIVATE volcast_warnings)

add_executable(bench_cuda_render render_bench.cpp)
set_target_properties(bench_cuda_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(bench_cuda_render PRIVATE volcast_bench_ceiling volcast_cuda volcast::volcast
                      volcast_testing nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
                      volcast_warnings)

# Out-of-core rendering (issue 7): in-core vs bricked, upload bandwidth, a large mmap'd volume.
add_executable(bench_cuda_ooc ooc_bench.cpp)
set_target_properties(bench_cuda_ooc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(bench_cuda_ooc PRIVATE volcast_cuda volcast::volcast volcast_testing
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX volcast_warnings)
