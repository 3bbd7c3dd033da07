// From a file's geometry (its index axes in LPS world space) to the renderer's axis-aligned
// frame: which output axis each file axis becomes, which are flipped, and the geometry after.
#pragma once

#include <array>
#include <string>

#include "volcast/volume.h"

namespace volcast::io {

using Mat3 = std::array<double, 9>;  // row-major; column a = world direction of index axis a
constexpr Mat3 kIdentity3{1, 0, 0, 0, 1, 0, 0, 0, 1};

struct FileGeometry {
  Dims dims;                               // along the file's axes, x fastest in the file
  std::array<double, 3> spacing{1, 1, 1};  // world length of one step along each file axis
  std::array<double, 3> origin{0, 0, 0};   // world position (LPS) of file voxel (0,0,0)
  Mat3 direction = kIdentity3;             // unit columns, LPS
  std::string spacingField = "spacing";    // the header field spacing came from (messages)
};

// Spacing within what the renderer's float geometry can hold: each value finite, at least
// kMinSpacing, and each axis' extent (size x spacing) at most kMaxExtent, so that distances and
// their squares stay finite in float. Zero, negative, NaN, Inf or 1e39 is BadInput naming the
// file and field. The one check of spacing for every reader (placeAxisAligned calls it).
constexpr double kMinSpacing = 1e-30, kMaxExtent = 1e18;
void checkSpacing(const std::string& file, const std::string& field,
                  const std::array<double, 3>& spacing, const Dims& dims);

// File axis a goes to output axis outAxis[a], reversed when flip[a].
struct AxisMap {
  std::array<int, 3> outAxis{0, 1, 2};
  std::array<bool, 3> flip{false, false, false};
  bool identity() const noexcept {
    return outAxis == std::array<int, 3>{0, 1, 2} && !flip[0] && !flip[1] && !flip[2];
  }
};

struct Placement {
  Dims dims;  // output dims
  AxisMap map;
  std::array<float, 3> spacing{1, 1, 1}, origin{0, 0, 0};
  std::array<float, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

// Validates (checkSpacing, finite non-degenerate directions, an origin float can hold) and
// picks the permutation and flips nearest to the world axes. field names the header field for
// messages about the directions.
Placement placeAxisAligned(const FileGeometry& g, const std::string& file,
                           const std::string& directionField = "direction");

// Rows 0 and 1 negated: RAS <-> LPS for a direction matrix or a point.
Mat3 flipXY(const Mat3& m) noexcept;
std::array<double, 3> flipXY(const std::array<double, 3>& p) noexcept;

// "file axes R,A,S -> reoriented (flipped x, y)" style description; empty for identity.
std::string describeReorientation(const FileGeometry& g, const AxisMap& map);

}  // namespace volcast::io
