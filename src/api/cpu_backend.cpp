#include "api/cpu_backend.h"

#include <chrono>
#include <fstream>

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

class CpuRenderer final : public Renderer {
 public:
  void setVolume(std::shared_ptr<const Volume> volume) override { volume_ = std::move(volume); }

  Image render(const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
               RenderStats* stats) override {
    if (!volume_) throw Error(ErrorKind::Usage, "render: setVolume was not called");
    const auto start = std::chrono::steady_clock::now();
    const core::FrameParams frame = makeFrameParams(*volume_, camera, tf, options);
    const std::vector<core::Vec4> table = bakeTransferTable(tf, options);
    if (options.ess != EssMode::None) {
      throw Error(ErrorKind::Usage, "--ess " + std::string(toString(options.ess)) +
                                        ": empty-space skipping is not built into this renderer");
    }
    Image image(options.width, options.height);
    const auto s2 = std::chrono::steady_clock::now();
    const cpu::CpuFrameResult r = cpu::renderFrame(*volume_, frame, table.data(), int(table.size()),
                                                   nullptr, image.data(), options.threads);
    const auto end = std::chrono::steady_clock::now();
    if (stats) {
      using Ms = std::chrono::duration<double, std::milli>;
      stats->totalMs = Ms(end - start).count();
      stats->stage1Ms = Ms(s2 - start).count();
      stats->stage2Ms = Ms(end - s2).count();
      stats->samples = r.samples;
      stats->rays = r.rays;
      stats->skippedFraction = 0;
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
  mutable std::string device_;
};

}  // namespace

std::unique_ptr<Renderer> makeCpuRenderer() {
  return std::make_unique<CpuRenderer>();
}

}  // namespace volcast
