#include "dist/layers.h"

#include <cstddef>

#include "core/classify.h"
#include "core/composite.h"
#include "model/frame_setup.h"

namespace volcast::dist {

LayerFrame layerFrame(const TransferFunction& tf, const RenderOptions& options,
                      const VolumePart& part, std::pair<float, float> window) {
  LayerFrame f{tf, options};
  f.tf.window = window;
  if (options.mode == RenderMode::Mip) {
    f.tf = TransferFunction({{0, 0, 0, 0, 1}, {1, 1, 0, 0, 1}}, window, "mip-ramp");
  }
  f.options.part = part;
  f.options.background = {0, 0, 0, 0};
  return f;
}

void compositeBehind(Image& front, const Image& back, RenderMode mode) {
  float* f = front.data();
  const float* b = back.data();
  const size_t n = size_t(front.width()) * size_t(front.height());
  for (size_t i = 0; i < n; ++i, f += 4, b += 4) {
    if (mode == RenderMode::Mip) {
      if (b[3] > 0.0f && (!(f[3] > 0.0f) || b[0] > f[0])) {
        f[0] = b[0];
        f[3] = b[3];
      }
      continue;
    }
    core::Vec4 acc = core::make4(f[0], f[1], f[2], f[3]);
    core::compositeFrontToBack(acc, core::make4(b[0], b[1], b[2], b[3]));
    f[0] = acc.x;
    f[1] = acc.y;
    f[2] = acc.z;
    f[3] = acc.w;
  }
}

Image compositeInOrder(const std::vector<Image>& layers, const std::vector<int>& order,
                       RenderMode mode) {
  Image out = layers[size_t(order.front())];
  for (size_t i = 1; i < order.size(); ++i)
    compositeBehind(out, layers[size_t(order[i])], mode);
  return out;
}

Image finishComposite(const Image& combined, const TransferFunction& tf, const RenderOptions& o) {
  const auto& bg = o.background;
  const core::Vec4 background = core::make4(bg[0] * bg[3], bg[1] * bg[3], bg[2] * bg[3], bg[3]);
  const std::vector<core::Vec4> table = bakeTransferTable(tf, o);
  const core::TableClassifier classify{table.data(), int(table.size())};
  Image out(combined.width(), combined.height(), Image::Uninitialised{});
  const float* c = combined.data();
  float* p = out.data();
  const size_t n = size_t(combined.width()) * size_t(combined.height());
  for (size_t i = 0; i < n; ++i, c += 4, p += 4) {
    core::Vec4 acc = core::make4(c[0], c[1], c[2], c[3]);
    if (o.mode == RenderMode::Mip) acc = c[3] > 0.0f ? classify(c[0]) : core::Vec4{};
    const core::Vec4 v = core::overBackground(acc, background);
    p[0] = v.x;
    p[1] = v.y;
    p[2] = v.z;
    p[3] = v.w;
  }
  return out;
}

}  // namespace volcast::dist
