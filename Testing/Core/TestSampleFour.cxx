// Four (SSE2) and eight (AVX2) samples at once equal scalar samples bit for bit: every image
// type, points inside, on and beyond the block's faces, flat axes, negative zero, NaN voxels;
// and a ray marched several at a time gives March's old one-at-a-time value, its t and its
// sample count. ctest runs these once more with SEGRC_NO_AVX2 set, so both paths are checked on
// a processor with AVX2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "RayCasting.h"

using namespace segrc;
using namespace segrc::raycast;

namespace
{
bool SameBits(float a, float b)
{
  return std::memcmp(&a, &b, sizeof a) == 0;
}

template<typename T>
std::vector<T> RandomVoxels(const glm::ivec3& n, unsigned seed)
{
  std::vector<T> v(static_cast<std::size_t>(n.x) * n.y * n.z);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (T& x : v)
  {
    const double lo = std::is_floating_point_v<T> ? -3000.0 : double(std::numeric_limits<T>::min());
    const double hi = std::is_floating_point_v<T> ? 3000.0 : double(std::numeric_limits<T>::max());
    x = static_cast<T>(lo + (hi - lo) * u(rng));
    if constexpr (std::is_floating_point_v<T>)
    {
      if (rng() % 50 == 0)
        x = std::numeric_limits<T>::quiet_NaN();
    }
  }
  return v;
}

// Points on random rays, many beyond the block (clamped), with t from a ray's multiples of a
// step, `Width` at a time through `sample`.
template<typename T, int Width, typename Sample>
void ExpectWideEqualScalar(const glm::ivec3& n, unsigned seed, Sample&& sample)
{
  const std::vector<T> v = RandomVoxels<T>(n, seed);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  int compared = 0;
  for (int ray = 0; ray < 400; ++ray)
  {
    const glm::dvec3 o(u(rng) * n.x, u(rng) * n.y, u(rng) * n.z);
    glm::dvec3 d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    if (ray % 7 == 0)
      d = { 0.0, -0.0, 1.0 }; // axis-aligned, with a negative zero
    const double step = 0.37;
    for (double k = -8.0; k < 60.0; k += Width)
    {
      double t[Width];
      for (int j = 0; j < Width; ++j)
        t[j] = (k + j) * step;
      float wide[Width];
      sample(v.data(), n, o, d, t, wide);
      for (int j = 0; j < Width; ++j)
      {
        const float one = SampleInside(v.data(), n, o + t[j] * d);
        ASSERT_TRUE(SameBits(one, wide[j]) || (std::isnan(one) && std::isnan(wide[j])))
          << "ray " << ray << " t " << t[j] << ": " << one << " vs " << wide[j];
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 20000);
}

template<typename T>
void ExpectFourEqualScalar(const glm::ivec3& n, unsigned seed)
{
  ExpectWideEqualScalar<T, 4>(n,
                              seed,
                              [](const T* data,
                                 const glm::ivec3& dims,
                                 const glm::dvec3& o,
                                 const glm::dvec3& d,
                                 const double* t,
                                 float* out) { SampleFour(data, dims, o, d, t, out); });
}

#if SEGRC_HAS_AVX2_PATH
// Out of line and marked AVX2, as SampleEight may be inlined only there.
template<typename T>
__attribute__((target("avx2"))) void CallSampleEight(const T* data,
                                                     const glm::ivec3& n,
                                                     const glm::dvec3& o,
                                                     const glm::dvec3& d,
                                                     const double* t,
                                                     float* out)
{
  SampleEight(data, n, o, d, t, out);
}

template<typename T>
void ExpectEightEqualScalar(const glm::ivec3& n, unsigned seed)
{
  ASSERT_TRUE(EightWideFits<T>(n));
  ExpectWideEqualScalar<T, 8>(n, seed, CallSampleEight<T>);
}
#endif
} // namespace

TEST(SampleFour, EqualsScalarSamplesForEveryImageType)
{
  ExpectFourEqualScalar<std::uint8_t>({ 13, 11, 9 }, 1);
  ExpectFourEqualScalar<std::int16_t>({ 13, 11, 9 }, 2);
  ExpectFourEqualScalar<std::uint16_t>({ 13, 11, 9 }, 3);
  ExpectFourEqualScalar<float>({ 13, 11, 9 }, 4);
}

TEST(SampleEight, EqualsScalarSamplesForEveryImageTypeItServes)
{
#if SEGRC_HAS_AVX2_PATH
  if (!EightWide())
  {
    GTEST_SKIP() << "no AVX2 here, or SEGRC_NO_AVX2 is set";
  }
  ExpectEightEqualScalar<std::int16_t>({ 13, 11, 9 }, 2);
  ExpectEightEqualScalar<std::uint16_t>({ 13, 11, 9 }, 3);
  ExpectEightEqualScalar<float>({ 13, 11, 9 }, 4);
  ExpectEightEqualScalar<std::int16_t>({ 7, 1, 5 }, 5); // one slice in y
  ExpectEightEqualScalar<std::int16_t>({ 6, 5, 1 }, 6); // one slice in z
  ExpectEightEqualScalar<std::int16_t>({ 2, 2, 2 }, 7); // one cell
  ExpectEightEqualScalar<float>({ 2, 1, 6 }, 9);
#else
  GTEST_SKIP() << "not built for x86";
#endif
}

TEST(SampleEight, ServesOnlyWhatItCanRead)
{
  // 8-bit pairs would be read past the image's end; one voxel wide in x has no pairs; a gather
  // lane holds indices below 2^31.
  EXPECT_FALSE(EightWideFits<std::uint8_t>({ 13, 11, 9 }));
  EXPECT_FALSE(EightWideFits<std::int16_t>({ 1, 11, 9 }));
  EXPECT_FALSE(EightWideFits<std::int16_t>({ 2048, 1024, 1024 }));
  EXPECT_TRUE(EightWideFits<std::int16_t>({ 1024, 1024, 1024 }));
  // The environment's switches are what ctest's two runs of these tests rely on: the first
  // forces eight at a time where there is AVX2, the second four at a time.
  if (std::getenv("SEGRC_NO_AVX2"))
  {
    EXPECT_FALSE(EightWide());
  }
  else if (std::getenv("SEGRC_AVX2"))
  {
    EXPECT_EQ(EightWide(), HasEightWide());
  }
}

// Without either switch, the path is the one that measured faster here; the measurement times
// both paths over the same samples.
TEST(SampleEight, ThePathIsChosenByTimingBoth)
{
  const SamplePathTimes times = MeasureSamplePaths();
  EXPECT_TRUE(std::isfinite(times.four) && times.four > 0.0) << times.four;
  if (HasEightWide())
  {
    EXPECT_TRUE(std::isfinite(times.eight) && times.eight > 0.0) << times.eight;
  }
  else
  {
    EXPECT_EQ(times.eight, 0.0);
    EXPECT_FALSE(EightWide());
  }
  // A sample costs nanoseconds either way; a microsecond would mean the probe timed something
  // else (a page fault per sample, a wrong count).
  EXPECT_LT(times.four, 1000.0);
  EXPECT_LT(times.eight, 1000.0);
  // One decision for the process: what this program asks is what the library chose.
  EXPECT_EQ(EightWide(), ChooseEightWide());
  // Unforced (ctest runs this test once more with neither switch set), the decision is the
  // faster path, wherever the two differ by more than a fresh measurement's noise.
  if (!std::getenv("SEGRC_NO_AVX2") && !std::getenv("SEGRC_AVX2") && HasEightWide() &&
      std::abs(times.eight - times.four) > 0.25 * std::min(times.eight, times.four))
  {
    EXPECT_EQ(ChooseEightWide(), times.eight < times.four)
      << "four " << times.four << " ns, eight " << times.eight << " ns a sample";
  }
}

TEST(SampleFour, EqualsScalarSamplesOnFlatAndThinGrids)
{
  ExpectFourEqualScalar<std::int16_t>({ 7, 1, 5 }, 5); // one slice in y
  ExpectFourEqualScalar<std::int16_t>({ 6, 5, 1 }, 6); // one slice in z
  ExpectFourEqualScalar<std::int16_t>({ 2, 2, 2 }, 7); // one cell
  ExpectFourEqualScalar<std::int16_t>({ 1, 4, 4 }, 8); // one voxel wide in x: scalar path
  ExpectFourEqualScalar<float>({ 1, 1, 6 }, 9);
}

// The value, t and count of a MIP, MinIP and alpha ray, against a one-at-a-time march written
// out here as March was before it took samples four at a time.
template<typename T>
void ExpectMarchAsOneAtATime(unsigned seed)
{
  const glm::ivec3 n(21, 17, 12);
  const std::vector<T> v = RandomVoxels<T>(n, seed);
  const TransferFunction tf =
    TransferFunction::Ramp(-20000.0f, 30000.0f, { 1.0f, 0.8f, 0.6f }, 0.3f);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int ray = 0; ray < 300; ++ray)
  {
    const glm::dvec3 o(u(rng) * n.x, u(rng) * n.y, -2.0);
    const glm::dvec3 d(u(rng) - 0.5, u(rng) - 0.5, 1.0);
    const Interval span{ 2.0 + 3.0 * u(rng), 2.0 + 12.0 * u(rng) + 3.0 };
    const double step = 0.25;
    MaximumPolicy max;
    MinimumPolicy min;
    AlphaPolicy alpha(tf, step);
    MaximumPolicy max1;
    MinimumPolicy min1;
    AlphaPolicy alpha1(tf, step);
    std::size_t n1 = 0;
    std::size_t a1 = 0;
    const double first = std::ceil(span.lo / step);
    const double last = std::floor(span.hi / step);
    for (double k = first; k <= last; k += 1.0)
    {
      const float s = SampleInside(v.data(), n, o + (k * step) * d);
      max1.Add(s, k * step);
      min1.Add(s, k * step);
      ++n1;
      if (!alpha1.Done())
      {
        alpha1.Add(s, k * step);
        ++a1;
      }
    }
    EXPECT_EQ(March(v.data(), n, o, d, span, step, max), n1);
    EXPECT_EQ(March(v.data(), n, o, d, span, step, min), n1);
    EXPECT_EQ(March(v.data(), n, o, d, span, step, alpha), a1);
    EXPECT_TRUE(SameBits(max.value, max1.value));
    EXPECT_EQ(max.at, max1.at);
    EXPECT_TRUE(SameBits(min.value, min1.value));
    EXPECT_EQ(min.at, min1.at);
    for (int c = 0; c < 4; ++c)
      EXPECT_TRUE(SameBits(alpha.color[c], alpha1.color[c]));
  }
}

TEST(SampleFour, MarchGivesTheOneAtATimeResult)
{
  ExpectMarchAsOneAtATime<std::int16_t>(11);
  ExpectMarchAsOneAtATime<float>(13); // NaN voxels, which never win
}

// A MIP's or MinIP's extreme kept from farther along the ray (a brick walk takes runs out of
// order) moves to the nearest sample equal to it: a block of samples is passed over only when
// every one of them is strictly beyond the extreme, on either path.
TEST(SampleFour, SamplesEqualToTheExtremeMoveItNearer)
{
  Grid g;
  g.dims = { 16, 16, 16 };
  const std::vector<std::int16_t> flat(g.VoxelCount(), 7);
  const glm::dvec3 o(1.0, 2.0, 0.5);
  const glm::dvec3 d(0.1, 0.2, 0.9);
  for (const double last : { 40.0, 45.0 }) // whole blocks, and a part block at the end
  {
    MaximumPolicy highest;
    highest.Add(7.0f, 1e9);
    EXPECT_EQ(SampleSteps(flat.data(), g.dims, o, d, 0.0, last, 0.25, highest), last + 1.0);
    EXPECT_EQ(highest.at, 0.0);
    MinimumPolicy lowest;
    lowest.Add(7.0f, 1e9);
    EXPECT_EQ(SampleSteps(flat.data(), g.dims, o, d, 0.0, last, 0.25, lowest), last + 1.0);
    EXPECT_EQ(lowest.at, 0.0);
  }
}
