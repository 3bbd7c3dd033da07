#include "bench_measure.h"

#include "volcast/progress.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>

namespace volcast::cli {

namespace {

std::string quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        q += "\\\"";
        break;
      case '\\':
        q += "\\\\";
        break;
      case '\n':
        q += "\\n";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(c));
          q += buf;
        } else {
          q += c;
        }
    }
  }
  return q + "\"";
}

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

BenchResult measureCase(Renderer& r, const BenchCase& c, int warmup, int frames, Image* lastImage,
                        RenderStats* lastStats) {
  BenchResult res;
  res.dataset = c.dataset;
  res.variant = c.variant;
  res.width = c.options.width;
  res.height = c.options.height;
  res.backend = r.backendName();
  try {
    struct Frame {
      double wall;
      RenderStats st;
    };
    std::vector<Frame> timed;
    Image image;
    ProgressBar bar = ProgressBar::onStderr("bench " + c.dataset + " " + c.variant,
                                            uint64_t(warmup + frames), c.progress, "frames");
    for (int i = 0; i < warmup + frames; ++i) {
      bar.update(uint64_t(i));
      RenderStats st;
      const auto t0 = std::chrono::steady_clock::now();
      image = r.render(c.camera, c.tf, c.options, &st);
      const double wall =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (i >= warmup) timed.push_back(Frame{wall, std::move(st)});
    }
    std::sort(timed.begin(), timed.end(),
              [](const Frame& a, const Frame& b) { return a.wall < b.wall; });
    const Frame& med = timed[timed.size() / 2];
    res.frames = int(timed.size());
    res.frameMs = med.wall;
    res.frameMsP10 = timed[timed.size() / 10].wall;
    res.frameMsP90 = timed[std::min(timed.size() - 1, timed.size() * 9 / 10)].wall;
    const RenderStats& s = med.st;
    const StreamingStats& p = s.streaming;
    res.stage1Ms = p.schedule.empty() ? s.stage1Ms : p.stage1WallMs;
    res.stage1CpuMs = p.stage1CpuMs;
    res.stage2Ms = s.stage2Ms;
    res.copyMs = p.copyMs;
    res.downloadMs = p.downloadMs;
    res.gpuWaitMs = p.gpuWaitMs;
    res.overlap = p.overlapFraction;
    res.skipped = s.skippedFraction;
    res.samples = s.samples;
    res.stage1Rays = p.stage1Rays;
    res.regions = p.regions;
    res.segments = p.segments;
    res.units = p.units;
    res.unitTiles = p.unitTiles;
    res.workers = p.workers;
    res.regionSize = p.regionSize;
    res.threads = s.threads;
    res.essOn = p.essOn;
    res.schedule = p.schedule;
    if (lastStats) *lastStats = timed.back().st;
    if (lastImage) *lastImage = std::move(image);
  } catch (const std::exception& e) {
    res.error = e.what();
    std::fprintf(stderr, "bench: %s / %s: %s\n", c.dataset.c_str(), c.variant.c_str(), e.what());
  }
  return res;
}

ImageDelta compareImages(const Image& a, const Image& b) {
  ImageDelta d;
  if (a.width() != b.width() || a.height() != b.height() || a.floatCount() == 0) {
    d.maxAbs = 1e30;
    return d;
  }
  double se = 0;
  for (size_t i = 0; i < a.floatCount(); ++i) {
    const double e = double(a.data()[i]) - double(b.data()[i]);
    d.maxAbs = std::max(d.maxAbs, std::fabs(e));
    se += e * e;
  }
  const double mse = se / double(a.floatCount());
  d.psnr = mse > 0 ? 10.0 * std::log10(1.0 / mse) : 999.0;
  return d;
}

Json Json::object() {
  return Json();
}

Json Json::array() {
  Json j;
  j.isArray_ = true;
  return j;
}

Json Json::raw(std::string text) {
  Json j;
  j.rawValue_ = true;
  j.items_.emplace_back("", std::move(text));
  return j;
}

Json& Json::add(const std::string& key, const Json& v) {
  items_.emplace_back(key, v.str());
  return *this;
}
Json& Json::add(const std::string& key, const std::string& v) {
  items_.emplace_back(key, quote(v));
  return *this;
}
Json& Json::add(const std::string& key, const char* v) {
  return add(key, std::string(v));
}
Json& Json::add(const std::string& key, double v) {
  items_.emplace_back(key, number(v));
  return *this;
}
Json& Json::add(const std::string& key, int v) {
  items_.emplace_back(key, std::to_string(v));
  return *this;
}
Json& Json::add(const std::string& key, uint64_t v) {
  items_.emplace_back(key, std::to_string(v));
  return *this;
}
Json& Json::add(const std::string& key, bool v) {
  items_.emplace_back(key, v ? "true" : "false");
  return *this;
}
Json& Json::push(const Json& v) {
  items_.emplace_back("", v.str());
  return *this;
}

std::string Json::str() const {
  if (rawValue_) return items_.empty() ? "null" : items_[0].second;
  std::string s = isArray_ ? "[" : "{";
  for (size_t i = 0; i < items_.size(); ++i) {
    if (i) s += ", ";
    if (!isArray_) s += quote(items_[i].first) + ": ";
    s += items_[i].second;
  }
  return s + (isArray_ ? "]" : "}");
}

Json toJson(const BenchResult& r) {
  Json j = Json::object();
  j.add("dataset", r.dataset).add("variant", r.variant).add("backend", r.backend);
  j.add("width", r.width).add("height", r.height).add("frames", r.frames);
  if (!r.ok()) return j.add("error", r.error);
  j.add("frameMs", r.frameMs).add("frameMsP10", r.frameMsP10).add("frameMsP90", r.frameMsP90);
  j.add("fps", r.fps()).add("stage1Ms", r.stage1Ms).add("stage1CpuMs", r.stage1CpuMs);
  j.add("stage2Ms", r.stage2Ms).add("copyMs", r.copyMs).add("downloadMs", r.downloadMs);
  j.add("gpuWaitMs", r.gpuWaitMs).add("overlap", r.overlap).add("skipped", r.skipped);
  j.add("samples", r.samples).add("stage1Rays", r.stage1Rays).add("regions", r.regions);
  j.add("segments", r.segments).add("units", r.units).add("unitTiles", r.unitTiles);
  j.add("workers", r.workers).add("regionSize", r.regionSize).add("threads", r.threads);
  j.add("essOn", r.essOn).add("schedule", r.schedule);
  return j;
}

}  // namespace volcast::cli
