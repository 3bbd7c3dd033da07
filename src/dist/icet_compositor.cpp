#include "dist/icet_compositor.h"

#include <IceTMPI.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "volcast/error.h"

namespace volcast::dist {

namespace {

void checkIceT(const char* what) {
  const IceTEnum e = icetGetError();
  if (e == ICET_NO_ERROR) return;
  char code[16];
  std::snprintf(code, sizeof code, "0x%x", unsigned(e));
  throw Error(ErrorKind::Runtime, std::string("IceT: ") + what + " failed (error " + code + ")");
}

// MIP: depth 0 for the largest possible maximum, 0.5 for the smallest, 1 (IceT's background)
// where the ray took no sample; the colour carries the maximum's window position in red.
std::vector<float> mipDepth(const Image& layer) {
  const size_t n = size_t(layer.width()) * size_t(layer.height());
  std::vector<float> depth(n);
  const float* c = layer.data();
  for (size_t i = 0; i < n; ++i, c += 4)
    depth[i] = c[3] > 0.0f ? 0.5f * (1.0f - c[0]) : 1.0f;
  return depth;
}

void configure(const CompositeRequest& r) {
  icetSetColorFormat(ICET_IMAGE_COLOR_RGBA_FLOAT);
  if (r.mode == RenderMode::Mip) {
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT);
    icetCompositeMode(ICET_COMPOSITE_MODE_Z_BUFFER);
    icetDisable(ICET_ORDERED_COMPOSITE);
  } else {
    icetSetDepthFormat(ICET_IMAGE_DEPTH_NONE);
    icetCompositeMode(ICET_COMPOSITE_MODE_BLEND);
    icetEnable(ICET_ORDERED_COMPOSITE);
    icetCompositeOrder(r.order.data());
  }
  if (r.bounded) {
    const auto& b = r.bounds;
    icetBoundingBoxd(b[0], b[1], b[2], b[3], b[4], b[5]);
  } else {
    icetBoundingVertices(0, ICET_DOUBLE, 0, 0, nullptr);
  }
  checkIceT("setting up the composite");
}

}  // namespace

IceTCompositor::IceTCompositor(MPI_Comm comm) {
  MPI_Comm_rank(comm, &rank_);
  communicator_ = icetCreateMPICommunicator(comm);
  context_ = icetCreateContext(communicator_);
  icetDiagnostics(ICET_DIAG_ERRORS | ICET_DIAG_ALL_NODES);
  // One tile (the whole image) shown on rank 0; radix-k (rounds of k-way exchanges, any rank
  // count, ordered) composites it.
  icetStrategy(ICET_STRATEGY_SEQUENTIAL);
  icetSingleImageStrategy(ICET_SINGLE_IMAGE_STRATEGY_RADIXK);
  checkIceT("creating the context");
}

IceTCompositor::~IceTCompositor() {
  if (context_) icetDestroyContext(context_);
  if (communicator_) icetDestroyMPICommunicator(communicator_);
}

void IceTCompositor::setSize(int width, int height) {
  if (width == width_ && height == height_) return;
  icetResetTiles();
  icetAddTile(0, 0, width, height, 0);
  icetPhysicalRenderSize(width, height);
  width_ = width;
  height_ = height;
}

CompositeResult IceTCompositor::composite(const CompositeRequest& r) {
  icetSetContext(context_);
  const Image& layer = *r.layer;
  setSize(layer.width(), layer.height());
  configure(r);
  const std::vector<float> depth =
      r.mode == RenderMode::Mip ? mipDepth(layer) : std::vector<float>();
  const IceTFloat transparent[4] = {0, 0, 0, 0};
  const IceTImage image = icetCompositeImage(layer.data(), depth.empty() ? nullptr : depth.data(),
                                             nullptr, r.projection.projection.data(),
                                             r.projection.modelview.data(), transparent);
  checkIceT("icetCompositeImage");
  CompositeResult out;
  IceTDouble seconds = 0;
  icetGetDoublev(ICET_COMPOSITE_TIME, &seconds);
  out.compositeMs = 1e3 * seconds;
  icetGetDoublev(ICET_TOTAL_DRAW_TIME, &seconds);
  out.icetMs = 1e3 * seconds;
  IceTInt bytes = 0;
  icetGetIntegerv(ICET_BYTES_SENT, &bytes);
  out.bytesSent = uint64_t(bytes);
  out.strategy = icetGetSingleImageStrategyName();
  if (rank_ == 0) {
    if (icetImageGetWidth(image) != layer.width() || icetImageGetHeight(image) != layer.height()) {
      throw Error(ErrorKind::Runtime, "IceT: the composited image has the wrong size");
    }
    out.image = Image(layer.width(), layer.height(), Image::Uninitialised{});
    std::memcpy(out.image.data(), icetImageGetColorcf(image),
                sizeof(float) * out.image.floatCount());
  }
  return out;
}

}  // namespace volcast::dist
