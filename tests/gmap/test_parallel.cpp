// Work over threads: every iteration once, failures passed on.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "gmap/parallel.h"

namespace faisceau {
namespace {

TEST(Parallel, EveryIterationRunsOnceOnAnyThreadCount) {
  for (const int threads : {1, 2, 7}) {
    std::vector<std::atomic<int>> runs(1000);
    parallel_for(runs.size(), threads, [&](std::size_t i) { ++runs[i]; });
    for (std::size_t i = 0; i < runs.size(); ++i) ASSERT_EQ(runs[i].load(), 1) << i << " on " << threads;
  }
  parallel_for(0, 4, [](std::size_t) { FAIL(); });
}

TEST(Parallel, TheFirstFailureIsRethrown) {
  std::atomic<int> after{0};
  EXPECT_THROW(parallel_for(100, 3,
                            [&](std::size_t i) {
                              if (i == 10) throw std::runtime_error("ten");
                              ++after;
                            }),
               std::runtime_error);
  EXPECT_LT(after.load(), 100);
}

// Per-thread state: each iteration knows the one worker that runs it, and
// no worker runs two iterations at once.
TEST(Parallel, EachWorkerRunsItsIterationsAlone) {
  for (const int threads : {1, 3}) {
    std::vector<std::atomic<int>> busy(static_cast<std::size_t>(threads)), runs(500);
    std::atomic<bool> overlapped{false}, out_of_range{false};
    const std::size_t used = parallel_for(runs.size(), threads, [&](std::size_t i, std::size_t worker) {
      if (worker >= busy.size()) {
        out_of_range = true;
        return;
      }
      if (busy[worker]++ != 0) overlapped = true;
      ++runs[i];
      --busy[worker];
    });
    EXPECT_FALSE(out_of_range);
    EXPECT_FALSE(overlapped);
    EXPECT_GE(used, 1u);
    EXPECT_LE(used, std::size_t(threads));
    for (std::size_t i = 0; i < runs.size(); ++i) ASSERT_EQ(runs[i].load(), 1) << i;
  }
  EXPECT_EQ(parallel_for(2, 8, [](std::size_t, std::size_t) {}), 2u);  // no more workers than iterations
}

TEST(Parallel, AvailableThreadsIsWhatTheProcessMayUse) {
  const int n = available_threads();
  EXPECT_GE(n, 1);
  EXPECT_LE(n, int(std::max(1u, std::thread::hardware_concurrency())));
}

}  // namespace
}  // namespace faisceau
