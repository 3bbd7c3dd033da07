// The bricked targets' one translation of the scheduler's frame statistics into the public
// report (volcast/gpu_memory.h).
#pragma once

#include "accel/brick_scheduler.h"
#include "volcast/gpu_memory.h"

namespace volcast {

inline void reportBrickFrame(const accel::BrickFrameStats& st, BrickedFrameReport& r) {
  r.needed = st.needed;
  r.cacheHits = st.cacheHits;
  r.uploaded = st.uploaded;
  r.evicted = st.evicted;
  r.passes = st.passes;
  r.chunks = st.chunks;
  r.cleanupPasses = st.cleanupPasses;
  r.multiPass = st.multiPass;
  r.stoppedEarly = st.stoppedEarly;
}

}  // namespace volcast
