#pragma once
/// @file ObjectDistance.h
/// @brief An object's dilated extent as the renderer dilates it, voxel by voxel: an exact
/// Euclidean distance map to the centres of its boundary voxels, over the object's box grown by
/// a margin. The margin QA report, the exports and gated deep rays read it.

#include <cstdint>
#include <set>
#include <vector>

#include <glm/vec3.hpp>

#include "Bounds.h"
#include "Grid.h"
#include "LabelMap.h"
#include "Scene.h"
#include "segrc_core_export.h"

namespace segrc
{

/// An inclusive box of voxel indices inside a grid, numbered i fastest.
struct SEGRC_CORE_EXPORT BoxIndex
{
  glm::ivec3 lo{ 0 };
  glm::ivec3 hi{ -1 };
  glm::ivec3 gridDims{ 0 };

  glm::ivec3 Size() const { return glm::max(hi - lo + 1, glm::ivec3(0)); }
  std::size_t Count() const
  {
    const glm::ivec3 n = Size();
    return static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y) *
           static_cast<std::size_t>(n.z);
  }
  bool Contains(const glm::ivec3& p) const
  {
    return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
  }
  std::size_t FromIndex(const glm::ivec3& p) const
  {
    const glm::ivec3 n = Size();
    return static_cast<std::size_t>(p.x - lo.x) +
           static_cast<std::size_t>(n.x) *
             (static_cast<std::size_t>(p.y - lo.y) +
              static_cast<std::size_t>(n.y) * static_cast<std::size_t>(p.z - lo.z));
  }
  glm::ivec3 Index(std::size_t b) const
  {
    const glm::ivec3 n = Size();
    const std::size_t row = b / static_cast<std::size_t>(n.x);
    return lo + glm::ivec3(static_cast<int>(b % static_cast<std::size_t>(n.x)),
                           static_cast<int>(row % static_cast<std::size_t>(n.y)),
                           static_cast<int>(row / static_cast<std::size_t>(n.y)));
  }
  /// The grid's linear index of box voxel b.
  std::size_t Linear(std::size_t b) const
  {
    const glm::ivec3 p = Index(b);
    return static_cast<std::size_t>(p.x) +
           static_cast<std::size_t>(gridDims.x) *
             (static_cast<std::size_t>(p.y) +
              static_cast<std::size_t>(gridDims.y) * static_cast<std::size_t>(p.z));
  }
};

/// Which objects own a voxel, over the label layers the scene's objects came from
/// (Scene::LabelLayers: none for a scene of tubes only).
class SEGRC_CORE_EXPORT LabelVoxels
{
public:
  explicit LabelVoxels(const Scene& scene);
  /// Some layer gives voxel v the label.
  bool Has(std::size_t v, std::uint16_t label) const
  {
    for (const std::uint16_t* l : layers_)
    {
      if (l[v] == label)
        return true;
    }
    return false;
  }
  /// Some object owns voxel v.
  bool Any(std::size_t v) const
  {
    for (const std::uint16_t* l : layers_)
    {
      if (l[v] != 0)
        return true;
    }
    return false;
  }
  /// Adds to `out` the labels other than 0 and `own` that voxel v has.
  void Collect(std::size_t v, std::uint16_t own, std::set<std::uint16_t>& out) const
  {
    for (const std::uint16_t* l : layers_)
    {
      if (l[v] != 0 && l[v] != own)
        out.insert(l[v]);
    }
  }

private:
  std::vector<const std::uint16_t*> layers_;
};

/// The world box of a label object's boundary voxels' spheres at a margin (mm). Throws
/// segrc::Error when the scene has no such label.
SEGRC_CORE_EXPORT Bounds ObjectBounds(const Scene& scene, std::uint16_t label, double marginMm);

/// @brief Squared distances (mm^2, float) from every voxel centre of a label object's index box,
/// grown by `marginMm` plus a sphere's radius and one voxel, to the nearest centre of the
/// object's boundary voxels.
///
/// A voxel centre lies in the object's dilated spheres at margin m exactly when its squared
/// distance is at most (VoxelSphereRadius() + m)^2. Computed exactly, by three passes of
/// lower envelopes of parabolas (Felzenszwalb and Huttenlocher's separable transform, with the
/// grid's spacing), in parallel over lines; 4 bytes per box voxel.
class SEGRC_CORE_EXPORT ObjectDistance
{
public:
  ObjectDistance(const Scene& scene, std::uint16_t label, double marginMm);
  /// The box the map covers, without computing it: what a caller checks its memory by first.
  static BoxIndex GrownBox(const Scene& scene, std::uint16_t label, double marginMm);
  const BoxIndex& Box() const { return box_; }
  double Squared(std::size_t b) const { return squared_[b]; }
  std::size_t MemoryBytes() const { return squared_.capacity() * sizeof(float); }

private:
  BoxIndex box_;
  std::vector<float> squared_;
};

} // namespace segrc
