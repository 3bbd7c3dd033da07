// The fuzz seed corpus and every saved fuzz finding, through the same in-memory entry the
// libFuzzer targets use, in the ordinary (and sanitizer) test run: seeds must load, findings
// must give a volcast::Error (never a crash or a foreign exception).
#include <filesystem>

#include "io/readers.h"
#include "io/zip_archive.h"
#include "io_test_util.h"

namespace volcast {
namespace {

namespace fs = std::filesystem;

fs::path fuzzDir() {
  return fs::path(__FILE__).parent_path().parent_path().parent_path() / "fuzz";
}

// Formats through an optional library are replayed only when volcast was built with it.
bool libraryFormatAvailable(const std::string& format) {
  return (format != "nifti" && format != "vdb") || iotest::formatAvailable(format);
}

// Returns true when it loaded, false on a volcast::Error; anything else fails the test.
bool readOne(const std::string& format, const fs::path& file) {
  const std::string bytes = iotest::readBytes(file.string());
  const std::span<const std::byte> span(reinterpret_cast<const std::byte*>(bytes.data()),
                                        bytes.size());
  try {
    if (format == "zip") {
      const io::ZipArchive zip(span, file.string());
      for (const auto& m : zip.members()) {
        (void)zip.extractPrefix(m, 132);
        (void)zip.extract(m, 1 << 20);
      }
      return true;
    }
    if (format == "tf") {
      (void)TransferFunction::fromJson(bytes, file.string());
      return true;
    }
    std::vector<std::string> notes;
    LoadOptions o;
    o.notes = &notes;
    o.maxBytes = uint64_t(64) << 20;
    const Volume v = io::readFromMemory(format, span, o, file.string());
    (void)v.valueRange();
    return true;
  } catch (const Error&) {
    return false;
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << ": a foreign exception escaped: " << e.what();
    return false;
  }
}

TEST(FuzzCorpus, SeedsLoadAndFindingsFailCleanly) {
  const fs::path dir = fuzzDir();
  ASSERT_TRUE(fs::exists(dir / "corpus")) << dir;
  int seeds = 0, findings = 0;
  for (const auto& formatDir : fs::directory_iterator(dir / "corpus")) {
    const std::string format = formatDir.path().filename().string();
    if (!libraryFormatAvailable(format)) continue;
    for (const auto& f : fs::directory_iterator(formatDir.path())) {
      ++seeds;
      // vtk.js metadata names an external data file, which in-memory reading refuses.
      const bool expectLoad = format != "vtkjs";
      EXPECT_EQ(readOne(format, f.path()), expectLoad) << f.path();
    }
  }
  if (fs::exists(dir / "regressions")) {
    for (const auto& formatDir : fs::directory_iterator(dir / "regressions")) {
      const std::string format = formatDir.path().filename().string();
      if (!libraryFormatAvailable(format)) continue;
      for (const auto& f : fs::directory_iterator(formatDir.path())) {
        ++findings;
        readOne(format, f.path());  // either outcome; only crashes and foreign exceptions fail
      }
    }
  }
  EXPECT_GE(seeds, 20);
  RecordProperty("seeds", seeds);
  RecordProperty("findings", findings);
}

}  // namespace
}  // namespace volcast
