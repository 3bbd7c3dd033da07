// Sort-last compositing of the ranks' layers through IceT (the compositor of ParaView and
// VisIt): DVR and isosurfaces blend in the view's visibility order (ICET_COMPOSITE_MODE_BLEND,
// ordered, premultiplied RGBA float); MIP layers keep the largest maximum (ICET_COMPOSITE_MODE_
// Z_BUFFER on a depth that falls as the maximum rises). The image lands on rank 0.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <IceT.h>

#include "dist/mpi_session_impl.h"
#include "model/screen_projection.h"
#include "volcast/image.h"
#include "volcast/render_options.h"

namespace volcast::dist {

struct CompositeRequest {
  const Image* layer = nullptr;  // this rank's, premultiplied, transparent background
  RenderMode mode = RenderMode::Dvr;
  std::vector<int> order;  // ranks front to back (blending)
  ScreenProjection projection;
  // World bounds of what this rank sampled, for IceT to skip the pixels it cannot cover; none
  // (every pixel) when the eye is in or next to them.
  bool bounded = false;
  std::array<double, 6> bounds{};  // x min, x max, y min, y max, z min, z max
};

struct CompositeResult {
  Image image;             // rank 0
  double icetMs = 0;       // all of icetCompositeImage on this rank (ICET_TOTAL_DRAW_TIME)
  double compositeMs = 0;  // its exchanges and blending (ICET_COMPOSITE_TIME)
  uint64_t bytesSent = 0;  // by this rank
  std::string strategy;
};

class IceTCompositor {
 public:
  explicit IceTCompositor(MPI_Comm comm);
  ~IceTCompositor();
  IceTCompositor(const IceTCompositor&) = delete;
  IceTCompositor& operator=(const IceTCompositor&) = delete;
  // Collective.
  CompositeResult composite(const CompositeRequest& request);

 private:
  void setSize(int width, int height);
  IceTCommunicator communicator_ = nullptr;
  IceTContext context_ = nullptr;
  int rank_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace volcast::dist
