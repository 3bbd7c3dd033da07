// What `volcast bench` measures per configuration (the median of timed frames after warm-up)
// and the small JSON writer its report uses.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "volcast/camera.h"
#include "volcast/renderer.h"

namespace volcast::cli {

struct BenchCase {
  std::string dataset;
  std::string variant;  // e.g. "none", "conservative/cpu-pipelined"
  std::shared_ptr<Volume> volume;
  TransferFunction tf;
  Camera camera;
  RenderOptions options;
  bool progress = false;  // a bar over the case's frames on a terminal (bench without --quiet)
};

struct BenchResult {
  std::string dataset, variant, backend, error;
  int width = 0, height = 0;
  int frames = 0;
  double frameMs = 0, frameMsP10 = 0, frameMsP90 = 0;  // host wall time of render()
  double stage1Ms = 0, stage1CpuMs = 0, stage2Ms = 0, copyMs = 0, downloadMs = 0;
  double gpuWaitMs = 0, overlap = 0, skipped = 0;
  uint64_t samples = 0, stage1Rays = 0, regions = 0, segments = 0;
  int units = 0, unitTiles = 0, workers = 0, regionSize = 0, threads = 0;
  std::string essOn, schedule;
  double fps() const { return frameMs > 0 ? 1000.0 / frameMs : 0; }
  bool ok() const { return error.empty(); }
};

// Renders warmup + frames frames; the figures are medians over the timed frames (the stage
// times of the median frame by wall time). `last` receives the last frame's image and stats.
BenchResult measureCase(Renderer& r, const BenchCase& c, int warmup, int frames,
                        Image* lastImage = nullptr, RenderStats* lastStats = nullptr);

// Largest absolute difference over all channels and linear PSNR (peak 1) of two images.
struct ImageDelta {
  double maxAbs = 0;
  double psnr = 0;
};
ImageDelta compareImages(const Image& a, const Image& b);

// A minimal JSON value writer (objects keep insertion order).
class Json {
 public:
  static Json object();
  static Json array();
  Json& add(const std::string& key, const Json& v);
  Json& add(const std::string& key, const std::string& v);
  Json& add(const std::string& key, const char* v);
  Json& add(const std::string& key, double v);
  Json& add(const std::string& key, int v);
  Json& add(const std::string& key, uint64_t v);
  Json& add(const std::string& key, bool v);
  Json& push(const Json& v);
  // Raw JSON text (already valid), e.g. a timeline.
  static Json raw(std::string text);
  std::string str() const;

 private:
  bool isArray_ = false;
  bool rawValue_ = false;
  std::vector<std::pair<std::string, std::string>> items_;  // key (objects), serialised value
};

Json toJson(const BenchResult& r);

}  // namespace volcast::cli
