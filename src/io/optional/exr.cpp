// OpenEXR output (and input, for tests): linear RGBA, premultiplied as EXR expects, 32-bit
// float or half channels.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>

#include <exception>

#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast {

bool exrAvailable() noexcept {
  return true;
}

void writeExr(const std::string& path, const Image& image, bool half) {
  if (image.width() < 1 || image.height() < 1) {
    throw Error(ErrorKind::Usage, path + ": cannot write an empty image");
  }
  const int w = image.width(), h = image.height();
  try {
    Imf::Header header(w, h);
    const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
    for (const char* c : {"R", "G", "B", "A"})
      header.channels().insert(c, Imf::Channel(type));
    Imf::FrameBuffer fb;
    // Half channels are converted from our float data by the library (the slice type says
    // what is in memory).
    char* base = reinterpret_cast<char*>(const_cast<float*>(image.data()));
    const std::size_t xs = 4 * sizeof(float), ys = xs * std::size_t(w);
    const char* names[4] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys));
    Imf::OutputFile out(path.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(h);
  } catch (const std::exception& e) {
    throw Error(ErrorKind::Runtime, path + ": OpenEXR write failed: " + e.what());
  }
}

Image readExr(const std::string& path) {
  try {
    Imf::InputFile in(path.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    if (w < 1 || h < 1 || w > 65536 || h > 65536) {
      throwBadInput(path, "dataWindow", "1..65536 pixels per side",
                    std::to_string(w) + "x" + std::to_string(h));
    }
    Image img(w, h);
    Imf::FrameBuffer fb;
    char* base = reinterpret_cast<char*>(img.data()) -
                 (std::ptrdiff_t(dw.min.x) + std::ptrdiff_t(dw.min.y) * w) * 16;
    const char* names[4] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * 4, 16, std::size_t(w) * 16, 1, 1,
                                     c == 3 ? 1.0 : 0.0));
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    return img;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throwBadInput(path, "OpenEXR", "a readable EXR image", e.what());
  }
}

}  // namespace volcast
