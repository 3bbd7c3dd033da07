#include "api/cpu_backend.h"

#include <chrono>
#include <cstring>
#include <fstream>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_cache.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "cpu/cpu_renderer.h"
#include "cpu/fast_renderer.h"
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
    padded_ = cpu::PaddedVolume();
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
    Image image(options.width, options.height, Image::Uninitialised{});  // every pixel is written
    const bool fast = options.cpuPath == CpuPath::Fast && cpu::PaddedVolume::fits(*volume_);
    if (fast && padded_.empty()) padded_ = cpu::PaddedVolume::build(*volume_, options.threads);
    const auto s1 = std::chrono::steady_clock::now();
    accel::WorklistBuildStats built;
    core::WorklistView view;
    const bool lists =
        options.ess == EssMode::Corners || (options.ess == EssMode::Conservative && !fast);
    if (lists) {
      accel::WorklistBuildOptions wo;
      wo.mode = options.ess;
      wo.threads = options.threads;
      built = builder_->build(frame, ranges_.get(table, frame.march, octree_.finiteMagnitude()), 0,
                              frame.tiles.tileCount(), wo, worklist_);
      view = worklist_.view();
    }
    // The fast path skips empty leaves as it marches (exact): conservative needs no lists.
    const bool skip = fast && options.ess != EssMode::None;
    if (skip) {
      skipGrid_.build(octree_, ranges_.get(table, frame.march, octree_.finiteMagnitude()),
                      frame.march.isoValue, options.threads);
    }
    const auto s2 = std::chrono::steady_clock::now();
    cpu::CpuFrameResult r;
    if (fast) {
      cpu::FastFrame ff;
      ff.volume = volume_.get();
      ff.padded = &padded_;
      ff.skip = skip ? &skipGrid_ : nullptr;
      ff.ranges = &ranges_.get(table, frame.march, octree_.finiteMagnitude());
      ff.frame = &frame;
      ff.table = table.data();
      ff.tableSize = int(table.size());
      ff.worklist = lists ? &view : nullptr;
      ff.threads = options.threads;
      r = cpu::renderFrameFast(ff, image.data());
    } else {
      r = cpu::renderFrame(*volume_, frame, table.data(), int(table.size()),
                           lists ? &view : nullptr, image.data(), options.threads);
    }
    const auto end = std::chrono::steady_clock::now();
    if (stats) {
      stats->totalMs = Ms(end - start).count();
      stats->stage1Ms = Ms(s2 - s1).count();
      stats->stage2Ms = Ms(end - s2).count();
      stats->samples = r.samples;
      stats->rays = r.rays;
      // Estimated on each region's centre ray: the share of its length inside the volume that
      // the work lists leave out (independent of early termination; 0 without skipping).
      // The fast path counts the samples it skipped (their sum with those taken is the no-skip
      // count, early termination included).
      // With corner lists, the lists' estimate (what they leave out is counted nowhere).
      if (lists) {
        stats->skippedFraction = built.skippedEstimate();
      } else if (fast) {
        const double all = double(r.samples + r.skipped);
        stats->skippedFraction = all > 0 ? double(r.skipped) / all : 0.0;
      } else {
        stats->skippedFraction = 0.0;
      }
      stats->backend = "cpu";
      stats->device = deviceName();
      stats->threads = r.threads;
      stats->laneUtilisation = r.laneSteps ? double(r.samples) / double(r.laneSteps) : 0.0;
      stats->cpuPath =
          fast ? std::string("fast (") + cpu::packetKernel().target + ")"
               : (options.cpuPath == CpuPath::Fast ? "reference (fast: padded volume over 2 GiB)"
                                                   : "reference");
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
  cpu::PaddedVolume padded_;  // the fast path's copy, built on its first frame
  cpu::SkipGrid skipGrid_;
  mutable std::string device_;
};

}  // namespace

std::unique_ptr<Renderer> makeCpuRenderer() {
  return std::make_unique<CpuRenderer>();
}

}  // namespace volcast
