#pragma once
/// @file Grid.h
/// @brief The geometry of a voxel grid in world space, with ITK's conventions.

#include <cstddef>
#include <cstdint>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "segrc_core_export.h"

namespace segrc
{

/// @brief Dimensions, spacing, origin and direction of a 3-D grid.
///
/// World space is ITK's physical space (LPS for medical images):
///   world = origin + direction * (spacing ⊙ index),
/// where index (i, j, k) addresses voxel centres. Voxels are stored with i fastest.
/// The direction matrix is orthonormal and its columns are the world directions of i, j and k.
struct SEGRC_CORE_EXPORT Grid
{
  glm::ivec3 dims{ 0, 0, 0 };
  glm::dvec3 spacing{ 1.0, 1.0, 1.0 };
  glm::dvec3 origin{ 0.0, 0.0, 0.0 };
  glm::dmat3 direction{ 1.0 };

  /// Number of voxels; the grid holds at most 2^32 - 1 of them (linear indices are 32-bit).
  std::size_t VoxelCount() const
  {
    return static_cast<std::size_t>(dims.x) * static_cast<std::size_t>(dims.y) *
           static_cast<std::size_t>(dims.z);
  }
  std::size_t LinearIndex(int i, int j, int k) const
  {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims.x) *
             (static_cast<std::size_t>(j) +
              static_cast<std::size_t>(dims.y) * static_cast<std::size_t>(k));
  }
  glm::ivec3 IndexFromLinear(std::size_t linear) const;

  /// Continuous index → world position (mm).
  glm::dvec3 WorldFromIndex(const glm::dvec3& index) const;
  /// World position (mm) → continuous index.
  glm::dvec3 IndexFromWorld(const glm::dvec3& world) const;

  bool ContainsIndex(const glm::ivec3& index) const
  {
    return index.x >= 0 && index.y >= 0 && index.z >= 0 && index.x < dims.x && index.y < dims.y &&
           index.z < dims.z;
  }
  /// True when the continuous index lies inside the block of voxels, faces included
  /// (each voxel reaches half a voxel beyond its centre).
  bool ContainsContinuousIndex(const glm::dvec3& index) const;
  bool ContainsWorld(const glm::dvec3& world) const
  {
    return ContainsContinuousIndex(IndexFromWorld(world));
  }

  /// Same dimensions and, within `tolerance` (relative to the spacing), the same geometry.
  bool SameGeometry(const Grid& other, double tolerance = 1e-4) const;

  /// Half the diagonal of one voxel in mm: the default sphere radius of a boundary voxel.
  double HalfVoxelDiagonal() const;
  double SmallestSpacing() const;

  /// Checks dims > 0, spacing > 0 and finite, a direction matrix that is orthonormal and the
  /// 2^32 voxel limit; throws segrc::Error naming `what` otherwise.
  void Validate(const char* what) const;
};

} // namespace segrc
