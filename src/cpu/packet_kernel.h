// The fast path's SIMD march, as the best target this CPU runs (Highway's runtime dispatch:
// AVX-512, AVX2, SSE4, NEON, ... or the portable emulation).
#pragma once

#include "cpu/packet.h"

namespace volcast::cpu {

using MarchPacketFn = void (*)(const MarchInputs& in, const PacketRays& rays,
                               const core::RaySegment* segs, int count, PacketState& out);

struct PacketKernel {
  MarchPacketFn march = nullptr;
  int lanes = 0;            // rays per packet (<= kMaxLanes)
  const char* target = "";  // Highway's name of the chosen target, e.g. "AVX3"
};

PacketKernel choosePacketKernel();

}  // namespace volcast::cpu
