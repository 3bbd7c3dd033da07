// Blending two transfer functions (volcast/animation.h): the union of their control points,
// each evaluated on both and mixed, so the blend is exactly the mix of the two functions.
#include <algorithm>
#include <vector>

#include "volcast/animation.h"

namespace volcast {

TransferFunction blendTransferFunctions(const TransferFunction& a, const TransferFunction& b,
                                        double t, std::pair<float, float> fallback) {
  const float u = float(std::clamp(t, 0.0, 1.0));
  if (u == 0 || u == 1) {  // at a key: that key's TF itself (the image `render` gives with it)
    TransferFunction key = u == 0 ? a : b;
    if (!key.window) key.window = fallback;
    return key;
  }
  std::vector<float> xs;
  for (const ControlPoint& p : a.points())
    xs.push_back(p.x);
  for (const ControlPoint& p : b.points())
    xs.push_back(p.x);
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  const auto mix = [u](float p, float q) { return p + (q - p) * u; };
  std::vector<ControlPoint> points;
  for (float x : xs) {
    const ControlPoint pa = a.evaluate(x), pb = b.evaluate(x);
    points.push_back({x, mix(pa.r, pb.r), mix(pa.g, pb.g), mix(pa.b, pb.b), mix(pa.a, pb.a)});
  }
  const auto wa = a.window.value_or(fallback), wb = b.window.value_or(fallback);
  std::pair<float, float> window{mix(wa.first, wb.first), mix(wa.second, wb.second)};
  return TransferFunction(std::move(points), window, "blend");
}

}  // namespace volcast
