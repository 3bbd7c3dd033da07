// Per target (Highway): the pixel rays of a packet, all lanes at once -- core::setupPixelRay
// (camera_frame.h generateRay, ray.h toIndexSpace, aabb.h intersect, pixelJitter) with the same
// float operations in the same order, so every lane's ray, box interval and lattice base are the
// reference's bit for bit (the fast path's sources are compiled without FMA contraction). Plus
// what the march needs per lane: the direction to the eye and the light, the Blinn-Phong half
// vector and the skipping allowance.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "cpu/packet_rays.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>

#include "cpu/packet.h"
#include "cpu/packet_kernel.h"
#include "cpu/packet_sample-inl.h"

HWY_BEFORE_NAMESPACE();
namespace volcast::cpu::HWY_NAMESPACE {

namespace {

HWY_INLINE VF sel(MF m, VF a, VF b) {
  return hn::IfThenElse(m, a, b);
}
// core::maxf / core::minf: a > b ? a : b, a < b ? a : b.
HWY_INLINE VF maxOf(VF a, VF b) {
  return sel(hn::Gt(a, b), a, b);
}
HWY_INLINE VF minOf(VF a, VF b) {
  return sel(hn::Lt(a, b), a, b);
}
HWY_INLINE V3 splat(core::Vec3 v) {
  const DF df;
  return V3{hn::Set(df, v.x), hn::Set(df, v.y), hn::Set(df, v.z)};
}
HWY_INLINE V3 add(const V3& a, const V3& b) {
  return V3{hn::Add(a.x, b.x), hn::Add(a.y, b.y), hn::Add(a.z, b.z)};
}
HWY_INLINE void store(const V3& v, float* x, float* y, float* z) {
  const DF df;
  hn::Store(v.x, df, x);
  hn::Store(v.y, df, y);
  hn::Store(v.z, df, z);
}
HWY_INLINE V3 scale(const V3& a, VF s) {
  return V3{hn::Mul(a.x, s), hn::Mul(a.y, s), hn::Mul(a.z, s)};
}
// core::normalize: a * (1 / |a|) when |a| > 0.
HWY_INLINE V3 normalized(const V3& a) {
  const DF df;
  const VF len = hn::Sqrt(dot(a, a));
  const MF pos = hn::Gt(len, hn::Zero(df));
  const V3 n = scale(a, hn::Div(hn::Set(df, 1.0f), len));
  return V3{sel(pos, n.x, a.x), sel(pos, n.y, a.y), sel(pos, n.z, a.z)};
}

// core::intersect against box within [0, 3e38], one axis; sets miss where the reference returns
// the empty interval. Returns 1 / d.
HWY_INLINE VF slabAxis(VF o, VF d, float lo, float hi, VF& t0, VF& t1, MF& miss) {
  const DF df;
  const VF inv = hn::Div(hn::Set(df, 1.0f), d);
  const VF ta = hn::Mul(hn::Sub(hn::Set(df, lo), o), inv);
  const VF tb = hn::Mul(hn::Sub(hn::Set(df, hi), o), inv);
  const MF nan = hn::Or(hn::IsNaN(inv), hn::Or(hn::IsNaN(ta), hn::IsNaN(tb)));
  const MF outside = hn::Or(hn::Lt(o, hn::Set(df, lo)), hn::Gt(o, hn::Set(df, hi)));
  miss = hn::Or(miss, hn::And(nan, outside));
  const MF swap = hn::Gt(ta, tb);
  const VF near = sel(swap, tb, ta), far = sel(swap, ta, tb);
  t0 = sel(nan, t0, maxOf(t0, near));
  t1 = sel(nan, t1, minOf(t1, far));
  return inv;
}

// core::pixelJitter.
HWY_INLINE VF jitterOf(VI x, VI y, unsigned seed) {
  const DU du;
  VU h = hn::Xor(hn::Xor(hn::Mul(hn::BitCast(du, x), hn::Set(du, 0x8da6b343u)),
                         hn::Mul(hn::BitCast(du, y), hn::Set(du, 0xd8163841u))),
                 hn::Set(du, seed * 0xcb1ab31fu));
  h = hn::Xor(h, hn::ShiftRight<16>(h));
  h = hn::Mul(h, hn::Set(du, 0x7feb352du));
  h = hn::Xor(h, hn::ShiftRight<15>(h));
  h = hn::Mul(h, hn::Set(du, 0x846ca68bu));
  h = hn::Xor(h, hn::ShiftRight<16>(h));
  return hn::Mul(hn::ConvertTo(DF(), hn::BitCast(DI(), hn::ShiftRight<8>(h))),
                 hn::Set(DF(), 1.0f / 16777216.0f));
}

}  // namespace

void setupPacket(const core::FrameParams& f, const int32_t* px, const int32_t* py, int count,
                 PacketRays& r) {
  const DF df;
  const DI di;
  const core::CameraFrame& c = f.camera;
  const VI xi = hn::Load(di, px), yi = hn::Load(di, py);
  const VF half = hn::Set(df, 0.5f), two = hn::Set(df, 2.0f), one = hn::Set(df, 1.0f);
  const VF fx = hn::Add(hn::ConvertTo(df, xi), half), fy = hn::Add(hn::ConvertTo(df, yi), half);
  const VF sx = hn::Mul(hn::Sub(hn::Div(hn::Mul(two, fx), hn::Set(df, float(c.width))), one),
                        hn::Set(df, c.aspect));
  const VF sy = hn::Sub(one, hn::Div(hn::Mul(two, fy), hn::Set(df, float(c.height))));
  V3 o, d;
  if (c.orthographic) {
    const VF h = hn::Set(df, c.orthoHalfHeight);
    o = add(add(splat(c.eye), scale(splat(c.right), hn::Mul(sx, h))),
            scale(splat(c.up), hn::Mul(sy, h)));
    d = splat(c.forward);
  } else {
    const VF t = hn::Set(df, c.tanHalfFovY);
    o = splat(c.eye);
    d = normalized(add(add(splat(c.forward), scale(splat(c.right), hn::Mul(sx, t))),
                       scale(splat(c.up), hn::Mul(sy, t))));
  }
  const V3 toEye{hn::Neg(d.x), hn::Neg(d.y), hn::Neg(d.z)};
  const V3 is = splat(f.invSpacing), vo = splat(core::latticeOrigin(f));
  const V3 io{hn::Mul(hn::Sub(o.x, vo.x), is.x), hn::Mul(hn::Sub(o.y, vo.y), is.y),
              hn::Mul(hn::Sub(o.z, vo.z), is.z)};
  const V3 id{hn::Mul(d.x, is.x), hn::Mul(d.y, is.y), hn::Mul(d.z, is.z)};
  VF t0 = hn::Zero(df), t1 = hn::Set(df, 3.0e38f);
  MF miss = hn::FirstN(df, 0);
  const core::Aabb b = core::latticeBox(f.march);
  hn::Store(slabAxis(io.x, id.x, b.lo.x, b.hi.x, t0, t1, miss), df, r.idx);
  hn::Store(slabAxis(io.y, id.y, b.lo.y, b.hi.y, t0, t1, miss), df, r.idy);
  hn::Store(slabAxis(io.z, id.z, b.lo.z, b.hi.z, t0, t1, miss), df, r.idz);
  t0 = sel(miss, one, t0);
  t1 = sel(miss, hn::Zero(df), t1);
  const VF tBase =
      f.jitter ? hn::Mul(jitterOf(xi, yi, f.jitterSeed), hn::Set(df, f.march.dt)) : hn::Zero(df);
  const float allowance = 1e-3f + 1e-5f * float(std::max({f.dims.x, f.dims.y, f.dims.z}));
  const VF m = hn::Max(hn::Max(hn::Abs(io.x), hn::Abs(io.y)), hn::Abs(io.z));
  const MF live = hn::And(hn::FirstN(df, size_t(count)), hn::Le(t0, t1));
  store(io, r.ox, r.oy, r.oz);
  store(id, r.dx, r.dy, r.dz);
  if (marchShades(f.march)) {
    const V3 toLight = f.march.headlight ? toEye : splat(f.march.lightDir);
    store(toEye, r.ex, r.ey, r.ez);
    store(toLight, r.lx, r.ly, r.lz);
    store(normalized(add(toEye, toLight)), r.hx, r.hy, r.hz);
  }
  hn::Store(t0, df, r.t0);
  hn::Store(t1, df, r.t1);
  hn::Store(tBase, df, r.tBase);
  hn::Store(hn::Add(hn::Set(df, allowance), hn::Mul(hn::Set(df, 1e-5f), m)), df, r.delta);
  hn::Store(hn::IfThenElseZero(hn::RebindMask(di, live), hn::Set(di, 1)), di, r.live);
}

}  // namespace volcast::cpu::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace volcast::cpu {

HWY_EXPORT(setupPacket);

SetupPacketFn chooseSetupPacket() {
  return HWY_DYNAMIC_DISPATCH(setupPacket);
}

}  // namespace volcast::cpu
#endif
