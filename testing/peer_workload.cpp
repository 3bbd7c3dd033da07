#include "volcast_testing/peer_workload.h"

#include <array>
#include <vector>

namespace volcast::testing {

TransferFunction peerTransferFunction() {
  const float rgba[9][4] = {{0, 0, 0, 0}, {1, 0, 0, 1}, {1, .5f, 0, 1}, {1, 1, 0, 1}, {0, 1, 0, 1},
                            {0, 1, 1, 1}, {0, 0, 1, 1}, {1, 0, 1, 1},   {0, 0, 0, 0}};
  std::vector<ControlPoint> pts;
  for (int i = 0; i < 9; ++i)
    pts.push_back({(i + 0.5f) / 9, rgba[i][0], rgba[i][1], rgba[i][2], rgba[i][3] * 0.05f});
  return TransferFunction(pts, std::make_pair(0.0f, 255.0f));
}

Camera peerCamera(const Volume& volume) {
  const WorldBox b = worldBox(volume);
  const std::array<float, 3> c{(b.lo[0] + b.hi[0]) / 2, (b.lo[1] + b.hi[1]) / 2,
                               (b.lo[2] + b.hi[2]) / 2};
  const float width = b.hi[0] - b.lo[0];
  return Camera::lookAt({c[0], c[1], c[2] - 2 * width}, c, {0, 1, 0}, 53.13f);
}

}  // namespace volcast::testing
