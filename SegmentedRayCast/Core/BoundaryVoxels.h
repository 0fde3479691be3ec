#pragma once
/// @file BoundaryVoxels.h
/// @brief The boundary voxels of every label object: the points the renderer projects.

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "LabelMap.h"
#include "segrc_core_export.h"

namespace segrc
{

/// Per-object summary and the slice of BoundaryVoxels::indices that belongs to it.
struct BoundaryObject
{
  std::uint16_t label = 0;
  std::uint32_t first = 0;      ///< offset of the object's first boundary voxel in `indices`
  std::uint32_t count = 0;      ///< number of boundary voxels
  std::uint64_t voxelCount = 0; ///< all voxels of the object, interior included
  glm::ivec3 boundsMin{ 0 };    ///< inclusive index bounding box
  glm::ivec3 boundsMax{ -1 };
};

/// @brief Boundary voxels of all objects, stored as one array of 32-bit linear voxel indices
/// (4 bytes per boundary voxel) grouped by object, ascending within each object.
///
/// A boundary voxel, as Bullitt & Aylward define it, is a voxel with a non-zero label that lies on
/// the outer face of the volume block or shares a face (6-neighbourhood) with a voxel whose label
/// differs. Its world centre comes from the grid: grid.WorldFromIndex(grid.IndexFromLinear(i)).
struct SEGRC_CORE_EXPORT BoundaryVoxels
{
  std::vector<std::uint32_t> indices;
  std::vector<BoundaryObject> objects; ///< in the order of LabelMap::Objects()

  const BoundaryObject* FindObject(std::uint16_t label) const;
  std::size_t MemoryBytes() const
  {
    return indices.capacity() * sizeof(std::uint32_t) + objects.capacity() * sizeof(BoundaryObject);
  }
};

/// Extracts the boundary voxels of every object listed in labels.Objects(), in parallel over
/// slabs of slices; the result is the same for any thread count. Throws segrc::Error when a
/// voxel carries a label that Objects() does not list (call LabelMap::DiscoverObjects first).
SEGRC_CORE_EXPORT BoundaryVoxels ExtractBoundaryVoxels(const LabelMap& labels);

} // namespace segrc
