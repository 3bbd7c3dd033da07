// The streaming model of the GPU backend (the seed's section 6.4): stage 1 (work lists) and
// stage 2 (rendering) overlap in units of N tiles. Options that steer it and the per-frame
// statistics it reports. Used when RenderOptions::ess is not none; the CPU backend ignores them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace volcast {

// Where stage 1 runs: CPU worker threads (the seed's design) or a GPU kernel over the same
// octree; Auto picks by measured rates (docs/performance.md says why).
enum class EssPlacement { Auto, Cpu, Gpu };
// Pipelined: units of N tiles, stage 1 of unit i+1 while the GPU renders unit i.
// Serial: the whole frame's stage 1, then the whole frame's stage 2 (the baseline it beats).
enum class StreamSchedule { Pipelined, Serial };

struct StreamingOptions {
  EssPlacement essOn = EssPlacement::Auto;
  StreamSchedule schedule = StreamSchedule::Pipelined;
  int unitTiles = 0;  // tiles per unit; 0 = automatic (at least 2 per SM, the seed's rule)
  int workers = 0;    // stage-1 threads; 0 = RenderOptions::threads, or all hardware threads
  int ringSlots = 0;  // pinned host buffers; 0 = workers + 2 * streams
  int streams = 0;    // concurrent compute streams for unit kernels; 0 = automatic (2)
  bool reuseWorklists = true;   // keep the lists when neither camera nor TF changed
  bool autoRegionSize = false;  // conservative mode: raise k when CPU stage 1 cannot keep up

  static constexpr int kMaxUnitTiles = 1 << 20;
  // Throws Error(Usage) naming the field when a value is out of range.
  void validate() const;
};

std::string_view toString(EssPlacement p) noexcept;
std::string_view toString(StreamSchedule s) noexcept;
std::optional<EssPlacement> parseEssPlacement(std::string_view s) noexcept;
std::optional<StreamSchedule> parseStreamSchedule(std::string_view s) noexcept;

// One unit of one frame. Times are milliseconds since the frame started, host (stage 1) and GPU
// (copy, kernel) clocks aligned at the frame's start event (to within a few microseconds).
// A unit whose lists are all empty is not launched (its tiles get the background).
struct UnitTiming {
  int unit = 0;
  int tileBegin = 0, tileEnd = 0;
  int worker = -1;  // stage-1 thread; -1 for GPU stage 1 or reused lists
  uint64_t segments = 0;
  bool launched = false;
  double buildStartMs = 0, buildEndMs = 0;
  double copyStartMs = 0, copyEndMs = 0;
  double kernelStartMs = 0, kernelEndMs = 0;
};

struct StreamingStats {
  std::string essOn;     // "cpu" or "gpu"; empty when no skipping ran
  std::string schedule;  // "pipelined", "serial", or "single-shot" (no skipping)
  bool reused = false;   // the work lists of the previous frame were reused
  int units = 0, unitsLaunched = 0, unitTiles = 0;
  int workers = 0, ringSlots = 0, streams = 0;
  int regionSize = 0;          // k the lists were built with
  double stage1WallMs = 0;     // first stage-1 start to last stage-1 end (GPU: kernel time)
  double stage1CpuMs = 0;      // summed over workers (GPU stage 1: its kernels' time)
  double stage2Ms = 0;         // GPU busy rendering: union of the unit kernels' intervals
  double copyMs = 0;           // host-to-device copies of the lists (summed)
  double downloadMs = 0;       // the image, once per frame
  double gpuWaitMs = 0;        // frame start to last kernel end, minus stage2Ms: GPU starved
  double overlapFraction = 0;  // |stage 1 ∩ stage 2| / min(|stage 1|, |stage 2|), 0..1
  double frameMs = 0;          // host wall time of the frame
  uint64_t stage1Rays = 0;     // octree traversals
  uint64_t regions = 0, segments = 0;
  std::vector<UnitTiming> timeline;

  std::string timelineJson() const;  // {"frame": {...stats...}, "units": [...]}
  std::string timelineCsv() const;   // one line per unit, with a header line
};

}  // namespace volcast
