// The public streaming options and statistics (include/volcast/streaming.h): bounds are
// refused with the field named, names parse both ways, and the timeline writers produce one
// record per unit with the numbers given.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "volcast/error.h"
#include "volcast/render_options.h"
#include "volcast/streaming.h"

namespace volcast {
namespace {

TEST(StreamOptions, OutOfRangeValuesNameTheField) {
  RenderOptions o;
  EXPECT_NO_THROW(o.validate());
  auto expectRefused = [](RenderOptions bad, const std::string& field) {
    try {
      bad.validate();
      FAIL() << "expected a usage error for " << field;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Usage);
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  RenderOptions b = o;
  b.streaming.unitTiles = -1;
  expectRefused(b, "unit tiles");
  b = o;
  b.streaming.unitTiles = StreamingOptions::kMaxUnitTiles + 1;
  expectRefused(b, "unit tiles");
  b = o;
  b.streaming.workers = -3;
  expectRefused(b, "workers");
  b = o;
  b.streaming.streams = 17;
  expectRefused(b, "streams");
  b = o;
  b.streaming.ringSlots = 5000;
  expectRefused(b, "ring slots");
}

TEST(StreamOptions, NamesRoundTrip) {
  for (EssPlacement p : {EssPlacement::Auto, EssPlacement::Cpu, EssPlacement::Gpu}) {
    EXPECT_EQ(parseEssPlacement(toString(p)), p);
  }
  for (StreamSchedule s : {StreamSchedule::Pipelined, StreamSchedule::Serial}) {
    EXPECT_EQ(parseStreamSchedule(toString(s)), s);
  }
  EXPECT_FALSE(parseEssPlacement("tpu"));
  EXPECT_FALSE(parseStreamSchedule("parallel"));
}

TEST(StreamOptions, TimelineWritersHaveOneRecordPerUnit) {
  StreamingStats s;
  s.essOn = "cpu";
  s.schedule = "pipelined";
  s.units = 3;
  s.stage2Ms = 1.25;
  s.overlapFraction = 0.875;
  for (int u = 0; u < 3; ++u) {
    UnitTiming t;
    t.unit = u;
    t.tileBegin = 10 * u;
    t.tileEnd = 10 * u + 10;
    t.worker = u % 2;
    t.segments = 100 + u;
    t.launched = u != 1;
    t.buildStartMs = 0.5 * u;
    t.buildEndMs = 0.5 * u + 0.25;
    t.kernelStartMs = 1.0 + u;
    t.kernelEndMs = 1.5 + u;
    s.timeline.push_back(t);
  }
  const std::string csv = s.timelineCsv();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);  // header + 3
  EXPECT_NE(csv.find("\n1,10,20,1,101,0,0.5000,0.7500,"), std::string::npos) << csv;
  const std::string json = s.timelineJson();
  EXPECT_NE(json.find("\"overlapFraction\": 0.8750"), std::string::npos) << json;
  EXPECT_NE(json.find("\"stage2Ms\": 1.2500"), std::string::npos) << json;
  size_t records = 0;
  for (size_t p = json.find("{\"unit\": "); p != std::string::npos;
       p = json.find("{\"unit\": ", p + 1))
    ++records;
  EXPECT_EQ(records, 3u);
  EXPECT_NE(json.find("\"kernelEndMs\": 3.5000"), std::string::npos) << json;
}

}  // namespace
}  // namespace volcast
