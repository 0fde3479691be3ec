#include "RayCasting.h"

#include <algorithm>

#include <glm/matrix.hpp>

namespace segrc::raycast
{

Block::Block(const Grid& grid)
  : origin(grid.origin)
  , dims(grid.dims)
{
  // index = diag(1 / spacing) * direction^T * (world - origin)
  const glm::dmat3 inverseSpacing(glm::dvec3(1.0 / grid.spacing.x, 0, 0),
                                  glm::dvec3(0, 1.0 / grid.spacing.y, 0),
                                  glm::dvec3(0, 0, 1.0 / grid.spacing.z));
  indexFromWorld = inverseSpacing * glm::transpose(grid.direction);
}

std::optional<Interval> Block::Clip(const glm::dvec3& o,
                                    const glm::dvec3& d,
                                    const Interval& span) const
{
  double lo = span.lo;
  double hi = span.hi;
  for (int a = 0; a < 3; ++a)
  {
    const double top = dims[a] - 1;
    if (std::abs(d[a]) < 1e-15)
    {
      if (o[a] < 0.0 || o[a] > top)
      {
        return std::nullopt;
      }
      continue;
    }
    double t0 = (0.0 - o[a]) / d[a];
    double t1 = (top - o[a]) / d[a];
    if (t0 > t1)
    {
      std::swap(t0, t1);
    }
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  if (lo > hi)
  {
    return std::nullopt;
  }
  return Interval{ lo, hi };
}

} // namespace segrc::raycast
