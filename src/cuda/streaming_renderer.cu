// The streaming pipeline's device side: ring of pinned slots, copy stream, compute streams,
// per-unit events, the device arena that keeps a frame's lists for reuse, and the launches.
#include "cuda/streaming_renderer.h"

#include <cuda_runtime.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "cuda/device_buffer.h"
#include "cuda/render_launch.h"
#include "volcast/error.h"

namespace volcast::cuda {

using stream::UnitRange;

namespace {

using Clock = std::chrono::steady_clock;

double msBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

float elapsedMs(cudaEvent_t from, cudaEvent_t to) {
  float ms = 0;
  VOLCAST_CUDA_CHECK(cudaEventElapsedTime(&ms, from, to));
  return ms;
}

size_t pixelsOf(const core::FrameParams& f) {
  return size_t(f.tiles.imageWidth) * size_t(f.tiles.imageHeight);
}

// One block per tile: every pixel of the tile gets what a render with an empty list writes.
__global__ void fillTilesKernel(const __grid_constant__ core::FrameParams f, int firstTile,
                                float4* __restrict__ out) {
  const core::TileGeometry& g = f.tiles;
  const int tile = firstTile + int(blockIdx.x);
  const int x0 = (tile % g.tilesX()) * g.tileWidth, y0 = (tile / g.tilesX()) * g.tileHeight;
  const core::RayState empty;
  const core::Vec4 c = core::overBackground(empty.acc, f.background);
  for (int i = int(threadIdx.x); i < g.tileWidth * g.tileHeight; i += int(blockDim.x)) {
    const int x = x0 + i % g.tileWidth, y = y0 + i / g.tileWidth;
    if (x < g.imageWidth && y < g.imageHeight) {
      out[size_t(y) * g.imageWidth + x] = make_float4(c.x, c.y, c.z, c.w);
    }
  }
}

struct Slot {
  PinnedBuffer<uint32_t> begin;
  PinnedBuffer<core::RaySegment> segments;
  std::unique_ptr<Event> free;  // recorded after the slot's copies: the device is done with it
};

// Where the device arena holds one unit's lists (for its launch, and for reuse next frame).
struct UnitPlace {
  size_t beginOffset = 0;
  size_t segmentOffset = 0;
};

struct LaunchSetup {
  const core::FrameParams* f = nullptr;
  DeviceResources res;
  KernelOptions kernel;
  bool strict = false;
  int tableEntries = 0;
  int beginEntries = 0;
  int room = 0;  // segments per tile that fit in shared memory next to table and offsets
};

LaunchSetup setupLaunch(const core::FrameParams& f, const DeviceResources& res,
                        const KernelOptions& k) {
  LaunchSetup s;
  s.f = &f;
  s.res = res;
  s.kernel = k;
  s.strict = k.sampler == SamplerPath::Strict;
  s.tableEntries = !s.strict && res.tablePath == TablePath::Shared ? res.tableSize : 0;
  s.beginEntries = paddedBeginEntries(f.tiles);
  s.room = std::max(
      0, std::min((res.sharedLimitBytes - s.tableEntries * 16 - s.beginEntries * 4) / 8, 1536));
  if (k.sharedSegmentCapacity >= 0) s.room = std::min(s.room, k.sharedSegmentCapacity);
  return s;
}

int capacityFor(const LaunchSetup& s, uint32_t maxTile) {
  return std::max(0, std::min<int>(int(std::min<uint32_t>(maxTile, 1u << 20)), s.room));
}

void launchTiles(const LaunchSetup& s, UnitRange range, const uint32_t* begin,
                 const core::RaySegment* segments, uint32_t maxTile, float4* out,
                 unsigned long long* counters, cudaStream_t stream) {
  const core::TileGeometry& g = s.f->tiles;
  RenderLaunch l;
  l.firstTile = range.tileBegin;
  l.tileCount = range.tiles();
  l.blockThreads = blockThreadsFor(g);
  const int capacity = capacityFor(s, maxTile);
  l.layout = SharedLayout{s.tableEntries, s.beginEntries, capacity};
  l.useWorklist = true;
  l.worklist = DeviceWorklist{begin, segments, range.tileBegin * g.regionsPerTile(), capacity};
  l.out = out;
  l.counters = counters;
  l.stream = stream;
  if (l.tileCount <= 0) return;
  if (s.strict) {
    const GlobalTable table{s.res.table, s.res.tableSize};
    launchStrictKernel(*s.f, s.res.kind, s.res.volumeLinear, s.res.scale, table, l);
  } else {
    const TextureSampler sampler{cudaTextureObject_t(s.res.volumeTexture)};
    const TextureClassifier tc{cudaTextureObject_t(s.res.tableTexture), float(s.res.tableSize - 1)};
    const SharedTable table{s.res.table, s.res.tableSize};
    launchTextureKernel(*s.f, sampler, s.res.tablePath, table, tc, s.kernel.countFetches, l);
  }
}

void checkFrame(const core::FrameParams& f) {
  const core::TileGeometry& g = f.tiles;
  checkedBlockThreads(g);
  if (g.imageWidth < 1 || g.imageHeight < 1) {
    throw Error(ErrorKind::Usage, "CUDA renderer: empty image");
  }
}

}  // namespace

void fillBackground(const core::FrameParams& f, float* rgba) {
  const core::RayState empty;
  const core::Vec4 c = core::overBackground(empty.acc, f.background);
  const size_t pixels = pixelsOf(f);
  for (size_t p = 0; p < pixels; ++p) {
    rgba[p * 4 + 0] = c.x;
    rgba[p * 4 + 1] = c.y;
    rgba[p * 4 + 2] = c.z;
    rgba[p * 4 + 3] = c.w;
  }
}

struct StreamingRenderer::Impl {
  explicit Impl(FrameRenderer& g) : gpu(g) {}

  FrameRenderer& gpu;
  Stream copy;
  std::vector<std::unique_ptr<Stream>> compute;
  std::vector<std::unique_ptr<Slot>> ring;
  std::vector<std::unique_ptr<Event>> events;  // 4 per unit: copy start/end, kernel start/end
  Event frameStart, done, downloadStart, downloadEnd;
  std::vector<std::unique_ptr<Event>> streamDone;

  DeviceBuffer<uint32_t> begin;  // units * (unit regions + 1)
  DeviceBuffer<core::RaySegment> arena;
  size_t arenaUsed = 0;
  DeviceBuffer<float4> image;
  DeviceBuffer<unsigned long long> counters;
  PinnedBuffer<unsigned long long> countersHost;

  // The frame prepared last, and its launches.
  core::FrameParams frame;
  LaunchSetup setup;
  // The lists of the last CPU-stage-1 frame: slot sizes and each unit's place in the arena.
  size_t unitRegions = 0;
  int maxSegmentsPerRegion = 0;
  std::vector<UnitPlace> places;
  // Reuse of the GPU builder's last lists.
  bool gpuCacheValid = false;
  GpuBuildResult gpuLast;

  cudaEvent_t ev(int unit, int which) { return events[size_t(unit) * 4 + size_t(which)]->get(); }

  void prepare(const core::FrameParams& f, const core::Vec4* table, int tableSize,
               const KernelOptions& kernel) {
    checkFrame(f);
    frame = f;
    const DeviceResources res = gpu.prepareResources(table, tableSize, kernel);
    setup = setupLaunch(frame, res, kernel);
  }
  void ensureStreams(int n) {
    while (int(compute.size()) < n) {
      compute.push_back(std::make_unique<Stream>());
      streamDone.push_back(std::make_unique<Event>());
    }
  }
  void ensureEvents(int units) {
    while (events.size() < size_t(units) * 4)
      events.push_back(std::make_unique<Event>());
  }
  void ensureRing(int slots, size_t regions, size_t segments) {
    while (int(ring.size()) < slots)
      ring.push_back(std::make_unique<Slot>());
    for (auto& s : ring) {
      s->begin.resize(regions);
      s->segments.resize(std::max<size_t>(segments, 1));
      if (!s->free) s->free = std::make_unique<Event>();
    }
  }
  void syncAll() {
    VOLCAST_CUDA_CHECK(cudaStreamSynchronize(copy.get()));
    for (auto& s : compute)
      VOLCAST_CUDA_CHECK(cudaStreamSynchronize(s->get()));
  }
  // Room for `count` segments; growing waits for every stream (kernels may read the old arena)
  // and keeps what is there (offsets stay valid).
  void ensureArena(size_t count) {
    if (count <= arena.size()) return;
    syncAll();
    DeviceBuffer<core::RaySegment> bigger(std::max(count, arena.size() * 2));
    if (arenaUsed) {
      VOLCAST_CUDA_CHECK(cudaMemcpy(bigger.get(), arena.get(), arenaUsed * sizeof(core::RaySegment),
                                    cudaMemcpyDeviceToDevice));
    }
    arena = std::move(bigger);
  }
  // The image to the host on `s`, timed by events (downloadMs after the stream is synchronised).
  void queueDownload(float* rgba, cudaStream_t s) {
    VOLCAST_CUDA_CHECK(cudaEventRecord(downloadStart.get(), s));
    VOLCAST_CUDA_CHECK(cudaMemcpyAsync(rgba, image.get(), pixelsOf(frame) * sizeof(float4),
                                       cudaMemcpyDeviceToHost, s));
    VOLCAST_CUDA_CHECK(cudaEventRecord(downloadEnd.get(), s));
  }
  void queueCounters(cudaStream_t s) {
    VOLCAST_CUDA_CHECK(cudaMemcpyAsync(countersHost.get(), counters.get(),
                                       2 * sizeof(unsigned long long), cudaMemcpyDeviceToHost, s));
  }
};

StreamingRenderer::StreamingRenderer(FrameRenderer& gpu) : impl_(std::make_unique<Impl>(gpu)) {
  impl_->counters.resize(2);
  impl_->countersHost.resize(2);
}

StreamingRenderer::~StreamingRenderer() {
  if (impl_) {
    try {
      impl_->syncAll();
    } catch (...) {
      // Destructors never throw; the next checked call reports a broken device.
    }
  }
}

const DeviceInfo& StreamingRenderer::device() const noexcept {
  return impl_->gpu.device();
}

void StreamingRenderer::invalidate() noexcept {
  impl_->gpuCacheValid = false;
}

// ---------------------------------------------------------------------------------------------
// The frame loop's device (stream::StreamDevice).

void StreamingRenderer::prepareFrame(const core::FrameParams& f, const core::Vec4* table,
                                     int tableSize, const KernelOptions& kernel) {
  impl_->prepare(f, table, tableSize, kernel);
}

void StreamingRenderer::beginFrame(int units, int queues) {
  Impl& m = *impl_;
  m.ensureStreams(queues);
  m.ensureEvents(units);
  m.image.resize(pixelsOf(m.frame));
  VOLCAST_CUDA_CHECK(
      cudaMemsetAsync(m.counters.get(), 0, 2 * sizeof(unsigned long long), m.copy.get()));
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.frameStart.get(), m.copy.get()));
  VOLCAST_CUDA_CHECK(cudaEventSynchronize(m.frameStart.get()));
  for (int s = 0; s < queues; ++s) {
    VOLCAST_CUDA_CHECK(cudaStreamWaitEvent(m.compute[size_t(s)]->get(), m.frameStart.get(), 0));
  }
}

int StreamingRenderer::sharedSegmentRoom() const {
  return impl_->setup.room;
}

void StreamingRenderer::prepareLists(int units, int slots, size_t unitRegions, int cap,
                                     size_t frameRegions) {
  Impl& m = *impl_;
  m.unitRegions = unitRegions;
  m.maxSegmentsPerRegion = cap;
  m.ensureRing(slots, unitRegions + 1, unitRegions * size_t(cap));
  m.begin.resize(size_t(units) * (unitRegions + 1));
  m.arenaUsed = 0;
  m.ensureArena(std::max<size_t>(frameRegions * 2, 1024));
  m.places.assign(size_t(units), UnitPlace{});
}

stream::UnitSlot StreamingRenderer::slot(int s) {
  Impl& m = *impl_;
  Slot& sl = *m.ring[size_t(s)];
  return stream::UnitSlot{sl.begin.get(), sl.segments.get(), m.unitRegions + 1,
                          m.unitRegions * size_t(m.maxSegmentsPerRegion)};
}

void StreamingRenderer::waitSlotFree(int s) {
  Impl& m = *impl_;
  VOLCAST_CUDA_CHECK(cudaSetDevice(m.gpu.device().ordinal));
  VOLCAST_CUDA_CHECK(cudaEventSynchronize(m.ring[size_t(s)]->free->get()));
}

void StreamingRenderer::uploadUnit(int u, int s, size_t regions, uint64_t segments) {
  Impl& m = *impl_;
  Slot& sl = *m.ring[size_t(s)];
  UnitPlace& p = m.places[size_t(u)];
  m.ensureArena(m.arenaUsed + segments);
  p.beginOffset = size_t(u) * (m.unitRegions + 1);
  p.segmentOffset = m.arenaUsed;
  m.arenaUsed += segments;
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(u, 0), m.copy.get()));
  VOLCAST_CUDA_CHECK(cudaMemcpyAsync(m.begin.get() + p.beginOffset, sl.begin.get(),
                                     (regions + 1) * sizeof(uint32_t), cudaMemcpyHostToDevice,
                                     m.copy.get()));
  VOLCAST_CUDA_CHECK(cudaMemcpyAsync(m.arena.get() + p.segmentOffset, sl.segments.get(),
                                     segments * sizeof(core::RaySegment), cudaMemcpyHostToDevice,
                                     m.copy.get()));
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(u, 1), m.copy.get()));
  VOLCAST_CUDA_CHECK(cudaEventRecord(sl.free->get(), m.copy.get()));
}

void StreamingRenderer::launchUnit(int u, UnitRange range, int queue, bool afterUpload,
                                   uint32_t maxTile) {
  Impl& m = *impl_;
  const UnitPlace& p = m.places[size_t(u)];
  cudaStream_t cs = m.compute[size_t(queue)]->get();
  if (afterUpload) VOLCAST_CUDA_CHECK(cudaStreamWaitEvent(cs, m.ev(u, 1), 0));
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(u, 2), cs));
  launchTiles(m.setup, range, m.begin.get() + p.beginOffset, m.arena.get() + p.segmentOffset,
              maxTile, m.image.get(), m.counters.get(), cs);
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(u, 3), cs));
}

void StreamingRenderer::fillUnit(UnitRange r) {
  Impl& m = *impl_;
  fillTilesKernel<<<r.tiles(), 128, 0, m.compute[0]->get()>>>(m.frame, r.tileBegin, m.image.get());
  VOLCAST_CUDA_CHECK_LAUNCH("fillTilesKernel");
}

stream::FrameEnd StreamingRenderer::endFrame(int queues, bool anyLaunch, float* rgba) {
  Impl& m = *impl_;
  cudaStream_t join = m.compute[0]->get();
  for (int s = 1; s < queues; ++s) {
    VOLCAST_CUDA_CHECK(
        cudaEventRecord(m.streamDone[size_t(s)]->get(), m.compute[size_t(s)]->get()));
    VOLCAST_CUDA_CHECK(cudaStreamWaitEvent(join, m.streamDone[size_t(s)]->get(), 0));
  }
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.done.get(), join));
  m.queueCounters(join);
  if (rgba && anyLaunch) m.queueDownload(rgba, join);
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(join));
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(m.copy.get()));
  stream::FrameEnd end;
  if (rgba && !anyLaunch) fillBackground(m.frame, rgba);
  if (rgba && anyLaunch) end.downloadMs = elapsedMs(m.downloadStart.get(), m.downloadEnd.get());
  end.samples = m.countersHost.get()[0];
  return end;
}

stream::UnitTimes StreamingRenderer::unitTimes(int u, bool uploaded) {
  Impl& m = *impl_;
  stream::UnitTimes t;
  if (uploaded) {
    t.copyStartMs = elapsedMs(m.frameStart.get(), m.ev(u, 0));
    t.copyEndMs = elapsedMs(m.frameStart.get(), m.ev(u, 1));
  }
  t.kernelStartMs = elapsedMs(m.frameStart.get(), m.ev(u, 2));
  t.kernelEndMs = elapsedMs(m.frameStart.get(), m.ev(u, 3));
  return t;
}

// ---------------------------------------------------------------------------------------------
// Stage 1 on the GPU: the builder's lists, then one launch over every tile.

namespace {

stream::StreamFrameResult gpuStage1Result(const core::TileGeometry& g) {
  stream::StreamFrameResult r;
  r.gpuStage1 = true;
  r.plan.unitTiles = g.tileCount();
  r.plan.units = 1;
  r.plan.workers = 0;
  r.plan.streams = 1;
  r.plan.ringSlots = 0;
  r.regions = uint64_t(g.tileCount()) * uint64_t(g.regionsPerTile());
  return r;
}

}  // namespace

stream::StreamFrameResult StreamingRenderer::renderGpuStage1(
    const core::FrameParams& f, const core::Vec4* table, int tableSize, const KernelOptions& kernel,
    GpuWorklistBuilder& builder, const RangeTableUpload& ranges, GpuEssMode mode, int cap,
    bool reuse, float* rgba) {
  Impl& m = *impl_;
  const auto hostStart = Clock::now();
  m.prepare(f, table, tableSize, kernel);
  m.ensureStreams(1);
  m.ensureEvents(1);
  cudaStream_t cs = m.compute[0]->get();
  m.image.resize(pixelsOf(f));

  stream::StreamFrameResult result = gpuStage1Result(f.tiles);
  const bool canReuse = reuse && m.gpuCacheValid;
  m.gpuCacheValid = false;
  result.reused = canReuse;
  const GpuBuildResult b = canReuse ? m.gpuLast : builder.build(f, ranges, mode, cap, cs);
  m.gpuLast = b;
  const double stage1 = canReuse ? 0.0 : b.ms;

  stream::UnitRecord rec;
  rec.range = UnitRange{0, f.tiles.tileCount()};
  rec.segments = b.segmentCount;
  rec.rays = canReuse ? 0 : b.rays;
  rec.buildEndMs = stage1;
  rec.launched = b.segmentCount > 0;
  result.downloadMs = renderGpuLists(b, rec, stage1, rgba);
  if (rec.launched) {
    result.stage2Ms = rec.kernelEndMs - rec.kernelStartMs;
    result.unitsLaunched = 1;
  }
  // The builder reports only the largest tile: -1 says "some tiles read lists from global".
  result.tilesFromGlobal = rec.launched && b.maxSegmentsPerTile > m.setup.room ? -1 : 0;
  m.gpuCacheValid = true;
  result.units.push_back(rec);
  result.stage1WallMs = result.stage1CpuMs = stage1;
  result.segments = b.segmentCount;
  result.rays = rec.rays;
  result.insideLength = b.insideLength;
  result.listedLength = b.listedLength;
  result.samples = m.countersHost.get()[0];
  result.frameMs = msBetween(hostStart, Clock::now());
  return result;
}

double StreamingRenderer::renderGpuLists(const GpuBuildResult& b, stream::UnitRecord& rec,
                                         double stage1, float* rgba) {
  Impl& m = *impl_;
  cudaStream_t cs = m.compute[0]->get();
  VOLCAST_CUDA_CHECK(cudaMemsetAsync(m.counters.get(), 0, 2 * sizeof(unsigned long long), cs));
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.frameStart.get(), cs));
  if (rec.launched) {
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(0, 2), cs));
    launchTiles(m.setup, rec.range, b.regionBegin, b.segments, uint32_t(b.maxSegmentsPerTile),
                m.image.get(), m.counters.get(), cs);
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(0, 3), cs));
  }
  m.queueCounters(cs);
  if (rgba && rec.launched) m.queueDownload(rgba, cs);
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(cs));
  if (rgba && !rec.launched) fillBackground(m.frame, rgba);
  if (!rec.launched) return 0.0;
  rec.kernelStartMs = stage1 + elapsedMs(m.frameStart.get(), m.ev(0, 2));
  rec.kernelEndMs = stage1 + elapsedMs(m.frameStart.get(), m.ev(0, 3));
  return rgba ? elapsedMs(m.downloadStart.get(), m.downloadEnd.get()) : 0.0;
}

}  // namespace volcast::cuda
