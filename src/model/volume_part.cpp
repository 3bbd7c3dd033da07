// RenderOptions::part -> the frame's core::LatticePart (data-parallel rendering,
// core/lattice_part.h).
#include <algorithm>
#include <cmath>
#include <string>

#include "model/frame_setup.h"
#include "volcast/error.h"

namespace volcast {

namespace {

using core::make3;

[[noreturn]] void badPart(const std::string& field, const std::string& expected,
                          const std::string& found) {
  throw Error(ErrorKind::Usage,
              "render options: part: " + field + ": expected " + expected + ", found " + found);
}

std::string triple(const std::array<int64_t, 3>& v) {
  return std::to_string(v[0]) + "," + std::to_string(v[1]) + "," + std::to_string(v[2]);
}

// The part's cells lie inside the whole volume, and the part volume holds them plus `ghost`
// layers on each face shared with another part (fewer where the whole volume ends).
void checkPart(const VolumePart& p, Dims local, int ghost) {
  const int64_t whole[3] = {p.whole.x, p.whole.y, p.whole.z};
  const int64_t dims[3] = {local.x, local.y, local.z};
  for (int a = 0; a < 3; ++a) {
    const std::string axis(1, "xyz"[a]);
    if (!(p.lo[a] >= 0 && p.lo[a] <= p.hi[a] && p.hi[a] <= whole[a] - 1)) {
      badPart("cells " + axis, "0 <= lo <= hi <= " + std::to_string(whole[a] - 1),
              std::to_string(p.lo[a]) + ".." + std::to_string(p.hi[a]));
    }
    if (p.lo[a] == p.hi[a] && whole[a] > 1) {
      badPart("cells " + axis, "at least one cell", "none at " + std::to_string(p.lo[a]));
    }
    const int64_t needLo = std::min<int64_t>(ghost, p.lo[a]);
    const int64_t needHi = std::min<int64_t>(ghost, whole[a] - 1 - p.hi[a]);
    const int64_t first = p.offset[a], last = p.offset[a] + dims[a] - 1;
    if (first > p.lo[a] - needLo || last < p.hi[a] + needHi) {
      badPart("voxels " + axis,
              std::to_string(p.lo[a] - needLo) + ".." + std::to_string(p.hi[a] + needHi) +
                  " (the cells and " + std::to_string(ghost) + " ghost layers)",
              std::to_string(first) + ".." + std::to_string(last) + " (offset " + triple(p.offset) +
                  ")");
    }
  }
}

}  // namespace

int partGhostLayers(const RenderOptions& o) {
  // Trilinear reads reach one voxel past a sample, central differences one more, and a rounding
  // of the sample position in the part's own index space may cross one voxel face: 2. The
  // isosurface's look-behind sample lies up to a step outside the part.
  const int base = 2;
  return o.mode == RenderMode::Iso ? base + int(std::ceil(o.stepVoxels)) : base;
}

core::LatticePart makeLatticePart(const Volume& volume, const TransferFunction& tf,
                                  const RenderOptions& o) {
  const VolumePart& p = *o.part;
  if (!tf.window) {
    badPart("transfer function window", "an explicit window (the whole volume's value range)",
            "none (the part's own range would differ between parts)");
  }
  checkPart(p, volume.dims(), partGhostLayers(o));
  core::LatticePart lp;
  lp.enabled = 1;
  lp.lookBehind = o.mode == RenderMode::Iso ? 1 : 0;
  lp.wholeOrigin = make3(p.wholeOrigin[0], p.wholeOrigin[1], p.wholeOrigin[2]);
  // The single process's sampled box, computed as makeFrameParams computes it.
  const core::Vec3 last = make3(float(p.whole.x - 1), float(p.whole.y - 1), float(p.whole.z - 1));
  lp.sampled = {make3(o.clipMin[0] * last.x, o.clipMin[1] * last.y, o.clipMin[2] * last.z),
                make3(o.clipMax[0] * last.x, o.clipMax[1] * last.y, o.clipMax[2] * last.z)};
  lp.own = {make3(float(p.lo[0]), float(p.lo[1]), float(p.lo[2])),
            make3(float(p.hi[0]), float(p.hi[1]), float(p.hi[2]))};
  const int64_t whole[3] = {p.whole.x, p.whole.y, p.whole.z};
  for (int a = 0; a < 3; ++a) {
    if (p.lo[a] > 0) lp.splitFaces |= 1 << (2 * a);
    if (p.hi[a] < whole[a] - 1) lp.splitFaces |= 1 << (2 * a + 1);
  }
  return lp;
}

}  // namespace volcast
