// `mpirun --oversubscribe -np N volcast render ...` against the single-process image, N = 1, 2,
// 3, 4, 8 on the CPU backend, in every mode, cameras outside and inside the volume; the parts
// read in ranges (raw, NRRD, a RAS NRRD the loader reorients) and sent by rank 0 (gzip NRRD);
// the faults (a rank that cannot read its part, a volume smaller than the rank count). Run by
// .ci/steps/mpi.sh (ctest label mpi).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "test_seed.h"
#include "test_support.h"
#include "volcast/io.h"
#include "volcast_testing/image_metrics.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

namespace fs = std::filesystem;
using testing::runCommand;

constexpr double kTolerance = 1.0 / 255.0;

std::string cli() {
  return VOLCAST_CLI_PATH;
}

// Open MPI refuses root without --allow-run-as-root; --bind-to none: ranks may outnumber cores.
std::string mpirun(int ranks) {
  std::string cmd = std::string(VOLCAST_MPIEXEC) + " --oversubscribe --bind-to none";
  if (geteuid() == 0) cmd += " --allow-run-as-root";
  return cmd + " -np " + std::to_string(ranks) + " ";
}

std::string out(const std::string& name) {
  return testing::testOutputPath("mpi/" + name);
}

// A random u8 volume written as raw and as gzip NRRD; its seed printed (tests/test_seed.h).
struct RandomFiles {
  std::string raw, nrrd, rawFlags;
};

const RandomFiles& randomFiles() {
  static const RandomFiles files = [] {
    fs::create_directories(out(""));
    const Dims d{37, 29, 23};
    Volume v = testing::randomVolume(d, VoxelType::U8, testing::testSeed());
    RandomFiles f{out("random.raw"), out("random.nrrd"), "--dims 37,29,23 --type u8"};
    FILE* raw = std::fopen(f.raw.c_str(), "wb");
    std::fwrite(v.data(), 1, v.byteSize(), raw);
    std::fclose(raw);
    writeNrrd(f.nrrd, v, NrrdEncoding::Gzip);
    return f;
  }();
  return files;
}

void expectSameAsSingleProcess(const std::string& input, const std::string& options,
                               const std::string& name, std::initializer_list<int> ranks,
                               double tolerance = kTolerance) {
  const std::string ref = out(name + "-1proc.exr");
  const auto single = runCommand(cli() + " render " + input + " " + options + " -o " + ref);
  ASSERT_EQ(single.exitCode, 0) << single.output;
  const Image expected = readExr(ref);
  for (int n : ranks) {
    const std::string got = out(name + "-np" + std::to_string(n) + ".exr");
    const auto r =
        runCommand(mpirun(n) + cli() + " render " + input + " " + options + " -o " + got);
    ASSERT_EQ(r.exitCode, 0) << "np " << n << ": " << r.output;
    EXPECT_NE(r.output.find(std::to_string(n) + " ranks"), std::string::npos) << r.output;
    const testing::ImageDiff d = testing::compareImages(expected, readExr(got));
    std::printf("[ diff     ] %s, np %d: max %.2g over %ld differing pixels\n", name.c_str(), n,
                d.maxAbs, d.differing);
    EXPECT_LE(d.maxAbs, tolerance) << name << ", np " << n << ": " << d.differing << " pixels";
  }
}

const char* kModes[][2] = {{"dvr-shaded", "--mode dvr"},
                           {"dvr-unshaded", "--mode dvr --no-shading"},
                           {"mip", "--mode mip"},
                           {"iso", "--mode iso"}};
const char* kCameras[][2] = {{"outside", "--camera 30,20"}, {"inside", "--camera 40,25,0.1"}};

// Early termination off: each rank would stop on its own (the next test bounds that).
const std::string kCommon = " --backend cpu --size 48x40 --termination 1 --tf ct-soft-bone";

TEST(MpiRender, RandomVolumeReadInRangesEveryModeAndRankCount) {
  const RandomFiles& f = randomFiles();
  for (const auto& mode : kModes) {
    for (const auto& cam : kCameras) {
      expectSameAsSingleProcess(f.raw + " " + f.rawFlags, kCommon + " " + mode[1] + " " + cam[1],
                                std::string("random-") + mode[0] + "-" + cam[0], {1, 2, 3, 4, 8});
    }
  }
}

// The same voxels under a detached NRRD header in RAS space whose index axes run along A, I and L:
// the loader permutes and flips them; every rank still reads its part in ranges (OrientedView).
TEST(MpiRender, ASagittalRasNrrdIsReadInRangesReoriented) {
  const RandomFiles& f = randomFiles();
  const std::string nhdr = out("sagittal-ras.nhdr");
  FILE* h = std::fopen(nhdr.c_str(), "wb");
  const std::string header =
      "NRRD0004\ntype: uint8\ndimension: 3\nspace: right-anterior-superior\nsizes: 37 29 23\n"
      "space directions: (0,1.2,0) (0,0,-0.9) (-1,0,0)\nencoding: raw\ndata file: " +
      fs::path(f.raw).filename().string() + "\n";
  std::fputs(header.c_str(), h);
  std::fclose(h);
  const auto r =
      runCommand(mpirun(3) + cli() + " render " + nhdr + kCommon + " -o " + out("sagittal.exr"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(r.output.find("rank 0 read"), std::string::npos) << r.output;
  for (const auto& mode : {kModes[0], kModes[3]}) {
    expectSameAsSingleProcess(nhdr, kCommon + " " + mode[1] + " --camera 30,20",
                              std::string("sagittal-") + mode[0], {2, 4});
  }
}

TEST(MpiRender, GzipNrrdIsReadByRankZeroAndSent) {
  const RandomFiles& f = randomFiles();
  const auto r =
      runCommand(mpirun(3) + cli() + " render " + f.nrrd + kCommon + " -o " + out("gzip-np3.exr"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("rank 0 read the volume and sent each rank its part"), std::string::npos)
      << r.output;
  expectSameAsSingleProcess(f.nrrd, kCommon + " --mode mip --camera 120,-30", "gzip-mip", {2, 8});
}

TEST(MpiRender, RealDatasets) {
  VOLCAST_REQUIRE_DATASET(nucleon, "kan_inr/nucleon_41x41x41_uint8.raw");
  VOLCAST_REQUIRE_DATASET(headsq, "vtk-data/headsq/quarter.nhdr");
  for (const auto& mode : kModes) {
    expectSameAsSingleProcess(nucleon + " --dims 41,41,41 --type u8", kCommon + " " + mode[1],
                              std::string("nucleon-") + mode[0], {4});
  }
  // Anisotropic int16 CT, a multi-file NRRD (sent by rank 0), camera inside.
  expectSameAsSingleProcess(headsq, kCommon + " --camera 200,10,0.1", "headsq-inside", {3, 8});
  expectSameAsSingleProcess(headsq, kCommon + " --mode iso --camera 10,60", "headsq-iso", {5});
}

TEST(MpiRender, EarlyTerminationDiffersByAtMostOneMinusTheThreshold) {
  VOLCAST_REQUIRE_DATASET(nucleon, "kan_inr/nucleon_41x41x41_uint8.raw");
  expectSameAsSingleProcess(nucleon + " --dims 41,41,41 --type u8",
                            " --backend cpu --size 48x40 --termination 0.98", "nucleon-ert", {2, 8},
                            0.02 + 1e-5);
}

// One "volcast: error:" line in the whole job's output, and the exit code of its kind.
void expectOneError(const testing::CommandResult& r, int code, const std::string& needle) {
  EXPECT_EQ(r.exitCode, code) << r.output;
  size_t count = 0;
  for (size_t p = r.output.find("volcast: error:"); p != std::string::npos;
       p = r.output.find("volcast: error:", p + 1))
    ++count;
  EXPECT_EQ(count, 1u) << r.output;
  EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
}

TEST(MpiRender, ARankThatCannotReadItsPartEndsTheJobWithOneMessage) {
  const RandomFiles& f = randomFiles();
  // timeout: a hang would fail the test instead of stalling CI.
  const auto r = runCommand("VOLCAST_TEST_FAIL_PART_READ=2 timeout 60 " + mpirun(4) + cli() +
                            " render " + f.raw + " " + f.rawFlags + " -o " + out("fail.png"));
  expectOneError(r, 2, "rank 2 of 4");
  EXPECT_FALSE(fs::exists(out("fail.png")));
}

TEST(MpiRender, RankZeroFailingToLoadEndsTheJobWithOneMessage) {
  const std::string bad = out("truncated.nrrd");
  {
    std::string text = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 8\nencoding: gzip\n\n";
    text += std::string(20, 'x');
    FILE* file = std::fopen(bad.c_str(), "wb");
    std::fwrite(text.data(), 1, text.size(), file);
    std::fclose(file);
  }
  const auto r =
      runCommand("timeout 60 " + mpirun(3) + cli() + " render " + bad + " -o " + out("fail2.png"));
  expectOneError(r, 2, "rank 0 of 3");
}

TEST(MpiRender, AVolumeSmallerThanTheRankCountIsRefused) {
  const std::string tiny = out("tiny.raw");
  {
    FILE* file = std::fopen(tiny.c_str(), "wb");
    const unsigned char v[12] = {};
    std::fwrite(v, 1, sizeof v, file);
    std::fclose(file);
  }
  const auto r = runCommand("timeout 60 " + mpirun(4) + cli() + " render " + tiny +
                            " --dims 2,2,3 --type u8 -o " + out("tiny.png"));
  expectOneError(r, 1, "cannot be split into 4 parts");
}

}  // namespace
}  // namespace volcast
