// Image comparison for tests and benchmarks: max abs difference, PSNR, a diff picture.
#pragma once

#include <string>

#include "volcast/image.h"

namespace volcast::testing {

struct ImageDiff {
  double maxAbs = 0;  // over all channels, linear values
  double rmse = 0;
  double psnr = 0;     // dB against a peak of 1; infinity when identical
  long differing = 0;  // pixels with any channel differing by more than 1e-6
};

ImageDiff compareImages(const Image& a, const Image& b);
// |a - b| per pixel, amplified by gain, as an 8-bit PNG.
void writeDiffImage(const std::string& path, const Image& a, const Image& b, float gain = 10.0f);

}  // namespace volcast::testing
