// The march over a bricked volume: a ray's lattice steps are cut into runs that belong to one
// brick each (the brick of clamp(floor(pos)), core/brick_layout.h), and every run goes through
// the one march loop, core::marchSegment, with that brick's sampler. The run's samples, their
// gradients and the isosurface refinement all read the brick's stored voxels (the apron covers
// them), so one indirection lookup per brick serves the whole run and the image is that of the
// in-core volume:
//  - resident brick: its sampler (BrickGrid on the host and the strict path: bit for bit);
//  - kBrickConstant: the brick's constant value; runs whose samples change nothing are skipped
//    with the state marchSegment would have left (checked against marchSegment in the tests);
//  - kBrickMissing: the ray suspends before the run (RayState.nextK marks the step) and names
//    the brick; a later pass with the brick resident resumes it exactly there.
// Steps along a ray visit bricks monotonically per axis (positions are monotone in t), so a run
// is contiguous and is found from the brick's exit parameter, then corrected step-exactly.
#pragma once

#include "core/brick_layout.h"
#include "core/brick_sampler.h"
#include "core/frame.h"

namespace volcast::core {

// The apron a frame's reads need (core/brick_layout.h): 0 for unshaded DVR and for MIP, 1 with
// gradients, 1 + ceil(largest per-axis index step) for isosurfaces (the refinement looks back one
// step, then takes a gradient there).
VOLCAST_HDI int apronNeeded(const MarchParams& p) {
  if (p.mode == Mode::Iso) {
    const float inv = maxf(p.invSpacing.x, maxf(p.invSpacing.y, p.invSpacing.z));
    return 1 + int(ceilf(p.dt * inv));
  }
  return p.mode == Mode::Dvr && p.shading.enabled ? 1 : 0;
}

// A ray's lattice steps as marchSegment computes them: step k samples
// samplePoint(p, ray, tBase + k * p.dt).
struct StepLattice {
  const MarchParams& p;
  const Ray& ray;
  float tBase;
};

// Position of lattice step k, with marchSegment's arithmetic.
VOLCAST_HDI Vec3 stepPosition(const StepLattice& s, int k) {
  const float t = s.tBase + float(k) * s.p.dt;
  return samplePoint(s.p, s.ray, t);
}

VOLCAST_HDI bool stepInBrick(const BrickLayout& l, const StepLattice& s, int k, Int3 b) {
  return sameBrick(brickOfPosition(l, stepPosition(s, k)), b);
}

// Largest j in [lo, hi) with step j in b, given step lo in b and step hi not in b.
VOLCAST_HDI int bisectBrickEnd(const BrickLayout& l, const StepLattice& s, Int3 b, int lo, int hi) {
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    if (stepInBrick(l, s, mid, b)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

// Parameter where the ray leaves brick b's cells (3e38 when it never does). r: in this volume's
// index space.
VOLCAST_HDI float brickExitT(const BrickLayout& l, const Ray& r, Int3 b) {
  float t = 3.0e38f;
  const float o[3] = {r.origin.x, r.origin.y, r.origin.z};
  const float d[3] = {r.dir.x, r.dir.y, r.dir.z};
  const int bi[3] = {b.x, b.y, b.z};
  const int nb[3] = {l.bricks.x, l.bricks.y, l.bricks.z};
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0f && bi[a] < nb[a] - 1) {
      t = minf(t, (float((bi[a] + 1) << l.shift) - o[a]) / d[a]);
    } else if (d[a] < 0.0f && bi[a] > 0) {
      t = minf(t, (float(bi[a] << l.shift) - o[a]) / d[a]);
    }
  }
  return t;
}

// The last step of [k, kEnd] in brick b (step k is in b).
VOLCAST_HDI int lastStepInBrick(const BrickLayout& l, const StepLattice& s, Int3 b, int k,
                                int kEnd) {
  // An estimate (the shifted origin may round), corrected step-exactly below.
  const float tExit = brickExitT(l, Ray{s.ray.origin - s.p.latticeShift, s.ray.dir}, b);
  int est = kEnd;
  if (tExit < 3.0e38f) {
    const float e = floorf((tExit - s.tBase) / s.p.dt);
    est = e < float(k) ? k : (e > float(kEnd) ? kEnd : int(e));
  }
  if (!stepInBrick(l, s, est, b)) {
    return bisectBrickEnd(l, s, b, k, est);
  }
  // The estimate is in b: gallop forward to the first step that is not.
  int lo = est, stride = 1;
  while (lo < kEnd) {
    const int hi = kEnd - lo > stride ? lo + stride : kEnd;
    if (!stepInBrick(l, s, hi, b)) {
      return bisectBrickEnd(l, s, b, lo, hi);
    }
    lo = hi;
    stride *= 2;
  }
  return lo;
}

// Steps [k, kLast] of a constant-valued brick: the state marchSegment with a ConstantSampler
// leaves, without taking each sample where the samples change nothing but counters.
template <class Classifier>
VOLCAST_HDI void marchConstantRun(float value, const Classifier& classify, const MarchParams& p,
                                  const Ray& idxRay, Vec3 worldDir, float tBase, int k, int kLast,
                                  RayState& st) {
  const ConstantSampler s{value};
  const float tLo = tBase + (float(k) - 0.5f) * p.dt;
  const float tHi = tBase + (float(kLast) + 0.5f) * p.dt;
  const unsigned n = unsigned(kLast - k + 1);
  if (p.mode == Mode::Mip) {
    st.maxValue = maxf(st.maxValue, value);
    st.samples += n;
    st.nextK = kLast + 1;
  } else if (p.mode == Mode::Dvr) {
    if (classify(normalizeScalar(value, p.windowLo, p.windowInvWidth)).w > 0.0f) {
      marchSegment(s, classify, p, idxRay, worldDir, tBase, tLo, tHi, st);  // not empty after all
    } else {
      st.samples += n;
      st.nextK = kLast + 1;
    }
  } else {
    // Iso: the first step may complete a crossing with the previous value; the rest repeat the
    // same value and cannot.
    const float tFirst = tBase + (float(k) + 0.5f) * p.dt;
    marchSegment(s, classify, p, idxRay, worldDir, tBase, tLo, tFirst, st);
    if (!st.done && kLast > k) {
      st.prevK = kLast;
      st.prevValue = value;
      st.samples += n - 1;
      st.nextK = kLast + 1;
    }
  }
}

// March the steps of [t0, t1] (clipped to the box interval) brick by brick. Returns false when
// the ray suspended at a missing brick (*blocked names it; st.nextK is the step to resume at).
template <class Pool, class Classifier>
VOLCAST_HDI bool marchBricked(const Pool& pool, const Classifier& classify, const MarchParams& p,
                              const Ray& idxRay, Vec3 worldDir, float tBase, float t0, float t1,
                              RayState& st, uint32_t* blocked) {
  if (st.done) return true;
  const BrickLayout& l = pool.layout;
  int k = firstLatticeIndex(t0, tBase, p.dt);
  if (k < st.nextK) k = st.nextK;
  const int kEnd = lastLatticeIndex(t1, tBase, p.dt);
  const StepLattice steps{p, idxRay, tBase};
  while (k <= kEnd) {
    const Int3 b = brickOfPosition(l, stepPosition(steps, k));
    const uint32_t id = l.brickId(b);
    const uint32_t e = pool.entry(id);
    if (e == kBrickMissing) {
      st.nextK = k;
      *blocked = id;
      return false;
    }
    const int kLast = lastStepInBrick(l, steps, b, k, kEnd);
    if (e == kBrickConstant) {
      marchConstantRun(pool.constant(id), classify, p, idxRay, worldDir, tBase, k, kLast, st);
    } else {
      const float tLo = tBase + (float(k) - 0.5f) * p.dt;
      const float tHi = tBase + (float(kLast) + 0.5f) * p.dt;
      marchSegment(pool.sampler(e, b), classify, p, idxRay, worldDir, tBase, tLo, tHi, st);
    }
    if (st.done) return true;
    k = kLast + 1;
  }
  return true;
}

// One pass over one pixel: resumes its ray from st (RayState{} on the first pass) and marches
// until the ray ends (returns true: st.done is then set, finishRay gives the pixel) or reaches a
// missing brick (returns false, *blocked names the brick). segs: the region's work list, or null
// for the whole box interval.
template <class Pool, class Classifier>
VOLCAST_HDI bool renderPixelBrickedPass(const Pool& pool, const Classifier& classify,
                                        const FrameParams& f, int x, int y, const RaySegment* segs,
                                        int count, RayState& st, uint32_t* blocked) {
  if (st.done) return true;
  const PixelRay r = setupPixelRay(f, x, y);
  if (!isEmpty(r.box)) {
    if (!segs) {
      if (!marchBricked(pool, classify, f.march, r.index, r.world.dir, r.tBase, r.box.t0, r.box.t1,
                        st, blocked)) {
        return false;
      }
    } else {
      for (int i = 0; i < count && !st.done; ++i) {
        const float t0 = maxf(segs[i].t0, r.box.t0), t1 = minf(segs[i].t1, r.box.t1);
        if (t0 <= t1 && !marchBricked(pool, classify, f.march, r.index, r.world.dir, r.tBase, t0,
                                      t1, st, blocked)) {
          return false;
        }
      }
    }
  }
  st.done = 1;
  return true;
}

}  // namespace volcast::core
