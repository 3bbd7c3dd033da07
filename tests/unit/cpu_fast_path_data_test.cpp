// The CPU fast path against the reference on every real dataset in ../shared/data, in every
// mode (DVR shaded and unshaded, MIP, iso at the middle of the window), with the CLI's defaults
// for files (ct-soft-bone over the volume's range, orbit 30,20): max |difference| <= 1/255 per
// channel; and conservative skipping exact against none within the fast path.
#include <gtest/gtest.h>

#include "cpu_fast_path_support.h"
#include "test_support.h"
#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast {
namespace {

struct Dataset {
  const char* name;
  const char* path;  // under shared/data
};
// bench/parity/datasets.txt lists the same files.
constexpr Dataset kDatasets[] = {
    {"nucleon", "kan_inr/nucleon_41x41x41_uint8.raw"},
    {"neghip", "vtk-data/neghip.slc"},
    {"ironProt", "vtk-data/ironProt.vtk"},
    {"hydrogen", "vtk-data/hydrogen/hydrogen.vti"},
    {"carotid", "vtk-data/carotid.vtk"},
    {"headsq", "vtk-data/headsq/quarter.nhdr"},
    {"HeadMR", "vtk-data/HeadMRVolume.mhd"},
    {"frog", "vtk-data/froggy/frogtissue.mhd"},
    {"embryo", "vtk-data/embryo.slc"},
    {"avg152T1", "vtk-data/avg152T1_RL_nifti.nii.gz"},
    {"dicom_stack", "vtk-data/DICOM_Stack/data.zip"},
    {"fuel", "VolumeRenderingData/OpenSciVis/fuel.nii.gz"},
    {"engine", "VolumeRenderingData/OpenSciVis/engine.nii.gz"},
    {"bonsai", "VolumeRenderingData/OpenSciVis/bonsai.nii.gz"},
    {"heptane", "VolumeRenderingData/OpenSciVis/heptane.nii.gz"},
    {"AVM", "VolumeRenderingData/Prism/AVM.nii.gz"},
    {"carp", "MRIcroGL10_OLD/carp.nii.gz"},
    {"LIDC2", "vtk-js/LIDC2.vti"},
    {"MNI152", "niivue/MNI152_2009_template.nii.gz"},
    {"FLAIR", "niivue/FLAIR.nrrd"},
    {"norm", "niivue/norm.mgz"},
    {"totalseg_ct", "TotalSegmentator/example_ct_dicom"},
    {"smoke", "openvdb-js/smoke.vdb"},
};

class CpuFastPathData : public ::testing::TestWithParam<int> {};

TEST_P(CpuFastPathData, MatchesTheReferenceInEveryModeAndSkipsExactly) {
  const Dataset& d = kDatasets[GetParam()];
  VOLCAST_REQUIRE_DATASET(path, d.path);
  LoadOptions opt;
  if (std::string(d.name) == "nucleon") {
    opt.raw = RawParams{};
    opt.raw->dims = {41, 41, 41};
    opt.raw->type = VoxelType::U8;
  }
  testing::FastPathCase c;
  try {
    c.volume = std::make_shared<Volume>(loadVolume(path, opt));
  } catch (const Error& e) {
    GTEST_SKIP() << d.name << ": not readable in this build: " << e.what();
  }
  c.camera = Camera::orbit(*c.volume, 30, 20);
  c.tf = TransferFunction::preset("ct-soft-bone");
  c.options.width = c.options.height = 80;
  const auto [lo, hi] = c.tf.resolveWindow(*c.volume);
  c.options.isoValue = 0.5f * (lo + hi);
  struct Mode {
    RenderMode mode;
    bool shaded;
    const char* name;
  };
  for (const Mode& m :
       {Mode{RenderMode::Dvr, true, "dvr-shaded"}, Mode{RenderMode::Dvr, false, "dvr-unshaded"},
        Mode{RenderMode::Mip, false, "mip"}, Mode{RenderMode::Iso, true, "iso"}}) {
    SCOPED_TRACE(std::string(d.name) + " " + m.name);
    c.options.mode = m.mode;
    c.options.shading = m.shaded;
    const double worst = testing::expectFastMatchesReference(c, EssMode::None);
    RecordProperty(std::string(m.name) + "_max_abs_diff", testing::formatDiff(worst));
    const Image none = testing::renderCase(c, CpuPath::Fast, EssMode::None, 0, nullptr);
    const Image skip = testing::renderCase(c, CpuPath::Fast, EssMode::Conservative, 0, nullptr);
    testing::expectIdentical(skip, none);
  }
}

INSTANTIATE_TEST_SUITE_P(Datasets, CpuFastPathData, ::testing::Range(0, int(std::size(kDatasets))),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::string(kDatasets[p.param].name);
                         });

}  // namespace
}  // namespace volcast
