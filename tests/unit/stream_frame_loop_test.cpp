// The streaming pipeline's frame loop (src/stream/frame_loop.h, free of CUDA) against a device
// in host memory that reads an uploaded slot only later (when a worker waits for the slot, or
// the unit's launch needs it), like a cudaMemcpyAsync: the lists the device launches must equal
// a whole-frame build bit for bit, pipelined and serial, for several unit sizes; every unit is
// uploaded before it is launched, the serial schedule launches after every upload, a reused
// frame launches the kept lists without stage 1, empty units get the background, and a plan
// that does not fit or an inconsistent list is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <numeric>
#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "api/unit_list_builders.h"
#include "model/frame_setup.h"
#include "stream/frame_loop.h"
#include "stream_test_scene.h"
#include "test_seed.h"
#include "volcast/error.h"
#include "volcast_testing/procedural.h"

namespace volcast::stream {
namespace {

using Lists = std::vector<std::vector<core::RaySegment>>;  // per region

// A device in host memory that records what the loop asked of it.
class HostDevice final : public StreamDevice {
 public:
  explicit HostDevice(int room = 1 << 20) : room_(room) {}

  void beginFrame(int units, int queues) override {
    std::lock_guard<std::mutex> l(m_);
    ++frames;
    queuesAsked = queues;
    launched.clear();
    filled.clear();
    uploadsThisFrame = 0;
    firstLaunchAfterUploads = -1;
    if (int(stored_.size()) != units) stored_.resize(size_t(units));
  }
  int sharedSegmentRoom() const override { return room_; }
  void prepareLists(int units, int slots, size_t unitRegions, int cap, size_t) override {
    std::lock_guard<std::mutex> l(m_);
    slots_.assign(size_t(slots), HostSlot{});
    for (HostSlot& s : slots_) {
      s.begin.assign(unitRegions + 1, 0);
      s.segments.assign(unitRegions * size_t(cap), core::RaySegment{});
    }
    unitRegions_ = unitRegions;
    cap_ = cap;
    stored_.assign(size_t(units), Lists{});
  }
  UnitSlot slot(int s) override {
    std::lock_guard<std::mutex> l(m_);
    HostSlot& h = slots_[size_t(s)];
    return UnitSlot{h.begin.data(), h.segments.data(), unitRegions_ + 1,
                    unitRegions_ * size_t(cap_)};
  }
  void waitSlotFree(int s) override {
    std::lock_guard<std::mutex> l(m_);
    readPending([&](const Pending& p) { return p.slot == s; });
  }
  void uploadUnit(int unit, int s, size_t regions, uint64_t segments) override {
    std::lock_guard<std::mutex> l(m_);
    pending_.push_back(Pending{unit, s, regions, segments});
    ++uploadsThisFrame;
    ++uploads;
  }
  void launchUnit(int unit, UnitRange, int queue, bool afterUpload, uint32_t) override {
    std::lock_guard<std::mutex> l(m_);
    if (afterUpload) readPending([&](const Pending& p) { return p.unit == unit; });
    EXPECT_FALSE(stored_[size_t(unit)].empty()) << "unit " << unit << " launched without lists";
    EXPECT_LT(queue, queuesAsked);
    if (launched.empty()) firstLaunchAfterUploads = uploadsThisFrame;
    launched.push_back(unit);
  }
  void fillUnit(UnitRange range) override { filled.push_back(range.tileBegin); }
  FrameEnd endFrame(int, bool anyLaunch, float*) override {
    std::lock_guard<std::mutex> l(m_);
    readPending([](const Pending&) { return true; });
    lastAnyLaunch = anyLaunch;
    return FrameEnd{uint64_t(launched.size()), 0.0};
  }
  UnitTimes unitTimes(int unit, bool uploaded) override {
    UnitTimes t;
    if (uploaded) {
      t.copyStartMs = unit;
      t.copyEndMs = unit + 0.5;
    }
    t.kernelStartMs = unit + 1.0;
    t.kernelEndMs = unit + 2.0;
    return t;
  }

  // The device's lists of every unit, concatenated per region (a unit with no segments is not
  // uploaded: its regions' lists are empty).
  Lists gathered(const StreamFrameResult& r, int regionsPerTile) const {
    Lists all;
    for (const UnitRecord& u : r.units) {
      const Lists& l = stored_[size_t(u.unit)];
      if (u.segments == 0) {
        all.resize(all.size() + size_t(u.range.tiles() * regionsPerTile));
      } else {
        all.insert(all.end(), l.begin(), l.end());
      }
    }
    return all;
  }

  int frames = 0, queuesAsked = 0, uploads = 0, uploadsThisFrame = 0;
  int firstLaunchAfterUploads = -1;  // uploads queued before the frame's first launch
  bool lastAnyLaunch = false;
  std::vector<int> launched, filled;

 private:
  struct HostSlot {
    std::vector<uint32_t> begin;
    std::vector<core::RaySegment> segments;
  };
  struct Pending {
    int unit, slot;
    size_t regions;
    uint64_t segments;
  };
  // The device reads the uploads that match (the slot's contents at this moment).
  template <class Match>
  void readPending(Match match) {
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (!match(*it)) {
        ++it;
        continue;
      }
      const HostSlot& h = slots_[size_t(it->slot)];
      EXPECT_EQ(h.begin[it->regions], it->segments);
      Lists lists;
      for (size_t r = 0; r < it->regions; ++r)
        lists.emplace_back(h.segments.begin() + h.begin[r], h.segments.begin() + h.begin[r + 1]);
      stored_[size_t(it->unit)] = std::move(lists);
      it = pending_.erase(it);
    }
  }

  std::mutex m_;
  int room_;
  std::vector<HostSlot> slots_;
  std::vector<Pending> pending_;
  std::vector<Lists> stored_;
  size_t unitRegions_ = 0;
  int cap_ = 1;
};

using Scene = StreamScene;

Lists wholeFrame(const Scene& s, const accel::WorklistBuildOptions& wo) {
  accel::Worklist whole;
  accel::WorklistBuilder(s.tree).build(s.frame, s.ranges, 0, s.tiles(), wo, whole);
  Lists out;
  for (int r = 0; r < whole.regionCount(); ++r) {
    out.emplace_back(whole.segments.begin() + whole.regionBegin[size_t(r)],
                     whole.segments.begin() + whole.regionBegin[size_t(r) + 1]);
  }
  return out;
}

bool sameLists(const Lists& a, const Lists& b) {
  if (a.size() != b.size()) return false;
  for (size_t r = 0; r < a.size(); ++r) {
    if (a[r].size() != b[r].size()) return false;
    if (!a[r].empty() &&
        std::memcmp(a[r].data(), b[r].data(), a[r].size() * sizeof(core::RaySegment)) != 0) {
      return false;
    }
  }
  return true;
}

FrameLoopInput inputFor(const Scene& s, int unitTiles, int workers, int slots, bool serial) {
  FrameLoopInput in;
  PlanInput p;
  p.tileCount = s.tiles();
  p.requestedUnitTiles = unitTiles;
  p.requestedWorkers = workers;
  p.requestedRingSlots = slots;
  in.plan = planPipeline(p);
  in.tileCount = s.tiles();
  in.regionsPerTile = s.regionsPerTile();
  in.maxSegmentsPerRegion = core::kMaxSegmentsPerRegion;
  in.serial = serial;
  return in;
}

accel::WorklistBuildOptions unitOptions(EssMode mode) {
  accel::WorklistBuildOptions wo;
  wo.mode = mode;
  wo.threads = 1;
  return wo;
}

TEST(StreamFrameLoop, TheDeviceLaunchesTheWholeFramesListsPipelinedAndSerial) {
  const Scene s(203, 77, volcast::testing::testSeed());
  for (const EssMode mode : {EssMode::Conservative, EssMode::Corners}) {
    const accel::WorklistBuildOptions wo = unitOptions(mode);
    const Lists whole = wholeFrame(s, wo);
    for (const int unitTiles : {1, 3, 17, s.tiles()}) {
      for (const bool serial : {false, true}) {
        SCOPED_TRACE(::testing::Message()
                     << "unit tiles " << unitTiles << (serial ? " serial" : ""));
        HostDevice device;
        FrameLoop loop;
        UnitListBuilders builders;
        const FrameLoopInput in = inputFor(s, unitTiles, 3, 2, serial);
        builders.ensure(in.plan.workers, s.tree);
        const StreamFrameResult r = loop.run(device, in, builders.forFrame(s.frame, s.ranges, wo));
        EXPECT_TRUE(sameLists(device.gathered(r, s.regionsPerTile()), whole));
        EXPECT_FALSE(r.reused);
        EXPECT_EQ(r.units.size(), size_t(in.plan.units));
        EXPECT_EQ(r.unitsLaunched, int(device.launched.size()));
        EXPECT_EQ(int(device.launched.size() + device.filled.size()), in.plan.units);
        uint64_t segments = 0;
        for (const auto& l : whole)
          segments += l.size();
        EXPECT_EQ(r.segments, segments);
        if (serial) {
          EXPECT_EQ(device.firstLaunchAfterUploads, device.uploadsThisFrame)
              << "serial: uploads first";
        }
        for (const UnitRecord& u : r.units) {
          EXPECT_GE(u.worker, 0);
          EXPECT_LE(u.buildStartMs, u.buildEndMs);
        }
      }
    }
  }
}

TEST(StreamFrameLoop, AReusedFrameLaunchesTheKeptListsWithoutStageOne) {
  const Scene s(96, 40, volcast::testing::testSeed());
  const accel::WorklistBuildOptions wo = unitOptions(EssMode::Conservative);
  HostDevice device;
  FrameLoop loop;
  UnitListBuilders builders;
  FrameLoopInput in = inputFor(s, 4, 2, 3, false);
  builders.ensure(in.plan.workers, s.tree);
  const StreamFrameResult first = loop.run(device, in, builders.forFrame(s.frame, s.ranges, wo));
  const std::vector<int> firstLaunched = device.launched;
  const int uploads = device.uploads;
  in.reuse = true;
  int builds = 0;
  const UnitBuildFn counting = [&](int, UnitRange, const UnitSlot&) {
    ++builds;
    return UnitFill{};
  };
  const StreamFrameResult second = loop.run(device, in, counting);
  EXPECT_TRUE(second.reused);
  EXPECT_EQ(builds, 0);
  EXPECT_EQ(device.uploads, uploads) << "no copies";
  std::vector<int> a = firstLaunched, b = device.launched;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
  EXPECT_EQ(second.segments, first.segments);
  EXPECT_EQ(second.stage1WallMs, 0.0);
  EXPECT_EQ(second.copyMs, 0.0);
  EXPECT_EQ(second.tilesFromGlobal, -1);

  // A new volume, or another plan: built again.
  loop.invalidate();
  const StreamFrameResult third = loop.run(device, in, builders.forFrame(s.frame, s.ranges, wo));
  EXPECT_FALSE(third.reused);
  EXPECT_GT(device.uploads, uploads);
}

// A unit of n tiles whose regions get one segment each where `visible` says so.
UnitFill fillRegions(const UnitSlot& slot, int regions, bool visible) {
  slot.regionBegin[0] = 0;
  for (int r = 0; r < regions; ++r) {
    if (visible) slot.segments[r] = core::RaySegment{float(r), float(r) + 1.0f};
    slot.regionBegin[r + 1] = visible ? uint32_t(r + 1) : 0u;
  }
  UnitFill f;
  f.segments = visible ? uint64_t(regions) : 0;
  return f;
}

TEST(StreamFrameLoop, EmptyUnitsGetTheBackgroundAndNothingLaunchesWhenAllAreEmpty) {
  const Scene s(64, 32, 1);
  const int rpt = s.regionsPerTile();
  HostDevice device;
  FrameLoop loop;
  const FrameLoopInput in = inputFor(s, 2, 2, 2, false);
  const UnitBuildFn oddUnits = [&](int, UnitRange r, const UnitSlot& slot) {
    return fillRegions(slot, r.tiles() * rpt, (r.tileBegin / 2) % 2 == 1);
  };
  const StreamFrameResult r = loop.run(device, in, oddUnits);
  EXPECT_EQ(r.unitsLaunched, in.plan.units / 2);
  EXPECT_EQ(int(device.filled.size()), in.plan.units - in.plan.units / 2);
  EXPECT_TRUE(device.lastAnyLaunch);

  const UnitBuildFn none = [&](int, UnitRange range, const UnitSlot& slot) {
    return fillRegions(slot, range.tiles() * rpt, false);
  };
  const StreamFrameResult e = loop.run(device, in, none);
  EXPECT_EQ(e.unitsLaunched, 0);
  EXPECT_TRUE(device.filled.empty()) << "no launch at all: the host writes the background";
  EXPECT_FALSE(device.lastAnyLaunch);
}

TEST(StreamFrameLoop, TilesOverTheSharedRoomAreCounted) {
  const Scene s(64, 32, 1);
  const int rpt = s.regionsPerTile();
  HostDevice device(rpt - 1);  // a full tile has rpt segments: one over
  FrameLoop loop;
  const FrameLoopInput in = inputFor(s, 3, 1, 2, false);
  const UnitBuildFn full = [&](int, UnitRange r, const UnitSlot& slot) {
    return fillRegions(slot, r.tiles() * rpt, true);
  };
  const StreamFrameResult r = loop.run(device, in, full);
  EXPECT_EQ(r.tilesFromGlobal, s.tiles());
}

TEST(StreamFrameLoop, RefusesAPlanThatDoesNotFitAndAnInconsistentList) {
  const Scene s(64, 32, 1);
  HostDevice device;
  FrameLoop loop;
  FrameLoopInput in = inputFor(s, 2, 1, 2, false);
  in.plan.units += 1;
  const UnitBuildFn none = [](int, UnitRange, const UnitSlot&) { return UnitFill{}; };
  EXPECT_THROW(loop.run(device, in, none), Error);
  in = inputFor(s, 2, 1, 2, false);
  in.maxSegmentsPerRegion = 0;
  EXPECT_THROW(loop.run(device, in, none), Error);
  in = inputFor(s, 2, 1, 2, false);
  const UnitBuildFn liar = [&](int, UnitRange r, const UnitSlot& slot) {
    UnitFill f = fillRegions(slot, r.tiles() * s.regionsPerTile(), true);
    f.segments += 1;
    return f;
  };
  try {
    loop.run(device, in, liar);
    ADD_FAILURE() << "an inconsistent list was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Runtime);
  }
}

}  // namespace
}  // namespace volcast::stream
