// The frame loop's steps: check the plan, start the device's frame, relaunch the kept lists or
// build, upload and launch every unit through the ring, finish the frame, keep the lists and
// sum up the timeline.
#include "stream/frame_loop.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>

#include "stream/overlap.h"
#include "stream/pipeline_scheduler.h"
#include "volcast/error.h"

namespace volcast::stream {

namespace {

using Clock = std::chrono::steady_clock;

double msBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// What a worker wrote into a ring slot, for the consumer.
struct SlotFill {
  uint64_t segments = 0;
  uint32_t maxTile = 0;
};

// The per-unit outputs of a worker that the statistics read after the frame.
struct UnitExtra {
  double insideLength = 0, listedLength = 0;
  int tilesOverRoom = 0;
};

}  // namespace

// One frame: the state its steps share.
class FrameLoop::Run {
 public:
  Run(FrameLoop& loop, StreamDevice& device, const FrameLoopInput& in, const UnitBuildFn& build)
      : loop_(loop), device_(device), in_(in), build_(build), hostStart_(Clock::now()) {}

  StreamFrameResult run() {
    checkInput();
    startResult();
    device_.beginFrame(units(), in_.plan.streams);
    zero_ = Clock::now();  // the host clock of the frame's device time 0
    if (result_.reused) {
      relaunchKept();
    } else {
      buildAndStream();
    }
    finishFrame();
    keepLists();
    summarize();
    return std::move(result_);
  }

 private:
  int units() const { return in_.plan.units; }
  std::size_t unitRegions() const {
    return std::size_t(in_.plan.unitTiles) * std::size_t(in_.regionsPerTile);
  }

  void checkInput() const {
    const PipelinePlan& p = in_.plan;
    if (p.unitTiles < 1 || p.units != unitCount(in_.tileCount, p.unitTiles) || p.workers < 1 ||
        p.streams < 1 || p.ringSlots < 1) {
      throw Error(ErrorKind::Usage, "streaming: the plan does not fit the frame's " +
                                        std::to_string(in_.tileCount) + " tiles");
    }
    if (in_.maxSegmentsPerRegion < 1 || in_.maxSegmentsPerRegion > core::kMaxSegmentsPerRegion) {
      throw Error(ErrorKind::Usage, "streaming: segments per region out of range");
    }
  }

  // The result's units, and whether the device's kept lists are this frame's.
  void startResult() {
    const Kept& k = loop_.kept_;
    result_.reused = in_.reuse && k.valid && k.unitTiles == in_.plan.unitTiles &&
                     k.tiles == in_.tileCount && k.regionsPerTile == in_.regionsPerTile &&
                     int(k.units.size()) == units();
    loop_.kept_.valid = false;
    result_.plan = in_.plan;
    result_.serial = in_.serial;
    result_.regions = uint64_t(in_.tileCount) * uint64_t(in_.regionsPerTile);
    result_.units.resize(std::size_t(units()));
    extra_.assign(std::size_t(units()), UnitExtra{});
    for (int u = 0; u < units(); ++u) {
      result_.units[std::size_t(u)].unit = u;
      result_.units[std::size_t(u)].range = unitRange(u, in_.tileCount, in_.plan.unitTiles);
    }
  }

  // Reuse: every unit with segments is launched again from the device's lists.
  void relaunchKept() {
    for (int u = 0; u < units(); ++u) {
      const KeptUnit& k = loop_.kept_.units[std::size_t(u)];
      result_.units[std::size_t(u)].segments = k.segments;
      if (k.segments == 0) {
        empty_.push_back(u);
      } else {
        launch(u, false);
      }
    }
  }

  // Stage 1 on the workers, each filled unit uploaded and (pipelined) launched at once.
  void buildAndStream() {
    std::unique_ptr<UnitScheduler>& s = loop_.scheduler_;
    if (!s || s->workers() != in_.plan.workers) {
      s.reset();
      s = std::make_unique<UnitScheduler>(in_.plan.workers);
    }
    device_.prepareLists(units(), in_.plan.ringSlots, unitRegions(), in_.maxSegmentsPerRegion,
                         std::size_t(result_.regions));
    loop_.kept_.units.assign(std::size_t(units()), KeptUnit{});
    slots_.assign(std::size_t(in_.plan.ringSlots), SlotFill{});
    room_ = device_.sharedSegmentRoom();
    s->run(
        units(), in_.plan.ringSlots, [this](int w, int u, int slot) { buildUnit(w, u, slot); },
        [this](int slot) { device_.waitSlotFree(slot); },
        [this](int u, int slot) { consumeUnit(u, slot); });
    for (int u : deferred_)
      launch(u, true);
  }

  // A worker: stage 1 of unit u into the slot, checked, with its longest tile measured.
  void buildUnit(int worker, int u, int slot) {
    const UnitSlot view = device_.slot(slot);
    UnitRecord& rec = result_.units[std::size_t(u)];
    const auto t0 = Clock::now();
    const UnitFill fill = build_(worker, rec.range, view);
    const auto t1 = Clock::now();
    const int rpt = in_.regionsPerTile;
    const std::size_t regions = std::size_t(rec.range.tiles()) * std::size_t(rpt);
    if (fill.segments > view.segmentCapacity || view.regionBegin[0] != 0 ||
        view.regionBegin[regions] != fill.segments) {
      throw Error(ErrorKind::Runtime, "streaming: stage 1 of unit " + std::to_string(u) +
                                          " wrote an inconsistent list (" +
                                          std::to_string(fill.segments) + " segments)");
    }
    uint32_t maxTile = 0;
    int over = 0;
    for (int t = 0; t < rec.range.tiles(); ++t) {
      const uint32_t n =
          view.regionBegin[std::size_t(t + 1) * rpt] - view.regionBegin[std::size_t(t) * rpt];
      maxTile = std::max(maxTile, n);
      over += n > uint32_t(room_) ? 1 : 0;
    }
    slots_[std::size_t(slot)] = SlotFill{fill.segments, maxTile};
    rec.worker = worker;
    rec.segments = fill.segments;
    rec.rays = fill.rays;
    rec.buildStartMs = msBetween(zero_, t0);
    rec.buildEndMs = msBetween(zero_, t1);
    extra_[std::size_t(u)] = UnitExtra{fill.insideLength, fill.listedLength, over};
  }

  // The calling thread: a filled unit's upload, then its launch (serial: after every upload).
  void consumeUnit(int u, int slot) {
    const SlotFill& fill = slots_[std::size_t(slot)];
    loop_.kept_.units[std::size_t(u)] = KeptUnit{fill.segments, fill.maxTile};
    if (fill.segments == 0) {
      empty_.push_back(u);
      return;
    }
    const UnitRange range = result_.units[std::size_t(u)].range;
    device_.uploadUnit(u, slot, std::size_t(range.tiles()) * std::size_t(in_.regionsPerTile),
                       fill.segments);
    if (in_.serial) {
      deferred_.push_back(u);
    } else {
      launch(u, true);
    }
  }

  // Queues are taken in turn, one launch after the other.
  void launch(int u, bool afterUpload) {
    UnitRecord& rec = result_.units[std::size_t(u)];
    const uint32_t maxTile = loop_.kept_.units[std::size_t(u)].maxTile;
    device_.launchUnit(u, rec.range, launched_ % in_.plan.streams, afterUpload, maxTile);
    rec.launched = true;
    ++launched_;
  }

  // Units with nothing to render get the background (no render launch). When no unit launched
  // at all, the device does nothing and the image is written on the host.
  void finishFrame() {
    const bool anyLaunch = launched_ > 0;
    if (anyLaunch) {
      for (int u : empty_)
        device_.fillUnit(result_.units[std::size_t(u)].range);
    }
    const FrameEnd end = device_.endFrame(in_.plan.streams, anyLaunch, in_.rgba);
    result_.samples = end.samples;
    result_.downloadMs = end.downloadMs;
  }

  void keepLists() {
    Kept& k = loop_.kept_;
    k.valid = true;
    k.unitTiles = in_.plan.unitTiles;
    k.tiles = in_.tileCount;
    k.regionsPerTile = in_.regionsPerTile;
  }

  // Timeline and statistics.
  void summarize() {
    std::vector<Interval> s1, s2;
    const bool built = !result_.reused;
    for (int u = 0; u < units(); ++u) {
      UnitRecord& rec = result_.units[std::size_t(u)];
      const UnitExtra& x = extra_[std::size_t(u)];
      result_.insideLength += x.insideLength;
      result_.listedLength += x.listedLength;
      result_.tilesFromGlobal += x.tilesOverRoom;
      result_.segments += rec.segments;
      result_.rays += rec.rays;
      if (built) {
        result_.stage1CpuMs += rec.buildEndMs - rec.buildStartMs;
        s1.emplace_back(rec.buildStartMs, rec.buildEndMs);
      }
      if (!rec.launched) continue;
      const UnitTimes t = device_.unitTimes(u, built);
      if (built) {
        rec.copyStartMs = t.copyStartMs;
        rec.copyEndMs = t.copyEndMs;
        result_.copyMs += rec.copyEndMs - rec.copyStartMs;
      }
      rec.kernelStartMs = t.kernelStartMs;
      rec.kernelEndMs = t.kernelEndMs;
      s2.emplace_back(rec.kernelStartMs, rec.kernelEndMs);
    }
    if (!built) result_.tilesFromGlobal = -1;  // not recounted
    summarizeStages(s1, s2);
  }

  void summarizeStages(const std::vector<Interval>& s1, const std::vector<Interval>& s2) {
    const OverlapSummary o = summarizeOverlap(s1, s2, 0.0);
    if (!s1.empty()) {
      double lo = s1.front().first, hi = s1.front().second;
      for (const Interval& i : s1) {
        lo = std::min(lo, i.first);
        hi = std::max(hi, i.second);
      }
      result_.stage1WallMs = hi - lo;
    }
    result_.stage2Ms = o.stage2Ms;
    result_.gpuWaitMs = o.gpuWaitMs;
    result_.overlapFraction = o.overlapFraction;
    result_.unitsLaunched = launched_;
    result_.frameMs = msBetween(hostStart_, Clock::now());
  }

  FrameLoop& loop_;
  StreamDevice& device_;
  const FrameLoopInput& in_;
  const UnitBuildFn& build_;
  const Clock::time_point hostStart_;
  Clock::time_point zero_;
  StreamFrameResult result_;
  std::vector<UnitExtra> extra_;
  std::vector<SlotFill> slots_;
  std::vector<int> empty_, deferred_;
  int room_ = 0;
  int launched_ = 0;
};

FrameLoop::FrameLoop() = default;
FrameLoop::~FrameLoop() = default;

StreamFrameResult FrameLoop::run(StreamDevice& device, const FrameLoopInput& input,
                                 const UnitBuildFn& build) {
  return Run(*this, device, input, build).run();
}

}  // namespace volcast::stream
