#include "volcast_testing/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast::testing {

ImageDiff compareImages(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height()) {
    throw Error(ErrorKind::Usage, "compareImages: sizes differ");
  }
  ImageDiff d;
  double sum2 = 0;
  const size_t pixels = size_t(a.width()) * a.height();
  for (size_t p = 0; p < pixels; ++p) {
    bool differs = false;
    for (int c = 0; c < 4; ++c) {
      const double e = std::fabs(double(a.data()[p * 4 + c]) - double(b.data()[p * 4 + c]));
      d.maxAbs = std::max(d.maxAbs, e);
      sum2 += e * e;
      differs = differs || e > 1e-6;
    }
    d.differing += differs ? 1 : 0;
  }
  d.rmse = std::sqrt(sum2 / double(pixels * 4));
  d.psnr = d.rmse > 0 ? 20.0 * std::log10(1.0 / d.rmse) : std::numeric_limits<double>::infinity();
  return d;
}

void writeDiffImage(const std::string& path, const Image& a, const Image& b, float gain) {
  Image out(a.width(), a.height());
  for (size_t p = 0; p < size_t(a.width()) * a.height(); ++p) {
    float e = 0;
    for (int c = 0; c < 4; ++c)
      e = std::max(e, std::fabs(a.data()[p * 4 + c] - b.data()[p * 4 + c]));
    const float v = std::min(1.0f, e * gain);
    out.data()[p * 4 + 0] = v;
    out.data()[p * 4 + 1] = v * 0.3f;
    out.data()[p * 4 + 2] = 0;
    out.data()[p * 4 + 3] = 1;
  }
  writePng(path, out, 8);
}

}  // namespace volcast::testing
