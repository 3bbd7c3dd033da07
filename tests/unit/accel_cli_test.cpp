// Empty-space skipping through the command line: every --ess mode renders, conservative writes
// the very PNG of none, a bad mode is a usage error (exit code 1).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "test_support.h"
#include "volcast/io.h"
#include "volcast_testing/image_metrics.h"

namespace volcast {
namespace {

int runCli(const std::string& args) {
  const std::string cmd = std::string(VOLCAST_CLI_PATH) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(EssCli, EveryModeRendersAndConservativeMatchesNone) {
  const std::string common =
      "render --backend cpu --demo-size 40 --size 48x40 --camera 35,25 --threads 2 ";
  for (const char* mode : {"dvr", "mip", "iso"}) {
    std::string out[3];
    const char* ess[] = {"none", "corners", "conservative"};
    for (int i = 0; i < 3; ++i) {
      out[i] = testing::testOutputPath(std::string("cli_ess_") + mode + "_" + ess[i] + ".png");
      ASSERT_EQ(runCli(common + "--mode " + mode + " --ess " + ess[i] + " -o " + out[i]), 0)
          << mode << " " << ess[i];
    }
    const Image none = readPng(out[0]), corners = readPng(out[1]), cons = readPng(out[2]);
    EXPECT_EQ(testing::compareImages(none, cons).maxAbs, 0.0) << mode;
    EXPECT_GT(testing::compareImages(none, corners).psnr, 25.0) << mode;
  }
  // The default is conservative: the same image as --ess conservative.
  const std::string def = testing::testOutputPath("cli_ess_default.png");
  ASSERT_EQ(runCli(common + "-o " + def), 0);
  EXPECT_EQ(testing::compareImages(readPng(def),
                                   readPng(testing::testOutputPath("cli_ess_dvr_conservative.png")))
                .maxAbs,
            0.0);
}

TEST(EssCli, UnknownModeIsAUsageError) {
  EXPECT_EQ(runCli("render --demo-size 16 --size 8 --ess sometimes -o " +
                   testing::testOutputPath("cli_ess_bad.png")),
            1);
}

}  // namespace
}  // namespace volcast
