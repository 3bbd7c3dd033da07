// Time series (volcast/series.h): the moving blob in every input form — a list, a glob, a folder
// of numbered files, 4-D NIfTI, NRRD and MetaImage (raw and compressed) — read step by step with
// the voxels of each step exact; steps that differ refused naming the file and the field; 4-D
// headers that promise more than their files hold refused before reading.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/time_steps.h"
#include "series/series_inputs.h"
#include "series_test_files.h"
#include "volcast/series.h"

namespace volcast {
namespace {

using iotest::expectBadInput;
using iotest::TempDir;
using seriestest::blobStep;
using seriestest::voxelBytes;

constexpr int kSteps = 4;

LoadOptions quietOptions(std::vector<std::string>* notes) {
  LoadOptions o;
  o.progress = false;
  o.notes = notes;
  return o;
}

// Every step of the series is the blob of that step, voxel for voxel.
void expectBlobSteps(const VolumeSeries& s, int steps) {
  ASSERT_EQ(s.size(), steps);
  EXPECT_EQ(s.dims(), (Dims{seriestest::kSide, seriestest::kSide, seriestest::kSide}));
  EXPECT_EQ(s.type(), VoxelType::U8);
  for (int t = steps - 1; t >= 0; --t) {  // out of order: each step is read on its own
    const auto v = s.load(t);
    EXPECT_EQ(voxelBytes(*v), voxelBytes(blobStep(t))) << s.stepName(t);
  }
  EXPECT_EQ(s.firstStepRange().max, blobStep(0).valueRange().max);
}

TEST(Series, ListGlobAndFolderOfNumberedFiles) {
  TempDir dir;
  std::vector<std::string> notes;
  const auto files = seriestest::writeStepFiles(dir, "blob", kSteps);
  const VolumeSeries list = VolumeSeries::open(files, quietOptions(&notes));
  EXPECT_EQ(list.kind(), "list");
  expectBlobSteps(list, kSteps);
  EXPECT_EQ(list.stepName(2), files[2]);

  const VolumeSeries glob = VolumeSeries::open({dir.file("blob_*.nrrd")}, quietOptions(&notes));
  EXPECT_EQ(glob.kind(), "glob");
  expectBlobSteps(glob, kSteps);

  const VolumeSeries folder = VolumeSeries::open({dir.path().string()}, quietOptions(&notes));
  EXPECT_EQ(folder.kind(), "folder");
  expectBlobSteps(folder, kSteps);
}

TEST(Series, FourDimensionalFilesReadAStepAtATime) {
  TempDir dir;
  std::vector<std::string> notes;
  struct Case {
    std::string path, kind;
  };
  std::vector<Case> cases = {
      {seriestest::writeNrrd4d(dir, "raw.nrrd", kSteps, false), "4-D nrrd"},
      {seriestest::writeNrrd4d(dir, "gz.nrrd", kSteps, true), "4-D nrrd"},
      {seriestest::writeMhd4d(dir, "raw4d", kSteps, false), "4-D metaimage"},
      {seriestest::writeMhd4d(dir, "zlib4d", kSteps, true), "4-D metaimage"},
  };
  if (iotest::formatAvailable("nifti")) {
    cases.push_back({seriestest::writeNifti4d(dir, "raw.nii", kSteps, false), "4-D nifti"});
    cases.push_back({seriestest::writeNifti4d(dir, "gz.nii.gz", kSteps, true), "4-D nifti"});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.path);
    const VolumeSeries s = VolumeSeries::open({c.path}, quietOptions(&notes));
    EXPECT_EQ(s.kind(), c.kind);
    expectBlobSteps(s, kSteps);
    EXPECT_EQ(s.stepName(3), c.path + ", step 3");
    // loadVolume reads one step: the first with a note, or the one asked for.
    std::vector<std::string> loadNotes;
    EXPECT_EQ(voxelBytes(iotest::load(c.path, &loadNotes)), voxelBytes(blobStep(0)));
    EXPECT_TRUE(iotest::anyContains(loadNotes, "4 time steps")) << c.path;
    LoadOptions o;
    o.timeStep = 2;
    EXPECT_EQ(voxelBytes(iotest::load(c.path, nullptr, o)), voxelBytes(blobStep(2)));
  }
}

TEST(Series, AOneStepSeriesIsTheFileItself) {
  TempDir dir;
  const auto files = seriestest::writeStepFiles(dir, "one", 1);
  const VolumeSeries s = VolumeSeries::open(files, quietOptions(nullptr));
  EXPECT_EQ(s.kind(), "file");
  expectBlobSteps(s, 1);
  EXPECT_THROW(s.load(1), Error);
}

TEST(Series, AStepOfOtherDimsOrTypeIsRefusedNamingItsFile) {
  TempDir dir;
  auto files = seriestest::writeStepFiles(dir, "blob", kSteps);
  seriestest::writeStepNrrd(files[2], blobStep(2, 16));  // 16^3 among 32^3
  const VolumeSeries s = VolumeSeries::open(files, quietOptions(nullptr));
  EXPECT_NO_THROW(s.load(1));
  expectBadInput([&] { s.load(2); }, {files[2], "dims", "32x32x32", "16x16x16", files[0]});

  Volume wide = Volume::allocate({32, 32, 32}, VoxelType::U16, "u16");
  seriestest::writeStepNrrd(files[3], wide);
  expectBadInput([&] { s.load(3); }, {files[3], "type", "u8", "u16"});

  iotest::writeBytes(files[1], "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 32 32 32\n\nshort");
  expectBadInput([&] { s.load(1); }, {files[1], "data"});
}

TEST(Series, InputsThatAreNoSeriesAreRefusedNamingThem) {
  TempDir dir;
  const auto files = seriestest::writeStepFiles(dir, "blob", 2);
  expectBadInput(
      [&] {
        VolumeSeries::open({files[0], dir.file("missing.nrrd")});
      },
      {"missing.nrrd", "no such file"});
  expectBadInput([&] { VolumeSeries::open({dir.file("nothing_*.nrrd")}); },
                 {"nothing_*.nrrd", "files", "none"});
  seriestest::writeStepNrrd(dir.file("mask.nrrd"), blobStep(0));
  expectBadInput([&] { VolumeSeries::open({dir.path().string()}); },
                 {dir.path().string(), "numbered", "mask.nrrd"});
}

TEST(Series, FourDimensionalHeadersPromisingMoreThanTheFileHoldsAreRefused) {
  TempDir dir;
  // A raw 4-D NRRD cut short: refused before any step is read, naming the file.
  const std::string path = seriestest::writeNrrd4d(dir, "cut.nrrd", kSteps, false);
  const std::string bytes = iotest::readBytes(path);
  iotest::writeBytes(path, bytes.substr(0, bytes.size() - 100));
  expectBadInput([&] { VolumeSeries::open({path}); }, {path, "data", "4 steps of 32x32x32"});
  // A tiny gzip stream claiming a million steps: over deflate's ratio bound.
  const std::string big = dir.file("big.nrrd");
  iotest::writeBytes(big,
                     "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 512 512 512 1000000\nkinds: "
                     "domain domain domain time\nencoding: gzip\n\n" +
                         iotest::compress("x"));
  expectBadInput([&] { VolumeSeries::open({big}); }, {big, "sizes"});
}

TEST(Series, NaturalOrderComparesNumbersAsNumbers) {
  EXPECT_TRUE(series::naturalLess("step_2.nrrd", "step_10.nrrd"));
  EXPECT_FALSE(series::naturalLess("step_10.nrrd", "step_2.nrrd"));
  EXPECT_TRUE(series::naturalLess("a_009", "a_10"));
  EXPECT_TRUE(series::naturalLess("a_1", "b_0"));
  EXPECT_FALSE(series::naturalLess("a_1", "a_1"));
}

TEST(Series, ANoteEveryStepRepeatsIsShownOnce) {
  TempDir dir;
  // int8 steps widen to i16 with a note on each read; the series prints it for the first only.
  std::vector<std::string> files;
  for (int t = 0; t < 3; ++t) {
    files.push_back(dir.file("s" + std::to_string(t) + ".nrrd"));
    iotest::writeBytes(files.back(),
                       "NRRD0004\ntype: int8\ndimension: 3\nsizes: 4 4 4\n"
                       "encoding: raw\n\n" +
                           std::string(64, '\x01'));
  }
  LoadOptions o;
  o.progress = false;
  ::testing::internal::CaptureStderr();
  const VolumeSeries s = VolumeSeries::open(files, o);
  for (int t = 1; t < 3; ++t)
    s.load(t);
  const std::string err = ::testing::internal::GetCapturedStderr();
  const std::size_t first = err.find("int8 voxels widened");
  ASSERT_NE(first, std::string::npos) << err;
  EXPECT_NE(err.find(files[0]), std::string::npos) << "the note names the first step: " << err;
  EXPECT_EQ(err.find("int8 voxels widened", first + 1), std::string::npos) << err;
}

}  // namespace
}  // namespace volcast
