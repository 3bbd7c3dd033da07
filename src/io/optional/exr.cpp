// OpenEXR output (and input, for tests): linear RGBA, premultiplied as EXR expects, 32-bit
// float or half channels.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <half.h>

#include <exception>
#include <vector>

#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/output_file.h"

namespace volcast {

bool exrAvailable() noexcept {
  return true;
}

void writeExr(const std::string& path, const Image& image, bool useHalf) {
  if (image.width() < 1 || image.height() < 1) {
    throw Error(ErrorKind::Usage, path + ": cannot write an empty image");
  }
  const int w = image.width(), h = image.height();
  try {
    Imf::Header header(w, h);
    const Imf::PixelType type = useHalf ? Imf::HALF : Imf::FLOAT;
    for (const char* c : {"R", "G", "B", "A"})
      header.channels().insert(c, Imf::Channel(type));
    Imf::FrameBuffer fb;
    // The frame buffer must hold the file's channel type: half output goes through a copy.
    std::vector<::half> halves;
    char* base = reinterpret_cast<char*>(const_cast<float*>(image.data()));
    std::size_t elem = sizeof(float);
    if (useHalf) {
      halves.resize(image.floatCount());
      for (std::size_t i = 0; i < halves.size(); ++i)
        halves[i] = ::half(image.data()[i]);
      base = reinterpret_cast<char*>(halves.data());
      elem = sizeof(::half);
    }
    const std::size_t xs = 4 * elem, ys = xs * std::size_t(w);
    const char* names[4] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice(type, base + std::size_t(c) * elem, xs, ys));
    AtomicOutput file(path);
    {
      Imf::OutputFile out(file.tempPath().c_str(), header);
      out.setFrameBuffer(fb);
      out.writePixels(h);
    }  // closed: the file is complete
    file.commit();
  } catch (const Error&) {
    throw;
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
