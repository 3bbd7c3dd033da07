// `volcast bench` end to end on whatever machine runs the tests (CI has no GPU): a tiny raw
// dataset from a manifest, the CPU-backend experiment and the per-dataset experiment; the report
// files are written, the CPU figures are real, GPU figures carry the reason they are missing, and
// bad arguments and manifests are refused with the offending item named.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "test_seed.h"
#include "test_support.h"

namespace volcast {
namespace {

using CliRun = testing::CommandResult;
using testing::runCli;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A 20 x 18 x 16 u8 volume of random blobs and its manifest line.
std::string writeTinyDataset(const std::string& dir, uint32_t seed) {
  std::filesystem::create_directories(dir);
  const std::string raw = dir + "/tiny.raw";
  std::vector<char> v(20 * 18 * 16, 0);
  std::mt19937 rng(seed);
  for (char& c : v)
    c = char(rng() % 4 == 0 ? 40 + rng() % 200 : 0);
  std::ofstream(raw, std::ios::binary).write(v.data(), std::streamsize(v.size()));
  const std::string manifest = dir + "/manifest.txt";
  std::ofstream(manifest) << "# name path X Y Z type header sx sy sz tf\n"
                          << "tiny tiny.raw 20 18 16 u8 0 1 1 1.5 cool-warm\n"
                          << "absent no_such.raw 8 8 8 u8 0 1 1 1\n";
  return manifest;
}

TEST(StreamBenchCli, WritesTheReportWithCpuFiguresAndNamesWhatIsMissing) {
  const std::string dir = testing::testOutputPath("stream_bench");
  std::filesystem::remove_all(dir);
  const std::string manifest = writeTinyDataset(dir, volcast::testing::testSeed());
  const CliRun r = runCli("bench --no-procedural --datasets " + manifest +
                          " --experiments cpu,datasets --image 24 --frames 1 --cpu-frames 1 "
                          "--warmup 0 --out " +
                          dir + "/out");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("absent"), std::string::npos) << "the missing file is reported";
  const std::string json = slurp(dir + "/out/bench.json");
  const std::string md = slurp(dir + "/out/bench.md");
  ASSERT_FALSE(json.empty());
  ASSERT_FALSE(md.empty());
  EXPECT_NE(json.find("\"name\": \"tiny\""), std::string::npos) << json.substr(0, 800);
  EXPECT_NE(json.find("\"dims\": \"20x18x16\""), std::string::npos);
  EXPECT_EQ(json.find("\"absent\""), std::string::npos);
  EXPECT_NE(
      json.find("\"cpuNone\": {\"dataset\": \"tiny\", \"variant\": \"cpu/none\", \"backend\": "
                "\"cpu\", \"width\": 24, \"height\": 24, \"frames\": 1, \"frameMs\": "),
      std::string::npos)
      << json;
  EXPECT_NE(md.find("## GPU vs the CPU backend (24^2"), std::string::npos) << md;
  EXPECT_NE(md.find("| tiny |"), std::string::npos) << md;
  // Per-dataset variants: real numbers with a GPU, else the reason in every row.
  for (const char* v : {"none", "corners/cpu", "conservative/gpu", "conservative/cpu-serial"}) {
    EXPECT_NE(json.find(std::string("\"variant\": \"") + v + "\""), std::string::npos) << v;
  }
  const bool gpu = json.find("\"device\": \"none") == std::string::npos;
  if (!gpu) {
    EXPECT_NE(json.find("\"error\": \"--backend cuda"), std::string::npos) << json;
  } else {
    EXPECT_NE(json.find("\"essOn\": \"gpu\""), std::string::npos) << json;
  }
}

TEST(StreamBenchCli, RefusesUnknownExperimentsAndBrokenManifests) {
  const std::string dir = testing::testOutputPath("stream_bench_bad");
  std::filesystem::create_directories(dir);
  CliRun r = runCli("bench --no-procedural --experiments cpu,warp --out " + dir);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("'warp'"), std::string::npos) << r.output;
  const std::string manifest = dir + "/broken.txt";
  std::ofstream(manifest) << "tiny tiny.raw 20 18\n";
  r = runCli("bench --no-procedural --datasets " + manifest + " --out " + dir);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("broken.txt"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("line 1"), std::string::npos) << r.output;
  r = runCli("bench --no-procedural --out " + dir);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("no datasets"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace volcast
