// Compiled only into builds with the CUDA backend (VOLCAST_WITH_CUDA).
#if VOLCAST_WITH_CUDA
#include "api/cuda_pipeline_backend.h"

#include <algorithm>
#include <cstring>
#include <thread>
#include <vector>

#include "api/cuda_octree_upload.h"
#include "api/cuda_voxel_kind.h"
#include "api/frame_conductor.h"
#include "api/stream_stats.h"
#include "api/unit_list_builders.h"
#include "cuda/gpu_worklist_builder.h"
#include "cuda/streaming_renderer.h"
#include "model/frame_setup.h"
#include "stream/frame_loop.h"
#include "stream/pipeline_plan.h"
#include "volcast/error.h"

namespace volcast {

namespace {

// Bytes that decide the work lists: the frame (camera, tiles, march, volume placement), the baked
// table and how the lists are built. Equal keys: the last frame's lists are this frame's lists.
std::vector<unsigned char> listKey(const core::FrameParams& f, const std::vector<core::Vec4>& table,
                                   const std::vector<int>& how) {
  std::vector<unsigned char> k(sizeof f + table.size() * sizeof(core::Vec4) + how.size() * 4);
  unsigned char* p = k.data();
  std::memcpy(p, &f, sizeof f);
  p += sizeof f;
  if (!table.empty()) std::memcpy(p, table.data(), table.size() * sizeof(core::Vec4));
  p += table.size() * sizeof(core::Vec4);
  if (!how.empty()) std::memcpy(p, how.data(), how.size() * 4);
  return k;
}

// Rates measured on this renderer's earlier frames, in pixels per millisecond (independent of
// k): what the automatic plan decides with.
struct MeasuredRates {
  double cpuPerWorker = 0;  // CPU stage 1
  double gpuStage1 = 0;
  double gpuStage2 = 0;
};

// --ess none renders in one launch; any other --ess streams units, stage 1 on CPU worker
// threads (the frame loop) or on the GPU.
class CudaStreamedTarget final : public Stage2Target {
 public:
  explicit CudaStreamedTarget(const cuda::KernelOptions& kernel)
      : kernel_(kernel), gpu_(0), stream_(gpu_) {}

  void setVolume(const std::shared_ptr<const Volume>& volume, SkippingState&) override {
    if (!volume || volume->empty()) throw Error(ErrorKind::Usage, "setVolume: no volume");
    const Dims d = volume->dims();
    cuda::VolumeUpload up;
    up.data = volume->data();
    up.dims = {int(d.x), int(d.y), int(d.z)};
    up.type = cudaVoxelKind(volume->type());
    up.sampleScale = sampleScale(volume->type());
    up.what = volume->source.empty() ? "volume" : volume->source;
    gpu_.setVolume(up);       // refuses what does not fit before anything reads the voxels
    gpuOctreeReady_ = false;  // the octree is built on the first frame that skips
    builders_.clear();
    lastKey_.clear();
    loop_.invalidate();
    stream_.invalidate();
  }

  FrameNeeds prepare(RenderOptions& o, SkippingState& skipping) override {
    streamed_ = o.ess != EssMode::None;
    if (!streamed_) return FrameNeeds{};
    const accel::MinMaxOctree& octree = skipping.octree();
    const stream::PlanInput probe = planInput(o, makeTileGeometry(o).tileCount());
    const int workers = stream::planPipeline(probe).workers;
    onGpu_ = stage1OnGpu(o, probe, workers, octree.levelCount());
    if (!onGpu_) coarsenRegions(o, workers);
    FrameNeeds needs;
    needs.ranges = true;
    return needs;
  }

  Image render(const FrameWork& work, RenderStats& st) override {
    Image image(work.options.width, work.options.height);
    st.rays = uint64_t(work.options.width) * uint64_t(work.options.height);
    if (streamed_) {
      renderStreamed(work, image, st);
    } else {
      renderSingleShot(work, image, st);
    }
    return image;
  }

  std::string backendName() const override { return "cuda"; }
  std::string deviceName() const override { return gpu_.device().describe(); }

 private:
  void renderSingleShot(const FrameWork& work, Image& image, RenderStats& st) {
    const cuda::FrameResult r = gpu_.render(work.frame, work.table.data(), int(work.table.size()),
                                            nullptr, kernel_, image.data());
    st.stage1Ms = work.setupMs;
    st.stage2Ms = r.kernelMs;
    st.samples = r.samples;
    st.threads = r.blockThreads;
    st.streaming.schedule = "single-shot";
    st.streaming.stage2Ms = r.kernelMs;
    st.streaming.downloadMs = r.downloadMs;
    st.streaming.regionSize = work.options.regionSize;
  }

  // Where stage 1 runs: as asked, or as the measured rates suggest; never on the GPU with an
  // octree deeper than its builder takes.
  bool stage1OnGpu(const RenderOptions& o, const stream::PlanInput& probe, int workers,
                   int octreeLevels) const {
    bool onGpu = false;
    switch (o.streaming.essOn) {
      case EssPlacement::Cpu:
        onGpu = false;
        break;
      case EssPlacement::Gpu:
        onGpu = true;
        break;
      case EssPlacement::Auto:
        onGpu = stream::chooseStage1Site(probe, workers) == stream::Stage1Site::Gpu;
        break;
    }
    if (onGpu && !cuda::GpuWorklistBuilder::supports(octreeLevels)) {
      if (o.streaming.essOn == EssPlacement::Gpu) {
        throw Error(ErrorKind::Usage, "--ess-on gpu: the octree has " +
                                          std::to_string(octreeLevels) +
                                          " levels; the GPU builder takes at most " +
                                          std::to_string(cuda::GpuWorklistBuilder::kMaxLevels));
      }
      onGpu = false;
    }
    return onGpu;
  }

  // k: in conservative mode the image does not depend on it, so a starved GPU may get coarser
  // regions (fewer CPU traversals per pixel).
  void coarsenRegions(RenderOptions& o, int workers) const {
    if (!o.streaming.autoRegionSize || o.ess != EssMode::Conservative) return;
    const int k0 = o.regionSize;
    const double cpu = rates_.cpuPerWorker * workers / double(k0 * k0);  // regions per ms
    const double gpu = rates_.gpuStage2 / double(k0 * k0);
    const int k = stream::chooseRegionSize(k0, std::max(k0, 16), cpu, gpu);
    if (k == k0) return;
    o.regionSize = k;
    o.tileHeight = std::max(o.tileHeight, k);
    o.tileWidth = std::max(o.tileWidth, k);
  }

  void renderStreamed(const FrameWork& work, Image& image, RenderStats& st) {
    const RenderOptions& o = work.options;
    const core::FrameParams& frame = work.frame;
    st.streaming.regionSize = o.regionSize;
    st.streaming.essOn = onGpu_ ? "gpu" : "cpu";
    // Nothing visible under this TF: every list is empty, the GPU launches nothing.
    if (!work.ranges->needed(work.skipping->octree().rootRange())) {
      cuda::fillBackground(frame, image.data());
      st.streaming.schedule = onGpu_ ? "gpu-stage1" : std::string(toString(o.streaming.schedule));
      st.streaming.regions = uint64_t(frame.tiles.tileCount()) * frame.tiles.regionsPerTile();
      st.skippedFraction = 1.0;
      return;
    }
    const stream::StreamFrameResult r =
        onGpu_ ? streamGpuStage1(work, image) : streamCpuStage1(work, image);
    st.streaming.schedule =
        onGpu_ ? std::string("gpu-stage1") : std::string(toString(o.streaming.schedule));
    updateRates(r, frame);
    reportStreamFrame(r, st);
  }

  // Reuse: the last frame's lists when nothing that decides them changed.
  bool sameListsAsLastFrame(const FrameWork& work, const std::vector<int>& how) {
    std::vector<unsigned char> key = listKey(work.frame, work.table, how);
    const bool same = work.options.streaming.reuseWorklists && key == lastKey_;
    lastKey_ = std::move(key);
    return same;
  }

  stream::StreamFrameResult streamGpuStage1(const FrameWork& work, Image& image) {
    const accel::MinMaxOctree& octree = work.skipping->octree();
    ensureGpuOctree(octree);
    const int cap = core::kMaxSegmentsPerRegion;
    const bool reuse = sameListsAsLastFrame(work, {int(work.options.ess), cap, 1});
    const cuda::RangeTableUpload rt = cuda::makeRangeTable(
        work.table.data(), int(work.table.size()), work.frame.march, octree.finiteMagnitude());
    const cuda::GpuEssMode mode = work.options.ess == EssMode::Conservative
                                      ? cuda::GpuEssMode::Conservative
                                      : cuda::GpuEssMode::Corners;
    return stream_.renderGpuStage1(work.frame, work.table.data(), int(work.table.size()), kernel_,
                                   *gpuBuilder_, rt, mode, cap, reuse, image.data());
  }

  stream::StreamFrameResult streamCpuStage1(const FrameWork& work, Image& image) {
    const RenderOptions& o = work.options;
    const stream::PipelinePlan plan =
        stream::planPipeline(planInput(o, work.frame.tiles.tileCount()));
    stream::FrameLoopInput in;
    in.plan = plan;
    in.tileCount = work.frame.tiles.tileCount();
    in.regionsPerTile = work.frame.tiles.regionsPerTile();
    in.maxSegmentsPerRegion = core::kMaxSegmentsPerRegion;
    in.serial = o.streaming.schedule == StreamSchedule::Serial;
    in.reuse = sameListsAsLastFrame(work, {int(o.ess), in.maxSegmentsPerRegion, 0, plan.unitTiles});
    in.rgba = image.data();
    builders_.ensure(plan.workers, work.skipping->octree());
    accel::WorklistBuildOptions wo;
    wo.mode = o.ess;
    wo.maxSegmentsPerRegion = in.maxSegmentsPerRegion;
    wo.threads = 1;  // one worker per unit; the workers are the parallelism
    stream_.prepareFrame(work.frame, work.table.data(), int(work.table.size()), kernel_);
    return loop_.run(stream_, in, builders_.forFrame(work.frame, *work.ranges, wo));
  }

  void ensureGpuOctree(const accel::MinMaxOctree& octree) {
    if (gpuOctreeReady_) return;
    if (!gpuBuilder_) gpuBuilder_ = std::make_unique<cuda::GpuWorklistBuilder>();
    gpuBuilder_->setOctree(octreeUpload(octree));
    gpuOctreeReady_ = true;
  }

  stream::PlanInput planInput(const RenderOptions& o, int tiles) const {
    stream::PlanInput in;
    in.tileCount = tiles;
    in.smCount = gpu_.device().smCount;
    in.hardwareThreads = int(std::max(1u, std::thread::hardware_concurrency()));
    in.requestedUnitTiles = o.streaming.unitTiles;
    in.requestedWorkers = o.streaming.workers > 0 ? o.streaming.workers : o.threads;
    in.requestedStreams = o.streaming.streams;
    in.requestedRingSlots = o.streaming.ringSlots;
    in.cpuRegionsPerMsPerWorker = rates_.cpuPerWorker;
    in.gpuStage1RegionsPerMs = rates_.gpuStage1;
    in.gpuStage2RegionsPerMs = rates_.gpuStage2;
    return in;
  }

  void updateRates(const stream::StreamFrameResult& r, const core::FrameParams& f) {
    if (r.reused) return;
    const double pixels = double(f.tiles.imageWidth) * double(f.tiles.imageHeight);
    if (r.stage2Ms > 0) rates_.gpuStage2 = pixels / r.stage2Ms;
    if (onGpu_) {
      if (r.stage1WallMs > 0) rates_.gpuStage1 = pixels / r.stage1WallMs;
    } else if (r.stage1CpuMs > 0) {
      rates_.cpuPerWorker = pixels / r.stage1CpuMs;
    }
  }

  cuda::KernelOptions kernel_;
  cuda::FrameRenderer gpu_;
  cuda::StreamingRenderer stream_;
  stream::FrameLoop loop_;
  std::unique_ptr<cuda::GpuWorklistBuilder> gpuBuilder_;
  bool gpuOctreeReady_ = false;
  UnitListBuilders builders_;
  std::vector<unsigned char> lastKey_;
  MeasuredRates rates_;
  bool streamed_ = false;  // this frame: units (else one launch)
  bool onGpu_ = false;     // this frame: stage 1 on the GPU
};

}  // namespace

std::unique_ptr<Stage2Target> makeCudaStreamedTarget(const cuda::KernelOptions& kernel) {
  return std::make_unique<CudaStreamedTarget>(kernel);
}

std::unique_ptr<Renderer> makeCudaPipelineRenderer() {
  return makeCudaPipelineRenderer(cuda::KernelOptions{});
}

std::unique_ptr<Renderer> makeCudaPipelineRenderer(const cuda::KernelOptions& kernel) {
  return std::make_unique<FrameConductor>(makeCudaStreamedTarget(kernel));
}

}  // namespace volcast

#endif  // VOLCAST_WITH_CUDA
