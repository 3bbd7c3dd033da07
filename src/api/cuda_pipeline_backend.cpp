// Compiled only into builds with the CUDA backend (VOLCAST_WITH_CUDA).
#if VOLCAST_WITH_CUDA
#include "api/cuda_pipeline_backend.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>
#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_cache.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "api/cuda_voxel_kind.h"
#include "api/unit_list_builders.h"
#include "cuda/gpu_worklist_builder.h"
#include "cuda/streaming_renderer.h"
#include "model/frame_setup.h"
#include "stream/frame_loop.h"
#include "stream/pipeline_plan.h"
#include "volcast/error.h"

namespace volcast {

namespace {

using Ms = std::chrono::duration<double, std::milli>;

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

class CudaPipelineRenderer final : public Renderer {
 public:
  explicit CudaPipelineRenderer(const cuda::KernelOptions& kernel)
      : kernel_(kernel), gpu_(0), stream_(gpu_) {}

  void setVolume(std::shared_ptr<const Volume> volume) override {
    if (!volume || volume->empty()) throw Error(ErrorKind::Usage, "setVolume: no volume");
    const Dims d = volume->dims();
    cuda::VolumeUpload up;
    up.data = volume->data();
    up.dims = {int(d.x), int(d.y), int(d.z)};
    up.type = cudaVoxelKind(volume->type());
    up.sampleScale = sampleScale(volume->type());
    up.what = volume->source.empty() ? "volume" : volume->source;
    gpu_.setVolume(up);  // refuses what does not fit before anything reads the voxels
    volume_ = std::move(volume);
    octree_ = accel::MinMaxOctree();  // built on the first frame that skips
    gpuOctreeReady_ = false;
    ranges_.invalidate();
    lastKey_.clear();
    loop_.invalidate();
    stream_.invalidate();
  }

  Image render(const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
               RenderStats* stats) override {
    if (!volume_) throw Error(ErrorKind::Usage, "render: setVolume was not called");
    const auto start = std::chrono::steady_clock::now();
    RenderOptions o = options;
    o.validate();
    Image image(o.width, o.height);
    RenderStats st;
    st.backend = "cuda";
    st.device = deviceName();
    st.rays = uint64_t(o.width) * uint64_t(o.height);
    if (o.ess == EssMode::None) {
      renderSingleShot(camera, tf, o, image, st);
    } else {
      renderStreamed(camera, tf, o, image, st);
    }
    st.totalMs = Ms(std::chrono::steady_clock::now() - start).count();
    st.streaming.frameMs = st.totalMs;
    if (stats) *stats = std::move(st);
    return image;
  }

  std::string backendName() const override { return "cuda"; }
  std::string deviceName() const override { return gpu_.device().describe(); }

 private:
  void renderSingleShot(const Camera& camera, const TransferFunction& tf, const RenderOptions& o,
                        Image& image, RenderStats& st) {
    const auto s0 = std::chrono::steady_clock::now();
    const core::FrameParams frame = makeFrameParams(*volume_, camera, tf, o);
    const std::vector<core::Vec4> table = bakeTransferTable(tf, o);
    const auto s1 = std::chrono::steady_clock::now();
    const cuda::FrameResult r =
        gpu_.render(frame, table.data(), int(table.size()), nullptr, kernel_, image.data());
    st.stage1Ms = Ms(s1 - s0).count();
    st.stage2Ms = r.kernelMs;
    st.samples = r.samples;
    st.threads = r.blockThreads;
    st.streaming.schedule = "single-shot";
    st.streaming.stage2Ms = r.kernelMs;
    st.streaming.downloadMs = r.downloadMs;
    st.streaming.regionSize = o.regionSize;
  }

  const accel::OpacityRangeTable& rangesFor(const std::vector<core::Vec4>& table,
                                            const core::MarchParams& m) {
    return ranges_.get(table, m, octree_.finiteMagnitude());
  }

  void ensureOctree() {
    if (octree_.empty()) octree_ = accel::MinMaxOctree::build(*volume_);
  }

  void ensureGpuOctree() {
    if (gpuOctreeReady_) return;
    if (!gpuBuilder_) gpuBuilder_ = std::make_unique<cuda::GpuWorklistBuilder>();
    cuda::OctreeUpload up;
    up.nodes = reinterpret_cast<const float*>(octree_.levelData(0));
    up.nodeCount = octree_.nodeCount();
    up.levels = octree_.levelCount();
    up.leafSize = octree_.leafSize();
    up.dims = octree_.volumeDims();
    for (int l = 0; l < up.levels; ++l) {
      up.levelDims.push_back(octree_.levelDims(l));
      up.levelOffset.push_back(size_t(octree_.levelData(l) - octree_.levelData(0)));
    }
    gpuBuilder_->setOctree(up);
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

  void renderStreamed(const Camera& camera, const TransferFunction& tf, RenderOptions o,
                      Image& image, RenderStats& st) {
    ensureOctree();
    const std::vector<core::Vec4> table = bakeTransferTable(tf, o);
    core::FrameParams frame = makeFrameParams(*volume_, camera, tf, o);
    const accel::OpacityRangeTable& ranges = rangesFor(table, frame.march);
    const stream::PlanInput probe = planInput(o, frame.tiles.tileCount());
    const int workers = stream::planPipeline(probe).workers;

    // Where stage 1 runs.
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
    if (onGpu && !cuda::GpuWorklistBuilder::supports(octree_.levelCount())) {
      if (o.streaming.essOn == EssPlacement::Gpu) {
        throw Error(ErrorKind::Usage, "--ess-on gpu: the octree has " +
                                          std::to_string(octree_.levelCount()) +
                                          " levels; the GPU builder takes at most " +
                                          std::to_string(cuda::GpuWorklistBuilder::kMaxLevels));
      }
      onGpu = false;
    }
    // k: in conservative mode the image does not depend on it, so a starved GPU may get coarser
    // regions (fewer CPU traversals per pixel).
    if (!onGpu && o.streaming.autoRegionSize && o.ess == EssMode::Conservative) {
      const int k0 = o.regionSize;
      const double cpu = rates_.cpuPerWorker * workers / double(k0 * k0);  // regions per ms
      const double gpu = rates_.gpuStage2 / double(k0 * k0);
      const int k = stream::chooseRegionSize(k0, std::max(k0, 16), cpu, gpu);
      if (k != k0) {
        o.regionSize = k;
        o.tileHeight = std::max(o.tileHeight, k);
        o.tileWidth = std::max(o.tileWidth, k);
        frame = makeFrameParams(*volume_, camera, tf, o);
      }
    }
    const int cap = core::kMaxSegmentsPerRegion;
    st.streaming.regionSize = o.regionSize;
    st.streaming.essOn = onGpu ? "gpu" : "cpu";

    // Nothing visible under this TF: every list is empty, the GPU launches nothing.
    if (!ranges.needed(octree_.rootRange())) {
      cuda::fillBackground(frame, image.data());
      st.streaming.schedule = onGpu ? "gpu-stage1" : std::string(toString(o.streaming.schedule));
      st.streaming.regions = uint64_t(frame.tiles.tileCount()) * frame.tiles.regionsPerTile();
      st.skippedFraction = 1.0;
      return;
    }

    const bool serial = o.streaming.schedule == StreamSchedule::Serial;
    stream::StreamFrameResult r;
    if (onGpu) {
      ensureGpuOctree();
      const std::vector<int> how{int(o.ess), cap, 1};
      std::vector<unsigned char> key = listKey(frame, table, how);
      const bool reuse = o.streaming.reuseWorklists && key == lastKey_;
      lastKey_ = std::move(key);
      const cuda::RangeTableUpload rt = cuda::makeRangeTable(
          table.data(), int(table.size()), frame.march, octree_.finiteMagnitude());
      r = stream_.renderGpuStage1(frame, table.data(), int(table.size()), kernel_, *gpuBuilder_, rt,
                                  o.ess == EssMode::Conservative ? cuda::GpuEssMode::Conservative
                                                                 : cuda::GpuEssMode::Corners,
                                  cap, reuse, image.data());
      st.streaming.schedule = "gpu-stage1";
    } else {
      stream::PlanInput in = planInput(o, frame.tiles.tileCount());
      const stream::PipelinePlan plan = stream::planPipeline(in);
      const std::vector<int> how{int(o.ess), cap, 0, plan.unitTiles};
      std::vector<unsigned char> key = listKey(frame, table, how);
      const bool reuse = o.streaming.reuseWorklists && key == lastKey_;
      lastKey_ = std::move(key);
      // One builder per worker (not reentrant); they read octree_, which setVolume refills.
      builders_.ensure(plan.workers, octree_);
      accel::WorklistBuildOptions wo;
      wo.mode = o.ess;
      wo.maxSegmentsPerRegion = cap;
      wo.threads = 1;  // one worker per unit; the workers are the parallelism
      stream::FrameLoopInput li;
      li.plan = plan;
      li.tileCount = frame.tiles.tileCount();
      li.regionsPerTile = frame.tiles.regionsPerTile();
      li.maxSegmentsPerRegion = cap;
      li.serial = serial;
      li.reuse = reuse;
      li.rgba = image.data();
      stream_.prepareFrame(frame, table.data(), int(table.size()), kernel_);
      r = loop_.run(stream_, li, builders_.forFrame(frame, ranges, wo));
      st.streaming.schedule = std::string(toString(o.streaming.schedule));
    }
    updateRates(r, frame, onGpu);
    fillStats(r, frame, st);
  }

  void updateRates(const stream::StreamFrameResult& r, const core::FrameParams& f, bool onGpu) {
    if (r.reused) return;
    const double pixels = double(f.tiles.imageWidth) * double(f.tiles.imageHeight);
    if (r.stage2Ms > 0) rates_.gpuStage2 = pixels / r.stage2Ms;
    if (onGpu) {
      if (r.stage1WallMs > 0) rates_.gpuStage1 = pixels / r.stage1WallMs;
    } else if (r.stage1CpuMs > 0) {
      rates_.cpuPerWorker = pixels / r.stage1CpuMs;
    }
  }

  static void fillStats(const stream::StreamFrameResult& r, const core::FrameParams& f,
                        RenderStats& st) {
    StreamingStats& s = st.streaming;
    s.reused = r.reused;
    s.units = r.plan.units;
    s.unitsLaunched = r.unitsLaunched;
    s.unitTiles = r.plan.unitTiles;
    s.workers = r.plan.workers;
    s.ringSlots = r.plan.ringSlots;
    s.streams = r.plan.streams;
    s.stage1WallMs = r.stage1WallMs;
    s.stage1CpuMs = r.stage1CpuMs;
    s.stage2Ms = r.stage2Ms;
    s.copyMs = r.copyMs;
    s.downloadMs = r.downloadMs;
    s.gpuWaitMs = r.gpuWaitMs;
    s.overlapFraction = r.overlapFraction;
    s.stage1Rays = r.rays;
    s.regions = r.regions;
    s.segments = r.segments;
    s.timeline.clear();
    for (const stream::UnitRecord& u : r.units) {
      UnitTiming t;
      t.unit = u.unit;
      t.tileBegin = u.range.tileBegin;
      t.tileEnd = u.range.tileEnd;
      t.worker = u.worker;
      t.segments = u.segments;
      t.launched = u.launched;
      t.buildStartMs = u.buildStartMs;
      t.buildEndMs = u.buildEndMs;
      t.copyStartMs = u.copyStartMs;
      t.copyEndMs = u.copyEndMs;
      t.kernelStartMs = u.kernelStartMs;
      t.kernelEndMs = u.kernelEndMs;
      s.timeline.push_back(t);
    }
    st.stage1Ms = r.stage1WallMs;
    st.stage2Ms = r.stage2Ms;
    st.samples = r.samples;
    st.threads = r.plan.workers;
    st.skippedFraction = r.insideLength > 0 ? 1.0 - r.listedLength / r.insideLength : 0.0;
    (void)f;
  }

  cuda::KernelOptions kernel_;
  cuda::FrameRenderer gpu_;
  cuda::StreamingRenderer stream_;
  std::unique_ptr<cuda::GpuWorklistBuilder> gpuBuilder_;
  bool gpuOctreeReady_ = false;
  std::shared_ptr<const Volume> volume_;
  accel::MinMaxOctree octree_;
  accel::OpacityRangeCache ranges_;
  stream::FrameLoop loop_;
  UnitListBuilders builders_;
  std::vector<unsigned char> lastKey_;
  MeasuredRates rates_;
};

}  // namespace

std::unique_ptr<Renderer> makeCudaPipelineRenderer() {
  return makeCudaPipelineRenderer(cuda::KernelOptions{});
}

std::unique_ptr<Renderer> makeCudaPipelineRenderer(const cuda::KernelOptions& kernel) {
  return std::make_unique<CudaPipelineRenderer>(kernel);
}

}  // namespace volcast

#endif  // VOLCAST_WITH_CUDA
