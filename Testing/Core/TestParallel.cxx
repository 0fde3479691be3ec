#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "Parallel.h"

namespace
{
struct ThreadCountGuard
{
  unsigned saved = segrc::GetThreadCount();
  ~ThreadCountGuard() { segrc::SetThreadCount(saved); }
};
} // namespace

TEST(Parallel, RunsEveryIndexExactlyOnce)
{
  ThreadCountGuard guard;
  for (unsigned threads : { 1u, 2u, 5u })
  {
    segrc::SetThreadCount(threads);
    std::vector<int> hits(1001, 0);
    segrc::ParallelFor(hits.size(), [&](std::size_t i) { ++hits[i]; });
    for (int h : hits)
    {
      ASSERT_EQ(h, 1);
    }
  }
}

TEST(Parallel, RethrowsOnTheCaller)
{
  ThreadCountGuard guard;
  segrc::SetThreadCount(3);
  std::atomic<int> ran{ 0 };
  EXPECT_THROW(segrc::ParallelFor(30,
                                  [&](std::size_t i)
                                  {
                                    ++ran;
                                    if (i == 17)
                                      throw std::runtime_error("boom");
                                  }),
               std::runtime_error);
  EXPECT_GE(ran.load(), 1);
}

// A slow item must not hold back the items after it: while item 0 runs, the other thread takes
// every other item (a fixed split in halves would leave items 1..9 queued behind item 0, which
// is what left one thread idle while the other drew the crowded rows of a frame).
TEST(Parallel, ASlowItemDoesNotHoldBackTheRest)
{
  ThreadCountGuard guard;
  segrc::SetThreadCount(2);
  constexpr std::size_t kItems = 20;
  std::mutex mutex;
  std::condition_variable done;
  std::size_t others = 0;
  bool othersRanWhileFirstWaited = false;
  segrc::ParallelFor(kItems,
                     [&](std::size_t i)
                     {
                       std::unique_lock<std::mutex> lock(mutex);
                       if (i == 0)
                       {
                         // Bounded, so that a regression fails instead of hanging.
                         othersRanWhileFirstWaited = done.wait_for(
                           lock, std::chrono::seconds(20), [&] { return others == kItems - 1; });
                         return;
                       }
                       ++others;
                       done.notify_all();
                     });
  EXPECT_TRUE(othersRanWhileFirstWaited);
  EXPECT_EQ(others, kItems - 1);
}

TEST(Parallel, ZeroCountIsANoOp)
{
  bool called = false;
  segrc::ParallelFor(0, [&](std::size_t) { called = true; });
  EXPECT_FALSE(called);
}
