#include "volcast/streaming.h"

#include <cstdio>
#include <string>

#include "model/enum_names.h"
#include "volcast/error.h"

namespace volcast {

namespace {

constexpr EnumName<EssPlacement> kEssPlacements[] = {
    {EssPlacement::Auto, "auto"}, {EssPlacement::Cpu, "cpu"}, {EssPlacement::Gpu, "gpu"}};
constexpr EnumName<StreamSchedule> kSchedules[] = {{StreamSchedule::Pipelined, "pipelined"},
                                                   {StreamSchedule::Serial, "serial"}};

[[noreturn]] void bad(const std::string& field, const std::string& expected, long long found) {
  throw Error(ErrorKind::Usage, "streaming options: " + field + ": expected " + expected +
                                    ", found " + std::to_string(found));
}

// Fixed-format numbers: JSON has no NaN or infinity, and none of these can be either.
std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

}  // namespace

void StreamingOptions::validate() const {
  if (unitTiles < 0 || unitTiles > kMaxUnitTiles)
    bad("unit tiles", "0 (auto) .. 1048576", unitTiles);
  if (workers < 0 || workers > 1024) bad("workers", "0 (auto) .. 1024", workers);
  if (ringSlots < 0 || ringSlots > 1024) bad("ring slots", "0 (auto) .. 1024", ringSlots);
  if (streams < 0 || streams > 16) bad("streams", "0 (auto) .. 16", streams);
}

std::string_view toString(EssPlacement p) noexcept {
  return nameOf(kEssPlacements, p);
}

std::optional<EssPlacement> parseEssPlacement(std::string_view s) noexcept {
  return valueNamed(kEssPlacements, s);
}

std::string_view toString(StreamSchedule s) noexcept {
  return nameOf(kSchedules, s);
}

std::optional<StreamSchedule> parseStreamSchedule(std::string_view s) noexcept {
  return valueNamed(kSchedules, s);
}

std::string StreamingStats::timelineJson() const {
  std::string j = "{\"frame\": {";
  j += "\"essOn\": " + quoted(essOn) + ", \"schedule\": " + quoted(schedule);
  j += ", \"reused\": " + std::string(reused ? "true" : "false");
  j += ", \"units\": " + std::to_string(units) +
       ", \"unitsLaunched\": " + std::to_string(unitsLaunched) +
       ", \"unitTiles\": " + std::to_string(unitTiles) +
       ", \"workers\": " + std::to_string(workers) +
       ", \"ringSlots\": " + std::to_string(ringSlots) +
       ", \"streams\": " + std::to_string(streams) +
       ", \"regionSize\": " + std::to_string(regionSize);
  j += ", \"stage1WallMs\": " + num(stage1WallMs) + ", \"stage1CpuMs\": " + num(stage1CpuMs) +
       ", \"stage2Ms\": " + num(stage2Ms) + ", \"copyMs\": " + num(copyMs) +
       ", \"downloadMs\": " + num(downloadMs) + ", \"gpuWaitMs\": " + num(gpuWaitMs) +
       ", \"overlapFraction\": " + num(overlapFraction) + ", \"frameMs\": " + num(frameMs);
  j += ", \"stage1Rays\": " + std::to_string(stage1Rays) +
       ", \"regions\": " + std::to_string(regions) + ", \"segments\": " + std::to_string(segments);
  j += "}, \"units\": [";
  for (size_t i = 0; i < timeline.size(); ++i) {
    const UnitTiming& u = timeline[i];
    j += i ? ",\n  " : "\n  ";
    j += "{\"unit\": " + std::to_string(u.unit) +
         ", \"tileBegin\": " + std::to_string(u.tileBegin) +
         ", \"tileEnd\": " + std::to_string(u.tileEnd) +
         ", \"worker\": " + std::to_string(u.worker) +
         ", \"segments\": " + std::to_string(u.segments) +
         ", \"launched\": " + (u.launched ? "true" : "false") +
         ", \"buildStartMs\": " + num(u.buildStartMs) + ", \"buildEndMs\": " + num(u.buildEndMs) +
         ", \"copyStartMs\": " + num(u.copyStartMs) + ", \"copyEndMs\": " + num(u.copyEndMs) +
         ", \"kernelStartMs\": " + num(u.kernelStartMs) +
         ", \"kernelEndMs\": " + num(u.kernelEndMs) + "}";
  }
  j += "]}\n";
  return j;
}

std::string StreamingStats::timelineCsv() const {
  std::string c =
      "unit,tile_begin,tile_end,worker,segments,launched,build_start_ms,build_end_ms,"
      "copy_start_ms,copy_end_ms,kernel_start_ms,kernel_end_ms\n";
  for (const UnitTiming& u : timeline) {
    c += std::to_string(u.unit) + "," + std::to_string(u.tileBegin) + "," +
         std::to_string(u.tileEnd) + "," + std::to_string(u.worker) + "," +
         std::to_string(u.segments) + "," + (u.launched ? "1" : "0") + "," + num(u.buildStartMs) +
         "," + num(u.buildEndMs) + "," + num(u.copyStartMs) + "," + num(u.copyEndMs) + "," +
         num(u.kernelStartMs) + "," + num(u.kernelEndMs) + "\n";
  }
  return c;
}

}  // namespace volcast
