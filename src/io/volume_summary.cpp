// Value statistics for `volcast info`: range, mean, spread, a histogram with percentiles, and
// how much of the volume lies at or below an emptiness threshold.
#include <cmath>
#include <cstdio>
#include <limits>

#include "volcast/io.h"

namespace volcast {

namespace {
template <class F>
void forEachValue(const Volume& v, F&& f) {
  const uint64_t n = v.voxelCount();
  switch (v.type()) {
    case VoxelType::U8:
      for (uint64_t i = 0; i < n; ++i)
        f(double(v.as<uint8_t>()[i]));
      break;
    case VoxelType::U16:
      for (uint64_t i = 0; i < n; ++i)
        f(double(v.as<uint16_t>()[i]));
      break;
    case VoxelType::I16:
      for (uint64_t i = 0; i < n; ++i)
        f(double(v.as<int16_t>()[i]));
      break;
    case VoxelType::F32:
      for (uint64_t i = 0; i < n; ++i)
        f(double(v.as<float>()[i]));
      break;
  }
}
}  // namespace

VolumeSummary summarizeVolume(const Volume& v, int bins, std::optional<double> threshold) {
  VolumeSummary s;
  if (v.empty()) return s;
  bins = std::max(1, std::min(bins, 4096));
  s.range = v.valueRange();
  s.threshold = threshold.value_or(s.range.min + 0.01 * (s.range.max - s.range.min));
  s.histogram.assign(std::size_t(bins), 0);
  const double lo = s.range.min, width = s.range.max - s.range.min;
  // Fine histogram for percentiles, folded into the requested bins afterwards.
  constexpr int kFine = 4096;
  std::vector<uint64_t> fine(kFine, 0);
  double sum = 0, sum2 = 0;
  uint64_t below = 0, finite = 0;
  forEachValue(v, [&](double x) {
    if (!std::isfinite(x)) {
      ++s.nonFinite;
      return;
    }
    ++finite;
    sum += x;
    sum2 += x * x;
    if (x <= s.threshold) ++below;
    int b = width > 0 ? int((x - lo) / width * kFine) : 0;
    b = std::min(std::max(b, 0), kFine - 1);
    ++fine[std::size_t(b)];
  });
  if (finite == 0) return s;
  s.mean = sum / double(finite);
  s.stddev = std::sqrt(std::max(0.0, sum2 / double(finite) - s.mean * s.mean));
  s.fractionBelow = double(below) / double(v.voxelCount());
  for (int b = 0; b < kFine; ++b)
    s.histogram[std::size_t(b) * std::size_t(bins) / kFine] += fine[std::size_t(b)];
  const double targets[5] = {0.01, 0.25, 0.5, 0.75, 0.99};
  uint64_t acc = 0;
  int t = 0;
  for (int b = 0; b < kFine && t < 5; ++b) {
    acc += fine[std::size_t(b)];
    while (t < 5 && double(acc) >= targets[t] * double(finite)) {
      s.percentiles[std::size_t(t)] = lo + width * (b + 0.5) / kFine;
      ++t;
    }
  }
  return s;
}

std::string orientationCode(const std::array<float, 9>& d) {
  static const char kPos[3] = {'L', 'P', 'S'}, kNeg[3] = {'R', 'A', 'I'};
  std::string code;
  for (int a = 0; a < 3; ++a) {
    int best = 0;
    for (int r = 1; r < 3; ++r)
      if (std::fabs(d[r * 3 + a]) > std::fabs(d[best * 3 + a])) best = r;
    const float v = d[best * 3 + a];
    float n2 = 0;
    for (int r = 0; r < 3; ++r)
      n2 += d[r * 3 + a] * d[r * 3 + a];
    const bool oblique =
        n2 > 0 && std::fabs(v) / std::sqrt(n2) < std::cos(1.0f * 3.14159265f / 180);
    char c = v >= 0 ? kPos[best] : kNeg[best];
    if (oblique) c = char(c - 'A' + 'a');
    code += c;
  }
  return code;
}

}  // namespace volcast
