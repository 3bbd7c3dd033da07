#include "cpu/fast_renderer.h"

#include <omp.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>

#include "core/composite.h"
#include "cpu/box_footprint.h"
#include "volcast/error.h"

namespace volcast::cpu {

namespace {

// Data-parallel rendering: each lane's interval cut to the part's share of the whole volume's
// lattice (core::setupPixelRay does the same for the reference path; the lanes' world rays are
// the reference's bit for bit, so both paths take the same samples).
void clipToPart(const core::FrameParams& f, const int32_t* px, const int32_t* py, int count,
                PacketRays& r) {
  for (int j = 0; j < count; ++j) {
    const core::Interval c =
        core::partInterval(f.part, f.march.dt, f.invSpacing, core::pixelRay(f.camera, px[j], py[j]),
                           r.tBase[j], core::Interval{r.t0[j], r.t1[j]});
    r.t0[j] = c.t0;
    r.t1[j] = c.t1;
    if (core::isEmpty(c)) r.live[j] = 0;
  }
}

// What one thread counts over the tiles it renders.
struct TileCounts {
  uint64_t samples = 0, skipped = 0, steps = 0;
};

// One frame's tiles, each rendered packet by packet: rays set up, marched, pixels written.
class TileRenderer {
 public:
  TileRenderer(const FastFrame& ff, const MarchInputs& in, float* rgba)
      : f_(*ff.frame),
        in_(in),
        rgba_(rgba),
        kernel_(packetKernel()),
        wl_(ff.worklist),
        footprint_(boxFootprint(f_)),
        background_(core::overBackground(core::Vec4{0, 0, 0, 0}, f_.background)) {}

  void render(int tile, TileCounts& counts) const {
    const core::TileGeometry& g = f_.tiles;
    const int rpt = g.regionsPerTile(), lanes = kernel_.lanes;
    PacketRays rays;
    PacketState st;
    alignas(64) int32_t px[kMaxLanes] = {}, py[kMaxLanes] = {};
    for (int local = 0; local < rpt; ++local) {
      const int region = tile * rpt + local;
      const core::PixelRect p = g.regionPixels(region);
      if (p.empty()) continue;
      if (!overlaps(p, footprint_)) {  // every ray misses the box: the march's background
        fillBackground(p);
        continue;
      }
      const core::RaySegment* segs = &whole_;
      int count = 1;
      if (wl_) {
        const int r = region - wl_->firstRegion;
        segs = wl_->segments + wl_->regionBegin[r];
        count = int(wl_->regionBegin[r + 1] - wl_->regionBegin[r]);
      }
      const int w = p.x1 - p.x0, n = w * (p.y1 - p.y0);
      int col = 0, row = 0;  // of the region's next pixel, row-major (no division per lane)
      for (int first = 0; first < n; first += lanes) {
        const int m = std::min(lanes, n - first);
        for (int j = 0; j < m; ++j) {
          px[j] = p.x0 + col;
          py[j] = p.y0 + row;
          if (++col == w) {
            col = 0;
            ++row;
          }
        }
        kernel_.setup(f_, px, py, m, rays);
        if (f_.part.enabled) clipToPart(f_, px, py, m, rays);
        kernel_.march(in_, rays, segs, count, st);
        counts.steps += uint64_t(st.steps);
        counts.samples += uint64_t(st.samples);
        counts.skipped += uint64_t(st.skipped);
        for (int j = 0; j < m; ++j) {  // fixed-size copies: a variable one is a `rep movs`
          std::memcpy(rgba_ + (size_t(py[j]) * g.imageWidth + px[j]) * 4, st.rgba + 4 * j,
                      sizeof(float) * 4);
        }
      }
    }
  }

 private:
  void fillBackground(const core::PixelRect& p) const {
    for (int y = p.y0; y < p.y1; ++y)
      for (int x = p.x0; x < p.x1; ++x)
        std::memcpy(rgba_ + (size_t(y) * f_.tiles.imageWidth + x) * 4, &background_,
                    sizeof(float) * 4);
  }

  const core::FrameParams& f_;
  const MarchInputs& in_;
  float* rgba_;
  const PacketKernel& kernel_;
  const core::WorklistView* wl_;
  core::PixelRect footprint_;              // outside it no ray meets the box (boxFootprint)
  core::Vec4 background_;                  // what the march writes for a ray that misses
  core::RaySegment whole_{0.0f, 3.0e38f};  // no lists: each ray's whole box interval
};

// One arena per concurrency for the life of the process: oneTBB 2021 keeps memory mapped for
// every arena created and executed (uxlfoundation/oneTBB#967), so an arena per frame grew
// `volcast serve` by ~7 KB a frame (found by the soak, bench/results/2026-12-16-soak). Arenas
// are safe to execute from several threads at once; never destroyed (no exit-order questions).
tbb::task_arena& arenaFor(int concurrency) {
  static std::mutex mutex;
  static auto* arenas = new std::map<int, std::unique_ptr<tbb::task_arena>>;
  std::lock_guard lock(mutex);
  std::unique_ptr<tbb::task_arena>& a = (*arenas)[concurrency];
  if (!a) a = std::make_unique<tbb::task_arena>(concurrency);
  return *a;
}

// Tiles by oneTBB's work stealing (each worker splits its range, idle ones steal halves; workers
// sleep instead of spinning when idle). Measured against OpenMP's dynamic schedule on the shared
// 2-core VM (bench/cpu/NOTES.md): the same with 1 thread, 70-76 vs 85-108 ms with 2.
template <class R>
TileCounts forTiles(const R& r, int tiles, int threads, int& used) {
  tbb::enumerable_thread_specific<TileCounts> counts;
  // More than the machine has only oversubscribes (and makes TBB warn): cap at its concurrency.
  tbb::task_arena& arena = arenaFor(std::min(threads, tbb::info::default_concurrency()));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& b) {
      TileCounts& c = counts.local();
      for (int tile = b.begin(); tile != b.end(); ++tile)
        r.render(tile, c);
    });
  });
  used = arena.max_concurrency();
  TileCounts total;
  for (const TileCounts& c : counts) {
    total.samples += c.samples;
    total.skipped += c.skipped;
    total.steps += c.steps;
  }
  return total;
}

CpuFrameResult renderTiles(const FastFrame& ff, const MarchInputs& in, float* rgba) {
  const core::TileGeometry& g = ff.frame->tiles;
  const TileRenderer r(ff, in, rgba);
  const int threads = ff.threads > 0 ? ff.threads : omp_get_num_procs();
  int used = 1;
  const TileCounts c = forTiles(r, g.tileCount(), threads, used);
  CpuFrameResult res{c.samples, uint64_t(g.imageWidth) * g.imageHeight, c.skipped, used};
  res.laneSteps = c.steps * uint64_t(packetKernel().lanes);
  return res;
}

}  // namespace

void PackedColours::pack(const core::Vec4* table, int size) {
  words.resize(size_t(size));
  alpha.resize(size_t(size));
  for (int i = 0; i < size; ++i) {
    const core::Vec4 e = table[i];
    alpha[size_t(i)] = e.w;
    const float inv = e.w > 0 ? 1.0f / e.w : 0.0f;
    auto code = [&](float premultiplied, float codes) {
      return uint32_t(std::lround(std::clamp(premultiplied * inv, 0.0f, 1.0f) * codes));
    };
    words[size_t(i)] = code(e.x, 2047) | (code(e.y, 2047) << 11) | (code(e.z, 1023) << 22);
  }
}

namespace {
const PacketKernel* testKernel = nullptr;
}  // namespace

const PacketKernel& packetKernel() {
  static const PacketKernel k = choosePacketKernel();
  return testKernel ? *testKernel : k;
}

void setPacketKernelForTest(const PacketKernel* kernel) {
  testKernel = kernel;
}

CpuFrameResult renderFrameFast(const FastFrame& ff, float* rgba) {
  const core::FrameParams& f = *ff.frame;
  const PaddedVolume& pv = *ff.padded;
  if (pv.empty() || pv.source() != ff.volume->data() || pv.type() != ff.volume->type()) {
    throw Error(ErrorKind::Usage, "fast CPU path: the padded volume is not the frame's volume");
  }
  MarchInputs in;
  in.voxels = pv.base();
  in.type = int(pv.type());
  in.xBytes = int(pv.strideX());
  in.yBytes = int(pv.strideY());
  in.zBytes = int(pv.strideZ());
  const bool paired = pv.layout() == PaddedVolume::Layout::PairedRows;
  in.bias = int(paired ? pv.byteOffset(0, 0, 0) : pv.byteOffset(-1, 0, 0));
  in.dims = pv.dims();
  in.scale = sampleScale(pv.type());
  in.table = ff.table;
  in.tableSize = ff.tableSize;
  thread_local PackedColours colours;
  colours.pack(ff.table, ff.tableSize);
  in.packedRgb = colours.words.data();
  in.alpha = colours.alpha.data();
  in.march = f.march;
  in.background = f.background;
  if (ff.ranges && ff.ranges->usesThresholds() && f.march.mode == core::Mode::Dvr) {
    // In stored units; the thresholds carry a margin (OpacityRangeTable's eps, 1e-5 of the
    // values' magnitude) far above the ulp this division and DVR's arithmetic can move a value.
    in.visibleLo = ff.ranges->neededHiMin() / in.scale;
    in.visibleHi = ff.ranges->neededLoMax() / in.scale;
  }
  const float last = float(ff.tableSize - 1);
  in.storedToTable.scale = in.scale * f.march.windowInvWidth * last;
  in.storedToTable.offset = -f.march.windowLo * f.march.windowInvWidth * last;
  const core::Vec3 is = f.march.invSpacing;
  in.storedGradientScale =
      core::Vec3{0.5f * is.x * in.scale, 0.5f * is.y * in.scale, 0.5f * is.z * in.scale};
  if (ff.skip && ff.skip->usable) {
    in.skip = ff.skip->cls[0].data();
    in.skipDims = ff.skip->dims[0];
    in.skipShift = ff.skip->shift;
  }
  return renderTiles(ff, in, rgba);
}

}  // namespace volcast::cpu
