// A streamed frame's result (src/stream/frame_result.h) in the public statistics: the pipeline's
// stages, copies and per-unit timeline (volcast/streaming.h) and the frame's totals.
#pragma once

#include "stream/frame_result.h"
#include "volcast/renderer.h"

namespace volcast {

void reportStreamFrame(const stream::StreamFrameResult& r, RenderStats& st);

}  // namespace volcast
