// The command line's out-of-core flags: --gpu-memory-budget parses bytes and auto and refuses
// anything else with a usage error; --mmap renders a raw or NRRD file mapped read-only, with the
// image of the loaded file, and refuses what it cannot map with a bad-input error.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>

#include "test_support.h"
#include "volcast/io.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using CliRun = testing::CommandResult;

CliRun cli(const std::string& args) {
  return testing::runCli(args);
}

TEST(OocCli, BadBudgetsAreUsageErrors) {
  const std::string o = " --demo-size 16 --size 8 -o " + testing::testOutputPath("ooc_cli.png");
  for (const char* bad : {"lots", "-5", "0", "12Q", "1e40"}) {
    const CliRun r = cli(std::string("render --gpu-memory-budget ") + bad + o);
    EXPECT_EQ(r.exitCode, 1) << bad << "\n" << r.output;
    EXPECT_NE(r.output.find("--gpu-memory-budget"), std::string::npos) << r.output;
  }
  for (const char* good : {"auto", "512M", "1.5G", "8GiB", "123456789"}) {
    const CliRun r = cli(std::string("render --backend cpu --gpu-memory-budget ") + good + o);
    EXPECT_EQ(r.exitCode, 0) << good << "\n" << r.output;
  }
}

TEST(OocCli, MappedRawAndNrrdFilesRenderAsLoadedOnes) {
  const Volume v = testing::sheppLogan(32);
  const std::string raw = testing::testOutputPath("ooc_cli_shepp.raw");
  {
    std::ofstream f(raw, std::ios::binary);
    f.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.byteSize()));
  }
  const std::string nhdr = testing::testOutputPath("ooc_cli_shepp.nhdr");
  {
    std::ofstream f(nhdr);
    f << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 32 32 32\nencoding: raw\n"
         "data file: ooc_cli_shepp.raw\n";
  }
  const std::string common = " --backend cpu --tf phantom --size 24 --ess none";
  const std::string loaded = testing::testOutputPath("ooc_cli_loaded.png");
  const std::string mapped = testing::testOutputPath("ooc_cli_mapped.png");
  const std::string mappedNrrd = testing::testOutputPath("ooc_cli_mapped_nrrd.png");
  CliRun r = cli("render " + raw + " --dims 32,32,32 --type u8" + common + " -o " + loaded);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = cli("render " + raw + " --mmap --dims 32,32,32 --type u8" + common + " -o " + mapped);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = cli("render " + nhdr + " --mmap" + common + " -o " + mappedNrrd);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Image a = readPng(loaded), b = readPng(mapped), c = readPng(mappedNrrd);
  ASSERT_EQ(a.floatCount(), b.floatCount());
  EXPECT_EQ(std::vector<float>(a.data(), a.data() + a.floatCount()),
            std::vector<float>(b.data(), b.data() + b.floatCount()));
  EXPECT_EQ(std::vector<float>(a.data(), a.data() + a.floatCount()),
            std::vector<float>(c.data(), c.data() + c.floatCount()));

  r = cli("render " + raw + " --mmap --dims 32,32,31 --type u8" + common + " -o " + mapped);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("file size"), std::string::npos) << r.output;
  r = cli("render --mmap" + common + " -o " + mapped);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  r = cli("render " + raw + " --mmap" + common + " -o " + mapped);
  EXPECT_EQ(r.exitCode, 2) << r.output;
}

}  // namespace
}  // namespace volcast
