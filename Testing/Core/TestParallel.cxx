#include <gtest/gtest.h>

#include <atomic>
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

TEST(Parallel, ZeroCountIsANoOp)
{
  bool called = false;
  segrc::ParallelFor(0, [&](std::size_t) { called = true; });
  EXPECT_FALSE(called);
}
