#include "api/cpu_backend.h"

#include <chrono>
#include <cstring>
#include <fstream>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_cache.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "cpu/cpu_renderer.h"
#include "model/frame_setup.h"
#include "volcast/error.h"

namespace volcast {

std::string cpuModelName() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto p = line.find(':');
      if (p != std::string::npos) return line.substr(p + 2);
    }
  }
  return "CPU";
}

namespace {

using Ms = std::chrono::duration<double, std::milli>;

class CpuRenderer final : public Renderer {
 public:
  // The octree depends on the voxels only: built once here, reused for every frame and TF.
  void setVolume(std::shared_ptr<const Volume> volume) override {
    if (volume && volume->memory() != VoxelMemory::Host) {
      throw Error(ErrorKind::Usage, volume->source +
                                        ": voxels in device memory: the CPU backend renders "
                                        "host voxels (use the CUDA backend, or copy to the host)");
    }
    volume_ = std::move(volume);
    octree_ = accel::MinMaxOctree();
    ranges_.invalidate();
    if (volume_ && !volume_->empty()) octree_ = accel::MinMaxOctree::build(*volume_);
    builder_ = std::make_unique<accel::WorklistBuilder>(octree_);
  }

  Image render(const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
               RenderStats* stats) override {
    if (!volume_) throw Error(ErrorKind::Usage, "render: setVolume was not called");
    const auto start = std::chrono::steady_clock::now();
    const core::FrameParams frame = makeFrameParams(*volume_, camera, tf, options);
    const std::vector<core::Vec4> table = bakeTransferTable(tf, options);
    Image image(options.width, options.height);
    const auto s1 = std::chrono::steady_clock::now();
    accel::WorklistBuildStats built;
    core::WorklistView view;
    const bool skip = options.ess != EssMode::None;
    if (skip) {
      accel::WorklistBuildOptions wo;
      wo.mode = options.ess;
      wo.threads = options.threads;
      built = builder_->build(frame, ranges_.get(table, frame.march, octree_.finiteMagnitude()), 0,
                              frame.tiles.tileCount(), wo, worklist_);
      view = worklist_.view();
    }
    const auto s2 = std::chrono::steady_clock::now();
    const cpu::CpuFrameResult r =
        cpu::renderFrame(*volume_, frame, table.data(), int(table.size()), skip ? &view : nullptr,
                         image.data(), options.threads);
    const auto end = std::chrono::steady_clock::now();
    if (stats) {
      stats->totalMs = Ms(end - start).count();
      stats->stage1Ms = Ms(s2 - s1).count();
      stats->stage2Ms = Ms(end - s2).count();
      stats->samples = r.samples;
      stats->rays = r.rays;
      // Estimated on each region's centre ray: the share of its length inside the volume that
      // the work lists leave out (independent of early termination; 0 without skipping).
      stats->skippedFraction = skip ? built.skippedEstimate() : 0.0;
      stats->backend = "cpu";
      stats->device = deviceName();
      stats->threads = r.threads;
    }
    return image;
  }

  std::string backendName() const override { return "cpu"; }
  std::string deviceName() const override {
    if (device_.empty()) device_ = cpuModelName();
    return device_;
  }

 private:
  std::shared_ptr<const Volume> volume_;
  accel::MinMaxOctree octree_;
  std::unique_ptr<accel::WorklistBuilder> builder_;
  accel::OpacityRangeCache ranges_;
  accel::Worklist worklist_;
  mutable std::string device_;
};

}  // namespace

std::unique_ptr<Renderer> makeCpuRenderer() {
  return std::make_unique<CpuRenderer>();
}

}  // namespace volcast
