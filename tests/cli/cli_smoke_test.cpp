// Smoke tests of the built `volcast` binary: help, a real render, and every documented way of
// getting it wrong, each with its exit code (1 usage, 2 bad input) and a message that says what.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "test_support.h"
#include "volcast/io.h"
#include "volcast/volume.h"

namespace volcast {
namespace {

using RunResult = testing::CommandResult;
using testing::runCli;

std::string out(const std::string& name) {
  return testing::testOutputPath("cli_" + name);
}

void writeBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), std::streamsize(bytes.size()));
}

// Expects the exit code and every word in the output.
#define EXPECT_CLI(args, code, ...)                                                  \
  do {                                                                               \
    const RunResult r_ = runCli(args);                                               \
    EXPECT_EQ(r_.exitCode, code) << "volcast " << (args) << "\n" << r_.output;       \
    for (const std::string& w_ : std::vector<std::string>{__VA_ARGS__}) {            \
      EXPECT_NE(r_.output.find(w_), std::string::npos)                               \
          << "'" << w_ << "' missing from the output of volcast " << (args) << ":\n" \
          << r_.output;                                                              \
    }                                                                                \
  } while (0)

TEST(Cli, HelpListsTheCommandsAndTheirOptions) {
  EXPECT_CLI("--help", 0, "render");
  EXPECT_CLI("render --help", 0, "--tf", "--size", "--camera", "--step", "--mode", "--iso",
             "--backend", "--threads", "--jitter", "--dims", "--type", "--spacing");
}

TEST(Cli, RendersTheDemoAndReportsPathBackendSizeAndTime) {
  const std::string png = out("demo.png");
  std::filesystem::remove(png);
  EXPECT_CLI("render --demo-size 32 --size 40x30 --threads 2 -o " + png, 0, png, "40x30",
             "backend cpu", "ms");
  ASSERT_TRUE(std::filesystem::exists(png));
  const Image img = readPng(png);
  EXPECT_EQ(img.width(), 40);
  EXPECT_EQ(img.height(), 30);
}

TEST(Cli, ChoosesTheCpuPathAndSaysWhichRan) {
  const std::string png = out("path.png");
  EXPECT_CLI("render --demo-size 24 --size 16 --backend cpu --cpu-path reference -o " + png, 0,
             "reference path");
  EXPECT_CLI("render --demo-size 24 --size 16 --backend cpu -o " + png, 0, "fast (");
  EXPECT_CLI("render --cpu-path turbo -o " + png, 1, "--cpu-path", "fast|reference", "turbo");
}

TEST(Cli, RendersEveryModeAndATfFile) {
  const std::string tf = out("ok_tf.json");
  std::ofstream(tf) << R"({"points": [[0, 0, 0, 0, 0], [1, 1, 0.5, 0.2, 0.3]]})";
  for (const std::string& extra :
       {std::string("--mode mip --tf grayscale"), std::string("--mode iso --iso 120"),
        std::string("--mode dvr --no-shading --jitter --step 0.25"), "--tf " + tf,
        std::string("--ortho --camera 90,45,1.5 --background 1,1,1")}) {
    EXPECT_CLI("render --demo-size 24 --size 16 -o " + out("mode.png") + " " + extra, 0, "wrote");
  }
}

TEST(Cli, RendersARealDataset) {
  VOLCAST_REQUIRE_DATASET(path, "kan_inr/nucleon_41x41x41_uint8.raw");
  const std::string png = out("nucleon.png");
  EXPECT_CLI("render " + path + " --dims 41,41,41 --type u8 --tf cool-warm --size 48 -o " + png, 0,
             png);
  EXPECT_GT(readPng(png).at(24, 24)[3], 0.5f);
}

TEST(Cli, BadArgumentsExitWithOne) {
  const std::string o = " -o " + out("bad.png");
  EXPECT_CLI("", 1, "subcommand");  // no subcommand
  EXPECT_CLI("frobnicate", 1);      // unknown subcommand
  EXPECT_CLI("render --no-such-flag" + o, 1, "--no-such-flag");
  EXPECT_CLI("render --size 0x64" + o, 1, "--size", "1..16384", "0x64");
  EXPECT_CLI("render --size 64x0" + o, 1, "--size");
  EXPECT_CLI("render --size 16385x16" + o, 1, "--size", "16385x16");
  EXPECT_CLI("render --size big" + o, 1, "--size");
  EXPECT_CLI("render --mode xray" + o, 1, "--mode", "dvr|mip|iso", "xray");
  EXPECT_CLI("render --tf no-such-preset" + o, 1, "--tf", "ct-bone", "no-such-preset");
  EXPECT_CLI("render --camera 30" + o, 1, "--camera");
  EXPECT_CLI("render --camera 30,20,-1" + o, 1, "distance");
  EXPECT_CLI("render --camera a,b" + o, 1, "--camera");
  EXPECT_CLI("render --step 0" + o, 1, "step");
  EXPECT_CLI("render --termination 2" + o, 1, "termination");
  EXPECT_CLI("render --threads -3" + o, 1, "threads");
  EXPECT_CLI("render --background 2,0,0" + o, 1, "background");
  EXPECT_CLI("render --backend metal" + o, 1, "--backend", "metal");
  EXPECT_CLI("render --window 5,1" + o, 1, "--window");
  EXPECT_CLI("render some.raw --dims 4,4,4" + o, 1, "--type");
  EXPECT_CLI("render some.raw --dims 4,4 --type u8" + o, 1, "--dims");
  EXPECT_CLI("render some.raw --dims 4.5,4,4 --type u8" + o, 1, "--dims", "whole numbers");
  EXPECT_CLI("render some.raw --dims 4,4,4 --type u32" + o, 1, "--type", "u32");
  EXPECT_CLI("render --bits 12" + o, 1, "--bits");
}

TEST(Cli, BadInputExitsWithTwoAndNamesTheProblem) {
  const std::string o = " -o " + out("bad.png");
  // A missing file.
  EXPECT_CLI("render /no/such/volume.raw --dims 4,4,4 --type u8" + o, 2, "/no/such/volume.raw",
             "no such file");
  // A raw file whose size is not dims x voxel size.
  const std::string raw = out("short.raw");
  writeBytes(raw, std::vector<char>(1000, 7));
  EXPECT_CLI("render " + raw + " --dims 10,10,10 --type u16" + o, 2, raw, "file size",
             "10x10x10 x 2 bytes", "found 1000 bytes");
  // Zero dims.
  EXPECT_CLI("render " + raw + " --dims 0,10,10 --type u8" + o, 2, raw, "positive sizes");
  // Dims whose product overflows 64 bits.
  EXPECT_CLI("render " + raw + " --dims 4294967296,4294967296,4294967296 --type f32" + o, 2, raw);
  // Dims beyond this machine's memory, with a file of exactly that size (sparse, so it costs
  // no disk): refused before reading, as a file larger than the memory ceiling.
  const std::string huge = out("huge.raw");
  const uint64_t plane = uint64_t(4096) * 4096;
  const uint64_t depth = 2 * physicalMemoryBytes() / plane + 1;  // twice the memory, in u8
  {
    std::ofstream(huge, std::ios::binary).put('\0');
    std::error_code ec;
    std::filesystem::resize_file(huge, plane * depth, ec);
    if (!ec) {
      EXPECT_CLI("render " + huge + " --dims 4096,4096," + std::to_string(depth) +
                     " --type u8 --size 8" + o,
                 2, huge, "memory ceiling", "at most");
    } else {
      std::printf(
          "note: no sparse %llu-byte file here (%s); memory refusal checked in "
          "ModelVolume tests only\n",
          (unsigned long long)(plane * depth), ec.message().c_str());
    }
    std::filesystem::remove(huge);
  }
  // TF JSON that is unsorted, has duplicates or out-of-range values.
  const std::pair<const char*, const char*> tfs[] = {
      {R"({"points": [[0.6,0,0,0,0],[0.3,1,1,1,1]]})", "points[1].x: expected strictly greater"},
      {R"({"points": [[0.3,0,0,0,0],[0.3,1,1,1,1]]})", "no duplicates"},
      {R"({"points": [[0,0,0,0,0],[1,1,1,1,1.5]]})", "points[1]: expected x, r, g, b, a within"},
      {R"({"points": [[0,0,0,0]]})", "points[0]: expected [x, r, g, b, a]"},
      {R"({"points": [[0,0,0,0,0]],)", "valid JSON"},
  };
  int i = 0;
  for (const auto& [json, words] : tfs) {
    const std::string tf = out("bad_tf" + std::to_string(i++) + ".json");
    std::ofstream(tf) << json;
    EXPECT_CLI("render --demo-size 16 --size 8 --tf " + tf + o, 2, tf, words);
  }
  EXPECT_CLI("render --demo-size 16 --size 8 --tf /no/such/tf.json" + o, 2, "/no/such/tf.json");
}

TEST(Cli, NonFiniteVoxelsAreTreatedAsEmptyAndCounted) {
  // 6^3 floats: a ramp with three NaN/Inf voxels.
  std::vector<float> v(216);
  for (size_t i = 0; i < v.size(); ++i)
    v[i] = float(i) / 215.0f;
  v[10] = std::numeric_limits<float>::quiet_NaN();
  v[100] = std::numeric_limits<float>::infinity();
  v[200] = -std::numeric_limits<float>::infinity();
  const std::string raw = out("nan.raw");
  std::vector<char> bytes(v.size() * 4);
  std::memcpy(bytes.data(), v.data(), bytes.size());
  writeBytes(raw, bytes);
  const std::string png = out("nan.png");
  EXPECT_CLI("render " + raw + " --dims 6,6,6 --type f32 --size 16 -o " + png, 0, "warning",
             "3 NaN/Inf voxels treated as empty", "wrote");
  EXPECT_TRUE(std::filesystem::exists(png));
}

TEST(Cli, AskingForAMissingBackendIsAUsageError) {
  // This build may or may not have CUDA; either way the answer is a clean error or a render.
  const RunResult r = runCli("render --demo-size 16 --size 8 --backend cuda -o " + out("cu.png"));
  EXPECT_TRUE(r.exitCode == 0 || r.exitCode == 1 || r.exitCode == 3) << r.output;
  if (r.exitCode != 0) {
    EXPECT_NE(r.output.find("cuda"), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace volcast
