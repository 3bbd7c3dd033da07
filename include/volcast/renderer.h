// The renderer: Renderer::create(Backend), setVolume once, render many frames.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "volcast/camera.h"
#include "volcast/image.h"
#include "volcast/render_options.h"
#include "volcast/transfer_function.h"
#include "volcast/volume.h"

namespace volcast {

enum class Backend { Cpu, Cuda, Auto };
struct GpuMemoryOptions;  // volcast/gpu_memory.h

struct RenderStats {
  double totalMs = 0;    // wall time of render()
  double stage1Ms = 0;   // work-list generation
  double stage2Ms = 0;   // rendering
  uint64_t samples = 0;  // volume samples taken (reconstructions, gradients excluded)
  uint64_t rays = 0;
  double skippedFraction = 0;  // fraction of the no-skip samples not taken (0 when ess none)
  std::string backend;         // "cpu" or "cuda"
  std::string device;          // CPU model / GPU name
  int threads = 0;
  std::string cpuPath;  // CPU backend: "fast (AVX3)" (the SIMD target), "reference", or why not
  double laneUtilisation = 0;  // CPU fast path: samples / (SIMD steps x lanes)
  StreamingStats streaming;    // the GPU pipeline's stages, copies and per-unit timeline
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  // Auto: CUDA when a device is present, else the CPU. Throws Error when Cuda is asked for and
  // is not available.
  static std::unique_ptr<Renderer> create(Backend backend = Backend::Auto);
  // With a GPU memory budget: the CUDA renderer keeps the volume in core when it fits and
  // renders it from bricks when it does not (volcast/gpu_memory.h); the CPU ignores it.
  static std::unique_ptr<Renderer> create(Backend backend, const GpuMemoryOptions& memory);

  // Prepares per-volume data (octree, device upload). The volume must outlive the renderer.
  virtual void setVolume(std::shared_ptr<const Volume> volume) = 0;
  virtual Image render(const Camera& camera, const TransferFunction& tf,
                       const RenderOptions& options, RenderStats* stats = nullptr) = 0;
  virtual std::string backendName() const = 0;
  virtual std::string deviceName() const = 0;
};

bool cudaBackendBuilt() noexcept;
bool cudaDeviceAvailable() noexcept;

}  // namespace volcast
