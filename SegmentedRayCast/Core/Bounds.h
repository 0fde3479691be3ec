#pragma once
/// @file Bounds.h
/// @brief An axis-aligned box in world space (mm): what a camera frames.

#include <glm/common.hpp>
#include <glm/vec3.hpp>

namespace segrc
{

struct Bounds
{
  glm::dvec3 lo{ 1e300 };
  glm::dvec3 hi{ -1e300 };

  bool Empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  /// Grows the box to hold a ball.
  void Add(const glm::dvec3& centre, double radius = 0.0)
  {
    lo = glm::min(lo, centre - radius);
    hi = glm::max(hi, centre + radius);
  }
  glm::dvec3 Centre() const { return 0.5 * (lo + hi); }
};

} // namespace segrc
