file(GLOB VOLCAST_BENCH_SOURCES CONFIGURE_DEPENDS cpu_*.cpp)
foreach(src ${VOLCAST_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  set_target_properties(bench_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_include_directories(bench_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(bench_${name} PRIVATE volcast::volcast volcast_testing
                        nlohmann_json::nlohmann_json volcast_warnings)
endforeach()
# Data-parallel rendering under mpirun (bench/mpi/strong_scaling.sh).
if(VOLCAST_WITH_MPI)
  add_executable(bench_mpi mpi/bench_mpi.cpp)
  set_target_properties(bench_mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_link_libraries(bench_mpi PRIVATE volcast::volcast volcast_dist volcast_testing
                        MPI::MPI_CXX nlohmann_json::nlohmann_json volcast_warnings)
endif()
if(TARGET volcast_cuda AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cuda/CMakeLists.txt)
  add_subdirectory(cuda)
endif()
