// Per target (Highway): the per-sample math of the shared core for a packet of samples, in two
// arithmetics (Arith): the reference's operations in its order, or DVR's faster arrangement of
// the same formulas.
#if defined(VOLCAST_CPU_PACKET_SAMPLE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef VOLCAST_CPU_PACKET_SAMPLE_INL_H_
#undef VOLCAST_CPU_PACKET_SAMPLE_INL_H_
#else
#define VOLCAST_CPU_PACKET_SAMPLE_INL_H_
#endif

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "core/vec.h"
#include "cpu/packet.h"
#include "cpu/packet_fetch-inl.h"

HWY_BEFORE_NAMESPACE();
namespace volcast::cpu::HWY_NAMESPACE {

// kExact: the same operations in the same order as core/sampling.h, classify.h, shading.h and
// composite.h (the fast path's sources are compiled without FMA contraction), so a sample's
// value, colour and gradient are the reference's bit for bit (MIP and iso: a crossing or a
// maximum must not move by an ulp). kFast (DVR): values in stored units (the type's scale folded
// into the table position and the gradient's factor), fused multiply-adds, the gradient from
// corner differences (central differences of trilinear samples one voxel apart are the trilinear
// interpolation of the corners' differences), colours lerped by two weights: the same formulas
// up to a few ulps, far inside the 1/255 tolerance (bench/cpu/NOTES.md, 18).
enum class Arith { kExact, kFast };

// core::lerpf: a + (b - a) * t.
HWY_INLINE VF lerp(VF a, VF b, VF t) {
  return hn::Add(a, hn::Mul(hn::Sub(b, a), t));
}
// a b + c: fused for kFast; two roundings, as the reference's a * b + c, for kExact.
template <Arith A>
HWY_INLINE VF mulAdd(VF a, VF b, VF c) {
  if constexpr (A == Arith::kFast) return hn::MulAdd(a, b, c);
  return hn::Add(hn::Mul(a, b), c);
}
// core::lerpf in either arithmetic (kExact: lerp's a + (b - a) t; the sum is commutative).
template <Arith A>
HWY_INLINE VF mix(VF a, VF b, VF t) {
  return mulAdd<A>(hn::Sub(b, a), t, a);
}

struct V3 {
  VF x, y, z;
};
// core::dot: (a.x * b.x + a.y * b.y) + a.z * b.z.
HWY_INLINE VF dot(const V3& a, const V3& b) {
  return hn::Add(hn::Add(hn::Mul(a.x, b.x), hn::Mul(a.y, b.y)), hn::Mul(a.z, b.z));
}
HWY_INLINE VF dotFast(const V3& a, const V3& b) {  // kFast
  return hn::MulAdd(a.z, b.z, hn::MulAdd(a.y, b.y, hn::Mul(a.x, b.x)));
}

// Where a packet samples: the cell floor(p) (clamped to [-1, n - 1] per axis, which the apron
// makes the same as the reference's per-corner clamp for every p within the box), the byte
// offset of its quad base, and the trilinear weights.
struct Cell {
  VF px, py, pz;  // the sample points
  VF fx, fy, fz;  // floor(p)
  VI ix, iy, iz;  // clamped cell
  VF wx, wy, wz;  // p - floor(p)
  VI off;         // the cell's base offset in the padded volume (see the layouts)
};

HWY_INLINE Cell cellAt(const MarchInputs& in, VF px, VF py, VF pz) {
  const DI di;
  Cell c;
  c.px = px;
  c.py = py;
  c.pz = pz;
  c.fx = hn::Floor(px);
  c.fy = hn::Floor(py);
  c.fz = hn::Floor(pz);
  c.wx = hn::Sub(px, c.fx);
  c.wy = hn::Sub(py, c.fy);
  c.wz = hn::Sub(pz, c.fz);
  const VI lo = hn::Set(di, -1);
  c.ix = hn::Min(hn::Max(truncInRange(c.fx), lo), hn::Set(di, in.dims.x - 1));
  c.iy = hn::Min(hn::Max(truncInRange(c.fy), lo), hn::Set(di, in.dims.y - 1));
  c.iz = hn::Min(hn::Max(truncInRange(c.fz), lo), hn::Set(di, in.dims.z - 1));
  const VI zy =
      hn::Add(hn::Mul(c.iz, hn::Set(di, in.zBytes)), hn::Mul(c.iy, hn::Set(di, in.yBytes)));
  c.off = hn::Add(hn::Add(zy, hn::Mul(c.ix, hn::Set(di, in.xBytes))), hn::Set(di, in.bias));
  return c;
}

// The four rows of the cell, x-interpolated; the order of DenseGrid::sample. Exact: values
// times the type's scale, as the reference reads them; fast: as stored.
struct CellRows {
  VF q00[4], q10[4], q01[4],
      q11[4];             // quads of rows (y, z), (y + 1, z), (y, z + 1), (y + 1, z + 1)
  VF r00, r10, r01, r11;  // the same rows at p.x
  VF y0, y1;              // lerp(r00, r10, wy), lerp(r01, r11, wy)
  VF value;
};

// The layout's row reader for this frame.
template <class L>
HWY_INLINE L rowsOf(const MarchInputs& in) {
  return L{hn::Set(DI(), in.yBytes), in.voxels};
}

// Stored values to the reference's units (exact), where the reference sampler converts them.
template <Arith A, class... V>
HWY_INLINE void toSampleUnits(const MarchInputs& in, V&... v) {
  if constexpr (A == Arith::kExact) {
    const VF s = hn::Set(DF(), in.scale);
    ((v = hn::Mul(v, s)), ...);
  }
}

template <class L, bool kQuads, Arith A>
HWY_INLINE void readCell(const MarchInputs& in, const Cell& c, CellRows& r) {
  const L rows = rowsOf<L>(in);
  const VI o1 = hn::Add(c.off, hn::Set(DI(), in.zBytes));
  if (kQuads) {
    rows.faceQuads(c.off, r.q00, r.q10);
    rows.faceQuads(o1, r.q01, r.q11);
    for (VF* q : {r.q00, r.q10, r.q01, r.q11})
      toSampleUnits<A>(in, q[0], q[1], q[2], q[3]);
    r.r00 = mix<A>(r.q00[1], r.q00[2], c.wx);
    r.r10 = mix<A>(r.q10[1], r.q10[2], c.wx);
    r.r01 = mix<A>(r.q01[1], r.q01[2], c.wx);
    r.r11 = mix<A>(r.q11[1], r.q11[2], c.wx);
  } else {
    VF a0, b0, a1, b1;
    rows.face(c.off, a0, b0, a1, b1);
    toSampleUnits<A>(in, a0, b0, a1, b1);
    r.r00 = mix<A>(a0, b0, c.wx);
    r.r10 = mix<A>(a1, b1, c.wx);
    rows.face(o1, a0, b0, a1, b1);
    toSampleUnits<A>(in, a0, b0, a1, b1);
    r.r01 = mix<A>(a0, b0, c.wx);
    r.r11 = mix<A>(a1, b1, c.wx);
  }
  r.y0 = mix<A>(r.r00, r.r10, c.wy);
  r.y1 = mix<A>(r.r01, r.r11, c.wy);
  r.value = mix<A>(r.y0, r.y1, c.wz);
}

// p + 1 on an axis may round up to the next integer (then its weight is exactly 0 and only the
// lower voxel counts): the weight, and whether the lower voxel is the second one up.
struct PlusOne {
  VF w;
  MF shifted;
};
HWY_INLINE PlusOne plusOne(VF p, VF f) {
  const VF q = hn::Add(p, hn::Set(DF(), 1.0f)), fq = hn::Floor(q);
  return PlusOne{hn::Sub(q, fq), hn::Gt(fq, hn::Add(f, hn::Set(DF(), 1.0f)))};
}
// p - 1 floors to floor(p) - 1 for every p >= -1 (the subtraction is exact or rounds within the
// same unit interval): only the weight is needed.
HWY_INLINE VF minusOne(VF p) {
  const VF q = hn::Sub(p, hn::Set(DF(), 1.0f));
  return hn::Sub(q, hn::Floor(q));
}

// core::centralGradient: six trilinear samples one voxel apart, from the cell's quads and eight
// more rows; each S(p +- e) interpolated exactly as DenseGrid::sample interpolates it.
template <class L>
HWY_INLINE V3 exactGradient(const MarchInputs& in, const Cell& c, const CellRows& r) {
  constexpr Arith kE = Arith::kExact;
  const L rows = rowsOf<L>(in);
  const VI dz = hn::Set(DI(), in.zBytes);
  // x: rows of the cell; S(p + ex) from voxels x + 1, x + 2 (or x + 2 alone), S(p - ex) from
  // x - 1, x.
  const PlusOne xp = plusOne(c.px, c.fx);
  const VF wxm = minusOne(c.px);
  auto xPlus = [&](const VF* q) {
    return lerp(hn::IfThenElse(xp.shifted, q[3], q[2]), q[3], xp.w);
  };
  auto xMinus = [&](const VF* q) { return lerp(q[0], q[1], wxm); };
  const VF sxp =
      lerp(lerp(xPlus(r.q00), xPlus(r.q10), c.wy), lerp(xPlus(r.q01), xPlus(r.q11), c.wy), c.wz);
  const VF sxm = lerp(lerp(xMinus(r.q00), xMinus(r.q10), c.wy),
                      lerp(xMinus(r.q01), xMinus(r.q11), c.wy), c.wz);
  // y: rows y - 1 and y + 2 at z and z + 1.
  VF a, b;
  const VI o1 = hn::Add(c.off, dz);
  rows.rowBelow(c.off, a, b);
  toSampleUnits<kE>(in, a, b);
  const VF ym0 = lerp(a, b, c.wx);
  rows.rowTwoAbove(c.off, a, b);
  toSampleUnits<kE>(in, a, b);
  const VF yp0 = lerp(a, b, c.wx);
  rows.rowBelow(o1, a, b);
  toSampleUnits<kE>(in, a, b);
  const VF ym1 = lerp(a, b, c.wx);
  rows.rowTwoAbove(o1, a, b);
  toSampleUnits<kE>(in, a, b);
  const VF yp1 = lerp(a, b, c.wx);
  const PlusOne yq = plusOne(c.py, c.fy);
  const VF syp = lerp(lerp(hn::IfThenElse(yq.shifted, yp0, r.r10), yp0, yq.w),
                      lerp(hn::IfThenElse(yq.shifted, yp1, r.r11), yp1, yq.w), c.wz);
  const VF wym = minusOne(c.py);
  const VF sym = lerp(lerp(ym0, r.r00, wym), lerp(ym1, r.r01, wym), c.wz);
  // z: the faces at z - 1 and z + 2.
  VF a1, b1;
  rows.face(hn::Sub(c.off, dz), a, b, a1, b1);
  toSampleUnits<kE>(in, a, b, a1, b1);
  const VF zm0 = lerp(a, b, c.wx), zm1 = lerp(a1, b1, c.wx);
  rows.face(hn::Add(o1, dz), a, b, a1, b1);
  toSampleUnits<kE>(in, a, b, a1, b1);
  const VF zp0 = lerp(a, b, c.wx), zp1 = lerp(a1, b1, c.wx);
  const PlusOne zq = plusOne(c.pz, c.fz);
  const VF zUp = lerp(zp0, zp1, c.wy);
  const VF szp = lerp(hn::IfThenElse(zq.shifted, zUp, r.y1), zUp, zq.w);
  const VF szm = lerp(lerp(zm0, zm1, c.wy), r.y0, minusOne(c.pz));
  // make3(gx, gy, gz) * invSpacing * 0.5f
  const VF half = hn::Set(DF(), 0.5f);
  const core::Vec3 is = in.march.invSpacing;
  return V3{hn::Mul(hn::Mul(hn::Sub(sxp, sxm), hn::Set(DF(), is.x)), half),
            hn::Mul(hn::Mul(hn::Sub(syp, sym), hn::Set(DF(), is.y)), half),
            hn::Mul(hn::Mul(hn::Sub(szp, szm), hn::Set(DF(), is.z)), half)};
}

// The same gradient for kFast: S(p + e) - S(p - e) = sum of w_corner (v(corner + e) -
// v(corner - e)) over the cell's corners (p +- e has p's weights), so each axis is one trilinear
// interpolation of eight differences; rows x-interpolated first, as lerps commute with them.
// In stored units; in.storedGradientScale carries 0.5 / spacing x the type's scale.
template <class L>
HWY_INLINE V3 cornerGradient(const MarchInputs& in, const Cell& c, const CellRows& r) {
  constexpr Arith kF = Arith::kFast;
  const L rows = rowsOf<L>(in);
  const VI dz = hn::Set(DI(), in.zBytes), o1 = hn::Add(c.off, dz);
  auto rowDx = [&](const VF* q) { return mix<kF>(hn::Sub(q[2], q[0]), hn::Sub(q[3], q[1]), c.wx); };
  const VF gx = mix<kF>(mix<kF>(rowDx(r.q00), rowDx(r.q10), c.wy),
                        mix<kF>(rowDx(r.q01), rowDx(r.q11), c.wy), c.wz);
  VF a, b, a1, b1;
  auto rowAt = [&](VF p, VF q) { return mix<kF>(p, q, c.wx); };
  rows.rowBelow(c.off, a, b);
  const VF ym0 = rowAt(a, b);
  rows.rowTwoAbove(c.off, a, b);
  const VF yp0 = rowAt(a, b);
  rows.rowBelow(o1, a, b);
  const VF ym1 = rowAt(a, b);
  rows.rowTwoAbove(o1, a, b);
  const VF yp1 = rowAt(a, b);
  const VF gy = mix<kF>(mix<kF>(hn::Sub(r.r10, ym0), hn::Sub(yp0, r.r00), c.wy),
                        mix<kF>(hn::Sub(r.r11, ym1), hn::Sub(yp1, r.r01), c.wy), c.wz);
  rows.face(hn::Sub(c.off, dz), a, b, a1, b1);
  const VF zm0 = rowAt(a, b), zm1 = rowAt(a1, b1);
  rows.face(hn::Add(o1, dz), a, b, a1, b1);
  const VF zp0 = rowAt(a, b), zp1 = rowAt(a1, b1);
  const VF gz = mix<kF>(mix<kF>(hn::Sub(r.r01, zm0), hn::Sub(r.r11, zm1), c.wy),
                        mix<kF>(hn::Sub(zp0, r.r00), hn::Sub(zp1, r.r10), c.wy), c.wz);
  const core::Vec3 k = in.storedGradientScale;
  return V3{hn::Mul(gx, hn::Set(DF(), k.x)), hn::Mul(gy, hn::Set(DF(), k.y)),
            hn::Mul(gz, hn::Set(DF(), k.z))};
}

template <class L, Arith A>
HWY_INLINE V3 gradient(const MarchInputs& in, const Cell& c, const CellRows& r) {
  if constexpr (A == Arith::kFast) return cornerGradient<L>(in, c, r);
  return exactGradient<L>(in, c, r);
}

// core::normalizeScalar then core::lookupTable's index and fraction.
struct TableAt {
  VI i4;  // 4 * entry index (floats into the Vec4 table; bytes into the 32-bit tables)
  VF f;
};
template <Arith A = Arith::kExact>
HWY_INLINE TableAt tableAt(const MarchInputs& in, VF v) {
  const DF df;
  const DI di;
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  const core::MarchParams& m = in.march;
  VF x;
  if constexpr (A == Arith::kFast) {  // ((v scale - lo) invWidth) (size - 1) as one v a + b
    x = hn::Min(hn::Max(hn::MulAdd(v, hn::Set(df, in.storedToTable.scale),
                                   hn::Set(df, in.storedToTable.offset)),
                        zero),
                hn::Set(df, float(in.tableSize - 1)));
  } else {
    VF s = hn::Min(
        hn::Max(hn::Mul(hn::Sub(v, hn::Set(df, m.windowLo)), hn::Set(df, m.windowInvWidth)), zero),
        one);
    x = hn::Mul(hn::Min(hn::Max(s, zero), one), hn::Set(df, float(in.tableSize - 1)));
  }
  const VI i = hn::Min(truncInRange(x), hn::Set(di, in.tableSize - 2));
  return TableAt{hn::ShiftLeft<2>(i), hn::Sub(x, hn::ConvertTo(df, i))};
}
// One channel of the two table entries around the lookup.
struct EntryPair {
  VF a, b;
};
HWY_INLINE EntryPair tableEntries(const MarchInputs& in, const TableAt& at, int channel) {
  const DF df;
  const float* t = &in.table[0].x + channel;
  return EntryPair{hn::GatherIndex(df, t, at.i4),
                   hn::GatherIndex(df, t, hn::Add(at.i4, hn::Set(DI(), 4)))};
}

// The opacities of the two entries (MarchInputs::alpha, one 64-bit gather of the pair per lane).
HWY_INLINE EntryPair alphaEntries(const MarchInputs& in, const TableAt& at) {
  VU a, b;
  gatherPair(reinterpret_cast<const uint32_t*>(in.alpha), at.i4, a, b);
  return EntryPair{hn::BitCast(DF(), a), hn::BitCast(DF(), b)};
}

HWY_INLINE VF lerpEntries(const EntryPair& e, VF f) {
  return lerp(e.a, e.b, f);
}
// One channel of core::lookupTable at the lookup (the float table: exact, as the reference).
HWY_INLINE VF tableChannel(const MarchInputs& in, const TableAt& at, int channel) {
  return lerpEntries(tableEntries(in, at, channel), at.f);
}

// The premultiplied rgb at the lookup from the packed colours (PackedColours): each entry's
// straight colour times its exact alpha, then lerped as core::lookupTable lerps (kFast: by the
// two weights (1 - f) alpha_a and f alpha_b).
template <Arith A>
HWY_INLINE V3 tableColour(const MarchInputs& in, const TableAt& at, const EntryPair& alpha) {
  const DF df;
  const DI di;
  VU wa, wb;
  gatherPair(in.packedRgb, at.i4, wa, wb);  // i4 = 4 i: the byte offset of entry i
  const VU m11 = hn::Set(DU(), 0x7FFu);
  auto code = [&](VU w, int c) {
    const VU q = c == 0 ? hn::And(w, m11)
                        : (c == 1 ? hn::And(hn::ShiftRight<11>(w), m11) : hn::ShiftRight<22>(w));
    return hn::ConvertTo(df, hn::BitCast(di, q));
  };
  const VF unit = hn::Set(df, 1.0f / 2047.0f);
  const VF twice = hn::Set(df, 2047.0f / 1023.0f);  // blue has half the codes
  if constexpr (A == Arith::kFast) {
    const VF ka = hn::Mul(hn::Mul(alpha.a, hn::Sub(hn::Set(df, 1.0f), at.f)), unit);
    const VF kb = hn::Mul(hn::Mul(alpha.b, at.f), unit);
    auto channel = [&](int c, VF wA, VF wB) {
      return hn::MulAdd(code(wb, c), wB, hn::Mul(code(wa, c), wA));
    };
    return V3{channel(0, ka, kb), channel(1, ka, kb),
              channel(2, hn::Mul(ka, twice), hn::Mul(kb, twice))};
  }
  const VF a = hn::Mul(alpha.a, unit);
  const VF b = hn::Mul(alpha.b, unit);
  return V3{
      lerp(hn::Mul(code(wa, 0), a), hn::Mul(code(wb, 0), b), at.f),
      lerp(hn::Mul(code(wa, 1), a), hn::Mul(code(wb, 1), b), at.f),
      lerp(hn::Mul(hn::Mul(code(wa, 2), twice), a), hn::Mul(hn::Mul(code(wb, 2), twice), b), at.f)};
}

// powf(x, e) for x in (0, 1]: by squaring when e is a whole number (the default 32: five
// multiplications, a few ulps from powf), else exp(e log x).
HWY_INLINE VF specularPower(VF x, float e) {
  const DF df;
  const int n = int(e);
  if (float(n) != e || n < 1 || n > 1024)
    return hn::Exp(df, hn::Mul(hn::Log(df, x), hn::Set(df, e)));
  VF result = hn::Set(df, 1.0f), base = x;
  for (int k = n; k > 0; k >>= 1) {
    if (k & 1) result = hn::Mul(result, base);
    if (k > 1) base = hn::Mul(base, base);
  }
  return result;
}

// The end of core::blinnPhong from n . l (diff) and n . h (nh), both clamped at 0: the specular
// term where both are positive (exp/log of powf needs nh > 0), then ambient + diffuse (flat:
// without the normal's diffuse) and specular.
template <Arith A>
HWY_INLINE V3 litColour(const core::ShadingParams& sp, const V3& c, VF alpha, MF flat, VF diff,
                        VF nh) {
  const DF df;
  const VF zero = hn::Zero(df);
  const MF lit = hn::And(hn::Gt(diff, zero), hn::Gt(nh, zero));
  const VF safe = hn::IfThenElse(lit, nh, hn::Set(df, 1.0f));
  const VF spec = hn::IfThenElseZero(lit, specularPower(safe, sp.shininess));
  const VF k = mulAdd<A>(hn::Set(df, sp.diffuse), diff, hn::Set(df, sp.ambient));
  const VF sa = hn::Mul(hn::Mul(hn::Set(df, sp.specular), spec), alpha);
  const VF kFlat = hn::Set(df, sp.ambient + sp.diffuse);
  return V3{hn::IfThenElse(flat, hn::Mul(c.x, kFlat), mulAdd<A>(c.x, k, sa)),
            hn::IfThenElse(flat, hn::Mul(c.y, kFlat), mulAdd<A>(c.y, k, sa)),
            hn::IfThenElse(flat, hn::Mul(c.z, kFlat), mulAdd<A>(c.z, k, sa))};
}

// core::blinnPhong (two-sided; flat regions get ambient + diffuse).
HWY_INLINE V3 blinnPhong(const MarchInputs& in, V3 c, VF alpha, const V3& grad, const V3& toEye,
                         const V3& toLight, const V3& half) {
  const DF df;
  const core::ShadingParams& sp = in.march.shading;
  const VF zero = hn::Zero(df);
  const VF g = hn::Sqrt(dot(grad, grad));
  const MF flat = hn::Lt(g, hn::Set(df, sp.minGradient));
  const VF inv = hn::Div(hn::Set(df, -1.0f), g);
  V3 n{hn::Mul(grad.x, inv), hn::Mul(grad.y, inv), hn::Mul(grad.z, inv)};
  const MF back = hn::Lt(dot(n, toEye), zero);
  n = V3{hn::IfThenElse(back, hn::Neg(n.x), n.x), hn::IfThenElse(back, hn::Neg(n.y), n.y),
         hn::IfThenElse(back, hn::Neg(n.z), n.z)};
  const VF diff = hn::Max(dot(n, toLight), zero);
  const VF nh = hn::Max(dot(n, half), zero);
  return litColour<Arith::kExact>(sp, c, alpha, flat, diff, nh);
}

// core::blinnPhong for kFast, the same terms without forming the normal: n = +-g / |g| (the sign
// that faces the eye, as the reference flips it), so n . v = (g . v) s with s = +-1 / |g| (a
// reciprocal square root and one Newton step); n . h raised as blinnPhong raises it.
HWY_INLINE V3 blinnPhongFast(const MarchInputs& in, V3 c, VF alpha, const V3& grad, const V3& toEye,
                             const V3& toLight, const V3& half) {
  const DF df;
  const core::ShadingParams& sp = in.march.shading;
  const VF zero = hn::Zero(df);
  const VF g2 = dotFast(grad, grad);
  const MF flat = hn::Lt(g2, hn::Set(df, sp.minGradient * sp.minGradient));
  const VF r0 = hn::ApproximateReciprocalSqrt(g2);  // Newton: r (1.5 - 0.5 g2 r^2)
  const VF r = hn::Mul(
      r0, hn::NegMulAdd(hn::Mul(hn::Set(df, 0.5f), g2), hn::Mul(r0, r0), hn::Set(df, 1.5f)));
  const VF gv = dotFast(grad, toEye);
  if (in.march.headlight) {  // light = eye = half vector: n . l = n . h = |g . v| / |g|
    // (Max, as below: 0 where g = 0 makes r infinite and the product NaN.)
    const VF diff = hn::Max(hn::Mul(hn::Abs(gv), r), zero);
    return litColour<Arith::kFast>(sp, c, alpha, flat, diff, diff);
  }
  const VF s = hn::IfThenElse(hn::Gt(gv, zero), r, hn::Neg(r));
  const VF diff = hn::Max(hn::Mul(dotFast(grad, toLight), s), zero);
  const VF nh = hn::Max(hn::Mul(dotFast(grad, half), s), zero);
  return litColour<Arith::kFast>(sp, c, alpha, flat, diff, nh);
}

template <Arith A>
HWY_INLINE V3 shade(const MarchInputs& in, V3 c, VF alpha, const V3& grad, const V3& toEye,
                    const V3& toLight, const V3& half) {
  if constexpr (A == Arith::kFast) return blinnPhongFast(in, c, alpha, grad, toEye, toLight, half);
  return blinnPhong(in, c, alpha, grad, toEye, toLight, half);
}

}  // namespace volcast::cpu::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard
