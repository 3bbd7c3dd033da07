// The CUDA renderer's host interface, free of CUDA headers: the api layer (compiled by the host
// compiler) hands it plain data only — the frame as core::FrameParams, the baked TF table, the
// voxels with their dims and type, and work lists in the core/worklist.h layout.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "core/frame.h"
#include "core/worklist.h"
#include "cuda/device_memory.h"

namespace volcast::cuda {

enum class VoxelKind { U8, U16, I16, F32 };  // the order of core::kVoxelFormats
std::size_t voxelBytes(VoxelKind kind) noexcept;
const char* toString(VoxelKind kind) noexcept;

// CUDA devices visible to this process; 0 when there is no device or no driver. Never throws.
int deviceCount() noexcept;

struct DeviceInfo {
  int ordinal = 0;
  std::string name;
  int computeMajor = 0, computeMinor = 0;
  int smCount = 0;
  int clockKHz = 0;
  std::size_t totalBytes = 0;
  std::size_t sharedPerBlock = 0;       // without opt-in
  std::size_t sharedPerBlockOptin = 0;  // with cudaFuncAttributeMaxDynamicSharedMemorySize
  int maxTexture3D[3] = {0, 0, 0};
  std::size_t l2Bytes = 0;
  std::string describe() const;  // "NVIDIA H100 80GB HBM3 (sm_90, 132 SMs, 79.2 GiB)"
};

// Makes `device` current and reads what it offers; Error(Runtime) naming `what` when there is no
// such device.
DeviceInfo openDevice(int device, const char* what);

struct VolumeUpload {
  const void* data = nullptr;  // x-fastest voxels, dims.x * dims.y * dims.z of `type`
  core::Int3 dims;
  VoxelKind type = VoxelKind::U8;
  float sampleScale = 1.0f;     // volcast::sampleScale(type): "sample units" per stored unit
  std::string what = "volume";  // for messages
};

// Reconstruction and classification paths.
//  Texture: the 3D texture unit's trilinear filter (fast; its weights are 8-bit fixed point, so
//           images differ from the CPU's by about 1e-5 relative).
//  Strict:  core::DenseGrid's float trilinear from global memory and the table from memory: the
//           CPU's arithmetic, for the tight parity check.
enum class SamplerPath { Texture, Strict };
//  Shared: the baked table copied into shared memory per block, float lerp (core's lookup);
//          tables over 2048 entries fall back to Texture. The strict path reads it in place.
//  Texture: a 1D float4 texture with linear filtering (8-bit fixed-point weights too).
enum class TablePath { Shared, Texture };

struct KernelOptions {
  SamplerPath sampler = SamplerPath::Texture;
  TablePath table = TablePath::Shared;
  // Segments per tile kept in shared memory; tiles with more read their lists from global memory.
  // -1: as many as the frame's largest tile needs, up to what shared memory holds.
  int sharedSegmentCapacity = -1;
  bool countFetches = false;  // benchmarks: count every volume fetch, gradients included
  bool poisonImage = false;   // tests: fill the image with NaN first (every pixel must be written)
};

// A frame's work lists on the host (core/worklist.h layout) with their array lengths.
struct WorklistInput {
  core::WorklistView view;
  std::size_t regionCount = 0;   // regionBegin has regionCount + 1 entries
  std::size_t segmentCount = 0;  // entries of segments[]
};

struct FrameResult {
  double kernelMs = 0;    // CUDA events around the render kernel
  double uploadMs = 0;    // host wall time of TF and work-list uploads
  double downloadMs = 0;  // host wall time of the image download
  uint64_t samples = 0;   // volume samples taken (gradient fetches excluded), as the CPU counts
  uint64_t fetches = 0;   // with countFetches: every volume fetch, gradients and bisection too
  int blockThreads = 0;
  int sharedBytes = 0;
  int tilesFromGlobal = 0;                  // tiles whose lists did not fit in shared memory
  TablePath tablePath = TablePath::Shared;  // the classifier used (a huge table forces Texture)
};

// What the streaming pipeline (src/cuda/streaming_renderer.cu) needs of the uploaded volume and
// table to launch the render kernel itself, unit by unit (CUDA handles as plain integers).
struct DeviceResources {
  unsigned long long volumeTexture = 0;  // cudaTextureObject_t
  unsigned long long tableTexture = 0;   // cudaTextureObject_t, the 1D float4 table
  const core::Vec4* table = nullptr;     // the baked table in device memory
  int tableSize = 0;
  const void* volumeLinear = nullptr;  // the strict path's linear copy (null otherwise)
  VoxelKind kind = VoxelKind::U8;
  float scale = 1.0f;
  TablePath tablePath = TablePath::Shared;  // effective (a huge table forces Texture)
  int sharedLimitBytes = 48 * 1024;         // per block, as render() uses it
};

class FrameRenderer {
 public:
  explicit FrameRenderer(int device = 0);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  const DeviceInfo& device() const noexcept;
  // Checks the device limits and free memory, then uploads into a 3D texture. Replaces any
  // earlier volume. The host voxels are not kept.
  void setVolume(const VolumeUpload& volume);
  bool hasVolume() const noexcept;

  // Renders one frame. rgba: width * height * 4 floats on the host, or null to leave the image on
  // the device (benchmarks). worklist: null for no skipping.
  FrameResult render(const core::FrameParams& frame, const core::Vec4* table, int tableSize,
                     const WorklistInput* worklist, const KernelOptions& options, float* rgba);

  // For the streaming pipeline: uploads the table when it changed (and the strict path's linear
  // volume when needed), waits for the uploads, and returns the device handles.
  DeviceResources prepareResources(const core::Vec4* table, int tableSize,
                                   const KernelOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace volcast::cuda
