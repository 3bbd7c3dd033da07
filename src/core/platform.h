// Host/device portability for the shared core: every function here compiles for the CPU and the
// GPU.
#pragma once

#if defined(__CUDACC__)
#define VOLCAST_HD __host__ __device__
#define VOLCAST_INLINE __forceinline__
#else
#define VOLCAST_HD
#define VOLCAST_INLINE inline
#endif

#define VOLCAST_HDI VOLCAST_HD VOLCAST_INLINE
