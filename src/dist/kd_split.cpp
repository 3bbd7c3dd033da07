#include "dist/kd_split.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "volcast/error.h"

namespace volcast::dist {

namespace {

int64_t cellsOf(const Brick& b, int axis) {
  return b.hi[size_t(axis)] - b.lo[size_t(axis)];
}

// How many one-cell bricks the box could hold (an axis without cells counts once).
int64_t capacity(const Brick& b) {
  int64_t c = 1;
  for (int a = 0; a < 3; ++a)
    c *= std::max<int64_t>(1, cellsOf(b, a));
  return c;
}

// The longest axis in cells; ties go to the slowest-varying axis (z), whose slabs are contiguous.
int longestAxis(const Brick& b) {
  int best = 2;
  for (int a = 1; a >= 0; --a) {
    if (cellsOf(b, a) > cellsOf(b, best)) best = a;
  }
  return best;
}

int build(Decomposition& d, const Brick& box, int parts) {
  const int index = int(d.nodes.size());
  d.nodes.emplace_back();
  if (parts == 1) {
    d.nodes[size_t(index)].brick = int(d.bricks.size());
    d.bricks.push_back(box);
    return index;
  }
  const int axis = longestAxis(box);
  const int64_t cells = cellsOf(box, axis), others = capacity(box) / cells;
  int64_t low = parts / 2;
  int64_t at = std::clamp<int64_t>(std::llround(double(cells) * double(low) / parts), 1, cells - 1);
  if (at * others < low || (cells - at) * others < parts - low) {
    // Too few cells for an even split of the parts: split the parts as the cells allow.
    low = std::clamp<int64_t>(std::llround(double(parts) * double(at) / double(cells)),
                              std::max<int64_t>(1, parts - (cells - at) * others),
                              std::min<int64_t>(parts - 1, at * others));
  }
  Brick lowBox = box, highBox = box;
  lowBox.hi[size_t(axis)] = box.lo[size_t(axis)] + at;
  highBox.lo[size_t(axis)] = lowBox.hi[size_t(axis)];
  const int lowNode = build(d, lowBox, int(low));
  const int highNode = build(d, highBox, parts - int(low));
  KdNode& n = d.nodes[size_t(index)];
  n.axis = axis;
  n.split = lowBox.hi[size_t(axis)];
  n.low = lowNode;
  n.high = highNode;
  return index;
}

void visit(const Decomposition& d, int node, const float* eye, const float* dir, bool ortho,
           std::vector<int>& order) {
  const KdNode& n = d.nodes[size_t(node)];
  if (n.brick >= 0) {
    order.push_back(n.brick);
    return;
  }
  const bool lowFirst = ortho ? !(dir[n.axis] < 0.0f) : eye[n.axis] < float(n.split);
  visit(d, lowFirst ? n.low : n.high, eye, dir, ortho, order);
  visit(d, lowFirst ? n.high : n.low, eye, dir, ortho, order);
}

}  // namespace

Decomposition splitKd(Dims whole, int parts) {
  if (parts < 1) {
    throw Error(ErrorKind::Usage,
                "split: parts: expected at least 1, found " + std::to_string(parts));
  }
  Decomposition d;
  d.whole = whole;
  Brick all;
  all.hi = {std::max<int64_t>(0, whole.x - 1), std::max<int64_t>(0, whole.y - 1),
            std::max<int64_t>(0, whole.z - 1)};
  if (capacity(all) < parts) {
    throw Error(ErrorKind::Usage,
                "split: the volume " + std::to_string(whole.x) + "x" + std::to_string(whole.y) +
                    "x" + std::to_string(whole.z) + " has " + std::to_string(capacity(all)) +
                    " cells (spaces between 8 neighbouring voxels) and cannot be split into " +
                    std::to_string(parts) + " parts of at least one cell each: expected at " +
                    "most " + std::to_string(capacity(all)) + " ranks");
  }
  build(d, all, parts);
  return d;
}

std::vector<int> visibilityOrder(const Decomposition& d, core::Vec3 eye, core::Vec3 dir,
                                 bool orthographic) {
  const float e[3] = {eye.x, eye.y, eye.z}, v[3] = {dir.x, dir.y, dir.z};
  std::vector<int> order;
  order.reserve(d.bricks.size());
  if (!d.nodes.empty()) visit(d, 0, e, v, orthographic, order);
  return order;
}

}  // namespace volcast::dist
