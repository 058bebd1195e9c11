// The one thread pool (reasoning/parallel.h).
#include "reasoning/parallel.h"

#include "reasoning/text_format.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace motive {
namespace {

TEST(ParallelForTest, RunsEveryIndexOnce) {
  for (int jobs : {1, 2, 8}) {
    std::vector<std::atomic<int>> runs(100);
    ParallelFor(runs.size(), jobs, [&](size_t i) { ++runs[i]; });
    for (const auto& r : runs) EXPECT_EQ(r.load(), 1) << jobs << " jobs";
  }
  ParallelFor(0, 4, [](size_t) { FAIL() << "no index to run"; });
}

TEST(ParallelForTest, RunsTheRestAfterAThrowThenRethrowsTheFirst) {
  std::atomic<int> ran{0};
  EXPECT_THROW(ParallelFor(20, 3,
                           [&](size_t i) {
                             ++ran;
                             if (i == 5) throw std::runtime_error("index 5");
                           }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 20);
}

TEST(FormatFixedTest, DecimalsAndTheTextOfNonFiniteNumbers) {
  EXPECT_EQ(FormatFixed(0.25, 3), "0.250");
  EXPECT_EQ(FormatFixed(-1.0 / 3.0, 2), "-0.33");
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(FormatFixed(inf, 3), "∞");
  EXPECT_EQ(FormatFixed(-inf, 3), "−∞");
  EXPECT_EQ(FormatFixed(std::nan(""), 3), "-");
  EXPECT_EQ(FormatFixed(std::nan(""), 3, {"n/a", "inf", "-inf"}), "n/a");
  EXPECT_EQ(FormatFixed(-inf, 3, {"n/a", "inf", "-inf"}), "-inf");
}

}  // namespace
}  // namespace motive
