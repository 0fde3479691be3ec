#include "Grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "Error.h"

namespace segrc
{

glm::ivec3 Grid::IndexFromLinear(std::size_t linear) const
{
  const auto nx = static_cast<std::size_t>(dims.x);
  const auto nxy = nx * static_cast<std::size_t>(dims.y);
  return { static_cast<int>(linear % nx),
           static_cast<int>((linear % nxy) / nx),
           static_cast<int>(linear / nxy) };
}

glm::dvec3 Grid::WorldFromIndex(const glm::dvec3& index) const
{
  return origin + direction * (spacing * index);
}

glm::dvec3 Grid::IndexFromWorld(const glm::dvec3& world) const
{
  // The direction is orthonormal, so its inverse is its transpose.
  return (glm::transpose(direction) * (world - origin)) / spacing;
}

bool Grid::ContainsContinuousIndex(const glm::dvec3& index) const
{
  for (int a = 0; a < 3; ++a)
  {
    if (!(index[a] >= -0.5 && index[a] <= dims[a] - 0.5))
    {
      return false;
    }
  }
  return true;
}

bool Grid::SameGeometry(const Grid& other, double tolerance) const
{
  if (dims != other.dims)
  {
    return false;
  }
  const double scale = SmallestSpacing();
  for (int a = 0; a < 3; ++a)
  {
    if (std::abs(spacing[a] - other.spacing[a]) > tolerance * scale ||
        std::abs(origin[a] - other.origin[a]) > tolerance * scale)
    {
      return false;
    }
    for (int b = 0; b < 3; ++b)
    {
      if (std::abs(direction[a][b] - other.direction[a][b]) > tolerance)
      {
        return false;
      }
    }
  }
  return true;
}

double Grid::HalfVoxelDiagonal() const
{
  return 0.5 * glm::length(spacing);
}

double Grid::SmallestSpacing() const
{
  return std::min({ spacing.x, spacing.y, spacing.z });
}

void Grid::Validate(const char* what) const
{
  const std::string name = what;
  if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0)
  {
    throw Error(name + ": the grid has no voxels (dimensions " + std::to_string(dims.x) + " x " +
                std::to_string(dims.y) + " x " + std::to_string(dims.z) + ")");
  }
  if (VoxelCount() >= std::numeric_limits<std::uint32_t>::max())
  {
    throw Error(name + ": more than 2^32 voxels are not supported");
  }
  for (int a = 0; a < 3; ++a)
  {
    // Bounds far beyond any scanner, so that world and index arithmetic stays well inside double
    // and int range (a spacing of 1e-300 would make every index infinite).
    if (!(spacing[a] >= 1e-6 && spacing[a] <= 1e6))
    {
      throw Error(name + ": the spacing along axis " + std::to_string(a + 1) + " is " +
                  FormatNumber(spacing[a]) + " mm; it must be 1e-6 to 1e6 mm");
    }
    if (!(std::abs(origin[a]) <= 1e8))
    {
      throw Error(name + ": the origin (" + FormatNumber(origin[a]) + " mm along axis " +
                  std::to_string(a + 1) + ") must be finite and within 1e8 mm");
    }
  }
  const glm::dmat3 shouldBeIdentity = glm::transpose(direction) * direction;
  for (int a = 0; a < 3; ++a)
  {
    for (int b = 0; b < 3; ++b)
    {
      if (std::abs(shouldBeIdentity[a][b] - (a == b ? 1.0 : 0.0)) > 1e-3)
      {
        throw Error(name + ": the direction matrix is not orthonormal");
      }
    }
  }
}

} // namespace segrc
