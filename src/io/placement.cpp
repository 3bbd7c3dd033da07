#include "io/placement.h"

#include <algorithm>
#include <cmath>

#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast::io {

namespace {
std::string vec3(double a, double b, double c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g,%g,%g)", a, b, c);
  return buf;
}
}  // namespace

Mat3 flipXY(const Mat3& m) noexcept {
  Mat3 r = m;
  for (int c = 0; c < 3; ++c) {
    r[0 * 3 + c] = -r[0 * 3 + c];
    r[1 * 3 + c] = -r[1 * 3 + c];
  }
  return r;
}

std::array<double, 3> flipXY(const std::array<double, 3>& p) noexcept {
  return {-p[0], -p[1], p[2]};
}

void checkSpacing(const std::string& file, const std::string& field, const std::array<double, 3>& s,
                  const Dims& dims) {
  const int64_t n[3] = {dims.x, dims.y, dims.z};
  for (int a = 0; a < 3; ++a) {
    // Written so that NaN fails too.
    if (!(s[a] >= kMinSpacing && s[a] * double(std::max<int64_t>(n[a], 1)) <= kMaxExtent)) {
      throwBadInput(file, field,
                    "finite positive spacing (at least 1e-30, each axis' size x spacing at most "
                    "1e18)",
                    vec3(s[0], s[1], s[2]));
    }
  }
}

Placement placeAxisAligned(const FileGeometry& g, const std::string& file,
                           const std::string& directionField) {
  Mat3 d = g.direction;
  const std::array<double, 3>& spacing = g.spacing;
  checkSpacing(file, g.spacingField, spacing, g.dims);
  for (int a = 0; a < 3; ++a) {
    double n2 = 0;
    for (int r = 0; r < 3; ++r) {
      if (!std::isfinite(d[r * 3 + a])) n2 = std::nan("");
      n2 += d[r * 3 + a] * d[r * 3 + a];
    }
    if (!(n2 > 1e-20) || !std::isfinite(n2)) {
      throwBadInput(file, directionField, "finite non-zero axis directions",
                    "axis " + std::to_string(a) + " " + vec3(d[a], d[3 + a], d[6 + a]));
    }
    const double n = std::sqrt(n2);
    for (int r = 0; r < 3; ++r)
      d[r * 3 + a] /= n;
  }
  for (int i = 0; i < 3; ++i) {
    if (!(std::fabs(g.origin[i]) <= kMaxExtent)) {
      throwBadInput(file, "origin", "finite coordinates of magnitude at most 1e18",
                    vec3(g.origin[0], g.origin[1], g.origin[2]));
    }
  }
  // Greedy assignment: the largest remaining |component| pairs a file axis with a world axis.
  Placement p;
  std::array<bool, 3> usedAxis{}, usedWorld{};
  for (int step = 0; step < 3; ++step) {
    int bestA = -1, bestW = -1;
    double best = -1;
    for (int a = 0; a < 3; ++a) {
      if (usedAxis[a]) continue;
      for (int w = 0; w < 3; ++w) {
        if (usedWorld[w]) continue;
        const double v = std::fabs(d[w * 3 + a]);
        if (v > best) best = v, bestA = a, bestW = w;
      }
    }
    usedAxis[bestA] = usedWorld[bestW] = true;
    p.map.outAxis[bestA] = bestW;
    p.map.flip[bestA] = d[bestW * 3 + bestA] < 0;
  }
  const int64_t fileDims[3] = {g.dims.x, g.dims.y, g.dims.z};
  int64_t outDims[3] = {1, 1, 1};
  std::array<double, 3> origin = g.origin;
  for (int a = 0; a < 3; ++a) {
    const int w = p.map.outAxis[a];
    outDims[w] = fileDims[a];
    p.spacing[w] = float(spacing[a]);
    const double sign = p.map.flip[a] ? -1.0 : 1.0;
    for (int r = 0; r < 3; ++r)
      p.direction[r * 3 + w] = float(sign * d[r * 3 + a]);
    if (p.map.flip[a]) {  // the new voxel 0 is the file's last along this axis
      for (int r = 0; r < 3; ++r)
        origin[r] += d[r * 3 + a] * spacing[a] * double(fileDims[a] - 1);
    }
  }
  p.dims = {outDims[0], outDims[1], outDims[2]};
  for (int r = 0; r < 3; ++r)
    p.origin[r] = float(origin[r]);
  return p;
}

std::string describeReorientation(const FileGeometry& g, const AxisMap& map) {
  if (map.identity()) return "";
  std::array<float, 9> f{};
  for (int i = 0; i < 9; ++i)
    f[i] = float(g.direction[i]);
  std::string s = "file axes " + orientationCode(f) + " reoriented to the axis-aligned frame (";
  static const char* kAxis = "xyz";
  bool first = true;
  for (int a = 0; a < 3; ++a) {
    if (map.outAxis[a] != a || map.flip[a]) {
      if (!first) s += ", ";
      first = false;
      s += std::string("file ") + kAxis[a] + " -> " + (map.flip[a] ? "-" : "+") +
           kAxis[map.outAxis[a]];
    }
  }
  return s + ")";
}

}  // namespace volcast::io
