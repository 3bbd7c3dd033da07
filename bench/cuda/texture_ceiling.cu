#include "texture_ceiling.h"

#include <algorithm>
#include <cstdint>
#include <random>

#include "cuda/cuda_check.h"
#include "cuda/device_buffer.h"
#include "cuda/device_texture.h"

namespace volcast::bench {

namespace {

constexpr int kImage = 1024;   // rays: kImage x kImage threads
constexpr int kSamples = 512;  // per ray
constexpr float kStep = 0.5f;  // voxels between samples, as the renderer's default

struct RayGrid {
  float x0, y0, spacing;  // ray origins on the z = z0 plane
  float z0;
  float dx, dy, dz;  // step vector
};

// Threads of a warp take an 8 x 4 patch of rays (as the renderer's region-major layout does).
__device__ __forceinline__ void rayOf(int& rx, int& ry) {
  const int warp = int(threadIdx.x) >> 5, lane = int(threadIdx.x) & 31;
  const int blockX = int(blockIdx.x) % (kImage / 32), blockY = int(blockIdx.x) / (kImage / 32);
  rx = blockX * 32 + warp * 8 + (lane & 7);
  ry = blockY * 4 + (lane >> 3);
}

template <bool kFilter>
__global__ void __launch_bounds__(128)
    marchVolume(cudaTextureObject_t tex, RayGrid g, float* __restrict__ out) {
  int rx, ry;
  rayOf(rx, ry);
  float x = g.x0 + rx * g.spacing + 0.5f, y = g.y0 + ry * g.spacing + 0.5f, z = g.z0 + 0.5f;
  float sum = 0.0f;
#pragma unroll 8
  for (int i = 0; i < kSamples; ++i) {
    sum += tex3D<float>(tex, x, y, z);
    x += g.dx;
    y += g.dy;
    z += g.dz;
  }
  out[size_t(ry) * kImage + rx] = sum;
}

__global__ void __launch_bounds__(128)
    lookupTable(cudaTextureObject_t tf, float n, float* __restrict__ out) {
  int rx, ry;
  rayOf(rx, ry);
  float s = float((rx * 7 + ry * 13) & 1023) / 1023.0f;
  float4 sum = make_float4(0, 0, 0, 0);
#pragma unroll 8
  for (int i = 0; i < kSamples; ++i) {
    const float4 v = tex1D<float4>(tf, s * (n - 1.0f) + 0.5f);
    sum.x += v.x;
    sum.w += v.w;
    s = s + 0.0137f;
    s = s > 1.0f ? s - 1.0f : s;
  }
  out[size_t(ry) * kImage + rx] = sum.x + sum.w;
}

double medianOf(std::vector<float> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class Launch>
double timeMs(Launch&& launch, int repeats) {
  cuda::Event a, b;
  for (int i = 0; i < 3; ++i)
    launch();  // warm-up
  VOLCAST_CUDA_CHECK(cudaDeviceSynchronize());
  std::vector<float> ms;
  for (int i = 0; i < repeats; ++i) {
    VOLCAST_CUDA_CHECK(cudaEventRecord(a.get()));
    launch();
    VOLCAST_CUDA_CHECK(cudaEventRecord(b.get()));
    VOLCAST_CUDA_CHECK(cudaEventSynchronize(b.get()));
    float t = 0;
    VOLCAST_CUDA_CHECK(cudaEventElapsedTime(&t, a.get(), b.get()));
    ms.push_back(t);
  }
  return medianOf(ms);
}

}  // namespace

std::vector<CeilingResult> measureTextureCeiling(int n, int repeats) {
  // A smooth random field (not zeros: constant data would make every fetch hit one texel).
  std::vector<uint8_t> voxels(size_t(n) * n * n);
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> u(0, 255);
  for (size_t i = 0; i < voxels.size(); ++i) {
    voxels[i] = uint8_t((u(rng) + int(i % 97)) & 255);
  }
  const cudaChannelFormatDesc ch = cudaCreateChannelDesc<uint8_t>();
  const cudaExtent extent = make_cudaExtent(size_t(n), size_t(n), size_t(n));
  cudaArray_t raw = nullptr;
  VOLCAST_CUDA_CHECK(cudaMalloc3DArray(&raw, &ch, extent));
  cuda::CudaArray array = cuda::CudaArray::adopt(raw);
  cudaMemcpy3DParms p{};
  p.srcPtr = make_cudaPitchedPtr(voxels.data(), size_t(n), size_t(n), size_t(n));
  p.dstArray = raw;
  p.extent = extent;
  p.kind = cudaMemcpyHostToDevice;
  VOLCAST_CUDA_CHECK(cudaMemcpy3D(&p));

  const cuda::TextureObject linear = cuda::makeVolumeTexture(raw, true, cudaFilterModeLinear);
  const cuda::TextureObject point = cuda::makeVolumeTexture(raw, true, cudaFilterModePoint);
  cuda::DeviceBuffer<float> out(size_t(kImage) * kImage);

  const float spacing = float(n) / float(kImage);  // the image covers the volume's face
  const float depth = kSamples * kStep;            // 256 voxels marched
  // Axis-aligned: along +z from the middle of the depth range the volume offers.
  const RayGrid axis{0.0f, 0.0f, spacing, std::max(0.0f, (float(n) - depth) * 0.5f), 0, 0, kStep};
  // Oblique: direction (0.3, 0.2, 1) normalised, origins shrunk so rays stay inside.
  const float len = std::sqrt(0.3f * 0.3f + 0.2f * 0.2f + 1.0f);
  const float ox = 0.3f / len * depth;  // largest sideways drift (x; y drifts less)
  const RayGrid oblique{0.0f,
                        0.0f,
                        (float(n) - ox) / float(kImage),
                        std::max(0.0f, (float(n) - depth / len) * 0.5f),
                        0.3f / len * kStep,
                        0.2f / len * kStep,
                        1.0f / len * kStep};

  const dim3 grid((kImage / 32) * (kImage / 4));
  const double samples = double(kImage) * kImage * kSamples;
  std::vector<CeilingResult> results;
  auto run = [&](const std::string& what, auto&& launch) {
    const double ms = timeMs(launch, repeats);
    VOLCAST_CUDA_CHECK(cudaGetLastError());
    results.push_back({what, n, samples / (ms * 1e6), ms, samples});
  };
  const std::string sz = std::to_string(n) + "^3";
  run("trilinear u8 " + sz + " axis-aligned", [&] {
    marchVolume<true><<<grid, 128>>>(linear.get(), axis, out.get());
    VOLCAST_CUDA_CHECK_LAUNCH("marchVolume");
  });
  run("trilinear u8 " + sz + " oblique", [&] {
    marchVolume<true><<<grid, 128>>>(linear.get(), oblique, out.get());
    VOLCAST_CUDA_CHECK_LAUNCH("marchVolume");
  });
  run("point u8 " + sz + " oblique", [&] {
    marchVolume<false><<<grid, 128>>>(point.get(), oblique, out.get());
    VOLCAST_CUDA_CHECK_LAUNCH("marchVolume");
  });

  // The TF as a 1D float4 texture (1024 entries, linear filtering).
  std::vector<float4> tf(1024);
  for (int i = 0; i < 1024; ++i)
    tf[size_t(i)] = make_float4(i / 1023.f, 0.5f, 0.25f, i / 2048.f);
  const cudaChannelFormatDesc ch4 = cudaCreateChannelDesc<float4>();
  cudaArray_t tfRaw = nullptr;
  VOLCAST_CUDA_CHECK(cudaMallocArray(&tfRaw, &ch4, 1024, 0));
  cuda::CudaArray tfArray = cuda::CudaArray::adopt(tfRaw);
  VOLCAST_CUDA_CHECK(cudaMemcpy2DToArray(tfRaw, 0, 0, tf.data(), sizeof(float4) * 1024,
                                         sizeof(float4) * 1024, 1, cudaMemcpyHostToDevice));
  cudaResourceDesc res{};
  res.resType = cudaResourceTypeArray;
  res.res.array.array = tfRaw;
  cudaTextureDesc td{};
  td.addressMode[0] = cudaAddressModeClamp;
  td.filterMode = cudaFilterModeLinear;
  td.readMode = cudaReadModeElementType;
  const cuda::TextureObject tfTex = cuda::TextureObject::create(res, td);
  if (n == 256) {
    run("1D float4 TF lookup, linear", [&] {
      lookupTable<<<grid, 128>>>(tfTex.get(), 1024.0f, out.get());
      VOLCAST_CUDA_CHECK_LAUNCH("lookupTable");
    });
  }
  return results;
}

}  // namespace volcast::bench
