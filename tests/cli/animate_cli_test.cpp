// volcast animate, render --time and info on series, end to end: the moving blob as a 4-D file
// and as numbered files; PNG-sequence frames identical to `render` images of the same step and
// camera; MP4 frames decoded with libavformat within 40 dB PSNR of them, with the frame count
// and rate in the container; a bad step refused naming its file with nothing left behind; the
// progress bar only on a terminal and never with --quiet.
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "harden_support.h"
#include "movie_decode.h"
#include "unit/series_test_files.h"

namespace volcast {
namespace {

using harden::contains;
using harden::describe;
using CliRun = harden::Run;
using iotest::TempDir;
namespace fs = std::filesystem;

constexpr int kSteps = 4;
const std::vector<std::string> kLook = {"--size", "48x40", "--threads", "2", "--tf", "cool-warm"};

CliRun cli(std::vector<std::string> args, const TempDir& dir, bool look = true) {
  if (look) args.insert(args.begin() + 1, kLook.begin(), kLook.end());  // the case's flags win
  return harden::volcast(args, dir);
}

// The RGBA bytes of a PNG (8-bit sRGB, as written).
std::vector<uint8_t> pngBytes(const std::string& path) {
  return toSrgba8(readPng(path));
}

// `render` of step t from azimuth az: the reference for frame t of the movies below.
std::vector<uint8_t> renderStep(const TempDir& dir, const std::string& input, int t, double az) {
  const std::string png = dir.file("render_" + std::to_string(t) + ".png");
  char camera[64];
  std::snprintf(camera, sizeof camera, "%.9g,20", az);
  const CliRun r =
      cli({"render", input, "--time", std::to_string(t), "--camera", camera, "-o", png}, dir);
  EXPECT_EQ(r.code, 0) << describe(r);
  return pngBytes(png);
}

TEST(Animate, PngSequenceFramesAreTheRenderImages) {
  TempDir dir;
  const std::string input = seriestest::writeNrrd4d(dir, "blob4d.nrrd", kSteps, false);
  const CliRun r = cli({"animate", input, "--turntable", "90", "-o", dir.file("f_%02d.png")}, dir);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "4 frames 48x40 at 24 fps, PNG sequence")) << r.out;
  EXPECT_TRUE(contains(r.out, "prefetched")) << r.out;
  for (int t = 0; t < kSteps; ++t) {
    char name[32];
    std::snprintf(name, sizeof name, "f_%02d.png", t);
    EXPECT_EQ(pngBytes(dir.file(name)), renderStep(dir, input, t, 30 + 22.5 * t)) << name;
  }
  EXPECT_FALSE(fs::exists(dir.file("f_04.png")));
}

#ifdef VOLCAST_TEST_VIDEO
TEST(Animate, Mp4FramesMatchRenderWithinFortyDecibels) {
  TempDir dir;
  seriestest::writeStepFiles(dir, "blob", kSteps);
  const std::string movie = dir.file("movie.mp4");
  const CliRun r = cli(
      {"animate", dir.file("blob_*.nrrd"), "--turntable", "90", "--fps", "12", "-o", movie}, dir);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "MP4, H.264 (libx264)")) << r.out;
  const movietest::Movie m = movietest::decodeMovie(movie);
  ASSERT_TRUE(m.error.empty()) << m.error;
  EXPECT_EQ(m.codec, "h264");
  EXPECT_EQ(m.width, 48);
  EXPECT_EQ(m.height, 40);
  EXPECT_EQ(m.rate.num, 12);
  EXPECT_EQ(m.rate.den, 1);
  EXPECT_EQ(m.statedFrames, kSteps);
  ASSERT_EQ(int(m.frames.size()), kSteps);
  for (int t = 0; t < kSteps; ++t) {
    const double db = movietest::psnr(m.frames[std::size_t(t)],
                                      renderStep(dir, dir.file("blob_*.nrrd"), t, 30 + 22.5 * t));
    EXPECT_GE(db, 40.0) << "frame " << t;
  }
  EXPECT_TRUE(harden::filesContaining(dir, "volcast-tmp").empty());
}

TEST(Animate, FrameRateIsARational) {
  TempDir dir;
  const std::string movie = dir.file("ntsc.mp4");
  const CliRun r =
      cli({"animate", "--demo-size", "16", "--frames", "3", "--fps", "29.97", "-o", movie}, dir);
  ASSERT_EQ(r.code, 0) << describe(r);
  const movietest::Movie m = movietest::decodeMovie(movie);
  EXPECT_EQ(m.rate.num, 30000);
  EXPECT_EQ(m.rate.den, 1001);
  EXPECT_EQ(m.frames.size(), 3u);
}
#endif

TEST(Animate, AJsonScriptDrivesCameraTimeAndTf) {
  TempDir dir;
  seriestest::writeStepFiles(dir, "blob", kSteps);
  iotest::writeBytes(dir.file("movie.json"), R"({"frames": 3, "time": 2,
      "camera": {"keys": [[0, 10, 5], [2, 50, 25, 1.5]]},
      "tf": [{"frame": 0, "tf": "grayscale", "window": [0, 255]}, {"frame": 2, "tf": "mri"}]})");
  const CliRun r = cli({"animate", dir.path().string(), "--script", dir.file("movie.json"), "-o",
                        dir.file("s_%d.png")},
                       dir);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(fs::exists(dir.file("s_2.png")));
  EXPECT_FALSE(fs::exists(dir.file("s_3.png")));
  // Frame 0: step 2 seen from the first key with the first key's TF, as `render` draws it.
  const CliRun ref =
      cli({"render", dir.path().string(), "--time", "2", "--camera", "10,5", "--size", "48x40",
           "--threads", "2", "--tf", "grayscale", "--window", "0,255", "-o", dir.file("ref.png")},
          dir, false);
  ASSERT_EQ(ref.code, 0) << describe(ref);
  EXPECT_EQ(pngBytes(dir.file("s_0.png")), pngBytes(dir.file("ref.png")));
  EXPECT_NE(pngBytes(dir.file("s_1.png")), pngBytes(dir.file("s_0.png")));
}

TEST(Animate, ABadStepIsRefusedNamingItAndNothingIsLeft) {
  TempDir dir;
  const auto files = seriestest::writeStepFiles(dir, "blob", kSteps);
  seriestest::writeStepNrrd(files[2], seriestest::blobStep(2, 16));
  const std::string movie = dir.file("movie.mp4");
  const CliRun r = cli({"animate", files[0], files[1], files[2], files[3], "-o", movie}, dir);
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, files[2] + ": dims: expected 32x32x32")) << r.err;
  EXPECT_FALSE(fs::exists(movie));
  EXPECT_TRUE(harden::filesContaining(dir, "volcast-tmp").empty());
}

struct Refusal {
  std::vector<std::string> args;
  int code;
  std::string message;
};

void expectRefusals(const TempDir& dir, const std::vector<Refusal>& cases) {
  for (const Refusal& c : cases) {
    const CliRun r = cli(c.args, dir);
    EXPECT_EQ(r.code, c.code) << describe(r);
    EXPECT_TRUE(contains(r.err, c.message)) << "'" << c.message << "' missing: " << r.err;
  }
}

TEST(Animate, RefusesBadOutputsBeforeReading) {
  TempDir dir;
  const std::string input = seriestest::writeNrrd4d(dir, "blob4d.nrrd", kSteps, false);
  const std::string movie = dir.file("m.mp4");
  expectRefusals(
      dir,
      {
          {{"animate", input, "-o", dir.file("plain.png")}, 1, "frame number"},
          {{"animate", input, "-o", dir.file("m.gif")}, 1, ".mp4 movie or a PNG sequence"},
          {{"animate", input, "-o", movie, "--size", "47x40"}, 1, "even width and height"},
          {{"animate", input, "-o", input + ".png", "--script", dir.file("none.json")}, 1, "frame"},
          {{"animate", input, "-o", movie, "--script", dir.file("none.json")}, 2, "none.json"},
      });
  EXPECT_FALSE(fs::exists(movie));
}

TEST(Animate, RefusesBadTimelinesBeforeRendering) {
  TempDir dir;
  const std::string input = seriestest::writeNrrd4d(dir, "blob4d.nrrd", kSteps, false);
  const std::string movie = dir.file("m.mp4");
  expectRefusals(dir,
                 {
                     {{"animate", input, "-o", movie, "--turntable", "90", "--orbit-key", "0=1,2"},
                      1,
                      "not both"},
                     {{"animate", input, "-o", movie, "--time", "9"}, 1, "time"},
                     {{"animate", input, "-o", movie, "--time-range", "0:x"}, 1, "--time-range"},
                     {{"animate", input, "-o", movie, "--fps", "0"}, 1, "--fps"},
                     {{"animate", input, "-o", movie, "--tf-key", "0=nope"}, 1, "--tf"},
                     {{"render", input, "--time", "4", "-o", dir.file("r.png")},
                      1,
                      "--time: expected a time step 0 to 3"},
                 });
  EXPECT_FALSE(fs::exists(movie));
}

TEST(Info, ASeriesPrintsItsStepsAndEachStepsRange) {
  TempDir dir;
  const std::string input = seriestest::writeMhd4d(dir, "blob4d", kSteps, false);
  const CliRun r = cli({"info", input}, dir, false);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "steps        4  (4-D metaimage)")) << r.out;
  for (int t = 0; t < kSteps; ++t)
    EXPECT_TRUE(contains(r.out, std::to_string(200 + 5 * t))) << r.out;
  const auto files = seriestest::writeStepFiles(dir, "blob", kSteps);
  const CliRun j =
      cli({"info", "--json", "--time", "1", files[0], files[1], files[2], files[3]}, dir, false);
  ASSERT_EQ(j.code, 0) << describe(j);
  EXPECT_TRUE(contains(j.out, "\"steps\": 4, \"series\": \"list\"")) << j.out;
  EXPECT_TRUE(contains(j.out, "[0, 215]")) << j.out;
  EXPECT_TRUE(contains(j.out, "\"max\": 205")) << "--time 1 is summarised: " << j.out;
}

// Runs the CLI on a pseudo-terminal (stdout and stderr both on it): what a user sees.
std::string runOnTerminal(const std::vector<std::string>& args) {
  int master = -1;
  std::fflush(nullptr);
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    ::setenv("VOLCAST_PROGRESS_DELAY", "0", 1);  // draw at once: the movie is short
    harden::execCli(VOLCAST_CLI_PATH, args);
  }
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) break;  // EIO once the child has closed the terminal
    out.append(buf, std::size_t(n));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  return out;
}

TEST(Progress, OnATerminalOnlyAndNeverWithQuiet) {
  TempDir dir;
  const std::string input = seriestest::writeNrrd4d(dir, "blob4d.nrrd", kSteps, false);
  const std::vector<std::string> animate = {"animate", input, "--size",
                                            "16x16",   "-o",  dir.file("p_%d.png")};
  std::vector<std::string> quiet = animate;
  quiet.push_back("--quiet");
  const std::string shown = runOnTerminal(animate);
  EXPECT_TRUE(contains(shown, "animate [")) << shown;
  EXPECT_TRUE(contains(shown, "frames/s")) << shown;
  const std::string silenced = runOnTerminal(quiet);
  EXPECT_FALSE(contains(silenced, "animate [")) << silenced;
  EXPECT_FALSE(contains(silenced, "\033[K")) << "nothing drawn with --quiet";
  ::setenv("VOLCAST_PROGRESS_DELAY", "0", 1);
  const CliRun piped = harden::volcast(animate, dir);  // stderr is a file, not a terminal
  ::unsetenv("VOLCAST_PROGRESS_DELAY");
  EXPECT_EQ(piped.code, 0) << describe(piped);
  EXPECT_FALSE(contains(piped.err, "animate [")) << piped.err;
  EXPECT_FALSE(contains(piped.err, "\r")) << piped.err;
  EXPECT_TRUE(contains(silenced, "wrote ")) << "--quiet keeps the summary: " << silenced;
}

}  // namespace
}  // namespace volcast
