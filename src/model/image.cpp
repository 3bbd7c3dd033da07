#include "volcast/image.h"

#include <cmath>

namespace volcast {

float linearToSrgb(float v) noexcept {
  if (!(v > 0.0f)) return 0.0f;
  if (v >= 1.0f) return 1.0f;
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

float srgbToLinear(float v) noexcept {
  if (!(v > 0.0f)) return 0.0f;
  if (v >= 1.0f) return 1.0f;
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

std::vector<uint8_t> toSrgba8(const Image& image) {
  std::vector<uint8_t> out(image.floatCount());
  const float* p = image.data();
  for (std::size_t i = 0; i < out.size(); i += 4) {
    const float a = p[i + 3];
    for (int c = 0; c < 4; ++c) {
      float v = p[i + c];
      // Colour is premultiplied in memory; PNG stores straight alpha.
      if (c < 3) v = linearToSrgb(a > 0.0f ? v / a : 0.0f);
      out[i + c] = uint8_t(std::lround(std::fmin(std::fmax(v, 0.0f), 1.0f) * 255.0f));
    }
  }
  return out;
}

}  // namespace volcast
