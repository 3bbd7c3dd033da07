// The GPU memory budget: parsing of --gpu-memory-budget values, the split of a budget into pool
// slots, tables and staging (never more than the budget; none when one brick does not fit), the
// options' validation and the reports' wording.
#include <gtest/gtest.h>

#include "accel/brick_plan.h"
#include "volcast/error.h"
#include "volcast/gpu_memory.h"

namespace volcast {
namespace {

TEST(OocBudget, ParsesAutoAndByteCounts) {
  EXPECT_EQ(parseGpuMemoryBudget("auto"), std::nullopt);
  EXPECT_EQ(parseGpuMemoryBudget("AUTO"), std::nullopt);
  EXPECT_EQ(parseGpuMemoryBudget("123456"), 123456u);
  EXPECT_EQ(parseGpuMemoryBudget("64k"), 65536u);
  EXPECT_EQ(parseGpuMemoryBudget("512M"), 512ull << 20);
  EXPECT_EQ(parseGpuMemoryBudget("512MiB"), 512ull << 20);
  EXPECT_EQ(parseGpuMemoryBudget("1.5G"), 3ull << 29);
  EXPECT_EQ(parseGpuMemoryBudget("8 GiB"), 8ull << 30);
  EXPECT_EQ(parseGpuMemoryBudget("2t"), 2ull << 40);
  for (const char* bad : {"", "x", "-1", "0", "0.1", "5 parsecs", "1e30G", "nan", "G"}) {
    try {
      parseGpuMemoryBudget(bad, "--budget-flag");
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Usage);
      EXPECT_NE(std::string(e.what()).find("--budget-flag"), std::string::npos) << e.what();
    }
  }
}

TEST(OocBudget, ABudgetSplitsIntoSlotsTablesAndStagingWithinItself) {
  const core::BrickLayout l = core::makeBrickLayout({512, 512, 300}, 5, 1);  // 16*16*10 bricks
  const uint64_t slot = 35ull * 35 * 35;
  for (const uint64_t budget : {1ull << 20, 10ull << 20, 1ull << 30, 40ull << 30}) {
    const accel::BrickBudget b = accel::brickBudgetFor(budget, l, 1);
    EXPECT_EQ(b.slotBytes, slot);
    EXPECT_EQ(b.tableBytes, 2560u * 9);
    ASSERT_GT(b.slots, 0u) << budget;
    EXPECT_LE(b.slots * slot + b.tableBytes + 2 * b.stagingBytes, budget);
    EXPECT_GT((b.slots + 1) * slot + b.tableBytes + 2 * b.stagingBytes, budget) << "all used";
    EXPECT_GE(b.stagingBytes, slot);
    EXPECT_LE(b.stagingBytes, 64u << 20);
  }
  const accel::BrickBudget none = accel::brickBudgetFor(3 * slot, l, 1);
  EXPECT_EQ(none.slots, 0u);
  EXPECT_EQ(none.minimumBytes, 2560u * 9 + 3 * slot);
  EXPECT_EQ(accel::brickBudgetFor(none.minimumBytes, l, 1).slots, 1u);
  EXPECT_EQ(accel::brickBudgetFor(none.minimumBytes - 1, l, 1).slots, 0u);
  // Wider voxels, fewer slots.
  EXPECT_LT(accel::brickBudgetFor(1ull << 30, l, 4).slots,
            accel::brickBudgetFor(1ull << 30, l, 1).slots / 3);
}

TEST(OocBudget, OptionsAreValidatedAndReportsSayWhatHappened) {
  GpuMemoryOptions o;
  EXPECT_NO_THROW(o.validate());
  o.brickSize = 48;
  EXPECT_THROW(o.validate(), Error);
  o.brickSize = 4;
  EXPECT_THROW(o.validate(), Error);
  o.brickSize = 64;
  o.budgetBytes = 0;
  EXPECT_THROW(o.validate(), Error);
  o.budgetBytes = 1 << 20;
  EXPECT_NO_THROW(o.validate());

  ResidencyReport r;
  r.volumeBytes = 3ull << 30;
  r.budgetBytes = 1ull << 30;
  r.bricked = true;
  r.reason = "the volume does not fit the budget";
  r.bricks = 4096;
  r.brickSize = 32;
  r.apron = 1;
  r.slots = 1200;
  r.poolBytes = 900ull << 20;
  const std::string s = r.describe();
  for (const char* w : {"3.00 GiB", "1.00 GiB", "bricks", "does not fit", "1200 slots", "32^3"})
    EXPECT_NE(s.find(w), std::string::npos) << w << " in " << s;
  r.bricked = false;
  r.reason = "the volume fits the budget";
  EXPECT_NE(r.describe().find("in core"), std::string::npos) << r.describe();
  BrickedFrameReport f;
  f.needed = 10;
  f.uploaded = 4;
  f.uploadBytes = 4 << 20;
  f.copyMs = 1.0;
  f.passes = 3;
  f.chunks = 3;
  f.multiPass = true;
  EXPECT_NEAR(f.copyGBps(), 4.194304, 1e-9);
  EXPECT_NE(f.describe().find("3 chunks"), std::string::npos) << f.describe();
  EXPECT_EQ(formatBytes(740), "740 B");
  EXPECT_EQ(formatBytes(3 << 19), "1.5 MiB");
}

}  // namespace
}  // namespace volcast
