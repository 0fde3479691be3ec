#include "LabelMap.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "Error.h"
#include "Parallel.h"

namespace segrc
{

glm::vec4 DefaultLabelColor(std::uint16_t label)
{
  // Twelve well-separated hues first (they cover typical segmentations); past those, the golden
  // angle keeps neighbouring labels apart.
  static const std::array<glm::vec3, 12> table = { {
    { 0.90f, 0.30f, 0.25f },
    { 0.30f, 0.70f, 0.35f },
    { 0.25f, 0.45f, 0.85f },
    { 0.95f, 0.75f, 0.20f },
    { 0.65f, 0.35f, 0.80f },
    { 0.20f, 0.75f, 0.80f },
    { 0.95f, 0.55f, 0.75f },
    { 0.60f, 0.45f, 0.25f },
    { 0.55f, 0.85f, 0.30f },
    { 0.95f, 0.55f, 0.20f },
    { 0.45f, 0.55f, 0.65f },
    { 0.80f, 0.80f, 0.55f },
  } };
  if (label == 0)
  {
    return { 0.0f, 0.0f, 0.0f, 0.0f };
  }
  if (label <= table.size())
  {
    const glm::vec3 c = table[label - 1];
    return { c, 1.0f };
  }
  const double hue = std::fmod(label * 137.50776405, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(hue, 2.0) - 1.0);
  const auto sector = static_cast<int>(hue);
  const std::array<glm::dvec3, 6> rgb = {
    { { 1, x, 0 }, { x, 1, 0 }, { 0, 1, x }, { 0, x, 1 }, { x, 0, 1 }, { 1, 0, x } }
  };
  const glm::dvec3 c = 0.2 + 0.7 * rgb[static_cast<std::size_t>(sector % 6)];
  return { static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b), 1.0f };
}

LabelMap::LabelMap(const Grid& grid, std::shared_ptr<const void> owner, const std::uint16_t* voxels)
  : grid_(grid)
  , owner_(std::move(owner))
  , voxels_(voxels)
{
  grid_.Validate("label map");
  if (voxels_ == nullptr)
  {
    throw Error("label map: no voxel data");
  }
}

LabelMap LabelMap::FromVector(const Grid& grid, std::shared_ptr<std::vector<std::uint16_t>> voxels)
{
  if (voxels->size() != grid.VoxelCount())
  {
    throw Error("label map: voxel count does not match the grid");
  }
  const std::uint16_t* data = voxels->data();
  return LabelMap(grid, std::move(voxels), data);
}

const LabelObject* LabelMap::FindObject(std::uint16_t label) const
{
  const auto it =
    std::lower_bound(objects_.begin(),
                     objects_.end(),
                     label,
                     [](const LabelObject& o, std::uint16_t l) { return o.label < l; });
  return it != objects_.end() && it->label == label ? &*it : nullptr;
}

void LabelMap::DiscoverObjects(const std::vector<LabelObject>& described)
{
  // One presence bitmap per chunk, OR-ed afterwards: cheap, and independent of thread count.
  const std::size_t n = grid_.VoxelCount();
  const std::size_t chunks = std::max<std::size_t>(1, std::min<std::size_t>(n / 262144 + 1, 64));
  std::vector<std::vector<bool>> present(chunks, std::vector<bool>(65536, false));
  ParallelFor(chunks,
              [&](std::size_t c)
              {
                std::vector<bool>& seen = present[c];
                for (std::size_t v = n * c / chunks; v < n * (c + 1) / chunks; ++v)
                {
                  seen[voxels_[v]] = true;
                }
              });
  objects_.clear();
  for (std::size_t label = 1; label < 65536; ++label)
  {
    bool any = false;
    for (const auto& seen : present)
    {
      any = any || seen[label];
    }
    if (!any)
    {
      continue;
    }
    LabelObject object;
    object.label = static_cast<std::uint16_t>(label);
    object.name = "Label " + std::to_string(label);
    object.color = DefaultLabelColor(object.label);
    for (const LabelObject& d : described)
    {
      if (d.label == label)
      {
        object.name = d.name;
        object.color = d.color;
      }
    }
    objects_.push_back(object);
  }
}

} // namespace segrc
