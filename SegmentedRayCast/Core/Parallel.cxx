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
  auto run = [&](std::size_t t)
  {
    const std::size_t begin = count * t / threads;
    const std::size_t end = count * (t + 1) / threads;
    try
    {
      for (std::size_t i = begin; i < end; ++i)
      {
        body(i);
      }
    }
    catch (...)
    {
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
    pool.emplace_back(run, t);
  }
  run(0);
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
