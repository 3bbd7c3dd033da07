// The one march loop both backends call: samples of one ray segment on the ray's global lattice
// t_k = tBase + k * dt, per sample reconstruct -> classify -> shade -> composite.
#pragma once

#include "core/aabb.h"
#include "core/classify.h"
#include "core/composite.h"
#include "core/sampling.h"
#include "core/shading.h"

namespace volcast::core {

enum class Mode : int { Dvr = 0, Mip = 1, Iso = 2 };

struct MarchParams {
  Mode mode = Mode::Dvr;
  float dt = 0.5f;            // world units between samples
  float termination = 0.99f;  // early ray termination when accumulated alpha reaches this
  float windowLo = 0.0f;      // value window, in sample units
  float windowInvWidth = 1.0f;
  float isoValue = 0.5f;  // sample units
  int bisectionSteps = 8;
  ShadingParams shading;
  int headlight = 1;  // light from the eye; otherwise lightDir (world, towards light)
  Vec3 lightDir = {0, 0, 1};
  Vec3 invSpacing = {1, 1, 1};  // gradient in world units
  Aabb box;                     // index-space bounds of the sampled domain: [0, n - 1]
  // The index ray is on the lattice of latticeOrigin (core/frame.h); a sample's position in this
  // volume is its point there minus latticeShift: 0, or a part's whole-index offset
  // (core/lattice_part.h). That subtraction of an integer from a larger position is exact, so a
  // part reads at the single process's positions bit for bit.
  Vec3 latticeShift = {0, 0, 0};
};

// Where lattice parameter t of the index ray samples this volume.
VOLCAST_HDI Vec3 samplePoint(const MarchParams& p, const Ray& idxRay, float t) {
  return pointAt(idxRay, t) - p.latticeShift;
}

struct RayState {
  Vec4 acc;  // premultiplied colour and alpha so far
  float maxValue = -3.0e38f;
  int nextK = -2147483647;  // first lattice index not yet taken (segments never re-sample)
  int prevK = -2147483647;  // lattice index of prevValue (isosurface crossing test)
  float prevValue = 0.0f;
  float hitT = -1.0f;  // isosurface: ray parameter of the refined hit; -1 when none
  int done = 0;
  unsigned samples = 0;  // samples taken (benchmarks count the work)
};

// Lattice index range [kBegin, kEnd] of the samples inside [t0, t1].
VOLCAST_HDI int firstLatticeIndex(float t0, float tBase, float dt) {
  return int(ceilf((t0 - tBase) / dt));
}
VOLCAST_HDI int lastLatticeIndex(float t1, float tBase, float dt) {
  return int(floorf((t1 - tBase) / dt));
}

template <class Sampler, class Classifier>
VOLCAST_HDI Vec4 shadeSample(const Sampler& s, const Classifier&, const MarchParams& p, Vec4 rgba,
                             Vec3 pos, Vec3 toEye) {
  if (!p.shading.enabled) return rgba;
  const Vec3 g = centralGradient(s, pos, p.invSpacing);
  const Vec3 toLight = p.headlight ? toEye : p.lightDir;
  const Vec3 c = blinnPhong(make3(rgba.x, rgba.y, rgba.z), rgba.w, g, toEye, toLight, p.shading);
  return make4(c.x, c.y, c.z, rgba.w);
}

// Where the straight line through (ta, va) and (tb, vb) meets the iso value, kept in [ta, tb].
// Ending the bisection with this makes the hit continuous in the sampled values: a bisection step
// that went the other way because a value lay within rounding of the iso value (a part of a
// split volume samples a few ulps off the single process) moves the hit by that rounding, not by
// the final bracket.
VOLCAST_HDI float interpolateCrossing(float ta, float va, float tb, float vb, float isoValue) {
  const float dv = vb - va;
  const float f = dv != 0.0f ? clampf((isoValue - va) / dv, 0.0f, 1.0f) : 0.5f;
  return ta + f * (tb - ta);
}

// Find the crossing of the iso value between lattice points ta (value va) and tb (value vb):
// bisection, then the linear crossing in the last bracket.
template <class Sampler>
VOLCAST_HDI float refineCrossing(const Sampler& s, const MarchParams& p, const Ray& idxRay,
                                 float ta, float va, float tb, float vb) {
  const bool aBelow = va < p.isoValue;
  for (int i = 0; i < p.bisectionSteps; ++i) {
    const float tm = 0.5f * (ta + tb);
    const float vm = s.sample(samplePoint(p, idxRay, tm));
    if ((vm < p.isoValue) == aBelow) {
      ta = tm;
      va = vm;
    } else {
      tb = tm;
      vb = vm;
    }
  }
  return interpolateCrossing(ta, va, tb, vb, p.isoValue);
}

// The isosurface hit between lattice samples ta (value va) and tb (value vb): refined, coloured
// by the TF at the iso value, opaque, shaded at the refined point; ends the ray.
template <class Sampler, class Classifier>
VOLCAST_HDI void isoHit(const Sampler& s, const Classifier& classify, const MarchParams& p,
                        const Ray& idxRay, Vec3 toEye, float ta, float va, float tb, float vb,
                        RayState& st) {
  const float th = refineCrossing(s, p, idxRay, ta, va, tb, vb);
  const Vec3 ph = samplePoint(p, idxRay, th);
  st.hitT = th;
  Vec4 rgba = classify(normalizeScalar(p.isoValue, p.windowLo, p.windowInvWidth));
  rgba.w = 1.0f;
  st.acc = shadeSample(s, classify, p, rgba, ph, toEye);
  st.done = 1;
}

// March the samples of [t0, t1] (already clipped to the ray's box interval). idxRay is the ray in
// the lattice's index space (samplePoint) with the same parameter t as the world ray whose
// direction is worldDir.
template <class Sampler, class Classifier>
VOLCAST_HDI void marchSegment(const Sampler& s, const Classifier& classify, const MarchParams& p,
                              const Ray& idxRay, Vec3 worldDir, float tBase, float t0, float t1,
                              RayState& st) {
  if (st.done) return;
  int k = firstLatticeIndex(t0, tBase, p.dt);
  if (k < st.nextK) k = st.nextK;
  const int kEnd = lastLatticeIndex(t1, tBase, p.dt);
  const Vec3 toEye = -worldDir;
  for (; k <= kEnd; ++k) {
    const float t = tBase + float(k) * p.dt;
    const Vec3 pos = samplePoint(p, idxRay, t);
    const float v = s.sample(pos);
    ++st.samples;
    if (p.mode == Mode::Dvr) {
      Vec4 rgba = classify(normalizeScalar(v, p.windowLo, p.windowInvWidth));
      if (rgba.w > 0.0f) {
        rgba = shadeSample(s, classify, p, rgba, pos, toEye);
        compositeFrontToBack(st.acc, rgba);
        if (opaqueEnough(st.acc, p.termination)) {
          st.done = 1;
          break;
        }
      }
    } else if (p.mode == Mode::Mip) {
      st.maxValue = maxf(st.maxValue, v);
    } else {  // isosurface: first crossing between consecutive lattice samples
      if (st.prevK == k - 1 && (st.prevValue < p.isoValue) != (v < p.isoValue)) {
        isoHit(s, classify, p, idxRay, toEye, t - p.dt, st.prevValue, t, v, st);
        break;
      }
      st.prevK = k;
      st.prevValue = v;
    }
  }
  if (k > st.nextK) st.nextK = k;  // the next segment starts after the last sample taken
}

// The ray's final premultiplied colour over the background.
template <class Classifier>
VOLCAST_HDI Vec4 finishRay(const Classifier& classify, const MarchParams& p, const RayState& st,
                           Vec4 background) {
  Vec4 acc = st.acc;
  if (p.mode == Mode::Mip && st.samples > 0) {
    acc = classify(normalizeScalar(st.maxValue, p.windowLo, p.windowInvWidth));
  }
  return overBackground(acc, background);
}

}  // namespace volcast::core
