#include "movie_output.h"

#include <cctype>
#include <cstdio>
#include <string_view>

#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/name_pattern.h"
#include "volcast/output_file.h"
#include "volcast/video.h"

namespace volcast::cli {

namespace {

// %d, %0Nd or %Nd (N < 10); %% for a literal percent sign.
bool frameNumber(std::string_view conversion) {
  std::string_view c = conversion;
  if (!c.empty() && c[0] == '0') c.remove_prefix(1);
  if (!c.empty() && std::isdigit((unsigned char)c[0])) c.remove_prefix(1);
  return c == "d";
}

class Mp4Output final : public MovieOutput {
 public:
  Mp4Output(const std::string& path, int width, int height, const VideoOptions& o)
      : writer_(path, width, height, o) {}
  void write(const Image& frame, int64_t) override { writer_.write(frame); }
  void finish() override { writer_.finish(); }
  std::string describe() const override {
    return "MP4, " + writer_.codec() + " (" + writer_.encoder() + ")";
  }

 private:
  VideoWriter writer_;
};

class PngSequence final : public MovieOutput {
 public:
  PngSequence(std::string pattern, int bits) : pattern_(std::move(pattern)), bits_(bits) {}
  void write(const Image& frame, int64_t index) override {
    writePng(framePath(pattern_, index), frame, bits_);  // each file atomic
  }
  void finish() override {}
  std::string describe() const override {
    return "PNG sequence (" + std::to_string(bits_) + "-bit)";
  }

 private:
  std::string pattern_;
  int bits_;
};

}  // namespace

MovieFormat movieFormatFor(const std::string& path, int width, int height) {
  const std::string ext = outputExtension(path);
  if (ext == ".mp4") {
    if (!videoSupport().available) {
      throw Error(ErrorKind::Runtime,
                  "-o: " + path +
                      ": MP4 output: volcast was built without FFmpeg (libavcodec-dev, "
                      "libavformat-dev, libswscale-dev); animate writes PNG sequences only "
                      "(-o frames_%04d.png)");
    }
    checkVideoSize(width, height, "--size");
    return {true, path};
  }
  if (ext == ".png") {
    if (!formatsOneValue(path, frameNumber)) {
      throw Error(ErrorKind::Usage,
                  "-o: a PNG sequence needs one frame number in its name "
                  "(frames_%04d.png), found '" +
                      path + "'");
    }
    return {false, path};
  }
  throw Error(
      ErrorKind::Usage,
      "-o: expected a .mp4 movie or a PNG sequence (frames_%04d.png), found '" + path + "'");
}

std::string framePath(const std::string& pattern, int64_t frame) {
  char buf[4096];
  const int n = std::snprintf(buf, sizeof buf, pattern.c_str(), int(frame));
  if (n < 0 || n >= int(sizeof buf)) {
    throw Error(ErrorKind::Usage, "-o: the frame file name is too long: '" + pattern + "'");
  }
  return buf;
}

void checkMovieOutputs(const MovieFormat& f, int64_t frames) {
  if (f.mp4) {
    checkOutputPath(f.path, "-o");
    return;
  }
  for (int64_t i = 0; i < frames; ++i)
    checkOutputPath(framePath(f.path, i), "-o");
}

std::unique_ptr<MovieOutput> openMovieOutput(const MovieFormat& f, int width, int height,
                                             double fps, int crf, int bits) {
  if (!f.mp4) return std::make_unique<PngSequence>(f.path, bits);
  VideoOptions o;
  o.fps = fps;
  o.crf = crf;
  return std::make_unique<Mp4Output>(f.path, width, height, o);
}

}  // namespace volcast::cli
