// Compiled only into builds with the CUDA backend (VOLCAST_WITH_CUDA).
#if VOLCAST_WITH_CUDA
#include "api/cuda_backend.h"

#include <chrono>

#include "api/cuda_voxel_kind.h"
#include "model/frame_setup.h"
#include "volcast/error.h"

namespace volcast {

int cudaDeviceCount() noexcept {
  return cuda::deviceCount();
}

namespace {

class CudaRenderer final : public Renderer {
 public:
  explicit CudaRenderer(const cuda::KernelOptions& kernel) : kernel_(kernel), gpu_(0) {}

  void setVolume(std::shared_ptr<const Volume> volume) override {
    if (!volume || volume->empty()) throw Error(ErrorKind::Usage, "setVolume: no volume");
    const Dims d = volume->dims();
    cuda::VolumeUpload up;
    up.data = volume->data();
    up.dims = {int(d.x), int(d.y), int(d.z)};
    up.type = cudaVoxelKind(volume->type());
    up.sampleScale = sampleScale(volume->type());
    up.what = volume->source.empty() ? "volume" : volume->source;
    gpu_.setVolume(up);
    volume_ = std::move(volume);
  }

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
    last_ = gpu_.render(frame, table.data(), int(table.size()), nullptr, kernel_, image.data());
    const auto end = std::chrono::steady_clock::now();
    if (stats) {
      using Ms = std::chrono::duration<double, std::milli>;
      stats->totalMs = Ms(end - start).count();
      stats->stage1Ms = Ms(s2 - start).count();
      stats->stage2Ms = last_.kernelMs;
      stats->samples = last_.samples;
      stats->rays = uint64_t(options.width) * uint64_t(options.height);
      stats->skippedFraction = 0;
      stats->backend = "cuda";
      stats->device = deviceName();
      stats->threads = last_.blockThreads;
    }
    return image;
  }

  std::string backendName() const override { return "cuda"; }
  std::string deviceName() const override { return gpu_.device().describe(); }
  const cuda::FrameResult& last() const noexcept { return last_; }

 private:
  cuda::KernelOptions kernel_;
  cuda::FrameRenderer gpu_;
  std::shared_ptr<const Volume> volume_;
  cuda::FrameResult last_;
};

}  // namespace

std::unique_ptr<Renderer> makeCudaRenderer() {
  return makeCudaRenderer(cuda::KernelOptions{});
}

std::unique_ptr<Renderer> makeCudaRenderer(const cuda::KernelOptions& kernel) {
  return std::make_unique<CudaRenderer>(kernel);
}

const cuda::FrameResult* lastCudaFrame(const Renderer& renderer) noexcept {
  const auto* r = dynamic_cast<const CudaRenderer*>(&renderer);
  return r ? &r->last() : nullptr;
}

}  // namespace volcast

#endif  // VOLCAST_WITH_CUDA
