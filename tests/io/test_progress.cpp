// The progress line (io/progress.hpp) after a restart: it must say where the run stands, not
// where this invocation does. Reference: a run of 1,000 steps with T = 100 steps restarted at
// step 600 is, at step 700, at step 700/1000 and t/T = 7 (by hand).
#include <gtest/gtest.h>

#include "winglbm/io/progress.hpp"

using namespace winglbm;

namespace {
std::string printed(Progress& progress, std::int64_t step, const std::string& extra) {
  testing::internal::CaptureStdout();
  progress.report(step, extra);
  return testing::internal::GetCapturedStdout();
}
}  // namespace

TEST(Progress, RestartedRunShowsItsOwnStepAndTime) {
  Progress progress(600, 1000, 100, 1.0, 0.0, true);
  const std::string line = printed(progress, 700, "CL 0.1");
  EXPECT_EQ(line.rfind("step 700/1000  t/T 7.0000  ", 0), 0u) << line;
  EXPECT_NE(line.find("CL 0.1"), std::string::npos) << line;
}

TEST(Progress, FreshRunCountsFromZero) {
  Progress progress(0, 400, 100, 1.0, 0.0, true);
  const std::string line = printed(progress, 50, "");
  EXPECT_EQ(line.rfind("step 50/400  t/T 0.5000  ", 0), 0u) << line;
}

TEST(Progress, DisabledPrintsNothing) {
  Progress progress(0, 400, 100, 1.0, 0.0, false);
  EXPECT_EQ(printed(progress, 50, "x"), "");
}
