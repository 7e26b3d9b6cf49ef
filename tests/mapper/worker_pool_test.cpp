#include "mapper/worker_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace rbpf::mapper {
namespace {

TEST(WorkerPool, CallsEveryIndexOnceInEveryJob) {
  for (const int threads : {1, 2, 5}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (const int n : {0, 1, 3, 30, 1000}) {
      for (int job = 0; job < 20; ++job) {
        std::vector<std::atomic<int>> calls(static_cast<size_t>(n));
        pool.ParallelFor(n, [&](int i) { calls[static_cast<size_t>(i)].fetch_add(1); });
        for (int i = 0; i < n; ++i) ASSERT_EQ(calls[static_cast<size_t>(i)].load(), 1) << i;
      }
    }
  }
}

TEST(WorkerPool, RethrowsTheFirstErrorAfterTheOthersFinishAndStaysUsable) {
  WorkerPool pool(3);
  std::atomic<int> done{0};
  EXPECT_THROW(pool.ParallelFor(100,
                                [&](int i) {
                                  if (i == 17) throw std::runtime_error("particle 17");
                                  done.fetch_add(1);
                                }),
               std::runtime_error);
  EXPECT_EQ(done.load(), 99);  // every other index still ran
  std::atomic<int> again{0};
  pool.ParallelFor(10, [&](int) { again.fetch_add(1); });
  EXPECT_EQ(again.load(), 10);
}

TEST(WorkerPool, ResolvesZeroThreadsToTheMachine) {
  EXPECT_EQ(ResolveThreads(3), 3);
  EXPECT_GE(ResolveThreads(0), 1);
}

}  // namespace
}  // namespace rbpf::mapper
