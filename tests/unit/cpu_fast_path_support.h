// What the fast-path tests share: one scene, rendered by either CPU path, and the two checks
// (within 1/255 per channel of the reference; identical).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "volcast/renderer.h"

namespace volcast::testing {

struct FastPathCase {
  std::shared_ptr<Volume> volume;
  Camera camera;
  TransferFunction tf;
  RenderOptions options;
};

inline constexpr double kFastPathTolerance = 1.0 / 255.0;

inline Image renderCase(const FastPathCase& c, CpuPath path, EssMode ess, int threads,
                        RenderStats* stats) {
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(c.volume);
  RenderOptions o = c.options;
  o.cpuPath = path;
  o.ess = ess;
  o.threads = threads;
  return r->render(c.camera, c.tf, o, stats);
}

// The largest channel difference and where it is.
struct WorstChannel {
  double diff = 0;
  int x = 0, y = 0, channel = 0;
  float a = 0, b = 0;
  long differing = 0;  // channel values that differ at all
};

inline WorstChannel worstChannel(const Image& a, const Image& b) {
  WorstChannel w;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      for (int ch = 0; ch < 4; ++ch) {
        const float p = a.at(x, y)[ch], q = b.at(x, y)[ch];
        const double d = std::fabs(double(p) - double(q));
        if (p != q) ++w.differing;
        if (d > w.diff || std::isnan(d)) w = {std::isnan(d) ? 1e9 : d, x, y, ch, p, q, w.differing};
      }
    }
  }
  return w;
}

// Fast vs reference with the same skipping mode; returns the largest difference.
inline double expectFastMatchesReference(const FastPathCase& c, EssMode ess) {
  RenderStats fs;
  const Image fast = renderCase(c, CpuPath::Fast, ess, 0, &fs);
  const Image ref = renderCase(c, CpuPath::Reference, ess, 0, nullptr);
  EXPECT_EQ(fs.cpuPath.rfind("fast", 0), 0u) << "the fast path did not run: " << fs.cpuPath;
  EXPECT_EQ(fast.width(), ref.width());
  const WorstChannel w = worstChannel(fast, ref);
  EXPECT_LE(w.diff, kFastPathTolerance)
      << "fast vs reference: channel " << w.channel << " of pixel (" << w.x << ", " << w.y
      << "): " << w.a << " vs " << w.b << " (" << w.differing << " channel values differ)";
  return w.diff;
}

inline std::string formatDiff(double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", d);
  return buf;
}

inline void expectIdentical(const Image& a, const Image& b) {
  const WorstChannel w = worstChannel(a, b);
  EXPECT_EQ(w.differing, 0) << "channel " << w.channel << " of pixel (" << w.x << ", " << w.y
                            << "): " << w.a << " vs " << w.b;
}

// A u8 volume's voxels as another type over that type's range (u16 x 257, i16 x 257 - 32768,
// f32 / 255), so that sparse test scenes exist for every type.
inline Volume convertVoxels(const Volume& u8, VoxelType type) {
  if (type == VoxelType::U8) {
    Volume v = Volume::allocate(u8.dims(), type, u8.source);
    std::copy_n(u8.as<uint8_t>(), u8.voxelCount(), v.mutableAs<uint8_t>());
    return v;
  }
  Volume v = Volume::allocate(u8.dims(), type, u8.source);
  for (uint64_t i = 0; i < u8.voxelCount(); ++i) {
    const int s = u8.as<uint8_t>()[i];
    if (type == VoxelType::U16) v.mutableAs<uint16_t>()[i] = uint16_t(s * 257);
    if (type == VoxelType::I16) v.mutableAs<int16_t>()[i] = int16_t(s * 257 - 32768);
    if (type == VoxelType::F32) v.mutableAs<float>()[i] = float(s) / 255.0f;
  }
  return v;
}

}  // namespace volcast::testing
