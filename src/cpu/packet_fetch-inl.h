// Per target (Highway): rows of voxels for a packet of samples, from the padded volume by
// 32-bit gathers at byte offsets. A "quad" is the four voxels x - 1 .. x + 2 of a row (a sample
// and its x-gradient), a "pair" the two voxels x, x + 1 (a sample); offsets address voxel x - 1.
// Values come out as the reference sampler reads them: float(voxel) * scale.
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

HWY_INLINE VU gatherWord(const uint8_t* base, VI offset) {
  return hn::GatherOffset(DU(), reinterpret_cast<const uint32_t*>(base), offset);
}
HWY_INLINE VF toFloat(VU v, VF scale) {
  return hn::Mul(hn::ConvertTo(DF(), hn::BitCast(DI(), v)), scale);
}
HWY_INLINE VF toFloat(VI v, VF scale) {
  return hn::Mul(hn::ConvertTo(DF(), v), scale);
}

template <class T>
struct Rows;

template <>
struct Rows<uint8_t> {
  static HWY_INLINE void quad(const uint8_t* base, VI off, VF s, VF q[4]) {
    const VU w = gatherWord(base, off), m = hn::Set(DU(), 0xFFu);
    q[0] = toFloat(hn::And(w, m), s);
    q[1] = toFloat(hn::And(hn::ShiftRight<8>(w), m), s);
    q[2] = toFloat(hn::And(hn::ShiftRight<16>(w), m), s);
    q[3] = toFloat(hn::ShiftRight<24>(w), s);
  }
  static HWY_INLINE void pair(const uint8_t* base, VI off, VF s, VF& a, VF& b) {
    const VU w = gatherWord(base, off), m = hn::Set(DU(), 0xFFu);
    a = toFloat(hn::And(hn::ShiftRight<8>(w), m), s);
    b = toFloat(hn::And(hn::ShiftRight<16>(w), m), s);
  }
};

template <>
struct Rows<uint16_t> {
  static HWY_INLINE void split(VU w, VF s, VF& lo, VF& hi) {
    lo = toFloat(hn::And(w, hn::Set(DU(), 0xFFFFu)), s);
    hi = toFloat(hn::ShiftRight<16>(w), s);
  }
  static HWY_INLINE void quad(const uint8_t* base, VI off, VF s, VF q[4]) {
    split(gatherWord(base, off), s, q[0], q[1]);
    split(gatherWord(base, hn::Add(off, hn::Set(DI(), 4))), s, q[2], q[3]);
  }
  static HWY_INLINE void pair(const uint8_t* base, VI off, VF s, VF& a, VF& b) {
    split(gatherWord(base, hn::Add(off, hn::Set(DI(), 2))), s, a, b);
  }
};

template <>
struct Rows<int16_t> {
  static HWY_INLINE void split(VU w, VF s, VF& lo, VF& hi) {
    const VI v = hn::BitCast(DI(), w);
    lo = toFloat(hn::ShiftRight<16>(hn::ShiftLeft<16>(v)), s);  // arithmetic: sign-extends
    hi = toFloat(hn::ShiftRight<16>(v), s);
  }
  static HWY_INLINE void quad(const uint8_t* base, VI off, VF s, VF q[4]) {
    split(gatherWord(base, off), s, q[0], q[1]);
    split(gatherWord(base, hn::Add(off, hn::Set(DI(), 4))), s, q[2], q[3]);
  }
  static HWY_INLINE void pair(const uint8_t* base, VI off, VF s, VF& a, VF& b) {
    split(gatherWord(base, hn::Add(off, hn::Set(DI(), 2))), s, a, b);
  }
};

template <>
struct Rows<float> {
  static HWY_INLINE VF at(const uint8_t* base, VI off, int bytes, VF s) {
    const VF v = hn::GatherOffset(DF(), reinterpret_cast<const float*>(base),
                                  hn::Add(off, hn::Set(DI(), bytes)));
    return hn::Mul(v, s);
  }
  static HWY_INLINE void quad(const uint8_t* base, VI off, VF s, VF q[4]) {
    for (int i = 0; i < 4; ++i)
      q[i] = at(base, off, 4 * i, s);
  }
  static HWY_INLINE void pair(const uint8_t* base, VI off, VF s, VF& a, VF& b) {
    a = at(base, off, 4, s);
    b = at(base, off, 8, s);
  }
};

}  // namespace volcast::cpu::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard
