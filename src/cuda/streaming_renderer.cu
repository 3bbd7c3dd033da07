// The streaming pipeline's device side: ring of pinned slots, copy stream, compute streams,
// per-unit events, the device arena that keeps a frame's lists for reuse, and the launches.
#include "cuda/streaming_renderer.h"

#include <cuda_runtime.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>

#include "cuda/device_buffer.h"
#include "cuda/render_launch.h"
#include "stream/overlap.h"
#include "stream/pipeline_scheduler.h"
#include "volcast/error.h"

namespace volcast::cuda {

using stream::Interval;
using stream::OverlapSummary;
using stream::summarizeOverlap;
using stream::unitCount;
using stream::unitRange;
using stream::UnitScheduler;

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
  uint64_t count = 0;
  uint32_t maxTile = 0;
};

// What the device arena holds of one unit (for the launch, and for reuse on the next frame).
struct UnitCache {
  size_t beginOffset = 0;
  size_t segmentOffset = 0;
  uint64_t segments = 0;
  uint32_t maxTile = 0;
};

// The per-unit outputs of a worker that the consumer reads after the hand-off.
struct UnitExtra {
  double insideLength = 0, listedLength = 0;
  int tilesOverRoom = 0;
};

}  // namespace

void fillBackground(const core::FrameParams& f, float* rgba) {
  const core::RayState empty;
  const core::Vec4 c = core::overBackground(empty.acc, f.background);
  const size_t pixels = size_t(f.tiles.imageWidth) * size_t(f.tiles.imageHeight);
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
  std::unique_ptr<UnitScheduler> scheduler;

  DeviceBuffer<uint32_t> begin;  // units * (unit regions + 1)
  DeviceBuffer<core::RaySegment> arena;
  size_t arenaUsed = 0;
  DeviceBuffer<float4> image;
  DeviceBuffer<unsigned long long> counters;
  PinnedBuffer<unsigned long long> countersHost;

  // Reuse: the lists of the last CPU-stage-1 frame, per unit.
  std::vector<UnitCache> cache;
  bool cacheValid = false;
  int cacheUnitTiles = 0, cacheTiles = 0, cacheRpt = 0;
  // Reuse of the GPU builder's last lists.
  bool gpuCacheValid = false;
  GpuBuildResult gpuLast;

  cudaEvent_t ev(int unit, int which) { return events[size_t(unit) * 4 + size_t(which)]->get(); }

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
  void ensureScheduler(int workers) {
    if (!scheduler || scheduler->workers() != workers) {
      scheduler.reset();
      scheduler = std::make_unique<UnitScheduler>(workers);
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
};

namespace {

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

StreamingRenderer::StreamingRenderer(FrameRenderer& gpu) : impl_(std::make_unique<Impl>(gpu)) {
  impl_->counters.resize(2);
  impl_->countersHost.resize(2);
}

StreamingRenderer::~StreamingRenderer() {
  if (impl_) {
    try {
      impl_->scheduler.reset();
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
  impl_->cacheValid = false;
  impl_->gpuCacheValid = false;
}

StreamFrameResult StreamingRenderer::renderCpuStage1(const core::FrameParams& f,
                                                     const core::Vec4* table, int tableSize,
                                                     const KernelOptions& kernel,
                                                     const PipelinePlan& plan, int cap,
                                                     const UnitBuildFn& userBuild, bool serial,
                                                     bool reuse, float* rgba) {
  Impl& m = *impl_;
  const auto hostStart = Clock::now();
  checkFrame(f);
  const core::TileGeometry& g = f.tiles;
  const int tiles = g.tileCount(), rpt = g.regionsPerTile();
  if (plan.unitTiles < 1 || plan.units != unitCount(tiles, plan.unitTiles) || plan.workers < 1 ||
      plan.streams < 1 || plan.ringSlots < 1) {
    throw Error(ErrorKind::Usage,
                "streaming: the plan does not fit the frame's " + std::to_string(tiles) + " tiles");
  }
  if (cap < 1 || cap > core::kMaxSegmentsPerRegion) {
    throw Error(ErrorKind::Usage, "streaming: segments per region out of range");
  }
  const DeviceResources res = m.gpu.prepareResources(table, tableSize, kernel);
  const LaunchSetup setup = setupLaunch(f, res, kernel);
  const int device = m.gpu.device().ordinal;
  const int units = plan.units;
  const size_t unitRegions = size_t(plan.unitTiles) * size_t(rpt);

  m.ensureStreams(plan.streams);
  m.ensureEvents(units);
  const size_t pixels = size_t(g.imageWidth) * size_t(g.imageHeight);
  m.image.resize(pixels);

  const bool canReuse = reuse && m.cacheValid && m.cacheUnitTiles == plan.unitTiles &&
                        m.cacheTiles == tiles && m.cacheRpt == rpt && int(m.cache.size()) == units;
  m.cacheValid = false;

  StreamFrameResult result;
  result.plan = plan;
  result.serial = serial;
  result.reused = canReuse;
  result.regions = uint64_t(tiles) * uint64_t(rpt);
  result.units.resize(size_t(units));
  std::vector<UnitExtra> extra(static_cast<size_t>(units));
  for (int u = 0; u < units; ++u) {
    result.units[size_t(u)].unit = u;
    result.units[size_t(u)].range = unitRange(u, tiles, plan.unitTiles);
  }

  VOLCAST_CUDA_CHECK(
      cudaMemsetAsync(m.counters.get(), 0, 2 * sizeof(unsigned long long), m.copy.get()));
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.frameStart.get(), m.copy.get()));
  VOLCAST_CUDA_CHECK(cudaEventSynchronize(m.frameStart.get()));
  const auto zero = Clock::now();  // the host clock of the frame's GPU time 0
  for (int s = 0; s < plan.streams; ++s) {
    VOLCAST_CUDA_CHECK(cudaStreamWaitEvent(m.compute[size_t(s)]->get(), m.frameStart.get(), 0));
  }

  int launched = 0;
  std::vector<int> empty;
  auto launchUnit = [&](int u, bool copied) {
    const UnitCache& c = m.cache[size_t(u)];
    UnitRecord& rec = result.units[size_t(u)];
    cudaStream_t cs = m.compute[size_t(launched % plan.streams)]->get();
    if (copied) VOLCAST_CUDA_CHECK(cudaStreamWaitEvent(cs, m.ev(u, 1), 0));
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(u, 2), cs));
    launchTiles(setup, rec.range, m.begin.get() + c.beginOffset, m.arena.get() + c.segmentOffset,
                c.maxTile, m.image.get(), m.counters.get(), cs);
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(u, 3), cs));
    rec.launched = true;
    ++launched;
  };

  if (canReuse) {
    for (int u = 0; u < units; ++u) {
      result.units[size_t(u)].segments = m.cache[size_t(u)].segments;
      if (m.cache[size_t(u)].segments == 0) {
        empty.push_back(u);
      } else {
        launchUnit(u, false);
      }
    }
  } else {
    m.ensureScheduler(plan.workers);
    m.ensureRing(plan.ringSlots, unitRegions + 1, unitRegions * size_t(cap));
    m.begin.resize(size_t(units) * (unitRegions + 1));
    m.arenaUsed = 0;
    m.ensureArena(std::max<size_t>(size_t(tiles) * size_t(rpt) * 2, 1024));
    m.cache.assign(size_t(units), UnitCache{});
    std::vector<int> deferred;

    const UnitScheduler::BuildFn build = [&](int w, int u, int s) {
      Slot& sl = *m.ring[size_t(s)];
      UnitRecord& rec = result.units[size_t(u)];
      UnitSlot view{sl.begin.get(), sl.segments.get(), unitRegions + 1, unitRegions * size_t(cap)};
      const auto t0 = Clock::now();
      const UnitFill fill = userBuild(w, rec.range, view);
      const auto t1 = Clock::now();
      const size_t regions = size_t(rec.range.tiles()) * size_t(rpt);
      if (fill.segments > view.segmentCapacity || sl.begin.get()[0] != 0 ||
          sl.begin.get()[regions] != fill.segments) {
        throw Error(ErrorKind::Runtime, "streaming: stage 1 of unit " + std::to_string(u) +
                                            " wrote an inconsistent list (" +
                                            std::to_string(fill.segments) + " segments)");
      }
      uint32_t maxTile = 0;
      int over = 0;
      for (int t = 0; t < rec.range.tiles(); ++t) {
        const uint32_t n = sl.begin.get()[size_t(t + 1) * rpt] - sl.begin.get()[size_t(t) * rpt];
        maxTile = std::max(maxTile, n);
        over += n > uint32_t(setup.room) ? 1 : 0;
      }
      sl.count = fill.segments;
      sl.maxTile = maxTile;
      rec.worker = w;
      rec.segments = fill.segments;
      rec.rays = fill.rays;
      rec.buildStartMs = msBetween(zero, t0);
      rec.buildEndMs = msBetween(zero, t1);
      extra[size_t(u)] = UnitExtra{fill.insideLength, fill.listedLength, over};
    };
    const UnitScheduler::WaitSlotFn waitSlot = [&](int s) {
      VOLCAST_CUDA_CHECK(cudaSetDevice(device));
      VOLCAST_CUDA_CHECK(cudaEventSynchronize(m.ring[size_t(s)]->free->get()));
    };
    const UnitScheduler::ConsumeFn consume = [&](int u, int s) {
      Slot& sl = *m.ring[size_t(s)];
      UnitCache& c = m.cache[size_t(u)];
      const UnitRange range = result.units[size_t(u)].range;
      c.segments = sl.count;
      c.maxTile = sl.maxTile;
      if (sl.count == 0) {
        empty.push_back(u);
        return;
      }
      m.ensureArena(m.arenaUsed + sl.count);
      c.beginOffset = size_t(u) * (unitRegions + 1);
      c.segmentOffset = m.arenaUsed;
      m.arenaUsed += sl.count;
      const size_t regions = size_t(range.tiles()) * size_t(rpt);
      VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(u, 0), m.copy.get()));
      VOLCAST_CUDA_CHECK(cudaMemcpyAsync(m.begin.get() + c.beginOffset, sl.begin.get(),
                                         (regions + 1) * sizeof(uint32_t), cudaMemcpyHostToDevice,
                                         m.copy.get()));
      VOLCAST_CUDA_CHECK(cudaMemcpyAsync(m.arena.get() + c.segmentOffset, sl.segments.get(),
                                         sl.count * sizeof(core::RaySegment),
                                         cudaMemcpyHostToDevice, m.copy.get()));
      VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(u, 1), m.copy.get()));
      VOLCAST_CUDA_CHECK(cudaEventRecord(sl.free->get(), m.copy.get()));
      if (serial) {
        deferred.push_back(u);
      } else {
        launchUnit(u, true);
      }
    };
    m.scheduler->run(units, plan.ringSlots, build, waitSlot, consume);
    for (int u : deferred)
      launchUnit(u, true);
  }

  // Units with nothing to render: their tiles get the background (no render launch). When no
  // unit launched at all, the GPU does nothing and the host writes the image.
  const bool anyLaunch = launched > 0;
  if (anyLaunch) {
    cudaStream_t cs = m.compute[0]->get();
    for (int u : empty) {
      const UnitRange r = result.units[size_t(u)].range;
      fillTilesKernel<<<r.tiles(), 128, 0, cs>>>(f, r.tileBegin, m.image.get());
      VOLCAST_CUDA_CHECK_LAUNCH("fillTilesKernel");
    }
  }
  cudaStream_t join = m.compute[0]->get();
  for (int s = 1; s < plan.streams; ++s) {
    VOLCAST_CUDA_CHECK(
        cudaEventRecord(m.streamDone[size_t(s)]->get(), m.compute[size_t(s)]->get()));
    VOLCAST_CUDA_CHECK(cudaStreamWaitEvent(join, m.streamDone[size_t(s)]->get(), 0));
  }
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.done.get(), join));
  VOLCAST_CUDA_CHECK(cudaMemcpyAsync(m.countersHost.get(), m.counters.get(),
                                     2 * sizeof(unsigned long long), cudaMemcpyDeviceToHost, join));
  if (rgba && anyLaunch) {
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.downloadStart.get(), join));
    VOLCAST_CUDA_CHECK(cudaMemcpyAsync(rgba, m.image.get(), pixels * sizeof(float4),
                                       cudaMemcpyDeviceToHost, join));
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.downloadEnd.get(), join));
  }
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(join));
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(m.copy.get()));
  if (rgba && !anyLaunch) fillBackground(f, rgba);
  if (rgba && anyLaunch) result.downloadMs = elapsedMs(m.downloadStart.get(), m.downloadEnd.get());

  m.cacheValid = true;
  m.cacheUnitTiles = plan.unitTiles;
  m.cacheTiles = tiles;
  m.cacheRpt = rpt;

  // Timeline and statistics.
  std::vector<Interval> s1, s2;
  for (int u = 0; u < units; ++u) {
    UnitRecord& rec = result.units[size_t(u)];
    const UnitExtra& x = extra[size_t(u)];
    result.insideLength += x.insideLength;
    result.listedLength += x.listedLength;
    result.tilesFromGlobal += x.tilesOverRoom;
    result.segments += rec.segments;
    result.rays += rec.rays;
    if (!canReuse) {
      result.stage1CpuMs += rec.buildEndMs - rec.buildStartMs;
      s1.emplace_back(rec.buildStartMs, rec.buildEndMs);
    }
    if (!rec.launched) continue;
    if (!canReuse) {
      rec.copyStartMs = elapsedMs(m.frameStart.get(), m.ev(u, 0));
      rec.copyEndMs = elapsedMs(m.frameStart.get(), m.ev(u, 1));
      result.copyMs += rec.copyEndMs - rec.copyStartMs;
    }
    rec.kernelStartMs = elapsedMs(m.frameStart.get(), m.ev(u, 2));
    rec.kernelEndMs = elapsedMs(m.frameStart.get(), m.ev(u, 3));
    s2.emplace_back(rec.kernelStartMs, rec.kernelEndMs);
  }
  if (canReuse) result.tilesFromGlobal = -1;  // not recounted
  const OverlapSummary o = summarizeOverlap(s1, s2, 0.0);
  if (!s1.empty()) {
    double lo = s1.front().first, hi = s1.front().second;
    for (const Interval& i : s1) {
      lo = std::min(lo, i.first);
      hi = std::max(hi, i.second);
    }
    result.stage1WallMs = hi - lo;
  }
  result.stage2Ms = o.stage2Ms;
  result.gpuWaitMs = o.gpuWaitMs;
  result.overlapFraction = o.overlapFraction;
  result.unitsLaunched = launched;
  result.samples = m.countersHost.get()[0];
  result.frameMs = msBetween(hostStart, Clock::now());
  return result;
}

StreamFrameResult StreamingRenderer::renderGpuStage1(
    const core::FrameParams& f, const core::Vec4* table, int tableSize, const KernelOptions& kernel,
    GpuWorklistBuilder& builder, const RangeTableUpload& ranges, GpuEssMode mode, int cap,
    bool reuse, float* rgba) {
  Impl& m = *impl_;
  const auto hostStart = Clock::now();
  checkFrame(f);
  const core::TileGeometry& g = f.tiles;
  const int tiles = g.tileCount();
  const DeviceResources res = m.gpu.prepareResources(table, tableSize, kernel);
  const LaunchSetup setup = setupLaunch(f, res, kernel);
  m.ensureStreams(1);
  m.ensureEvents(1);
  cudaStream_t cs = m.compute[0]->get();
  const size_t pixels = size_t(g.imageWidth) * size_t(g.imageHeight);
  m.image.resize(pixels);

  StreamFrameResult result;
  result.gpuStage1 = true;
  result.plan.unitTiles = tiles;
  result.plan.units = 1;
  result.plan.workers = 0;
  result.plan.streams = 1;
  result.plan.ringSlots = 0;
  result.regions = uint64_t(tiles) * uint64_t(g.regionsPerTile());
  const bool canReuse = reuse && m.gpuCacheValid;
  m.gpuCacheValid = false;
  result.reused = canReuse;
  GpuBuildResult b = canReuse ? m.gpuLast : builder.build(f, ranges, mode, cap, cs);
  m.gpuLast = b;
  const double stage1 = canReuse ? 0.0 : b.ms;

  VOLCAST_CUDA_CHECK(cudaMemsetAsync(m.counters.get(), 0, 2 * sizeof(unsigned long long), cs));
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.frameStart.get(), cs));
  UnitRecord rec;
  rec.range = UnitRange{0, tiles};
  rec.segments = b.segmentCount;
  rec.rays = canReuse ? 0 : b.rays;
  rec.buildEndMs = stage1;
  const bool launch = b.segmentCount > 0;
  if (launch) {
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(0, 2), cs));
    launchTiles(setup, rec.range, b.regionBegin, b.segments, uint32_t(b.maxSegmentsPerTile),
                m.image.get(), m.counters.get(), cs);
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.ev(0, 3), cs));
  }
  VOLCAST_CUDA_CHECK(cudaMemcpyAsync(m.countersHost.get(), m.counters.get(),
                                     2 * sizeof(unsigned long long), cudaMemcpyDeviceToHost, cs));
  if (rgba && launch) {
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.downloadStart.get(), cs));
    VOLCAST_CUDA_CHECK(
        cudaMemcpyAsync(rgba, m.image.get(), pixels * sizeof(float4), cudaMemcpyDeviceToHost, cs));
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.downloadEnd.get(), cs));
  }
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(cs));
  if (rgba && !launch) fillBackground(f, rgba);
  if (rgba && launch) result.downloadMs = elapsedMs(m.downloadStart.get(), m.downloadEnd.get());
  if (launch) {
    rec.launched = true;
    rec.kernelStartMs = stage1 + elapsedMs(m.frameStart.get(), m.ev(0, 2));
    rec.kernelEndMs = stage1 + elapsedMs(m.frameStart.get(), m.ev(0, 3));
    result.stage2Ms = rec.kernelEndMs - rec.kernelStartMs;
    result.unitsLaunched = 1;
  }
  // The builder reports only the largest tile: -1 says "some tiles read lists from global".
  result.tilesFromGlobal = launch && b.maxSegmentsPerTile > setup.room ? -1 : 0;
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

}  // namespace volcast::cuda
