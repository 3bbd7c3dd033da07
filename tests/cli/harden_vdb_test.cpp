// Issue 18, item 6: broken OpenVDB files must not blow up memory. The first 300 bytes of a real
// file, truncations anywhere, and random bytes after a valid header are refused (or, where the
// bytes happen to parse, loaded) with memory bounded by the file's size, never gigabytes.
#include "harden_support.h"
#include "test_support.h"

namespace volcast::harden {
namespace {

harden::RunLimits bounded() {
  harden::RunLimits l;
  l.addressSpaceBytes = uint64_t(3) << 30;  // the unfixed reader went past 5 GiB
  l.timeoutSeconds = 60;
  return l;
}

void expectBounded(const harden::Run& r, bool mayLoad) {
  EXPECT_EQ(r.signal, 0) << describe(r);
  EXPECT_FALSE(r.timedOut);
  if (!mayLoad || r.code != 0) {
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one message:\n" << r.err;
  }
  EXPECT_LT(r.maxRssKb, memoryBudgetKb(400 * 1024)) << describe(r);
}

class HardenVdb : public ::testing::Test {
 protected:
  void SetUp() override {
    VOLCAST_REQUIRE_DATASET(smoke, "openvdb-js/smoke.vdb");
    VOLCAST_REQUIRE_FORMAT("vdb");
    bytes_ = slurp(smoke);
  }
  // `volcast info` on content written as a .vdb file.
  harden::Run info(const std::string& content) {
    iotest::writeBytes(dir_.file("t.vdb"), content);
    return volcast({"info", dir_.file("t.vdb")}, dir_, bounded());
  }
  TempDir dir_;
  std::mt19937_64 rng_ = seededRng();
  std::string bytes_;  // smoke.vdb
};

TEST_F(HardenVdb, TruncatedFilesAreRefusedWithBoundedMemory) {
  for (const std::size_t n :
       {std::size_t(300), std::size_t(64 + rng_() % 1000), std::size_t(rng_() % bytes_.size())}) {
    SCOPED_TRACE(n);
    expectBounded(info(bytes_.substr(0, n)), false);
  }
}

TEST_F(HardenVdb, RandomBytesAfterAValidHeaderStayBounded) {
  for (int trial = 0; trial < 4; ++trial) {
    // Keep the header and some of the metadata, grid descriptor or tree; the rest is noise.
    const std::size_t keep = 64 + rng_() % (trial < 2 ? 1024 : 65536);
    SCOPED_TRACE(keep);
    expectBounded(info(bytes_.substr(0, keep) + randomBytes(rng_, bytes_.size() - keep)), true);
  }
}

}  // namespace
}  // namespace volcast::harden
