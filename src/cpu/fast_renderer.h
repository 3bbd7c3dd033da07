// The CPU backend's fast stage 2: packets of pixel rays marched with SIMD (packet_march.cpp)
// over the padded copy of the volume, tiles shared out dynamically among the threads. The image
// is the reference renderer's (cpu_renderer.h) within 1/255 per channel -- bit for bit except
// for the specular power of shaded DVR -- and does not depend on the thread count.
#pragma once

#include "cpu/cpu_renderer.h"
#include "cpu/packet_kernel.h"
#include "cpu/padded_volume.h"
#include "cpu/skip_grid.h"

namespace volcast::cpu {

struct FastFrame {
  const Volume* volume = nullptr;        // the source (the iso hit is refined on it, scalar)
  const PaddedVolume* padded = nullptr;  // built from *volume
  const SkipGrid* skip = nullptr;        // null or unusable: skip nothing
  const accel::OpacityRangeTable* ranges = nullptr;  // the frame's; null: no opacity shortcut
  const core::FrameParams* frame = nullptr;
  const core::Vec4* table = nullptr;
  int tableSize = 0;
  const core::WorklistView* worklist = nullptr;  // null: each ray's whole box interval
  int threads = 0;                               // 0 = all hardware threads
};

// The kernel for this CPU (chosen once per process), or the one a test set.
const PacketKernel& packetKernel();
// Tests: render with this kernel (packetKernelFor); null: the CPU's own again. Not thread-safe.
void setPacketKernelForTest(const PacketKernel* kernel);

CpuFrameResult renderFrameFast(const FastFrame& frame, float* rgba);

}  // namespace volcast::cpu
