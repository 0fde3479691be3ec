#pragma once
// Private to the core: sampling a volume along a ray and combining the samples. The compositing
// rules are small policies of one templated ray loop, so the loop is written once. Last, the
// phases of a frame that FrameRenderer and PieceRenderer share.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "BrickExtremes.h"
#include "Camera.h"
#include "DepthBuffers.h"
#include "DisplayState.h"
#include "Renderer.h"
#include "SampleEight.h"
#include "SampleFour.h"
#include "TransferFunction.h"
#include "Volume.h"

#if defined(__GNUC__)
#define SEGRC_NEVER_INLINE __attribute__((noinline))
#else
#define SEGRC_NEVER_INLINE
#endif

namespace segrc::raycast
{

/// The image's block of voxel centres, [0, n-1] per axis, and rays taken into index space.
struct Block
{
  explicit Block(const Grid& grid);
  /// The span of t where a ray, given in index space (IndexOrigin, IndexDirection), is inside the
  /// block, intersected with `span`.
  std::optional<Interval> Clip(const glm::dvec3& indexOrigin,
                               const glm::dvec3& indexDirection,
                               const Interval& span) const;
  glm::dvec3 IndexOrigin(const Ray& ray) const { return indexFromWorld * (ray.origin - origin); }
  glm::dvec3 IndexDirection(const Ray& ray) const { return indexFromWorld * ray.direction; }

  glm::dmat3 indexFromWorld{ 1.0 };
  glm::dvec3 origin{ 0.0 };
  glm::ivec3 dims{ 0 };
};

/// Trilinear interpolation at a continuous index that lies inside the block (up to rounding).
template<typename T>
inline float SampleInside(const T* data, const glm::ivec3& n, const glm::dvec3& p)
{
  int i[3];
  float w[3];
  for (int a = 0; a < 3; ++a)
  {
    const double c = std::min(std::max(p[a], 0.0), static_cast<double>(n[a] - 1));
    i[a] = std::min(static_cast<int>(c), std::max(n[a] - 2, 0));
    w[a] = static_cast<float>(c - i[a]);
  }
  const std::size_t sx = n.x > 1 ? 1 : 0;
  const std::size_t sy = n.y > 1 ? static_cast<std::size_t>(n.x) : 0;
  const std::size_t sz =
    n.z > 1 ? static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y) : 0;
  const T* q = data + static_cast<std::size_t>(i[0]) +
               static_cast<std::size_t>(n.x) *
                 (static_cast<std::size_t>(i[1]) +
                  static_cast<std::size_t>(n.y) * static_cast<std::size_t>(i[2]));
  const float c00 =
    static_cast<float>(q[0]) + w[0] * (static_cast<float>(q[sx]) - static_cast<float>(q[0]));
  const float c10 =
    static_cast<float>(q[sy]) + w[0] * (static_cast<float>(q[sy + sx]) - static_cast<float>(q[sy]));
  const float c01 =
    static_cast<float>(q[sz]) + w[0] * (static_cast<float>(q[sz + sx]) - static_cast<float>(q[sz]));
  const float c11 = static_cast<float>(q[sz + sy]) +
                    w[0] * (static_cast<float>(q[sz + sy + sx]) - static_cast<float>(q[sz + sy]));
  const float c0 = c00 + w[1] * (c10 - c00);
  const float c1 = c01 + w[1] * (c11 - c01);
  return c0 + w[2] * (c1 - c0);
}

/// Maximum intensity: keeps the largest sample, and the ray t where it lies (the nearest of equal
/// samples). A NaN sample (one that touches a non-finite, NaN-marked voxel) never wins; the same
/// holds for the minimum. Adding +0 turns a -0 sample into +0, so that neither the value nor its
/// t ever depends on the order of the samples: MarchBricks takes them out of order.
struct MaximumPolicy
{
  float value = -std::numeric_limits<float>::infinity();
  double at = std::numeric_limits<double>::infinity();
  void Add(float sample, double t)
  {
    const float v = sample + 0.0f;
    if (v > value || (v == value && t < at))
    {
      value = v;
      at = t;
    }
  }
  /// Four samples in turn; returns 4, the number used. Most samples of a ray are below its
  /// maximum so far, and one branch settles four of those. (A NaN compares false, so four with
  /// a NaN among them are added one by one, where it never wins.)
  int AddFour(const float v[4], const double t[4])
  {
    if ((v[0] < value) & (v[1] < value) & (v[2] < value) & (v[3] < value))
    {
      return 4;
    }
    for (int j = 0; j < 4; ++j)
    {
      Add(v[j], t[j]);
    }
    return 4;
  }
  bool Done() const { return false; }
  /// No sample between lo and hi, from ray t0 on, can change the maximum or where it lies: none
  /// can exceed it, and an equal one would lie farther than the one kept.
  bool Unchanged(float, float hi, double t0) const
  {
    return hi < value || (hi == value && t0 > at);
  }
};

/// Minimum intensity: keeps the smallest sample.
struct MinimumPolicy
{
  float value = std::numeric_limits<float>::infinity();
  double at = std::numeric_limits<double>::infinity();
  void Add(float sample, double t)
  {
    const float v = sample + 0.0f;
    if (v < value || (v == value && t < at))
    {
      value = v;
      at = t;
    }
  }
  int AddFour(const float v[4], const double t[4])
  {
    if ((v[0] > value) & (v[1] > value) & (v[2] > value) & (v[3] > value))
    {
      return 4;
    }
    for (int j = 0; j < 4; ++j)
    {
      Add(v[j], t[j]);
    }
    return 4;
  }
  bool Done() const { return false; }
  bool Unchanged(float lo, float, double t0) const
  {
    return lo > value || (lo == value && t0 > at);
  }
};

/// Front-to-back alpha compositing through a transfer function whose opacity is per mm.
struct AlphaPolicy
{
  AlphaPolicy(const TransferFunction& tf, double stepMm)
    : transfer(&tf)
    , step(static_cast<float>(stepMm))
  {
  }
  void Add(float sample, double)
  {
    if (!(sample == sample))
    {
      return; // NaN: a sample that touches a non-finite voxel adds nothing
    }
    const glm::vec4 c = transfer->Evaluate(sample);
    if (c.a <= 0.0f)
    {
      return;
    }
    const float a = 1.0f - std::pow(1.0f - std::min(c.a, 1.0f), step);
    const float weight = (1.0f - color.a) * a;
    color += glm::vec4(weight * glm::vec3(c), weight);
  }
  /// Four samples in turn, up to the one after which the ray is done; returns how many it used.
  int AddFour(const float v[4], const double t[4])
  {
    for (int j = 0; j < 4; ++j)
    {
      Add(v[j], t[j]);
      if (Done())
      {
        return j + 1;
      }
    }
    return 4;
  }
  // Past 99.6% opacity nothing behind changes an 8-bit pixel.
  static constexpr float kOpaque = 0.996f;
  bool Done() const { return color.a >= kOpaque; }
  // Every sample adds colour unless the transfer function is clear there: never skipped.
  bool Unchanged(float, float, double) const { return false; }

  const TransferFunction* transfer;
  float step;
  glm::vec4 color{ 0.0f }; // premultiplied while accumulating
};

/// Hands the policy the samples v[0..count) at t[0..count) in order, four at a time while four
/// remain, counting them in `taken`; true once the policy is done.
template<typename Policy>
bool Feed(Policy& policy, const float* v, const double* t, int count, std::size_t& taken)
{
  int j = 0;
  for (; j + 4 <= count; j += 4)
  {
    const int used = policy.AddFour(v + j, t + j);
    taken += static_cast<std::size_t>(used);
    if (used < 4 || policy.Done())
    {
      return true;
    }
  }
  for (; j < count; ++j)
  {
    policy.Add(v[j], t[j]);
    ++taken;
    if (policy.Done())
    {
      return true;
    }
  }
  return false;
}

#if SEGRC_HAS_AVX2_PATH
/// Whether none of the eight samples v can change a MIP's or MinIP's extreme, tested in one
/// compare: each strictly below the maximum (above the minimum), as AddFour tests four (a NaN
/// fails the test, and is then added one by one, where it never wins). False for any other
/// policy, which takes every sample.
template<typename Policy>
__attribute__((target("avx2"), always_inline)) inline bool EightLeaveExtreme(const Policy& policy,
                                                                             const float* v)
{
  if constexpr (std::is_same_v<Policy, MaximumPolicy> || std::is_same_v<Policy, MinimumPolicy>)
  {
    constexpr int kBeyond =
      std::is_same_v<Policy, MaximumPolicy> ? _CMP_LT_OQ : _CMP_GT_OQ; // ordered: NaN fails
    const __m256 beyond = _mm256_cmp_ps(_mm256_loadu_ps(v), _mm256_set1_ps(policy.value), kBeyond);
    return _mm256_movemask_ps(beyond) == 0xFF;
  }
  else
  {
    (void)policy;
    (void)v;
    return false;
  }
}

/// SampleSteps eight at a time, handed to the policy four by four in order. The last eight may
/// reach past `last`: the samples beyond are computed (inside the block, as every clamped
/// sample is) and not used, which costs less than taking the rest one at a time. Out of line by
/// necessity: an AVX2 function is never inlined into baseline code.
template<typename T, typename Policy>
__attribute__((target("avx2"))) std::size_t SampleEightSteps(const T* data,
                                                             const glm::ivec3& dims,
                                                             const glm::dvec3& o,
                                                             const glm::dvec3& d,
                                                             double first,
                                                             double last,
                                                             double step,
                                                             Policy& policy)
{
  std::size_t taken = 0;
  double k = first;
  for (; k + 15.0 <= last; k += 16.0)
  {
    double t[16];
    for (int j = 0; j < 16; ++j)
    {
      t[j] = (k + j) * step;
    }
    float v[16];
    SampleEight(data, dims, o, d, t, v);
    SampleEight(data, dims, o, d, t + 8, v + 8);
    // Deep in a ray most samples lie below its maximum so far: one test settles sixteen.
    if (EightLeaveExtreme(policy, v) && EightLeaveExtreme(policy, v + 8))
    {
      taken += 16;
      continue;
    }
    if (Feed(policy, v, t, 16, taken))
    {
      return taken;
    }
  }
  for (; k <= last; k += 8.0)
  {
    const double t[8] = { k * step,         (k + 1.0) * step, (k + 2.0) * step, (k + 3.0) * step,
                          (k + 4.0) * step, (k + 5.0) * step, (k + 6.0) * step, (k + 7.0) * step };
    float v[8];
    SampleEight(data, dims, o, d, t, v);
    const int count = last - k >= 7.0 ? 8 : static_cast<int>(last - k) + 1;
    if (EightLeaveExtreme(policy, v)) // the lanes past `last` too: then those before it are
    {
      taken += static_cast<std::size_t>(count);
      continue;
    }
    if (Feed(policy, v, t, count, taken))
    {
      return taken;
    }
  }
  return taken;
}
#endif

/// SampleSteps (below) four at a time (SSE2), the rest one at a time.
template<typename T, typename Policy>
std::size_t SampleFourSteps(const T* data,
                            const glm::ivec3& dims,
                            const glm::dvec3& o,
                            const glm::dvec3& d,
                            double first,
                            double last,
                            double step,
                            Policy& policy)
{
  std::size_t taken = 0;
  double k = first;
  for (; k + 3.0 <= last; k += 4.0)
  {
    const double t[4] = { k * step, (k + 1.0) * step, (k + 2.0) * step, (k + 3.0) * step };
    float v[4];
    SampleFour(data, dims, o, d, t, v);
    if (Feed(policy, v, t, 4, taken))
    {
      return taken;
    }
  }
  for (; k <= last; k += 1.0)
  {
    const double t = k * step;
    policy.Add(SampleInside(data, dims, o + t * d), t);
    ++taken;
    if (policy.Done())
    {
      break;
    }
  }
  return taken;
}

/// Feeds the policy the samples at t = k * step for k = first, first + 1, ..., last (whole
/// numbers), eight or four at a time, in order, stopping once the policy is done; returns how
/// many it was given.
template<typename T, typename Policy>
std::size_t SampleSteps(const T* data,
                        const glm::ivec3& dims,
                        const glm::dvec3& o,
                        const glm::dvec3& d,
                        double first,
                        double last,
                        double step,
                        Policy& policy)
{
#if SEGRC_HAS_AVX2_PATH
  // From three samples on, eight at once cost less than the samples one at a time.
  if (last - first >= 2.0 && EightWide() && EightWideFits<T>(dims))
  {
    return SampleEightSteps(data, dims, o, d, first, last, step, policy);
  }
#endif
  return SampleFourSteps(data, dims, o, d, first, last, step, policy);
}

/// Samples at the multiples of `step` along the ray (t = k * step) that fall inside the span,
/// feeding the policy; returns the number of samples taken. Anchoring the samples to the ray,
/// not to the span's start, means a larger span samples a superset of the same points: dilation
/// never lowers a MIP, and nothing flickers while a margin changes. A span too short to hold a
/// multiple of the step (a chord shorter than the step) is sampled once, at its middle, so that
/// every drawn pixel has a value it was given; only such pixels can lose that sample to a longer
/// span.
template<typename T, typename Policy>
std::size_t March(const T* data,
                  const glm::ivec3& dims,
                  const glm::dvec3& indexOrigin,
                  const glm::dvec3& indexDirection,
                  const Interval& span,
                  double step,
                  Policy& policy)
{
  const double first = std::ceil(span.lo / step);
  const double last = std::floor(span.hi / step);
  if (first > last)
  {
    const double middle = 0.5 * (span.lo + span.hi);
    policy.Add(SampleInside(data, dims, indexOrigin + middle * indexDirection), middle);
    return 1;
  }
  return SampleSteps(data, dims, indexOrigin, indexDirection, first, last, step, policy);
}

/// The voxel nearest to a continuous index (ties go up), clamped to the grid: the cell a gated
/// sample is judged by.
inline glm::ivec3 NearestCell(const glm::ivec3& dims, const glm::dvec3& p)
{
  glm::ivec3 c;
  for (int a = 0; a < 3; ++a)
  {
    c[a] = std::min(std::max(static_cast<int>(std::floor(p[a] + 0.5)), 0), dims[a] - 1);
  }
  return c;
}

/// March's samples, less those whose nearest voxel is not inside(cell) (DeepRays::Gated): a
/// sample is taken only where the ray is inside the owner. When none is, one sample is taken
/// at the span's start, which lies in the owner's nearest sphere. Returns the samples taken.
template<typename T, typename Policy, typename Inside>
std::size_t MarchGated(const T* data,
                       const glm::ivec3& dims,
                       const glm::dvec3& o,
                       const glm::dvec3& d,
                       const Interval& span,
                       double step,
                       Policy& policy,
                       const Inside& inside)
{
  const double first = std::ceil(span.lo / step);
  const double last = std::floor(span.hi / step);
  std::size_t taken = 0;
  for (double k = first; k <= last; k += 1.0)
  {
    const glm::dvec3 p = o + (k * step) * d;
    if (!inside(NearestCell(dims, p)))
    {
      continue;
    }
    policy.Add(SampleInside(data, dims, p), k * step);
    ++taken;
    if (policy.Done())
    {
      break;
    }
  }
  if (taken == 0)
  {
    policy.Add(SampleInside(data, dims, o + span.lo * d), span.lo);
    taken = 1;
  }
  return taken;
}

/// The parts of a span where the nearest voxel is inside(cell), in order: a walk over the
/// voxels' cells (the boxes of half a voxel around each centre) along the ray. `out` is
/// cleared first.
template<typename Inside>
void GateIntervals(const glm::ivec3& dims,
                   const glm::dvec3& o,
                   const glm::dvec3& d,
                   const Interval& span,
                   const Inside& inside,
                   std::vector<Interval>& out)
{
  out.clear();
  glm::ivec3 cell = NearestCell(dims, o + span.lo * d);
  int step[3];
  double next[3];
  double delta[3];
  for (int a = 0; a < 3; ++a)
  {
    if (std::abs(d[a]) < 1e-300)
    {
      step[a] = 0;
      next[a] = std::numeric_limits<double>::infinity();
      delta[a] = std::numeric_limits<double>::infinity();
    }
    else
    {
      step[a] = d[a] > 0.0 ? 1 : -1;
      next[a] = (cell[a] + 0.5 * step[a] - o[a]) / d[a];
      delta[a] = 1.0 / std::abs(d[a]);
    }
  }
  double ta = span.lo;
  const std::size_t limit = static_cast<std::size_t>(dims.x) + static_cast<std::size_t>(dims.y) +
                            static_cast<std::size_t>(dims.z) + 3;
  for (std::size_t visited = 0; visited < limit; ++visited)
  {
    const double tb = std::max(ta, std::min({ span.hi, next[0], next[1], next[2] }));
    if (inside(cell))
    {
      if (!out.empty() && out.back().hi >= ta)
      {
        out.back().hi = tb;
      }
      else
      {
        out.push_back({ ta, tb });
      }
    }
    if (tb >= span.hi)
    {
      break;
    }
    const int axis = next[0] <= next[1] && next[0] <= next[2] ? 0 : (next[1] <= next[2] ? 1 : 2);
    cell[axis] += step[axis];
    if (cell[axis] < 0 || cell[axis] >= dims[axis])
    {
      break;
    }
    next[axis] += delta[axis];
    ta = tb;
  }
}

/// A run of a ray's samples, k in [first, last], that lie in one brick, and that brick's bounds.
struct BrickRun
{
  double first = 0.0;
  double last = 0.0;
  float min = 0.0f;
  float max = 0.0f;
};

/// MarchBricks' walk from brick to brick along a ray (a 3-D DDA over bricks): the brick the ray
/// is in, and per axis the way it goes, the ray t of the next brick face and the t from one face
/// to the next. Past the block's last face samples clamp to the edge cells, so the edge brick
/// never ends.
struct BrickWalk
{
  /// Starts in the brick of the sample at continuous index p0, found as SampleInside finds its
  /// cell.
  SEGRC_ALWAYS_INLINE BrickWalk(const BrickExtremes& bricks,
                                const glm::ivec3& dims,
                                const glm::dvec3& o,
                                const glm::dvec3& d,
                                const glm::dvec3& p0)
    : count(bricks.bricks)
  {
    constexpr int kCells = BrickExtremes::kCells;
    const double inf = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a)
    {
      const double c = std::min(std::max(p0[a], 0.0), static_cast<double>(dims[a] - 1));
      brick[a] = std::min(static_cast<int>(c), std::max(dims[a] - 2, 0)) / kCells;
      dir[a] = d[a] > 0.0 ? 1 : (d[a] < 0.0 ? -1 : 0);
      delta[a] = dir[a] != 0 ? kCells / std::abs(d[a]) : inf;
      next[a] = dir[a] == 0 || LastAlong(a)
                  ? inf
                  : ((brick[a] + (dir[a] > 0 ? 1 : 0)) * kCells - o[a]) / d[a];
    }
  }

  /// Whether the brick is the last one the ray meets along axis a.
  bool LastAlong(int a) const { return dir[a] > 0 ? brick[a] + 1 >= count[a] : brick[a] <= 0; }

  /// The axis whose brick face the ray reaches first.
  int Nearest() const
  {
    return next[0] <= next[1] && next[0] <= next[2] ? 0 : (next[1] <= next[2] ? 1 : 2);
  }

  /// Into the brick of the sample at ray t: past every face the ray crosses before it, the
  /// first of them along `axis`.
  SEGRC_ALWAYS_INLINE void Enter(double t, int axis)
  {
    for (int a = axis; next[a] <= t; a = Nearest())
    {
      brick[a] += dir[a];
      next[a] = LastAlong(a) ? std::numeric_limits<double>::infinity() : next[a] + delta[a];
    }
  }

  // Vectors, not arrays: indexed through glm's operator[], the walk's state can live in
  // registers.
  glm::ivec3 count; ///< bricks per axis
  glm::ivec3 brick{ 0 };
  glm::ivec3 dir{ 0 };
  glm::dvec3 next{ 0.0 };
  glm::dvec3 delta{ 0.0 };
};

/// The ray's runs of the samples k = first..last, in order, one per brick it passes through.
/// The brick exits are exact up to rounding, so every sample of a run lies in its brick or, by
/// a rounding error, in the brick's one-voxel apron, which its bounds cover. Returns the index
/// of the most promising run: the largest bound for MIP (Maximum), the smallest for MinIP.
template<bool Maximum>
SEGRC_ALWAYS_INLINE std::size_t FindBrickRuns(const BrickExtremes& bricks,
                                              const glm::ivec3& dims,
                                              const glm::dvec3& o,
                                              const glm::dvec3& d,
                                              double first,
                                              double last,
                                              double step,
                                              std::vector<BrickRun>& runs)
{
  runs.clear();
  BrickWalk walk(bricks, dims, o, d, o + (first * step) * d);
  std::size_t best = 0;
  for (double k = first;;)
  {
    const int axis = walk.Nearest();
    const double end = std::min(last, std::max(k, std::floor(walk.next[axis] / step)));
    const std::size_t index = bricks.Index(walk.brick);
    runs.push_back({ k, end, bricks.min[index], bricks.max[index] });
    const BrickRun& top = runs[best];
    if (Maximum ? runs.back().max > top.max : runs.back().min < top.min)
    {
      best = runs.size() - 1;
    }
    k = end + 1.0;
    if (k > last)
    {
      break;
    }
    walk.Enter(k * step, axis);
  }
  return best;
}

/// Takes the runs' samples: the best run first, then the others in order, less those whose
/// bounds cannot change the policy's value. Returns the samples taken.
template<typename T, typename Policy>
SEGRC_ALWAYS_INLINE std::size_t TakeBrickRuns(const T* data,
                                              const glm::ivec3& dims,
                                              const glm::dvec3& o,
                                              const glm::dvec3& d,
                                              double step,
                                              Policy& policy,
                                              const std::vector<BrickRun>& runs,
                                              std::size_t best)
{
  std::size_t taken = 0;
  taken += SampleSteps(data, dims, o, d, runs[best].first, runs[best].last, step, policy);
  // Runs to take that follow one another are taken as one stretch, so that samples go four at
  // a time across brick faces. A stretch is taken before a run is left out, before the best run
  // (already taken), at the end, and once it holds kStretch samples: a run is judged by the
  // value before the stretch it would join, which can only keep more samples than needed, never
  // fewer, and the cap bounds how far behind that value falls.
  constexpr double kStretch = 32.0;
  double from = 0.0;
  double to = -1.0; // empty
  auto flush = [&]()
  {
    if (to >= from)
    {
      taken += SampleSteps(data, dims, o, d, from, to, step, policy);
    }
    to = from - 1.0;
  };
  for (std::size_t r = 0; r < runs.size(); ++r)
  {
    if (r == best || policy.Unchanged(runs[r].min, runs[r].max, runs[r].first * step))
    {
      flush();
      continue;
    }
    if (to < from)
    {
      from = runs[r].first;
    }
    to = runs[r].last;
    if (to - from + 1.0 >= kStretch)
    {
      flush();
    }
  }
  flush();
  return taken;
}

/// March's samples for MIP or MinIP (a policy whose result does not depend on the order of its
/// samples: std::max and std::min are exact, and ties keep the nearest), taken brick by brick:
/// first the run in the most promising brick (for MIP: the largest bound), which brings the
/// running value near its end at once, then the others in order, leaving out each whose bounds
/// cannot change the result (for MIP: its largest value is below the running maximum, or equal
/// to it with the run beyond the sample kept). The value and its t are bit-identical to March's;
/// only the number of samples taken (returned) drops. `runs` is scratch space, kept
/// by the caller from ray to ray. Never inlined: in the pixel loop that calls it, its walk's
/// state and the loop's would compete for registers (1.7% more instructions, counted).
/// What walking the bricks did on the rays that walked them (spans of 32 samples or more):
/// the bricks walked, the samples their spans hold and the samples taken.
struct BrickYield
{
  std::size_t bricks = 0;
  std::size_t spanned = 0;
  std::size_t taken = 0;
  BrickYield& operator+=(const BrickYield& o)
  {
    bricks += o.bricks;
    spanned += o.spanned;
    taken += o.taken;
    return *this;
  }
};

template<typename T, typename Policy>
SEGRC_NEVER_INLINE std::size_t MarchBricks(const T* data,
                                           const glm::ivec3& dims,
                                           const BrickExtremes& bricks,
                                           const glm::dvec3& o,
                                           const glm::dvec3& d,
                                           const Interval& span,
                                           double step,
                                           Policy& policy,
                                           std::vector<BrickRun>& runs,
                                           BrickYield* yield = nullptr)
{
  const double first = std::ceil(span.lo / step);
  const double last = std::floor(span.hi / step);
  // A span of fewer than kShort samples (a superficial shell, mostly) is sampled straight
  // through: walking its bricks would cost more than any brick it could leave out saves.
  constexpr double kShort = 32.0;
  if (first > last)
  {
    return March(data, dims, o, d, span, step, policy); // its one sample at the middle
  }
  if (last - first + 1.0 < kShort)
  {
    return SampleSteps(data, dims, o, d, first, last, step, policy);
  }
  constexpr bool maximum = std::is_same_v<Policy, MaximumPolicy>;
  const std::size_t best = FindBrickRuns<maximum>(bricks, dims, o, d, first, last, step, runs);
  const std::size_t taken = TakeBrickRuns(data, dims, o, d, step, policy, runs, best);
  if (yield)
  {
    *yield += { runs.size(), static_cast<std::size_t>(last - first + 1.0), taken };
  }
  return taken;
}

/// MarchExact's walk over the cells between voxel centres along a ray (a 3-D DDA): the cell the
/// ray is in, the last cell per axis, and per axis the way the ray goes, the ray t of the next
/// cell face and the t from one face to the next.
struct CellWalk
{
  /// Starts in the cell holding the ray at t (on a face, heading down: the cell below).
  SEGRC_ALWAYS_INLINE CellWalk(const glm::ivec3& dims,
                               const glm::dvec3& o,
                               const glm::dvec3& d,
                               double t)
  {
    const glm::dvec3 start = o + t * d;
    for (int a = 0; a < 3; ++a)
    {
      last[a] = std::max(dims[a] - 2, 0);
      const double p = std::min(std::max(start[a], 0.0), static_cast<double>(dims[a] - 1));
      int c = static_cast<int>(std::floor(p));
      if (d[a] < 0.0 && p == std::floor(p))
      {
        --c; // on a boundary, heading down: the cell below
      }
      cell[a] = std::min(std::max(c, 0), last[a]);
      if (dims[a] < 2 || std::abs(d[a]) < 1e-300)
      {
        step[a] = 0;
        next[a] = std::numeric_limits<double>::infinity();
        delta[a] = std::numeric_limits<double>::infinity();
      }
      else
      {
        step[a] = d[a] > 0.0 ? 1 : -1;
        next[a] = ((d[a] > 0.0 ? cell[a] + 1 : cell[a]) - o[a]) / d[a];
        delta[a] = 1.0 / std::abs(d[a]);
      }
    }
  }

  /// The ray t where the ray leaves the cell, or `hi` if the span ends first.
  double Exit(double hi) const { return std::min({ hi, next[0], next[1], next[2] }); }

  /// Into the next cell along the axis whose face comes first; false when that leaves the block.
  SEGRC_ALWAYS_INLINE bool Advance()
  {
    const int axis = next[0] <= next[1] && next[0] <= next[2] ? 0 : (next[1] <= next[2] ? 1 : 2);
    cell[axis] += step[axis];
    if (cell[axis] < 0 || cell[axis] > last[axis])
    {
      return false;
    }
    next[axis] += delta[axis];
    return true;
  }

  int cell[3];
  int last[3];
  int step[3];
  double next[3];
  double delta[3];
};

/// Where a cell's 8 corners lie in the image: the strides per axis (0 along a flat axis) and the
/// offsets of the corners from the first, in the order c000, c100, c010, c110, c001, c101, c011,
/// c111.
struct CellLayout
{
  explicit CellLayout(const glm::ivec3& dims)
    : stride{ dims.x > 1 ? 1u : 0u,
              dims.y > 1 ? static_cast<std::size_t>(dims.x) : 0u,
              dims.z > 1 ? static_cast<std::size_t>(dims.x) * static_cast<std::size_t>(dims.y)
                         : 0u }
  {
    for (int k = 0; k < 8; ++k)
    {
      corner[k] = ((k & 1) ? stride[0] : 0) + ((k & 2) ? stride[1] : 0) + ((k & 4) ? stride[2] : 0);
    }
  }

  std::size_t stride[3];
  std::size_t corner[8];
};

/// A cell's 8 corner values (CellLayout's order), each read once, their extremes, and whether
/// all of them are finite.
struct CellCorners
{
  double c[8];
  double max;
  double min;
  bool finite;
};

template<typename T>
SEGRC_ALWAYS_INLINE void ReadCorners(const T* data,
                                     const CellLayout& layout,
                                     const int cell[3],
                                     CellCorners& out)
{
  const T* q = data + static_cast<std::size_t>(cell[0]) * (layout.stride[0] ? 1 : 0) +
               static_cast<std::size_t>(cell[1]) * layout.stride[1] +
               static_cast<std::size_t>(cell[2]) * layout.stride[2];
  out.finite = true;
  out.max = -std::numeric_limits<double>::infinity();
  out.min = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 8; ++k)
  {
    out.c[k] = static_cast<double>(q[layout.corner[k]]);
    out.finite = out.finite && std::isfinite(out.c[k]);
    out.max = std::max(out.max, out.c[k]);
    out.min = std::min(out.min, out.c[k]);
  }
}

/// The trilinear interpolant along the ray inside one cell, from the ray t where the ray
/// enters it: f(s) = a0 + a1 s + a2 s^2 + a3 s^3 for s = t - ta.
struct CellCubic
{
  double a0;
  double a1;
  double a2;
  double a3;
  double At(double s) const { return a0 + s * (a1 + s * (a2 + s * a3)); }
};

SEGRC_ALWAYS_INLINE CellCubic CubicInCell(const double c[8],
                                          const glm::ivec3& dims,
                                          const glm::dvec3& o,
                                          const glm::dvec3& d,
                                          const int cell[3],
                                          double ta)
{
  // The interpolant as a + b u + c v + e w + g uv + h uw + k vw + m uvw in the cell's local
  // coordinates.
  const double a0 = c[0];
  const double b = c[1] - c[0];
  const double cv = c[2] - c[0];
  const double e = c[4] - c[0];
  const double g = c[3] - c[1] - c[2] + c[0];
  const double h = c[5] - c[1] - c[4] + c[0];
  const double k = c[6] - c[2] - c[4] + c[0];
  const double m = c[7] - c[3] - c[5] - c[6] + c[1] + c[2] + c[4] - c[0];
  const glm::dvec3 pa = o + ta * d;
  double u[3];
  double du[3];
  for (int a = 0; a < 3; ++a)
  {
    const bool flat = dims[a] < 2;
    u[a] = flat ? 0.0 : std::min(std::max(pa[a] - cell[a], 0.0), 1.0);
    du[a] = flat ? 0.0 : d[a];
  }
  CellCubic f;
  f.a0 = a0 + b * u[0] + cv * u[1] + e * u[2] + g * u[0] * u[1] + h * u[0] * u[2] +
         k * u[1] * u[2] + m * u[0] * u[1] * u[2];
  f.a1 = b * du[0] + cv * du[1] + e * du[2] + g * (u[0] * du[1] + u[1] * du[0]) +
         h * (u[0] * du[2] + u[2] * du[0]) + k * (u[1] * du[2] + u[2] * du[1]) +
         m * (u[0] * u[1] * du[2] + u[0] * u[2] * du[1] + u[1] * u[2] * du[0]);
  f.a2 = g * du[0] * du[1] + h * du[0] * du[2] + k * du[1] * du[2] +
         m * (u[0] * du[1] * du[2] + u[1] * du[0] * du[2] + u[2] * du[0] * du[1]);
  f.a3 = m * du[0] * du[1] * du[2];
  return f;
}

/// The extreme found so far (Maximum: the largest), and the ray t where it lies: the nearest
/// where it is reached more than once.
template<bool Maximum>
struct ExactExtreme
{
  double best =
    Maximum ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  double bestAt = 0.0;
  bool any = false;

  /// The value v at ray t = ta + s.
  SEGRC_ALWAYS_INLINE void Keep(double v, double ta, double s)
  {
    const bool better = Maximum ? v > best : v < best;
    if (!any || better || (v == best && ta + s < bestAt))
    {
      best = v;
      bestAt = ta + s;
    }
    any = true;
  }

  /// The interpolant inside a cell lies between its corners' extremes: a cell that cannot beat
  /// the best so far needs no polynomial.
  bool Hopeless(const CellCorners& corners) const
  {
    return any && (Maximum ? corners.max <= best : corners.min >= best);
  }
};

/// Keeps the cubic's extreme over the piece s in [0, length] of the ray in one cell: at an end,
/// or where its derivative f'(s) = 3 a3 s^2 + 2 a2 s + a1 vanishes inside the piece.
template<bool Maximum>
SEGRC_ALWAYS_INLINE void KeepCellExtreme(const CellCubic& f,
                                         double ta,
                                         double length,
                                         ExactExtreme<Maximum>& extreme)
{
  extreme.Keep(f.At(0.0), ta, 0.0);
  extreme.Keep(f.At(length), ta, length);
  const double qa = 3.0 * f.a3;
  const double qb = 2.0 * f.a2;
  if (std::abs(qa) > 1e-300)
  {
    const double disc = qb * qb - 4.0 * qa * f.a1;
    if (disc >= 0.0)
    {
      const double root = std::sqrt(disc);
      for (const double s : { (-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa) })
      {
        if (s > 0.0 && s < length)
          extreme.Keep(f.At(s), ta, s);
      }
    }
  }
  else if (std::abs(qb) > 1e-300)
  {
    const double s = -f.a1 / qb;
    if (s > 0.0 && s < length)
      extreme.Keep(f.At(s), ta, s);
  }
}

/// The exact maximum (Maximum = true) or minimum of the trilinear interpolant over the span, with
/// no step: the span is walked cell by cell (a 3-D DDA over the cells between voxel centres), and
/// inside one cell the interpolant along the ray is a cubic in t, whose extreme over the piece of
/// the span in that cell lies at an end or where its derivative (a quadratic) vanishes. Each cell
/// reads its 8 corners once. Cells touching a non-finite (NaN-marked) voxel are skipped, as the
/// step sampler skips samples that touch one. A larger span visits a superset of the same
/// pieces, so dilation never lowers an exact MIP. `bestT` gets the ray t of the extreme (the
/// nearest where it is reached more than once). `value` and `bestT` are left as they are when
/// every cell was skipped; returns the number of cells visited. `value` is a float for a frame's
/// value, or a double where margin reuse keeps the extreme to compare with later pieces of the
/// span as one walk would.
template<bool Maximum, typename T, typename Value>
std::size_t MarchExact(const T* data,
                       const glm::ivec3& dims,
                       const glm::dvec3& o,
                       const glm::dvec3& d,
                       const Interval& span,
                       Value& value,
                       double& bestT)
{
  const CellLayout layout(dims);
  CellWalk walk(dims, o, d, span.lo);
  ExactExtreme<Maximum> extreme;
  extreme.bestAt = span.lo;
  std::size_t visited = 0;
  double ta = span.lo;
  const std::size_t limit = static_cast<std::size_t>(dims.x) + static_cast<std::size_t>(dims.y) +
                            static_cast<std::size_t>(dims.z) + 3;
  while (visited < limit)
  {
    const double tb = walk.Exit(span.hi);
    ++visited;
    CellCorners corners;
    ReadCorners(data, layout, walk.cell, corners);
    if (corners.finite && !extreme.Hopeless(corners))
    {
      const CellCubic f = CubicInCell(corners.c, dims, o, d, walk.cell, ta);
      KeepCellExtreme(f, ta, std::max(tb - ta, 0.0), extreme);
    }
    if (tb >= span.hi || !walk.Advance())
    {
      break;
    }
    ta = tb;
  }
  if (extreme.any)
  {
    value = static_cast<Value>(extreme.best);
    bestT = extreme.bestAt;
  }
  return visited;
}

} // namespace segrc::raycast

namespace segrc::phase
{

// A frame is drawn in five phases, in this order, by FrameRenderer and PieceRenderer alike; a
// piece differs only where its slab or its exchange with the other ranks makes it:
//  1. validate: CheckInputs (a piece first refuses what a split study cannot draw);
//  2. reset: Reset sizes the frame's outputs for the camera;
//  3. z-buffer: the modified z-buffer of the drawn objects' spheres, or block mode's spans
//     (a piece keeps its own spheres, then exchanges owners, fronts and backs);
//  4. cast: rays through the marked pixels of a list of bands of rows (Bands: the whole
//     frame's), run by CastBands; FrameRenderer's bands clear and write only their own pixels,
//     so a shorter list casts only those again (a piece starts every pixel empty, casts its
//     bands, then exchanges its samples);
//  5. finish: each renderer's ids and memory, then Finish: the drawn pixels and the depth cue.

/// Rows [y0, y1) of a frame, row 0 at the bottom: what the cast phase runs in parallel.
struct RowBand
{
  int y0 = 0;
  int y1 = 0;
};

/// Throws segrc::Error, its message starting with `who`, for a bad camera, an empty image, a
/// display state out of DisplayLimits (its sample step held to the image's spacing), or an
/// opaque depth image (RenderSettings::opaqueDepth) of another size than the viewport. Returns
/// the frame's sample step in mm: the state's, or DefaultSampleStep's.
double CheckInputs(const char* who,
                   const Volume& image,
                   const Camera& camera,
                   const DisplayState& display,
                   const std::vector<float>* opaqueDepth);

/// The frame's outputs, sized for the camera (not cleared: the cast writes every pixel), its
/// stats zeroed and its depth cue off.
void Reset(const Camera& camera, Compositing compositing, Frame& frame);

/// A frame's fixed bands of rows, in order, covering all `height` rows: at most 64, the same on
/// any thread count, so a frame is bit-identical however many threads cast it.
std::vector<RowBand> Bands(int height);

/// castBand(band), which returns the samples it took, for every band in parallel; returns
/// their sum.
std::size_t CastBands(const std::vector<RowBand>& bands,
                      const std::function<std::size_t(const RowBand&)>& castBand);

/// The transfer function each object composites with (alpha compositing), in object order, and
/// one more at the end for the block.
std::vector<TransferFunction> TransferFunctions(const Scene& scene, const DisplayState& display);

/// Counts the frame's drawn pixels from its ids, and finds its depth cue's ranges when
/// DisplayState::depthCue asks for them (MIP and MinIP).
void Finish(const Scene& scene, const DisplayState& display, Frame& frame);

} // namespace segrc::phase
