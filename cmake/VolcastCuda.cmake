# VOLCAST_CUDA=AUTO builds the CUDA backend when nvcc is found; a machine without CUDA builds the
# CPU-only product; ON fails without nvcc; OFF never looks. Default architectures "90": CMake
# builds sm_90 machine code plus compute_90 PTX (JIT-compiled on newer cards); override with
# -DCMAKE_CUDA_ARCHITECTURES=... (e.g. "80;90" or "native").
set(VOLCAST_HAVE_CUDA OFF)
if(NOT VOLCAST_CUDA MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "VOLCAST_CUDA: expected AUTO, ON or OFF, found '${VOLCAST_CUDA}'")
endif()
if(NOT VOLCAST_CUDA STREQUAL "OFF")
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 90)
    endif()
    enable_language(CUDA)
    find_package(CUDAToolkit REQUIRED)
    # CMake < 3.26 does not know nvcc's C++20 flag (nvcc has it since CUDA 12.0).
    if(NOT DEFINED CMAKE_CUDA20_STANDARD_COMPILE_OPTION
       AND CMAKE_CUDA_COMPILER_VERSION VERSION_GREATER_EQUAL 12.0)
      set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
      set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
      # ...nor that the dialect exists: targets needing cxx_std_20 then fail at generation.
      list(APPEND CMAKE_CUDA20_COMPILE_FEATURES cuda_std_20)
      list(APPEND CMAKE_CUDA_COMPILE_FEATURES cuda_std_20)
    endif()
    set(CMAKE_CUDA_STANDARD 20)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    set(VOLCAST_HAVE_CUDA ON)
    message(STATUS "volcast: nvcc ${CMAKE_CUDA_COMPILER_VERSION}, architectures "
                   "${CMAKE_CUDA_ARCHITECTURES}")
  elseif(VOLCAST_CUDA STREQUAL "ON")
    message(FATAL_ERROR "VOLCAST_CUDA=ON but no CUDA compiler was found (set CMAKE_CUDA_COMPILER "
                        "or put nvcc on PATH)")
  else()
    message(STATUS "volcast: no CUDA compiler found; building the CPU-only product")
  endif()
endif()
