// The fast path's SIMD march, as the best target this CPU runs (Highway's runtime dispatch:
// AVX-512, AVX2, SSE4, NEON, ... or the portable emulation).
#pragma once

#include <cstdint>
#include <vector>

#include "cpu/packet.h"

namespace volcast::cpu {

using MarchPacketFn = void (*)(const MarchInputs& in, const PacketRays& rays,
                               const core::RaySegment* segs, int count, PacketState& out);

// Fills the rays of a packet's pixels (px, py: count pixels, lanes beyond are dead).
using SetupPacketFn = void (*)(const core::FrameParams& f, const int32_t* px, const int32_t* py,
                               int count, PacketRays& rays);

struct PacketKernel {
  MarchPacketFn march = nullptr;
  SetupPacketFn setup = nullptr;
  int lanes = 0;            // rays per packet (<= kMaxLanes)
  const char* target = "";  // Highway's name of the chosen target, e.g. "AVX3"
};

PacketKernel choosePacketKernel();
// Every target compiled in that this CPU runs (Highway's bits), best first, and one's kernel
// (for tests that run each target).
std::vector<int64_t> packetTargets();
PacketKernel packetKernelFor(int64_t target);
SetupPacketFn chooseSetupPacket();  // the same target's (called by choosePacketKernel)

}  // namespace volcast::cpu
