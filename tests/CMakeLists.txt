# All CPU tests in one GoogleTest binary; new test files are picked up without editing this file.
file(GLOB VOLCAST_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp cli/*.cpp golden/*.cpp)
# The web viewer's tests (unit/web_*) build only with the viewer (web/ switches off without its
# libraries).
if(NOT TARGET volcast_web_core)
  list(FILTER VOLCAST_TEST_SOURCES EXCLUDE REGEX "/unit/web_[^/]*$")
endif()
add_executable(volcast_tests ${VOLCAST_TEST_SOURCES})
if(TARGET volcast_web_core)
  target_link_libraries(volcast_tests PRIVATE volcast_web_core volcast_turbojpeg
                        nlohmann_json::nlohmann_json)
endif()
target_link_libraries(volcast_tests PRIVATE volcast::volcast volcast_cpu volcast_accel volcast_stream
                      volcast_testing volcast_dist_plan
                      GTest::gtest_main OpenMP::OpenMP_CXX volcast_warnings)
target_include_directories(volcast_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(volcast_tests PRIVATE
  VOLCAST_CLI_PATH="$<TARGET_FILE:volcast_cli>"
  VOLCAST_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  VOLCAST_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden/images"
  VOLCAST_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
add_dependencies(volcast_tests volcast_cli)
# The movie tests decode what animate wrote with the same FFmpeg libraries (when found).
if(TARGET PkgConfig::VOLCAST_FFMPEG)
  target_link_libraries(volcast_tests PRIVATE PkgConfig::VOLCAST_FFMPEG)
  target_compile_definitions(volcast_tests PRIVATE VOLCAST_TEST_VIDEO=1)
endif()
gtest_discover_tests(volcast_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600)

# GPU tests: ctest label "gpu"; each skips with a message when no device is present.
if(TARGET volcast_cuda)
  file(GLOB VOLCAST_GPU_TEST_SOURCES CONFIGURE_DEPENDS gpu/*.cpp)
  if(VOLCAST_GPU_TEST_SOURCES)
    add_executable(volcast_gpu_tests ${VOLCAST_GPU_TEST_SOURCES})
    target_link_libraries(volcast_gpu_tests PRIVATE volcast::volcast volcast_cpu volcast_accel
                          volcast_cuda volcast_testing GTest::gtest_main volcast_warnings)
    target_include_directories(volcast_gpu_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(volcast_gpu_tests PRIVATE
      VOLCAST_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
      VOLCAST_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
    gtest_discover_tests(volcast_gpu_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS gpu TIMEOUT 900)
  endif()
endif()

# MPI tests: the CLI under mpirun (ctest label mpi, run by .ci/steps/mpi.sh rather than with the
# rest of the suite: they launch dozens of MPI jobs).
if(VOLCAST_WITH_MPI)
  file(GLOB VOLCAST_MPI_TEST_SOURCES CONFIGURE_DEPENDS mpi/*.cpp)
  add_executable(volcast_mpi_tests ${VOLCAST_MPI_TEST_SOURCES})
  target_link_libraries(volcast_mpi_tests PRIVATE volcast::volcast volcast_testing GTest::gtest_main
                        volcast_warnings)
  target_include_directories(volcast_mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(volcast_mpi_tests PRIVATE
    VOLCAST_CLI_PATH="$<TARGET_FILE:volcast_cli>"
    VOLCAST_MPIEXEC="${VOLCAST_MPIEXEC}"
    VOLCAST_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    VOLCAST_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
  add_dependencies(volcast_mpi_tests volcast_cli)
  gtest_discover_tests(volcast_mpi_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS mpi TIMEOUT 600)
endif()
