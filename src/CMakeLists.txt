# Layering (enforced by target links): core <- model, accel, cpu, io, stream <- api; cuda <- core
# only (it sees stream's and accel's header-only parts).

# core: header-only, host + device.
add_library(volcast_core INTERFACE)
target_include_directories(volcast_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(volcast_core INTERFACE cxx_std_20)

# model: the public types of include/volcast and the frame set-up both backends share.
file(GLOB VOLCAST_MODEL_SOURCES CONFIGURE_DEPENDS model/*.cpp)
add_library(volcast_model STATIC ${VOLCAST_MODEL_SOURCES})
target_include_directories(volcast_model PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(volcast_model PUBLIC volcast_core PRIVATE nlohmann_json::nlohmann_json
                      OpenMP::OpenMP_CXX volcast_warnings)

# io: one file per format.
file(GLOB VOLCAST_IO_SOURCES CONFIGURE_DEPENDS io/*.cpp)
add_library(volcast_io STATIC ${VOLCAST_IO_SOURCES})
target_link_libraries(volcast_io PUBLIC volcast_model PRIVATE PNG::PNG ZLIB::ZLIB pugixml::pugixml
                      volcast_libzip volcast_warnings)
include(${CMAKE_CURRENT_SOURCE_DIR}/io/optional_formats.cmake OPTIONAL)

# accel: min-max octree, opacity range table, work-list builder (stage 1).
file(GLOB VOLCAST_ACCEL_SOURCES CONFIGURE_DEPENDS accel/*.cpp)
add_library(volcast_accel STATIC ${VOLCAST_ACCEL_SOURCES})
target_link_libraries(volcast_accel PUBLIC volcast_model volcast_core PRIVATE OpenMP::OpenMP_CXX volcast_warnings)

# cpu: the reference renderer and the fast path (Highway SIMD, runtime dispatch). No FMA
# contraction: the fast path repeats the reference's float operations in the same order, and the
# reference must not fuse them differently on targets with FMA.
file(GLOB VOLCAST_CPU_SOURCES CONFIGURE_DEPENDS cpu/*.cpp)
add_library(volcast_cpu STATIC ${VOLCAST_CPU_SOURCES})
target_link_libraries(volcast_cpu PUBLIC volcast_model volcast_core volcast_accel hwy::hwy
                      PRIVATE OpenMP::OpenMP_CXX TBB::tbb volcast_warnings)
target_compile_options(volcast_cpu PRIVATE -ffp-contract=off)
# SSSE3-only CPUs (no SSE4.1) take the portable emulation; one target less to compile.
# Under ASan + UBSan each target's instantiation of the packet march is slow to build; keep the
# portable emulation and AVX2 (the CI machine's best) so both kinds of code stay checked there.
# At -O1 -g1 (ASan's own advice; line tables are enough for its reports) packet_march.cpp builds
# in 258 s of CPU instead of about 950 s at -O2 -g (measured on the 2-core machine, two targets).
if(VOLCAST_SANITIZE)
  target_compile_definitions(volcast_cpu PRIVATE HWY_DISABLED_TARGETS=HWY_SSSE3|HWY_SSE4|HWY_AVX3)
  set_source_files_properties(cpu/packet_march.cpp cpu/packet_rays.cpp
                              PROPERTIES COMPILE_OPTIONS "-O1;-g1")
else()
  target_compile_definitions(volcast_cpu PRIVATE HWY_DISABLED_TARGETS=HWY_SSSE3)
endif()

# stream: the streaming pipeline's plan, unit scheduler and frame loop, free of CUDA, behind the
# device interface of stream/stream_device.h (header-only: src/cuda implements it).
file(GLOB VOLCAST_STREAM_SOURCES CONFIGURE_DEPENDS stream/*.cpp)
add_library(volcast_stream STATIC ${VOLCAST_STREAM_SOURCES})
target_include_directories(volcast_stream PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(volcast_stream PUBLIC volcast_core Threads::Threads PRIVATE volcast_warnings)

# cuda: the only folder that includes CUDA headers. Built when nvcc was found (VOLCAST_HAVE_CUDA)
# and the folder has sources; until then a CUDA machine still builds the CPU product.
set(VOLCAST_WITH_CUDA OFF)
if(VOLCAST_HAVE_CUDA)
  file(GLOB VOLCAST_CUDA_SOURCES CONFIGURE_DEPENDS cuda/*.cu cuda/*.cpp)
  if(VOLCAST_CUDA_SOURCES)
    set(VOLCAST_WITH_CUDA ON)
    add_library(volcast_cuda STATIC ${VOLCAST_CUDA_SOURCES})
    target_link_libraries(volcast_cuda PUBLIC volcast_core CUDA::cudart PRIVATE volcast_warnings)
    set_target_properties(volcast_cuda PROPERTIES CUDA_SEPARABLE_COMPILATION OFF
                                                  POSITION_INDEPENDENT_CODE ON)
    target_compile_options(volcast_cuda PRIVATE
                           $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -lineinfo>)
    include(${CMAKE_CURRENT_SOURCE_DIR}/cuda/cuda_target.cmake OPTIONAL)
  else()
    message(STATUS "volcast: nvcc found but src/cuda has no sources yet; CUDA backend not built")
  endif()
endif()
set(VOLCAST_WITH_CUDA ${VOLCAST_WITH_CUDA} PARENT_SCOPE)

# api: Renderer::create(Backend); the edge where backends meet the public types. Its cuda_*.cpp
# files (the CUDA Renderer) are compiled only with the CUDA backend.
file(GLOB VOLCAST_API_SOURCES CONFIGURE_DEPENDS api/*.cpp)
if(NOT VOLCAST_WITH_CUDA)
  list(FILTER VOLCAST_API_SOURCES EXCLUDE REGEX "/cuda_[^/]*\\.cpp$")
endif()
add_library(volcast_api STATIC ${VOLCAST_API_SOURCES})
target_link_libraries(volcast_api PUBLIC volcast_model volcast_io
                      PRIVATE volcast_cpu volcast_accel volcast_stream OpenMP::OpenMP_CXX
                      volcast_warnings)
if(VOLCAST_WITH_CUDA)
  target_link_libraries(volcast_api PRIVATE volcast_cuda)
  target_compile_definitions(volcast_api PRIVATE VOLCAST_WITH_CUDA=1)
else()
  target_compile_definitions(volcast_api PRIVATE VOLCAST_WITH_CUDA=0)
endif()
add_library(volcast::volcast ALIAS volcast_api)

# series: time series of volumes (a list, a glob, a numbered folder, one 4-D file), read a step at
# a time, and the prefetch thread that prepares the next step. On io and model only; part of
# volcast::volcast.
file(GLOB VOLCAST_SERIES_SOURCES CONFIGURE_DEPENDS series/*.cpp)
add_library(volcast_series STATIC ${VOLCAST_SERIES_SOURCES})
target_link_libraries(volcast_series PUBLIC volcast_model volcast_io PRIVATE Threads::Threads
                      volcast_warnings)
target_link_libraries(volcast_api PUBLIC volcast_series)

# animate: a movie's timeline (camera paths, time ranges, TF keyframes; the JSON script). On
# model only; part of volcast::volcast.
file(GLOB VOLCAST_ANIMATE_SOURCES CONFIGURE_DEPENDS animate/*.cpp)
add_library(volcast_animate STATIC ${VOLCAST_ANIMATE_SOURCES})
target_link_libraries(volcast_animate PUBLIC volcast_model PRIVATE nlohmann_json::nlohmann_json
                      volcast_warnings)
target_link_libraries(volcast_api PUBLIC volcast_animate)
# dist: data-parallel rendering (docs/distributed.md). The plan (k-d split, parts, layers; the
# camera's matrices are model/screen_projection) needs no MPI and is unit-tested alone; MPI and
# IceT come with VOLCAST_WITH_MPI, else the public API (volcast/distributed.h) says the build has
# no MPI.
add_library(volcast_dist_plan STATIC dist/kd_split.cpp dist/part_box.cpp dist/layers.cpp)
target_link_libraries(volcast_dist_plan PUBLIC volcast_model volcast_core
                      PRIVATE OpenMP::OpenMP_CXX volcast_warnings)
set(VOLCAST_DIST_SOURCES dist/distributed_common.cpp dist/file_readers.cpp)
if(VOLCAST_WITH_MPI)
  list(APPEND VOLCAST_DIST_SOURCES dist/mpi_session.cpp dist/collective.cpp dist/part_io.cpp
       dist/icet_compositor.cpp dist/distributed_renderer.cpp dist/gpu_binding.cpp)
else()
  list(APPEND VOLCAST_DIST_SOURCES dist/no_mpi.cpp)
endif()
add_library(volcast_dist STATIC ${VOLCAST_DIST_SOURCES})
target_link_libraries(volcast_dist PUBLIC volcast_api volcast_dist_plan PRIVATE volcast_warnings)
if(VOLCAST_WITH_MPI)
  target_link_libraries(volcast_dist PRIVATE volcast_icet)
endif()
