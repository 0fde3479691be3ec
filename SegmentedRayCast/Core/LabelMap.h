#pragma once
/// @file LabelMap.h
/// @brief A label map on an image grid: 0 is background, 1..65535 are objects.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "Grid.h"
#include "segrc_core_export.h"

namespace segrc
{

/// One segmented object: its label value, a display name and a colour (RGBA in 0..1).
struct LabelObject
{
  std::uint16_t label = 0;
  std::string name;
  glm::vec4 color{ 1.0f };
};

/// The colour an object gets when no label description names one: fixed per label value, so the
/// same label looks the same in every session and on every machine.
SEGRC_CORE_EXPORT glm::vec4 DefaultLabelColor(std::uint16_t label);

/// @brief Label voxels (2 bytes each, i fastest) plus the objects they name.
///
/// Like Volume, the voxels are shared, not owned: a reader can pass in the buffer it decoded.
class SEGRC_CORE_EXPORT LabelMap
{
public:
  LabelMap() = default;
  LabelMap(const Grid& grid, std::shared_ptr<const void> owner, const std::uint16_t* voxels);
  static LabelMap FromVector(const Grid& grid, std::shared_ptr<std::vector<std::uint16_t>> voxels);

  const Grid& GetGrid() const { return grid_; }
  const std::uint16_t* Voxels() const { return voxels_; }
  bool Empty() const { return voxels_ == nullptr; }
  std::size_t MemoryBytes() const { return grid_.VoxelCount() * sizeof(std::uint16_t); }
  std::uint16_t At(int i, int j, int k) const { return voxels_[grid_.LinearIndex(i, j, k)]; }

  /// Objects sorted by label value. After SetObjects or DiscoverObjects, each label that occurs
  /// in the voxels has an entry (named "Label N" with its default colour unless named otherwise).
  const std::vector<LabelObject>& Objects() const { return objects_; }
  const LabelObject* FindObject(std::uint16_t label) const;

  /// Scans the voxels (in parallel) and gives every label that occurs an object, keeping the names
  /// and colours of `described` where they list that label. Labels described but absent are
  /// dropped.
  void DiscoverObjects(const std::vector<LabelObject>& described = {});

private:
  Grid grid_;
  std::shared_ptr<const void> owner_;
  const std::uint16_t* voxels_ = nullptr;
  std::vector<LabelObject> objects_;
};

} // namespace segrc
