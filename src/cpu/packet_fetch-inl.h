// Per target (Highway): rows of voxels for a packet of samples, from the padded volume by
// 32-bit gathers at byte offsets. A "quad" is the four voxels x - 1 .. x + 2 of a row (a sample
// and its x-gradient), a "pair" the two voxels x, x + 1 (a sample); Rows<T> offsets address voxel
// x - 1. Values come out as stored (float(voxel)); the sampling code applies the type's scale
// (readCell: exactly where the reference sampler does, or folded into later constants).
// Included by packet_march.cpp once per target (the usual Highway include guard).
#if defined(VOLCAST_CPU_PACKET_FETCH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef VOLCAST_CPU_PACKET_FETCH_INL_H_
#undef VOLCAST_CPU_PACKET_FETCH_INL_H_
#else
#define VOLCAST_CPU_PACKET_FETCH_INL_H_
#endif

#include <hwy/highway.h>

#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace volcast::cpu::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::CappedTag<float, 16>;
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using VU = hn::Vec<DU>;
using MF = hn::Mask<DF>;

// float -> int32 by truncation, for values known to lie well inside the int32 range (clamped
// sample points, table positions, prefetch points; a NaN or overflow gives INT_MIN, which every
// caller clamps or ignores). On x86 the one instruction alone: Highway 1.0's ConvertTo adds a
// four-instruction overflow fix-up, and the march converts seven vectors a step.
HWY_INLINE VI truncInRange(VF v) {
#if HWY_TARGET <= HWY_AVX3
  return VI{_mm512_cvttps_epi32(v.raw)};
#elif HWY_TARGET == HWY_AVX2
  return VI{_mm256_cvttps_epi32(v.raw)};
#elif HWY_TARGET == HWY_SSE4 || HWY_TARGET == HWY_SSSE3
  return VI{_mm_cvttps_epi32(v.raw)};
#else
  return hn::ConvertTo(DI(), v);
#endif
}

HWY_INLINE VU gatherWord(const uint8_t* base, VI offset) {
  return hn::GatherOffset(DU(), reinterpret_cast<const uint32_t*>(base), offset);
}
HWY_INLINE VF toFloat(VU v) {
  return hn::ConvertTo(DF(), hn::BitCast(DI(), v));
}
HWY_INLINE VF toFloat(VI v) {
  return hn::ConvertTo(DF(), v);
}

// Entries i and i + 1 of a 32-bit table for every lane, from the lanes' byte offsets 4 i: one
// 64-bit gather of the pair per lane, split into the two entries. Gathers cost per element on
// the AMD cores measured (bench/cpu/NOTES.md, 14: four 64-bit elements 2.0 ns, eight 32-bit 3.5
// ns), so a pair costs about what one 32-bit gather of the same lanes does.
HWY_INLINE void gatherPair(const uint32_t* table, VI byteOffset, VU& first, VU& second) {
#if HWY_TARGET == HWY_SCALAR
  first = hn::GatherOffset(DU(), table, byteOffset);
  second = hn::GatherOffset(DU(), table, hn::Add(byteOffset, hn::Set(DI(), 4)));
#elif HWY_TARGET == HWY_AVX2
  // 32-bit offsets straight into vpgatherdq, the lanes ordered (0 1 4 5 | 2 3 6 7) first so that
  // the even/odd split (vshufps per 128-bit half) comes out in lane order: one permute of the
  // offsets instead of widening them and permuting both results.
  const __m256i order = _mm256_permute4x64_epi64(byteOffset.raw, 0xD8);
  const long long* base = reinterpret_cast<const long long*>(table);
  const __m256 lo =
      _mm256_castsi256_ps(_mm256_i32gather_epi64(base, _mm256_castsi256_si128(order), 1));
  const __m256 hi =
      _mm256_castsi256_ps(_mm256_i32gather_epi64(base, _mm256_extracti128_si256(order, 1), 1));
  first = VU{_mm256_castps_si256(_mm256_shuffle_ps(lo, hi, 0x88))};
  second = VU{_mm256_castps_si256(_mm256_shuffle_ps(lo, hi, 0xDD))};
#else
  const hn::Half<DI> dh;
  const hn::Rebind<int64_t, decltype(dh)> d64;
  const hn::RebindToUnsigned<decltype(d64)> du64;
  const uint64_t* base = reinterpret_cast<const uint64_t*>(table);
  const auto lo = hn::GatherOffset(du64, base, hn::PromoteTo(d64, hn::LowerHalf(dh, byteOffset)));
  const auto hi = hn::GatherOffset(du64, base, hn::PromoteTo(d64, hn::UpperHalf(dh, byteOffset)));
  first = hn::ConcatEven(DU(), hn::BitCast(DU(), hi), hn::BitCast(DU(), lo));
  second = hn::ConcatOdd(DU(), hn::BitCast(DU(), hi), hn::BitCast(DU(), lo));
#endif
}

// Byte i (u8), half i (16-bit) or the word (f32) of gathered words, as float.
HWY_INLINE VF byteOf(VU w, int i) {
  const VU v = i == 3 ? hn::ShiftRightSame(w, 24)
                      : hn::And(hn::ShiftRightSame(w, 8 * i), hn::Set(DU(), 0xFFu));
  return toFloat(v);
}

template <class T>
struct Rows;

template <>
struct Rows<uint8_t> {
  static HWY_INLINE void quad(const uint8_t* base, VI off, VF q[4]) {
    const VU w = gatherWord(base, off);
    for (int i = 0; i < 4; ++i)
      q[i] = byteOf(w, i);
  }
  static HWY_INLINE void pair(const uint8_t* base, VI off, VF& a, VF& b) {
    const VU w = gatherWord(base, off);
    a = byteOf(w, 1);
    b = byteOf(w, 2);
  }
};

// 16-bit voxels: two to a 32-bit word, split by Half<T> (zero- or sign-extending).
template <class T>
struct Half;
template <>
struct Half<uint16_t> {
  static HWY_INLINE void split(VU w, VF& lo, VF& hi) {
    lo = toFloat(hn::And(w, hn::Set(DU(), 0xFFFFu)));
    hi = toFloat(hn::ShiftRight<16>(w));
  }
};
template <>
struct Half<int16_t> {
  static HWY_INLINE void split(VU w, VF& lo, VF& hi) {
    const VI v = hn::BitCast(DI(), w);
    lo = toFloat(hn::ShiftRight<16>(hn::ShiftLeft<16>(v)));  // arithmetic: sign-extends
    hi = toFloat(hn::ShiftRight<16>(v));
  }
};

template <class T>
struct Rows16 {
  static HWY_INLINE void quad(const uint8_t* base, VI off, VF q[4]) {
    Half<T>::split(gatherWord(base, off), q[0], q[1]);
    Half<T>::split(gatherWord(base, hn::Add(off, hn::Set(DI(), 4))), q[2], q[3]);
  }
  static HWY_INLINE void pair(const uint8_t* base, VI off, VF& a, VF& b) {
    Half<T>::split(gatherWord(base, hn::Add(off, hn::Set(DI(), 2))), a, b);
  }
};
template <>
struct Rows<uint16_t> : Rows16<uint16_t> {};
template <>
struct Rows<int16_t> : Rows16<int16_t> {};

template <>
struct Rows<float> {
  static HWY_INLINE VF at(const uint8_t* base, VI off, int bytes) {
    return hn::GatherOffset(DF(), reinterpret_cast<const float*>(base),
                            hn::Add(off, hn::Set(DI(), bytes)));
  }
  static HWY_INLINE void quad(const uint8_t* base, VI off, VF q[4]) {
    for (int i = 0; i < 4; ++i)
      q[i] = at(base, off, 4 * i);
  }
  static HWY_INLINE void pair(const uint8_t* base, VI off, VF& a, VF& b) {
    a = at(base, off, 4);
    b = at(base, off, 8);
  }
};

// The two layouts of PaddedVolume, each giving a cell's rows to the sampling code: the face of
// the cell at one slice (rows y and y + 1 at x and x + 1), the same rows at x - 1 .. x + 2, and
// the rows y - 1 and y + 2 at x and x + 1. `off` is the cell's base offset (MarchInputs::bias).

// Linear (16- and 32-bit voxels): off addresses voxel (x - 1, y, z).
template <class T>
struct LinearRows {
  VI dy;
  const uint8_t* base;
  HWY_INLINE void face(VI off, VF& a0, VF& b0, VF& a1, VF& b1) const {
    Rows<T>::pair(base, off, a0, b0);
    Rows<T>::pair(base, hn::Add(off, dy), a1, b1);
  }
  HWY_INLINE void faceQuads(VI off, VF q0[4], VF q1[4]) const {
    Rows<T>::quad(base, off, q0);
    Rows<T>::quad(base, hn::Add(off, dy), q1);
  }
  HWY_INLINE void rowBelow(VI off, VF& a, VF& b) const {
    Rows<T>::pair(base, hn::Sub(off, dy), a, b);
  }
  HWY_INLINE void rowTwoAbove(VI off, VF& a, VF& b) const {
    Rows<T>::pair(base, hn::Add(off, hn::Add(dy, dy)), a, b);
  }
};

// PairedRows (u8): off addresses the pair (x, y, z); a word holds
// v(x, y), v(x, y + 1), v(x + 1, y), v(x + 1, y + 1).
struct PairedRows {
  VI dy;
  const uint8_t* base;
  HWY_INLINE void face(VI off, VF& a0, VF& b0, VF& a1, VF& b1) const {
    const VU w = gatherWord(base, off);
    a0 = byteOf(w, 0);
    a1 = byteOf(w, 1);
    b0 = byteOf(w, 2);
    b1 = byteOf(w, 3);
  }
  HWY_INLINE void faceQuads(VI off, VF q0[4], VF q1[4]) const {
    const VI two = hn::Set(DI(), 2);
    const VU lo = gatherWord(base, hn::Sub(off, two)), hi = gatherWord(base, hn::Add(off, two));
    q0[0] = byteOf(lo, 0);
    q1[0] = byteOf(lo, 1);
    q0[1] = byteOf(lo, 2);
    q1[1] = byteOf(lo, 3);
    q0[2] = byteOf(hi, 0);
    q1[2] = byteOf(hi, 1);
    q0[3] = byteOf(hi, 2);
    q1[3] = byteOf(hi, 3);
  }
  HWY_INLINE void rowBelow(VI off, VF& a, VF& b) const {  // the pair row y - 1: its first row
    const VU w = gatherWord(base, hn::Sub(off, dy));
    a = byteOf(w, 0);
    b = byteOf(w, 2);
  }
  HWY_INLINE void rowTwoAbove(VI off, VF& a, VF& b) const {  // the pair row y + 1: its second row
    const VU w = gatherWord(base, hn::Add(off, dy));
    a = byteOf(w, 1);
    b = byteOf(w, 3);
  }
};

}  // namespace volcast::cpu::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard
