// Where animate's frames go: an MP4 movie (H.264 through FFmpeg) or a PNG sequence named by a
// frame-number pattern (-o frames/f_%04d.png). Paths are checked before any volume is read.
#pragma once

#include <memory>
#include <string>

#include "volcast/image.h"

namespace volcast::cli {

struct MovieFormat {
  bool mp4 = false;  // else a PNG sequence
  std::string path;  // -o
};

// -o's format: .mp4 (Runtime error when built without FFmpeg), or .png with one %d-style frame
// number (%d, %04d); anything else is a Usage error. MP4 also needs even sides.
MovieFormat movieFormatFor(const std::string& path, int width, int height);
// PNG sequence: frame i's file.
std::string framePath(const std::string& pattern, int64_t frame);
// Every output path of a movie of `frames` frames is writable and no input (output_file.h).
void checkMovieOutputs(const MovieFormat& format, int64_t frames);

class MovieOutput {
 public:
  virtual ~MovieOutput() = default;
  virtual void write(const Image& frame, int64_t index) = 0;
  virtual void finish() = 0;
  virtual std::string describe() const = 0;  // "MP4, H.264 (libx264)", "PNG sequence"
};

std::unique_ptr<MovieOutput> openMovieOutput(const MovieFormat& format, int width, int height,
                                             double fps, int crf, int bits);

}  // namespace volcast::cli
