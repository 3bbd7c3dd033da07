// The CPU's stage-2 target: the reference renderer (the core march per pixel, OpenMP over tiles)
// or the fast path (SIMD packets over a padded copy, empty octree leaves skipped as it marches).
#include "api/cpu_backend.h"

#include <chrono>
#include <fstream>

#include "api/frame_conductor.h"
#include "cpu/cpu_renderer.h"
#include "cpu/fast_renderer.h"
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

void requireHostVoxels(const Volume& volume) {
  if (volume.memory() != VoxelMemory::Host) {
    throw Error(ErrorKind::Usage, volume.source +
                                      ": voxels in device memory: the CPU backend renders "
                                      "host voxels (use the CUDA backend, or copy to the host)");
  }
}

namespace {

using Clock = std::chrono::steady_clock;
using Ms = std::chrono::duration<double, std::milli>;

class CpuTilesTarget final : public Stage2Target {
 public:
  // The octree depends on the voxels only: built once here, reused for every frame and TF.
  void setVolume(const std::shared_ptr<const Volume>& volume, SkippingState& skipping) override {
    if (volume) requireHostVoxels(*volume);
    volume_ = volume.get();
    padded_ = cpu::PaddedVolume();
    if (volume_ && !volume_->empty()) skipping.octree();
  }

  FrameNeeds prepare(RenderOptions& o, SkippingState&) override {
    fast_ = o.cpuPath == CpuPath::Fast && cpu::PaddedVolume::fits(*volume_);
    if (fast_ && padded_.empty()) padded_ = cpu::PaddedVolume::build(*volume_, o.threads);
    FrameNeeds needs;
    // The fast path skips empty leaves as it marches (exact): conservative needs no lists.
    needs.lists = o.ess == EssMode::Corners || (o.ess == EssMode::Conservative && !fast_);
    needs.ranges = needs.lists || fast_;
    return needs;
  }

  Image render(const FrameWork& work, RenderStats& stats) override {
    const RenderOptions& o = work.options;
    Image image(o.width, o.height, Image::Uninitialised{});  // every pixel is written
    const core::WorklistView view = work.lists ? work.lists->view() : core::WorklistView{};
    const core::WorklistView* lists = work.lists ? &view : nullptr;
    const bool skip = fast_ && o.ess != EssMode::None;
    const auto s1 = Clock::now();
    if (skip) {
      skipGrid_.build(work.skipping->octree(), *work.ranges, work.frame.march.isoValue, o.threads);
    }
    const auto s2 = Clock::now();
    const cpu::CpuFrameResult r =
        fast_ ? renderFast(work, lists, skip, image)
              : cpu::renderFrame(*volume_, work.frame, work.table.data(), int(work.table.size()),
                                 lists, image.data(), o.threads);
    stats.stage1Ms = work.stage1Ms + Ms(s2 - s1).count();
    stats.stage2Ms = Ms(Clock::now() - s2).count();
    fillStats(r, work, stats);
    return image;
  }

  std::string backendName() const override { return "cpu"; }
  std::string deviceName() const override {
    if (device_.empty()) device_ = cpuModelName();
    return device_;
  }

 private:
  cpu::CpuFrameResult renderFast(const FrameWork& work, const core::WorklistView* lists, bool skip,
                                 Image& image) const {
    cpu::FastFrame ff;
    ff.volume = volume_;
    ff.padded = &padded_;
    ff.skip = skip ? &skipGrid_ : nullptr;
    ff.ranges = work.ranges;
    ff.frame = &work.frame;
    ff.table = work.table.data();
    ff.tableSize = int(work.table.size());
    ff.worklist = lists;
    ff.threads = work.options.threads;
    return cpu::renderFrameFast(ff, image.data());
  }

  void fillStats(const cpu::CpuFrameResult& r, const FrameWork& work, RenderStats& stats) const {
    stats.samples = r.samples;
    stats.rays = r.rays;
    // With lists: their estimate on each region's centre ray, the share of its length inside
    // the volume that they leave out (what corner lists leave out is counted nowhere). The fast
    // path counts the samples it skipped (their sum with those taken is the no-skip count,
    // early termination included). 0 without skipping.
    if (work.lists) {
      stats.skippedFraction = work.listStats.skippedEstimate();
    } else if (fast_) {
      const double all = double(r.samples + r.skipped);
      stats.skippedFraction = all > 0 ? double(r.skipped) / all : 0.0;
    } else {
      stats.skippedFraction = 0.0;
    }
    stats.threads = r.threads;
    stats.laneUtilisation = r.laneSteps ? double(r.samples) / double(r.laneSteps) : 0.0;
    stats.cpuPath = fast_ ? std::string("fast (") + cpu::packetKernel().target + ")"
                          : (work.options.cpuPath == CpuPath::Fast
                                 ? "reference (fast: padded volume over 2 GiB)"
                                 : "reference");
  }

  const Volume* volume_ = nullptr;
  bool fast_ = false;
  cpu::PaddedVolume padded_;  // the fast path's copy, built on its first frame
  cpu::SkipGrid skipGrid_;
  mutable std::string device_;
};

}  // namespace

std::unique_ptr<Renderer> makeCpuRenderer() {
  return std::make_unique<FrameConductor>(std::make_unique<CpuTilesTarget>());
}

}  // namespace volcast
