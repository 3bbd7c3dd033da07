// png_psnr A.png B.png: PSNR (dB, over all channels scaled to [0,1]), max and mean |difference|
// of two PNGs of the same size, 8- or 16-bit, any colour type (libpng expands to RGBA16).
// Prints "psnr_db max_abs mean_abs"; exit 2 on unreadable or mismatched input. Used by
// bench/parity/parity_all.sh to compare the CPU and CUDA backends' images on the GPU machine.
#include <png.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

bool readRgba16(const char* path, std::vector<double>& out, png_uint_32& w, png_uint_32& h) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path)) {
    std::fprintf(stderr, "png_psnr: %s: %s\n", path, img.message);
    return false;
  }
  img.format = PNG_FORMAT_LINEAR_RGB_ALPHA;  // 16-bit linear; sRGB 8-bit input is linearised
  std::vector<png_uint_16> px(PNG_IMAGE_SIZE(img) / 2);
  if (!png_image_finish_read(&img, nullptr, px.data(), 0, nullptr)) {
    std::fprintf(stderr, "png_psnr: %s: %s\n", path, img.message);
    return false;
  }
  w = img.width;
  h = img.height;
  out.resize(px.size());
  for (size_t i = 0; i < px.size(); ++i)
    out[i] = px[i] / 65535.0;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: png_psnr A.png B.png\n");
    return 1;
  }
  std::vector<double> a, b;
  png_uint_32 wa = 0, ha = 0, wb = 0, hb = 0;
  if (!readRgba16(argv[1], a, wa, ha) || !readRgba16(argv[2], b, wb, hb)) return 2;
  if (wa != wb || ha != hb) {
    std::fprintf(stderr, "png_psnr: sizes differ: %ux%u vs %ux%u\n", wa, ha, wb, hb);
    return 2;
  }
  double se = 0, maxAbs = 0, sumAbs = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = std::fabs(a[i] - b[i]);
    se += d * d;
    sumAbs += d;
    maxAbs = std::fmax(maxAbs, d);
  }
  const double mse = se / double(a.size());
  std::printf("%.2f %.6f %.7f\n", mse > 0 ? 10 * std::log10(1 / mse) : 999.0, maxAbs,
              sumAbs / double(a.size()));
  return 0;
}
