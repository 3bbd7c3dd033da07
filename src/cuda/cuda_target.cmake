# Extra settings of the volcast_cuda target (included from src/CMakeLists.txt).
# The CUDA code throws volcast::Error, a header-only public type.
target_include_directories(volcast_cuda PRIVATE ${PROJECT_SOURCE_DIR}/include)
# The strict path rounds like the host reference: no fused multiply-add contraction.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/render_kernel_strict.cu PROPERTIES
                            COMPILE_OPTIONS "--fmad=false")
# GPU stage 1 rounds like the host builder (the same lists): no contraction either.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/gpu_worklist_builder.cu PROPERTIES
                            COMPILE_OPTIONS "--fmad=false")
option(VOLCAST_CUDA_RESOURCE_USAGE "Print registers, shared memory and spills of every kernel" OFF)
if(VOLCAST_CUDA_RESOURCE_USAGE)
  target_compile_options(volcast_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--resource-usage>)
endif()
# The bricked strict kernel (issue 7) likewise: the out-of-core path's CPU-exact check.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/brick_kernel_strict.cu PROPERTIES
                            COMPILE_OPTIONS "--fmad=false")
# Debug builds wait for the device after every launch (cuda_check.h); this forces it in others.
option(VOLCAST_CUDA_SYNC_LAUNCHES "Synchronise and check after every kernel launch" OFF)
if(VOLCAST_CUDA_SYNC_LAUNCHES)
  target_compile_definitions(volcast_cuda PRIVATE VOLCAST_CUDA_SYNC_LAUNCHES=1)
endif()
