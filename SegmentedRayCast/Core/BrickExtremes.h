#pragma once
/// @file BrickExtremes.h
/// @brief The smallest and largest voxel value of each brick of the image, so that a MIP or
/// MinIP ray can step over runs of samples that cannot change its result.

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "Volume.h"
#include "segrc_core_export.h"

namespace segrc
{

/// @brief Per brick of kCells^3 interpolation cells (the cells between voxel centres), bounds
/// on every trilinear sample taken in it.
///
/// A sample in a cell is a weighted mean of the cell's 8 corners, so it lies between their
/// smallest and largest value. A brick's bounds are taken over its cells' corners and one more
/// voxel on every side: a sample computed a rounding error away from the brick's face still
/// reads only voxels inside that apron. For floating-point images the bounds are widened by a
/// few units in the last place, since float interpolation can round past a corner's value;
/// integer images keep exact bounds (their interpolation cannot). NaN voxels are left out: a
/// sample that touches one never changes a MIP or MinIP. Memory: 8 bytes per brick, 1/64 byte
/// per voxel; one parallel pass over the image.
struct SEGRC_CORE_EXPORT BrickExtremes
{
  static constexpr int kCells = 8;

  glm::ivec3 bricks{ 0 };
  std::vector<float> min;
  std::vector<float> max;

  static BrickExtremes Compute(const Volume& image);

  bool Empty() const { return max.empty(); }
  std::size_t Index(const glm::ivec3& brick) const
  {
    return static_cast<std::size_t>(brick.x) +
           static_cast<std::size_t>(bricks.x) *
             (static_cast<std::size_t>(brick.y) +
              static_cast<std::size_t>(bricks.y) * static_cast<std::size_t>(brick.z));
  }
  std::size_t MemoryBytes() const
  {
    return min.capacity() * sizeof(float) + max.capacity() * sizeof(float);
  }
};

} // namespace segrc
