#pragma once
/// @file DeepGate.h
/// @brief Where a gated deep ray's samples count (DeepRays::Gated): per object, a value per voxel
/// of its grown box that, compared with the frame's margin or factor, says whether the voxel lies
/// in the object grown by it. Built once per object and reach, not per margin.

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "DisplayState.h"
#include "ObjectDistance.h"
#include "Scene.h"
#include "segrc_core_export.h"

namespace segrc
{

/// @brief One object's gate.
///
/// Label objects: the squared distance (mm^2) from each voxel centre to the nearest centre of the
/// object's boundary voxels, 0 on the object's own voxels; a voxel is in at margin m when its value
/// is at most (VoxelSphereRadius() + m)^2. Tubes: min over the tube's points of
/// (|voxel centre - point| / radius)^2; a voxel is in at factor f when its value is at most f^2.
/// 4 bytes per voxel of the box, which covers the object grown by `reach` (a margin or a factor).
struct SEGRC_CORE_EXPORT GateMap
{
  BoxIndex box;
  std::vector<float> value;
  double reach = -1.0; ///< the margin (mm) or factor the box covers; -1 before it is built

  /// Whether the voxel `cell` (grid indices) is in at the given threshold (see above).
  bool Inside(const glm::ivec3& cell, double threshold) const
  {
    return box.Contains(cell) && value[box.FromIndex(cell)] <= threshold;
  }
  std::size_t MemoryBytes() const { return value.capacity() * sizeof(float); }
};

/// The gate of a label object covering margins up to `marginMm`.
SEGRC_CORE_EXPORT GateMap BuildLabelGate(const Scene& scene, std::size_t object, double marginMm);
/// The gate of a tube object covering factors up to `factor`.
SEGRC_CORE_EXPORT GateMap BuildTubeGate(const Scene& scene, std::size_t object, double factor);

/// @brief The gates of a scene's drawn objects, kept from frame to frame. Prepare builds what a
/// frame needs; a margin or factor beyond what a gate covers rebuilds it with headroom (2 mm or
/// half again for labels, half again for tubes), so that dragging a margin slider rebuilds it
/// rarely, not every frame. A hidden object's gate is freed.
class SEGRC_CORE_EXPORT DeepGates
{
public:
  /// Builds what the display needs. Throws segrc::Error, keeping no gate, when the drawn
  /// objects' gates together would exceed the budget (a margin of hundreds of mm over many
  /// objects), before allocating them.
  void Prepare(const Scene& scene, const DisplayState& display);
  /// The most memory the gates may take together (default 4 GiB).
  void SetBudget(std::size_t bytes) { budget_ = bytes; }
  /// The gate of an object and its threshold for the display Prepare saw.
  const GateMap& Gate(std::size_t object) const { return gates_[object]; }
  double Threshold(std::size_t object) const { return thresholds_[object]; }
  std::size_t MemoryBytes() const;

private:
  std::uint64_t serial_ = 0;
  std::size_t budget_ = std::size_t(4) << 30;
  std::vector<GateMap> gates_;
  std::vector<double> thresholds_;
};

} // namespace segrc
