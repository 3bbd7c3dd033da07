// The progress bar (volcast/progress.h): percent or a count, the rate and the ETA on one line;
// nothing at all unless its stream is a terminal.
#include <gtest/gtest.h>

#include <cstdio>

#include "volcast/progress.h"

namespace volcast {
namespace {

TEST(ProgressBar, ShowsTheCountTheRateAndTheEta) {
  const ProgressBar frames("animate", 100, nullptr, false, 0.0, "frames");
  const std::string line = frames.line(25, 5.0);  // 5 frames/s: 75 left take 15 s
  EXPECT_NE(line.find("animate ["), std::string::npos) << line;
  EXPECT_NE(line.find("25/100 frames"), std::string::npos) << line;
  EXPECT_NE(line.find("5 frames/s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 0:15"), std::string::npos) << line;
  const ProgressBar bytes("loading x", 4000000, nullptr, false);
  const std::string b = bytes.line(1000000, 0.5);
  EXPECT_NE(b.find(" 25%"), std::string::npos) << b;
  EXPECT_NE(b.find("2.0 MB/s"), std::string::npos) << b;
  EXPECT_NE(b.find("ETA 0:01"), std::string::npos) << b;
  EXPECT_EQ(bytes.line(4000000, 2).find("ETA"), std::string::npos) << "no ETA when done";
  EXPECT_NE(frames.line(10, 4000).find("ETA 10:00:00"), std::string::npos) << "hours";
}

TEST(ProgressBar, SilentUnlessTheStreamIsATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressBar off("animate", 10, f, /*terminal=*/false, 0.0, "frames");
    for (uint64_t i = 0; i <= 10; ++i)
      off.update(i);
    EXPECT_FALSE(off.drawn());
  }
  EXPECT_EQ(std::ftell(f), 0L);
  {
    ProgressBar on("animate", 10, f, true, 0.0, "frames");
    on.update(3);
    EXPECT_TRUE(on.drawn());
  }
  EXPECT_GT(std::ftell(f), 0L);
  std::fclose(f);
}

}  // namespace
}  // namespace volcast
