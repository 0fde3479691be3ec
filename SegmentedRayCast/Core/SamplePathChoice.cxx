// Which sampling path is faster on this machine: MeasureSamplePaths and ChooseEightWide
// (SampleEight.h).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#include "RayCasting.h"

namespace segrc::raycast
{

namespace
{
// A 64^3 block of 16-bit noise (512 KiB, about a core's cache) and a fan of 256 oblique rays
// through it at half a voxel, about 30,000 samples: a deep ray's work without the rest of a
// frame, large enough for the clock and small enough to cost about 2 ms in all.
struct Probe
{
  glm::ivec3 dims{ 64, 64, 64 };
  std::vector<std::int16_t> voxels;
  Probe()
  {
    voxels.resize(static_cast<std::size_t>(dims.x) * dims.y * dims.z);
    std::uint32_t state = 12345u;
    for (std::int16_t& v : voxels)
    {
      state = state * 1664525u + 1013904223u; // a fixed sequence: the same block every time
      v = static_cast<std::int16_t>((state >> 16) % 1000u);
    }
  }

  // ns a sample of one pass over the rays, four (eight false) or eight at a time.
  double Time(bool eight) const
  {
    const glm::dvec3 direction(0.11, 0.07, 0.99);
    const double step = 0.5;
    const double last = std::floor((dims.z - 2) / (step * direction.z));
    std::size_t samples = 0;
    float sink = 0.0f;
    const auto start = std::chrono::steady_clock::now();
    for (int r = 0; r < 256; ++r)
    {
      const glm::dvec3 origin(2.0 + 0.23 * (r % 16), 2.0 + 0.19 * (r / 16), 0.5);
      MaximumPolicy policy;
#if SEGRC_HAS_AVX2_PATH
      samples +=
        eight ? SampleEightSteps(voxels.data(), dims, origin, direction, 0.0, last, step, policy)
              : SampleFourSteps(voxels.data(), dims, origin, direction, 0.0, last, step, policy);
#else
      (void)eight;
      samples += SampleFourSteps(voxels.data(), dims, origin, direction, 0.0, last, step, policy);
#endif
      sink += policy.value;
    }
    const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
    // Keeps the samples from being optimized away.
    volatile float kept = sink;
    (void)kept;
    return ns / static_cast<double>(std::max<std::size_t>(samples, 1));
  }
};
} // namespace

SamplePathTimes MeasureSamplePaths()
{
  const Probe probe;
  SamplePathTimes times;
  times.four = std::numeric_limits<double>::infinity();
  times.eight = HasEightWide() ? std::numeric_limits<double>::infinity() : 0.0;
  // Alternating rounds, the fastest of each: a round slowed by another thread's work or a
  // frequency change costs both paths alike.
  for (int round = 0; round < 3; ++round)
  {
    times.four = std::min(times.four, probe.Time(false));
    if (HasEightWide())
    {
      times.eight = std::min(times.eight, probe.Time(true));
    }
  }
  return times;
}

bool ChooseEightWide()
{
  static const bool wide = HasEightWide() && !std::getenv("SEGRC_NO_AVX2") &&
                           (std::getenv("SEGRC_AVX2") != nullptr ||
                            []
                            {
                              const SamplePathTimes t = MeasureSamplePaths();
                              return t.eight < t.four;
                            }());
  return wide;
}

} // namespace segrc::raycast
