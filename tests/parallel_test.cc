#include "solvers/internal/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace lrfcal {
namespace {

TEST(ParallelFor, RunsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> runs(1000);
    ParallelFor(1000, threads, [&](int i) { ++runs[i]; });
    for (const auto& r : runs) ASSERT_EQ(r.load(), 1) << threads << " threads";
  }
}

TEST(ParallelFor, NothingToDoIsFine) {
  int calls = 0;
  ParallelFor(0, 2, [&](int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, AnExceptionReachesTheCaller) {
  EXPECT_THROW(ParallelFor(100, 2,
                           [](int i) {
                             if (i == 37) throw std::runtime_error("task 37");
                           }),
               std::runtime_error);
}

TEST(ResolveThreads, ZeroMeansEveryCore) {
  EXPECT_GE(ResolveThreads(0), 1);
  EXPECT_EQ(ResolveThreads(3), 3);
}

}  // namespace
}  // namespace lrfcal
