// The fast path's march (SIMD across the rays of a packet, Highway with runtime dispatch): the
// loop of core::renderPixelFromSegments / core::marchSegment run for every lane at once. All
// lanes step through the same lattice index k of the packet's shared segments; a lane takes the
// sample k when k lies in its own [kBegin, kEnd] of the segment and it is not done, exactly the
// samples the reference takes for that pixel. Where every active lane's sample falls in a leaf of
// the skip grid that cannot change the image, the packet jumps to the first lattice index past
// those leaves (see the exactness argument at skipTo).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "cpu/packet_march.cpp"
#include <hwy/cache_control.h>
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <climits>
#include <cstdint>

#include "cpu/packet.h"
#include "cpu/packet_kernel.h"
#include "cpu/packet_sample-inl.h"
#include "cpu/skip_grid.h"

HWY_BEFORE_NAMESPACE();
namespace volcast::cpu::HWY_NAMESPACE {

enum Kind { kDvrFlat, kDvrShaded, kMip, kIso };

HWY_INLINE int laneMin(VI v, hn::Mask<DI> m) {
  return hn::GetLane(hn::MinOfLanes(DI(), hn::IfThenElse(m, v, hn::Set(DI(), INT_MAX))));
}
HWY_INLINE int laneMax(VI v, hn::Mask<DI> m) {
  return hn::GetLane(hn::MaxOfLanes(DI(), hn::IfThenElse(m, v, hn::Set(DI(), INT_MIN))));
}
HWY_INLINE hn::Mask<DI> toI(MF m) {
  return hn::RebindMask(DI(), m);
}
HWY_INLINE MF toF(hn::Mask<DI> m) {
  return hn::RebindMask(DF(), m);
}

// The lanes' rays, loaded once per packet.
struct Lanes {
  V3 o, d, toEye, toLight, half;  // o: on the lattice (core::samplePoint)
  V3 shift, oNode;                // MarchParams::latticeShift; o - shift, for the skip grid
  V3 invD;  // 1 / d, clamped to +-1e30 (an axis the ray does not move along: +-1e30)
  VF t0, t1, tBase, delta, dt, invDt;
  MF live;
};

HWY_INLINE Lanes loadLanes(const PacketRays& r, const core::MarchParams& m) {
  const DF df;
  const float dt = m.dt;
  const bool shading = marchShades(m);
  Lanes l;
  l.o = V3{hn::Load(df, r.ox), hn::Load(df, r.oy), hn::Load(df, r.oz)};
  const core::Vec3 s = m.latticeShift;
  l.shift = V3{hn::Set(df, s.x), hn::Set(df, s.y), hn::Set(df, s.z)};
  l.oNode = V3{hn::Sub(l.o.x, l.shift.x), hn::Sub(l.o.y, l.shift.y), hn::Sub(l.o.z, l.shift.z)};
  l.d = V3{hn::Load(df, r.dx), hn::Load(df, r.dy), hn::Load(df, r.dz)};
  if (shading) {
    l.toEye = V3{hn::Load(df, r.ex), hn::Load(df, r.ey), hn::Load(df, r.ez)};
    l.toLight = V3{hn::Load(df, r.lx), hn::Load(df, r.ly), hn::Load(df, r.lz)};
    l.half = V3{hn::Load(df, r.hx), hn::Load(df, r.hy), hn::Load(df, r.hz)};
  }
  l.t0 = hn::Load(df, r.t0);
  l.t1 = hn::Load(df, r.t1);
  l.tBase = hn::Load(df, r.tBase);
  l.delta = hn::Load(df, r.delta);
  l.dt = hn::Set(df, dt);
  l.invDt = hn::Set(df, 1.0f / dt);
  // 1 / d (setupPacket's) clamped to +-1e30: finite, so that the slab test of skipping needs no
  // case for an axis the ray does not move along (0 x invD stays 0; bounds stay below 3.4e38).
  const VF big = hn::Set(df, 1.0e30f);
  auto clamped = [&](const float* inv) {
    return hn::Min(hn::Max(hn::Load(df, inv), hn::Neg(big)), big);
  };
  l.invD = V3{clamped(r.idx), clamped(r.idy), clamped(r.idz)};
  l.live = toF(hn::Ne(hn::Load(DI(), r.live), hn::Zero(DI())));
  return l;
}

// The lanes' sample points at lattice index k: t = tBase + k dt, p = o + d t - shift (the
// reference's core::samplePoint).
HWY_INLINE VF timeAt(const Lanes& l, int k) {
  return hn::Add(l.tBase, hn::Mul(hn::Set(DF(), float(k)), l.dt));
}
// kShift: the frame is a part's (a nonzero shift). Only then are the subtractions made: on every
// sample of a whole volume's frame they cost 2 % (unshaded DVR and MIP; NOTES.md, 24).
template <bool kShift>
HWY_INLINE Cell cellAtTime(const MarchInputs& in, const Lanes& l, VF t) {
  const V3 p{hn::Add(l.o.x, hn::Mul(l.d.x, t)), hn::Add(l.o.y, hn::Mul(l.d.y, t)),
             hn::Add(l.o.z, hn::Mul(l.d.z, t))};
  if constexpr (!kShift) return cellAt(in, p.x, p.y, p.z);
  return cellAt(in, hn::Sub(p.x, l.shift.x), hn::Sub(p.y, l.shift.y), hn::Sub(p.z, l.shift.z));
}

// A leaf's byte (SkipGrid::cls[0]: its class and coarsest empty level), by 32-bit gathers.
HWY_INLINE VI leafIndex(const MarchInputs& in, VI x, VI y, VI z) {
  const DI di;
  const core::Int3 d = in.skipDims;
  return hn::Add(hn::Mul(hn::Add(hn::Mul(z, hn::Set(di, d.y)), y), hn::Set(di, d.x)), x);
}
HWY_INLINE VI leafByte(const MarchInputs& in, VI idx) {
  return hn::BitCast(DI(), hn::And(gatherWord(in.skip, idx), hn::Set(DU(), 0xFFu)));
}

// The leaf (level-0 node) of each lane's sample: its clamped cell >> log2 B, clamped to the grid.
HWY_INLINE void leafOf(const MarchInputs& in, const Cell& c, VI leaf[3]) {
  const DI di;
  const VI z = hn::Zero(di);
  const core::Int3 d = in.skipDims;
  leaf[0] = hn::Min(hn::ShiftRightSame(hn::Max(c.ix, z), in.skipShift), hn::Set(di, d.x - 1));
  leaf[1] = hn::Min(hn::ShiftRightSame(hn::Max(c.iy, z), in.skipShift), hn::Set(di, d.y - 1));
  leaf[2] = hn::Min(hn::ShiftRightSame(hn::Max(c.iz, z), in.skipShift), hn::Set(di, d.z - 1));
}

// One axis of the slab test against the lane's node box shrunk by delta. node: the node index
// on this axis at the lane's level, side: log2 of the node side, last: the level's last index
// (nodes at either end of the grid reach to infinity there: clamped cells fall into them).
// invD is finite (Lanes::invD), so an axis the ray does not move along gives +-huge bounds
// around o inside the slab (no constraint) and none that holds outside it.
HWY_INLINE void nodeSlab(VI node, VI side, VI last, VF o, VF invD, VF delta, VF& enter, VF& exit) {
  const DF df;
  const DI di;
  const VF inf = hn::Set(df, 3.0e38f);
  const VF lo0 = hn::ConvertTo(df, (node << side));
  const VF hi0 = hn::ConvertTo(df, (hn::Add(node, hn::Set(di, 1)) << side));
  const VF lo = hn::IfThenElse(toF(hn::Eq(node, hn::Zero(di))), hn::Neg(inf), hn::Add(lo0, delta));
  const VF hi = hn::IfThenElse(toF(hn::Eq(node, last)), inf, hn::Sub(hi0, delta));
  const VF ta = hn::Mul(hn::Sub(lo, o), invD), tb = hn::Mul(hn::Sub(hi, o), invD);
  enter = hn::Max(enter, hn::Min(ta, tb));
  exit = hn::Min(exit, hn::Max(ta, tb));
}

// Why skipping is exact: every lane that takes sample k has it in a leaf of class != kNeeded
// (checked on the very position the sample would be read at), and so in every coarser node
// holding that leaf that is not kNeeded either. Its later samples up to the exit of the
// coarsest such node's box shrunk by delta -- the rounding allowance of positions, far above the
// few ulps by which a computed sample point and a slab parameter can be off -- lie in the same
// node when sample k itself lies in the shrunk box; otherwise only sample k is skipped. DVR:
// those samples have zero opacity and the reference composites nothing for them; MIP: they are
// below every visible value, so the visible maximum (or the background) is unchanged; iso: they
// lie on the side of the iso value of the lane's previous sample (checked), so no crossing is
// among them, and the lane's previous sample becomes the last of them with that side.
// level: per lane, that coarsest level (SkipGrid's bits 2-4 of the leaf). A level's node count
// per axis is ceil(leaves / 2^level), so its last index is (leaves - 1) >> level.
HWY_INLINE int skipTo(const MarchInputs& in, const Lanes& l, const VI leaf[3], VI level, VF t,
                      MF act, int k) {
  const DF df;
  const DI di;
  const VI side = hn::Add(level, hn::Set(di, in.skipShift));
  VF enter = hn::Set(df, -3.0e38f), exit = hn::Set(df, 3.0e38f);
  const VF o[3] = {l.oNode.x, l.oNode.y, l.oNode.z}, inv[3] = {l.invD.x, l.invD.y, l.invD.z};
  for (int a = 0; a < 3; ++a) {
    const VI last = hn::Set(di, (&in.skipDims.x)[a] - 1) >> level;
    nodeSlab((leaf[a] >> level), side, last, o[a], inv[a], l.delta, enter, exit);
  }
  const VF q = hn::Min(hn::Ceil(hn::Mul(hn::Sub(exit, l.tBase), l.invDt)), hn::Set(df, 1.0e9f));
  const VI next = hn::Max(hn::ConvertTo(di, q), hn::Set(di, k + 1));
  const MF inside = hn::Le(enter, t);
  const VI jump = hn::IfThenElse(toI(inside), next, hn::Set(di, k + 1));
  return laneMin(jump, toI(act));
}

// Prefetches the cells kPrefetchSteps lattice steps ahead for four of the packet's lanes (its
// first and last, two between): a ray that crosses slices leaves the hardware prefetchers
// behind. Measured (NOTES.md): 10-16 % off a frame; 3, 6 or 12 steps ahead make no difference.
// The cell ahead is this one's offset plus the lane's displacement over those steps rounded to
// whole voxels (aheadBytes): within a voxel of the exact cell, which is all a prefetch needs.
constexpr float kPrefetchSteps = 6;
HWY_INLINE VI aheadBytes(const MarchInputs& in, const Lanes& l, float dt) {
  const DF df;
  const DI di;
  const VF s = hn::Set(df, kPrefetchSteps * dt);
  auto voxels = [&](VF d) { return hn::NearestInt(hn::Mul(d, s)); };
  return hn::Add(hn::Add(hn::Mul(voxels(l.d.z), hn::Set(di, in.zBytes)),
                         hn::Mul(voxels(l.d.y), hn::Set(di, in.yBytes))),
                 hn::Mul(voxels(l.d.x), hn::Set(di, in.xBytes)));
}
// kGradient (shaded DVR): also the rows a gradient reads beyond the cell's own, the slices z - 1
// and z + 2 and the rows y - 1 (at z) and y + 2 (at z + 1): shaded 1.28 voxels -5 %, 0.5 -1.5 %
// (NOTES.md, 22).
template <bool kGradient>
HWY_INLINE void prefetchAhead(const MarchInputs& in, VI cellOffset, VI ahead) {
  const DI di;
  alignas(64) int32_t o[kMaxLanes];
  hn::Store(hn::Add(cellOffset, ahead), di, o);
  const uintptr_t base = reinterpret_cast<uintptr_t>(in.voxels);
  const int last = int(hn::Lanes(di)) - 1;
  for (const int j : {0, last / 3, 2 * last / 3, last}) {
    const uintptr_t at = base + uintptr_t(int64_t(o[j]));
    hwy::Prefetch(reinterpret_cast<const uint8_t*>(at));
    hwy::Prefetch(reinterpret_cast<const uint8_t*>(at + in.zBytes));
    if (kGradient) {
      hwy::Prefetch(reinterpret_cast<const uint8_t*>(at - in.zBytes));
      hwy::Prefetch(reinterpret_cast<const uint8_t*>(at + 2 * in.zBytes));
      hwy::Prefetch(reinterpret_cast<const uint8_t*>(at - in.yBytes));
      hwy::Prefetch(reinterpret_cast<const uint8_t*>(at + in.yBytes + in.zBytes));
    }
  }
}

// core::interpolateCrossing per lane, in its operations and order.
HWY_INLINE VF interpolateCrossing(VF ta, VF va, VF tb, VF vb, VF iso) {
  const DF df;
  const VF dv = hn::Sub(vb, va);
  const VF ratio = hn::Min(hn::Max(hn::Div(hn::Sub(iso, va), dv), hn::Zero(df)), hn::Set(df, 1.0f));
  const VF f = hn::IfThenElse(hn::Ne(dv, hn::Zero(df)), ratio, hn::Set(df, 0.5f));
  return hn::Add(ta, hn::Mul(f, hn::Sub(tb, ta)));
}

// core::isoHit for every lane that crossed the iso value between ta (value va) and tb (value
// vb), all at once: the same refinement (core::refineCrossing), the TF at the iso value made
// opaque, shaded at the refined point. The reference's operations in its order, so the hit is its
// bit for bit. Other lanes read clamped cells and are discarded by the caller.
template <class L, bool kShift>
HWY_INLINE V3 isoHits(const MarchInputs& in, const Lanes& l, VF ta, VF va, VF tb, VF vb) {
  const DF df;
  const VF iso = hn::Set(df, in.march.isoValue), half = hn::Set(df, 0.5f);
  const MF aBelow = hn::Lt(va, iso);
  CellRows r;
  for (int i = 0; i < in.march.bisectionSteps; ++i) {
    const VF tm = hn::Mul(half, hn::Add(ta, tb));
    readCell<L, false, Arith::kExact>(in, cellAtTime<kShift>(in, l, tm), r);
    const MF sameSide = hn::Not(hn::Xor(hn::Lt(r.value, iso), aBelow));
    ta = hn::IfThenElse(sameSide, tm, ta);
    va = hn::IfThenElse(sameSide, r.value, va);
    tb = hn::IfThenElse(sameSide, tb, tm);
    vb = hn::IfThenElse(sameSide, vb, r.value);
  }
  const VF th = interpolateCrossing(ta, va, tb, vb, iso);
  const TableAt at = tableAt(in, iso);
  const V3 rgb{tableChannel(in, at, 0), tableChannel(in, at, 1), tableChannel(in, at, 2)};
  if (!in.march.shading.enabled) return rgb;
  const Cell c = cellAtTime<kShift>(in, l, th);
  readCell<L, true, Arith::kExact>(in, c, r);
  const V3 g = gradient<L, Arith::kExact>(in, c, r);
  return blinnPhong(in, rgb, hn::Set(df, 1.0f), g, l.toEye, l.toLight, l.half);
}

template <class L, int kKind, bool kShift>
HWY_NOINLINE void marchKind(const MarchInputs& in, const PacketRays& rays,
                            const core::RaySegment* segs, int count, PacketState& out) {
  const DF df;
  const DI di;
  const core::MarchParams& m = in.march;
  const Lanes l = loadLanes(rays, m);
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  const VF iso = hn::Set(df, m.isoValue), term = hn::Set(df, m.termination);
  VF ar = zero, ag = zero, ab = zero, aa = zero;
  VF maxV = hn::Set(df, -3.0e38f), prevV = zero;
  VF crossTa = zero, crossVa = zero, crossTb = zero, crossVb = zero;
  VI nextK = hn::Set(di, -2147483647), prevK = hn::Set(di, -2147483647);
  MF sampled = hn::FirstN(df, 0);  // lanes that took a sample (MIP's finish needs it)
  int64_t samples = 0, skipped = 0;
  MF done = hn::Not(l.live), crossed = hn::FirstN(df, 0);
  const bool skipping = in.skip != nullptr;
  const VI ahead = aheadBytes(in, l, m.dt);
  const VF visibleLo = hn::Set(df, in.visibleLo), visibleHi = hn::Set(df, in.visibleHi);
  out.steps = 0;
  bool checkSkip = true;  // DVR: only while the last samples composited nothing
  VI checkedLeaf = hn::Set(di, -1), checkedClass = hn::Zero(di);  // the last leaf classes read
  // Software pipelining (DVR): the cell of sample k + 1 is read before sample k is classified, so
  // its gathers overlap the TF lookups and compositing of k (one step's chain of dependent
  // gathers is longer than the core's out-of-order window reaches; measured in NOTES.md, 13).
  // A sample's cell depends on k alone, so a read-ahead cell is valid whenever k comes next, in
  // any segment. MIP and iso classify nothing per sample and measured slower with it.
  constexpr bool kQuads = kKind == kDvrShaded;
  constexpr bool kDvr = kKind == kDvrFlat || kKind == kDvrShaded;
  constexpr Arith kA = kDvr ? Arith::kFast : Arith::kExact;  // see Arith
  int kReady = INT_MIN;
  Cell cReady{};
  CellRows rReady{};
  // Keep these two shapes: `r = ready ? rReady : readCellNow(c)` and readAhead's out-parameter
  // read into rReady. Writing readCell as a function returning CellRows, or the choice as an
  // if/else, measured 2-4 % slower in DVR (NOTES.md, 15).
  auto readCellNow = [&](const Cell& at) {
    CellRows rows;
    readCell<L, kQuads, kA>(in, at, rows);
    return rows;
  };
  auto readAhead = [&](int kNow) {
    cReady = cellAtTime<kShift>(in, l, timeAt(l, kNow + 1));
    readCell<L, kQuads, kA>(in, cReady, rReady);
    kReady = kNow + 1;
  };

  for (int s = 0; s < count && !hn::AllTrue(df, done); ++s) {
    const VF t0 = hn::Max(hn::Set(df, segs[s].t0), l.t0),
             t1 = hn::Min(hn::Set(df, segs[s].t1), l.t1);
    const MF valid = hn::AndNot(done, hn::Le(t0, t1));
    if (hn::AllFalse(df, valid)) continue;
    const VI kb = hn::Max(hn::ConvertTo(di, hn::Ceil(hn::Div(hn::Sub(t0, l.tBase), l.dt))), nextK);
    const VI ke = hn::ConvertTo(di, hn::Floor(hn::Div(hn::Sub(t1, l.tBase), l.dt)));
    int k = laneMin(kb, toI(valid));
    const int kHi = laneMax(ke, toI(valid));
    while (k <= kHi) {
      const VI kv = hn::Set(di, k);
      const MF inRange = toF(hn::Not(hn::Or(hn::Gt(kb, kv), hn::Gt(kv, ke))));
      const MF act = hn::AndNot(done, hn::And(valid, inRange));
      if (hn::AllFalse(df, act)) {  // the live lanes start later or have finished
        const auto pending = hn::And(toI(hn::AndNot(done, valid)), hn::Gt(kb, kv));
        if (hn::AllFalse(di, pending)) break;
        k = laneMin(kb, pending);
        continue;
      }
      const VF t = timeAt(l, k);
      const bool ready = kReady == k;
      const Cell c = ready ? cReady : cellAtTime<kShift>(in, l, t);
      if (skipping && checkSkip) {
        VI leaf[3];
        leafOf(in, c, leaf);
        // A ray stays in a leaf for several steps: the classes of the last check are reused
        // while every active lane is still in the leaf it was in then.
        const VI idx = leafIndex(in, leaf[0], leaf[1], leaf[2]);
        if (!hn::AllTrue(di, hn::Or(hn::Eq(idx, checkedLeaf), hn::Not(toI(act))))) {
          checkedLeaf = idx;
          checkedClass = leafByte(in, idx);
        }
        const VI cls = hn::And(checkedClass, hn::Set(di, SkipGrid::kClassMask));
        auto can = hn::Ne(cls, hn::Zero(di));
        if (kKind == kIso) {  // a lane whose previous sample is on the other side must look
          const auto below = hn::Eq(cls, hn::Set(di, SkipGrid::kSkipBelow));
          const auto prevBelow = toI(hn::Lt(prevV, iso));
          const auto consecutive = hn::Eq(prevK, hn::Sub(kv, hn::Set(di, 1)));
          const auto sameSide = hn::Not(hn::Xor(below, prevBelow));
          can = hn::And(can, hn::Or(hn::Not(consecutive), sameSide));
        }
        if (hn::AllTrue(di, hn::Or(can, hn::Not(toI(act))))) {
          const VI coarsest = hn::ShiftRight<SkipGrid::kCoarsestShift>(checkedClass);
          int next = skipTo(in, l, leaf, coarsest, t, act, k);
          const auto pending = hn::And(toI(hn::AndNot(done, valid)), hn::Gt(kb, kv));
          if (!hn::AllFalse(di, pending)) next = std::min(next, laneMin(kb, pending));
          const auto a = toI(act);
          const VI last = hn::Min(hn::Set(di, next - 1), ke);
          skipped += hn::GetLane(hn::SumOfLanes(
              di, hn::IfThenElseZero(a, hn::Add(hn::Sub(last, kv), hn::Set(di, 1)))));
          if (kKind == kIso) {
            prevK = hn::IfThenElse(a, last, prevK);
            const VF side = hn::IfThenElse(toF(hn::Eq(cls, hn::Set(di, SkipGrid::kSkipBelow))),
                                           hn::Set(df, -3.0e38f), hn::Set(df, 3.0e38f));
            prevV = hn::IfThenElse(act, side, prevV);
          }
          k = next;
          continue;
        }
      }
      prefetchAhead<kKind == kDvrShaded>(in, c.off, ahead);
      samples += int64_t(hn::CountTrue(df, act));
      if (kKind == kMip) sampled = hn::Or(sampled, act);
      ++out.steps;
      if (kKind == kDvrFlat || kKind == kDvrShaded) {
        const CellRows r = ready ? rReady : readCellNow(c);
        readAhead(k);
        // Values the range table proves invisible need no lookup (their opacity is 0).
        const MF maybe =
            hn::And(act, hn::And(hn::Ge(r.value, visibleLo), hn::Le(r.value, visibleHi)));
        checkSkip = true;
        if (!hn::AllFalse(df, maybe)) {
          const TableAt at = tableAt<kA>(in, r.value);
          const EntryPair alphas = alphaEntries(in, at);
          const VF alpha = mix<kA>(alphas.a, alphas.b, at.f);
          const MF paint = hn::And(act, hn::Gt(alpha, zero));
          checkSkip = hn::AllFalse(df, paint);
          if (!checkSkip) {
            V3 rgb = tableColour<kA>(in, at, alphas);
            if (kKind == kDvrShaded) {
              const V3 g = gradient<L, kA>(in, c, r);
              rgb = shade<kA>(in, rgb, alpha, g, l.toEye, l.toLight, l.half);
            }
            const VF w = hn::Sub(one, aa);  // core::compositeFrontToBack
            ar = hn::IfThenElse(paint, hn::MulAdd(w, rgb.x, ar), ar);
            ag = hn::IfThenElse(paint, hn::MulAdd(w, rgb.y, ag), ag);
            ab = hn::IfThenElse(paint, hn::MulAdd(w, rgb.z, ab), ab);
            aa = hn::IfThenElse(paint, hn::MulAdd(w, alpha, aa), aa);
            done = hn::Or(done, hn::And(paint, hn::Ge(aa, term)));
          }
        }
      } else if (kKind == kMip) {
        const CellRows r = readCellNow(c);
        maxV = hn::IfThenElse(act, hn::Max(maxV, r.value), maxV);
      } else {
        const CellRows r = readCellNow(c);
        const VF v = r.value;
        const auto consecutive = toF(hn::Eq(prevK, hn::Sub(kv, hn::Set(di, 1))));
        const MF flips = hn::Xor(hn::Lt(prevV, iso), hn::Lt(v, iso));
        const MF cross = hn::And(act, hn::And(consecutive, flips));
        if (!hn::AllFalse(df, cross)) {
          crossTa = hn::IfThenElse(cross, hn::Sub(t, l.dt), crossTa);
          crossVa = hn::IfThenElse(cross, prevV, crossVa);
          crossTb = hn::IfThenElse(cross, t, crossTb);
          crossVb = hn::IfThenElse(cross, v, crossVb);
          crossed = hn::Or(crossed, cross);
          done = hn::Or(done, cross);
        }
        const MF keep = hn::AndNot(cross, act);
        prevK = hn::IfThenElse(toI(keep), kv, prevK);
        prevV = hn::IfThenElse(keep, v, prevV);
      }
      ++k;
    }
    nextK = hn::IfThenElse(toI(valid), hn::Max(kb, hn::Add(ke, hn::Set(di, 1))), nextK);
  }
  if (kKind == kMip) {  // core::finishRay: the TF at the maximum, when any sample was taken
    const MF any = sampled;
    const TableAt at = tableAt(in, maxV);
    ar = hn::IfThenElseZero(any, tableChannel(in, at, 0));
    ag = hn::IfThenElseZero(any, tableChannel(in, at, 1));
    ab = hn::IfThenElseZero(any, tableChannel(in, at, 2));
    aa = hn::IfThenElseZero(any, tableChannel(in, at, 3));
  }
  if (kKind == kIso && !hn::AllFalse(df, crossed)) {
    const V3 hit = isoHits<L, kShift>(in, l, crossTa, crossVa, crossTb, crossVb);
    ar = hn::IfThenElse(crossed, hit.x, ar);
    ag = hn::IfThenElse(crossed, hit.y, ag);
    ab = hn::IfThenElse(crossed, hit.z, ab);
    aa = hn::IfThenElse(crossed, one, aa);
  }
  const core::Vec4 bg = in.background;  // core::overBackground
  const VF w = hn::Sub(one, aa);
  hn::StoreInterleaved4(hn::Add(ar, hn::Mul(w, hn::Set(df, bg.x))),
                        hn::Add(ag, hn::Mul(w, hn::Set(df, bg.y))),
                        hn::Add(ab, hn::Mul(w, hn::Set(df, bg.z))),
                        hn::Add(aa, hn::Mul(w, hn::Set(df, bg.w))), df, out.rgba);
  out.samples = samples;
  out.skipped = skipped;
}

template <class L, bool kShift>
void marchShifted(const MarchInputs& in, const PacketRays& rays, const core::RaySegment* segs,
                  int count, PacketState& out) {
  switch (in.march.mode) {
    case core::Mode::Dvr:
      if (in.march.shading.enabled) {
        return marchKind<L, kDvrShaded, kShift>(in, rays, segs, count, out);
      }
      return marchKind<L, kDvrFlat, kShift>(in, rays, segs, count, out);
    case core::Mode::Mip:
      return marchKind<L, kMip, kShift>(in, rays, segs, count, out);
    case core::Mode::Iso:
      return marchKind<L, kIso, kShift>(in, rays, segs, count, out);
  }
}

template <class L>
void marchLayout(const MarchInputs& in, const PacketRays& rays, const core::RaySegment* segs,
                 int count, PacketState& out) {
  const core::Vec3 s = in.march.latticeShift;
  if (s.x != 0.0f || s.y != 0.0f || s.z != 0.0f) {
    return marchShifted<L, true>(in, rays, segs, count, out);
  }
  marchShifted<L, false>(in, rays, segs, count, out);
}

void marchPacket(const MarchInputs& in, const PacketRays& rays, const core::RaySegment* segs,
                 int count, PacketState& out) {
  switch (in.type) {
    case 0:
      return marchLayout<PairedRows>(in, rays, segs, count, out);
    case 1:
      return marchLayout<LinearRows<uint16_t>>(in, rays, segs, count, out);
    case 2:
      return marchLayout<LinearRows<int16_t>>(in, rays, segs, count, out);
    default:
      return marchLayout<LinearRows<float>>(in, rays, segs, count, out);
  }
}

int packetLanes() {
  return int(hn::Lanes(DF()));
}

const char* targetName() {
  return hwy::TargetName(HWY_TARGET);
}

}  // namespace volcast::cpu::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace volcast::cpu {

HWY_EXPORT(marchPacket);
HWY_EXPORT(packetLanes);
HWY_EXPORT(targetName);

PacketKernel choosePacketKernel() {
  PacketKernel k;
  // The first dispatched call picks the target; the pointer taken after it is that target's.
  k.lanes = HWY_DYNAMIC_DISPATCH(packetLanes)();
  k.target = HWY_DYNAMIC_DISPATCH(targetName)();
  k.march = HWY_DYNAMIC_DISPATCH(marchPacket);
  k.setup = chooseSetupPacket();
  return k;
}

std::vector<int64_t> packetTargets() {
  return hwy::SupportedAndGeneratedTargets();
}

PacketKernel packetKernelFor(int64_t target) {
  hwy::SetSupportedTargetsForTest(target);
  hwy::GetChosenTarget().Update(hwy::SupportedTargets());
  const PacketKernel k = choosePacketKernel();
  hwy::SetSupportedTargetsForTest(0);
  hwy::GetChosenTarget().Update(hwy::SupportedTargets());
  return k;
}

}  // namespace volcast::cpu
#endif
