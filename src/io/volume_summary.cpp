// Value statistics for `volcast info`: range, mean, spread, a histogram with percentiles, and
// how much of the volume lies at or below an emptiness threshold.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "volcast/io.h"
#include "volcast/voxel_visit.h"

namespace volcast {

namespace {
template <class F>
void forEachValue(const Volume& v, F&& f) {
  const uint64_t n = v.voxelCount();
  visitVoxelType(v.type(), [&](auto tag) {
    const auto* p = v.as<decltype(tag)>();
    for (uint64_t i = 0; i < n; ++i)
      f(double(p[i]));
  });
}

// The exact value of a rank among the finite voxels (nearest-rank percentiles), for several ranks
// at once: each pass bins the values of every unfinished search's interval [lo, hi] and narrows
// it to the bin holding its rank (by that bin's own min and max), so ±3.4e38 outliers cost one
// extra pass instead of every percentile landing in one bin; an interval of few voxels is
// gathered and partitioned (nth_element).
class RankSearch {
 public:
  RankSearch(uint64_t rank, double lo, double hi) : k_(rank), lo_(lo), hi_(hi) {}
  bool done() const noexcept { return done_; }
  double value() const noexcept { return value_; }
  void startPass() {
    if (lo_ == hi_) done_ = true, value_ = lo_;
    if (done_) return;
    gather_ = inRange_ > 0 && inRange_ <= kGatherMax;
    if (gather_) values_.clear();
    count_.assign(kBins, 0);
    min_.assign(kBins, std::numeric_limits<double>::infinity());
    max_.assign(kBins, -std::numeric_limits<double>::infinity());
  }
  void add(double x) {
    if (done_ || !(x >= lo_ && x <= hi_)) return;
    if (gather_) {
      values_.push_back(x);
      return;
    }
    const int b = std::min(kBins - 1, int((x - lo_) / (hi_ - lo_) * kBins));
    ++count_[std::size_t(b)];
    min_[std::size_t(b)] = std::min(min_[std::size_t(b)], x);
    max_[std::size_t(b)] = std::max(max_[std::size_t(b)], x);
  }
  void finishPass() {
    if (done_) return;
    if (gather_) {
      std::nth_element(values_.begin(), values_.begin() + long(k_), values_.end());
      value_ = values_[std::size_t(k_)];
      done_ = true;
      return;
    }
    for (int b = 0; b < kBins; ++b) {
      const uint64_t c = count_[std::size_t(b)];
      if (k_ < c) {
        lo_ = min_[std::size_t(b)], hi_ = max_[std::size_t(b)], inRange_ = c;
        return;
      }
      k_ -= c;
    }
    done_ = true, value_ = hi_;  // not reached: k is below the count
  }

 private:
  static constexpr int kBins = 4096;
  static constexpr uint64_t kGatherMax = uint64_t(1) << 16;
  uint64_t k_, inRange_ = 0;
  double lo_, hi_, value_ = 0;
  bool done_ = false, gather_ = false;
  std::vector<uint64_t> count_;
  std::vector<double> min_, max_, values_;
};

std::array<double, 5> exactPercentiles(const Volume& v, uint64_t finite, ValueRange range) {
  const double targets[5] = {0.01, 0.25, 0.5, 0.75, 0.99};
  std::vector<RankSearch> searches;
  for (const double t : targets) {
    const uint64_t k = uint64_t(std::max(1.0, std::ceil(t * double(finite)))) - 1;
    searches.emplace_back(std::min(k, finite - 1), range.min, range.max);
  }
  for (int pass = 0; pass < 64; ++pass) {
    bool all = true;
    for (RankSearch& s : searches) {
      s.startPass();
      all = all && s.done();
    }
    if (all) break;
    forEachValue(v, [&](double x) {
      for (RankSearch& s : searches)
        s.add(x);
    });
    for (RankSearch& s : searches)
      s.finishPass();
  }
  std::array<double, 5> out{};
  for (std::size_t i = 0; i < 5; ++i)
    out[i] = searches[i].value();
  return out;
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
  // Fine histogram, folded into the requested bins afterwards (bin edges as before).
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
  s.percentiles = exactPercentiles(v, finite, s.range);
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
