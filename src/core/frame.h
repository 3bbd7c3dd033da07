// Everything a backend needs to render one frame, as plain data (built on the host by
// src/model/frame_setup.cpp from the public types; copied as-is to the GPU).
#pragma once

#include <type_traits>

#include "core/camera_frame.h"
#include "core/integrate.h"
#include "core/lattice_part.h"
#include "core/worklist.h"

namespace volcast::core {

struct FrameParams {
  CameraFrame camera;
  MarchParams march;
  TileGeometry tiles;
  Int3 dims;          // volume dimensions in voxels
  Vec3 volumeOrigin;  // world position of voxel (0,0,0)
  Vec3 invSpacing;    // 1 / spacing, per axis
  Vec4 background;    // premultiplied
  int jitter = 0;
  unsigned jitterSeed = 0;
  LatticePart part;  // data-parallel rendering: this frame's share of a larger volume
};
static_assert(std::is_trivially_copyable_v<FrameParams>);

// The world position of the sample lattice's index (0,0,0): the volume's voxel (0,0,0), or for a
// part of a larger volume the whole volume's, so that the part's index rays are the single
// process's bit for bit (MarchParams::latticeShift moves their points into the part).
VOLCAST_HDI Vec3 latticeOrigin(const FrameParams& f) {
  return f.part.enabled ? f.part.wholeOrigin : f.volumeOrigin;
}

// The sampled box (MarchParams::box) on the lattice; exact, since the shift is integral.
VOLCAST_HDI Aabb latticeBox(const MarchParams& m) {
  return Aabb{m.box.lo + m.latticeShift, m.box.hi + m.latticeShift};
}

// A pixel's ray, its index-space image on the lattice, its box interval and its lattice base, in
// one place.
struct PixelRay {
  Ray world;
  Ray index;
  Interval box;
  float tBase;
};

VOLCAST_HDI PixelRay setupPixelRay(const FrameParams& f, int x, int y) {
  PixelRay r;
  r.world = pixelRay(f.camera, x, y);
  r.index = toIndexSpace(r.world, latticeOrigin(f), f.invSpacing);
  r.box = intersect(r.index, latticeBox(f.march), 0.0f, 3.0e38f);
  r.tBase = f.jitter ? pixelJitter(x, y, f.jitterSeed) * f.march.dt : 0.0f;
  if (f.part.enabled) {
    r.box = partInterval(f.part, f.march.dt, f.invSpacing, r.world, r.tBase, r.box);
  }
  return r;
}

// Render one pixel with no skipping (one segment: the whole box interval).
template <class Sampler, class Classifier>
VOLCAST_HDI Vec4 renderPixelNoSkip(const Sampler& s, const Classifier& c, const FrameParams& f,
                                   int x, int y, unsigned* samples) {
  const PixelRay r = setupPixelRay(f, x, y);
  RayState st;
  if (!isEmpty(r.box)) {
    marchSegment(s, c, f.march, r.index, r.world.dir, r.tBase, r.box.t0, r.box.t1, st);
  }
  if (samples) *samples += st.samples;
  return finishRay(c, f.march, st, f.background);
}

// Render one pixel from its region's segment list.
template <class Sampler, class Classifier>
VOLCAST_HDI Vec4 renderPixelFromSegments(const Sampler& s, const Classifier& c,
                                         const FrameParams& f, int x, int y, const RaySegment* segs,
                                         int count, unsigned* samples) {
  const PixelRay r = setupPixelRay(f, x, y);
  RayState st;
  if (!isEmpty(r.box)) {
    for (int i = 0; i < count && !st.done; ++i) {
      const float t0 = maxf(segs[i].t0, r.box.t0), t1 = minf(segs[i].t1, r.box.t1);
      if (t0 <= t1) marchSegment(s, c, f.march, r.index, r.world.dir, r.tBase, t0, t1, st);
    }
  }
  if (samples) *samples += st.samples;
  return finishRay(c, f.march, st, f.background);
}

}  // namespace volcast::core
