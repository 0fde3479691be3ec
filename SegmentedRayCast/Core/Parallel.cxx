#include "Parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace segrc
{

namespace
{
std::atomic<unsigned> threadCountSetting{ 0 };
}

void SetThreadCount(unsigned count)
{
  threadCountSetting = count;
}

unsigned GetThreadCount()
{
  const unsigned setting = threadCountSetting.load();
  if (setting > 0)
  {
    return setting;
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

void ParallelFor(std::size_t count, const std::function<void(std::size_t)>& body)
{
  const std::size_t threads = std::min<std::size_t>(GetThreadCount(), count);
  if (threads <= 1)
  {
    for (std::size_t i = 0; i < count; ++i)
    {
      body(i);
    }
    return;
  }
  std::exception_ptr failure;
  std::mutex failureMutex;
  // Items are handed out one at a time, to whichever thread is free: a contiguous split left a
  // thread idle while the other drew the crowded half of a frame (a vessel tree's bands of rows
  // differ in work many times over). Which thread runs an item never changes what it writes.
  std::atomic<std::size_t> next{ 0 };
  std::atomic<bool> failed{ false };
  auto run = [&]()
  {
    try
    {
      for (std::size_t i = next++; i < count && !failed; i = next++)
      {
        body(i);
      }
    }
    catch (...)
    {
      failed = true;
      const std::lock_guard<std::mutex> lock(failureMutex);
      if (!failure)
      {
        failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (std::size_t t = 1; t < threads; ++t)
  {
    pool.emplace_back(run);
  }
  run();
  for (std::thread& thread : pool)
  {
    thread.join();
  }
  if (failure)
  {
    std::rethrow_exception(failure);
  }
}

} // namespace segrc
