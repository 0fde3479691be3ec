#pragma once
// Private to the core: sampling a volume along a ray and combining the samples. The compositing
// rules are small policies of one templated ray loop, so the loop is written once.

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "Camera.h"
#include "DepthBuffers.h"
#include "TransferFunction.h"
#include "Volume.h"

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

/// Maximum intensity: keeps the largest sample. std::max(value, NaN) keeps value, so a sample
/// that touches a non-finite (NaN-marked) voxel never wins; the same holds for the minimum.
struct MaximumPolicy
{
  float value = -std::numeric_limits<float>::infinity();
  void Add(float sample) { value = std::max(value, sample); }
  bool Done() const { return false; }
};

/// Minimum intensity: keeps the smallest sample.
struct MinimumPolicy
{
  float value = std::numeric_limits<float>::infinity();
  void Add(float sample) { value = std::min(value, sample); }
  bool Done() const { return false; }
};

/// Front-to-back alpha compositing through a transfer function whose opacity is per mm.
struct AlphaPolicy
{
  AlphaPolicy(const TransferFunction& tf, double stepMm)
    : transfer(&tf)
    , step(static_cast<float>(stepMm))
  {
  }
  void Add(float sample)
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
  // Past 99.6% opacity nothing behind changes an 8-bit pixel.
  bool Done() const { return color.a >= 0.996f; }

  const TransferFunction* transfer;
  float step;
  glm::vec4 color{ 0.0f }; // premultiplied while accumulating
};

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
    policy.Add(SampleInside(data, dims, indexOrigin + 0.5 * (span.lo + span.hi) * indexDirection));
    return 1;
  }
  std::size_t taken = 0;
  for (double k = first; k <= last; k += 1.0)
  {
    const double t = k * step;
    policy.Add(SampleInside(data, dims, indexOrigin + t * indexDirection));
    ++taken;
    if (policy.Done())
    {
      break;
    }
  }
  return taken;
}

} // namespace segrc::raycast
