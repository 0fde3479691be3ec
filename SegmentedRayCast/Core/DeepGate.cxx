#include "DeepGate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "Error.h"

namespace segrc
{

GateMap BuildLabelGate(const Scene& scene, std::size_t object, double marginMm)
{
  const SceneObject& so = scene.Object(object);
  GateMap gate;
  const ObjectDistance distance(scene, so.label, marginMm);
  gate.box = distance.Box();
  gate.value.resize(gate.box.Count());
  std::vector<const LabelMap*> layers;
  for (const LabelMap& layer : scene.LabelLayers())
  {
    layers.push_back(&layer);
  }
  const LabelVoxels labels(scene.LabelGrid(), layers);
  for (std::size_t b = 0; b < gate.value.size(); ++b)
  {
    gate.value[b] =
      labels.Has(gate.box.Linear(b), so.label) ? 0.0f : static_cast<float>(distance.Squared(b));
  }
  gate.reach = marginMm;
  return gate;
}

GateMap BuildTubeGate(const Scene& scene, std::size_t object, double factor)
{
  const SceneObject& so = scene.Object(object);
  const Tube* tube = scene.Tubes().FindTube(so.tubeId);
  if (tube == nullptr)
  {
    throw Error("gate: no tube " + std::to_string(so.tubeId) + " in the scene");
  }
  const Grid& grid = scene.Image().GetGrid();
  GateMap gate;
  gate.box.gridDims = grid.dims;
  gate.box.lo = grid.dims;
  gate.box.hi = glm::ivec3(-1);
  // Each point's sphere at the factor, in index space (an axis-aligned ellipsoid there: the
  // direction is orthonormal), clipped to the grid.
  auto extent = [&](const TubePoint& p, glm::ivec3& lo, glm::ivec3& hi)
  {
    const glm::dvec3 c = grid.IndexFromWorld(p.positionInWorld);
    const glm::dvec3 r = (factor * p.radiusInMm) / grid.spacing;
    lo = glm::max(glm::ivec3(glm::ceil(c - r)), glm::ivec3(0));
    hi = glm::min(glm::ivec3(glm::floor(c + r)), grid.dims - 1);
    return glm::all(glm::lessThanEqual(lo, hi));
  };
  for (const TubePoint& p : tube->points)
  {
    glm::ivec3 lo, hi;
    if (p.radiusInMm > 0.0 && extent(p, lo, hi))
    {
      gate.box.lo = glm::min(gate.box.lo, lo);
      gate.box.hi = glm::max(gate.box.hi, hi);
    }
  }
  gate.value.assign(gate.box.Count(), std::numeric_limits<float>::infinity());
  for (const TubePoint& p : tube->points)
  {
    glm::ivec3 lo, hi;
    if (!(p.radiusInMm > 0.0) || !extent(p, lo, hi))
    {
      continue;
    }
    for (int k = lo.z; k <= hi.z; ++k)
      for (int j = lo.y; j <= hi.y; ++j)
        for (int i = lo.x; i <= hi.x; ++i)
        {
          const glm::dvec3 x = grid.WorldFromIndex(glm::dvec3(i, j, k)) - p.positionInWorld;
          const double v = (x.x * x.x + x.y * x.y + x.z * x.z) / (p.radiusInMm * p.radiusInMm);
          float& cell = gate.value[gate.box.FromIndex({ i, j, k })];
          cell = std::min(cell, static_cast<float>(v));
        }
  }
  gate.reach = factor;
  return gate;
}

void DeepGates::Prepare(const Scene& scene, const DisplayState& display)
{
  const std::size_t n = scene.Objects().size();
  if (serial_ != scene.Serial() || gates_.size() != n)
  {
    gates_.assign(n, GateMap());
    serial_ = scene.Serial();
  }
  thresholds_.assign(n, 0.0);
  for (std::size_t o = 0; o < n; ++o)
  {
    if (!scene.IsDrawn(o))
    {
      continue;
    }
    const SceneObject& so = scene.Object(o);
    GateMap& gate = gates_[o];
    if (so.kind == ObjectKind::Label)
    {
      const double margin = display.LabelMarginOf(o);
      if (gate.reach < margin)
      {
        gate = BuildLabelGate(scene, o, std::max(margin + 2.0, 1.5 * margin));
      }
      const double r = scene.VoxelSphereRadius() + margin;
      thresholds_[o] = r * r;
    }
    else
    {
      const double factor = display.TubeFactorOf(o);
      if (gate.reach < factor)
      {
        gate = BuildTubeGate(scene, o, 1.5 * factor);
      }
      thresholds_[o] = factor * factor;
    }
  }
}

std::size_t DeepGates::MemoryBytes() const
{
  std::size_t bytes = 0;
  for (const GateMap& g : gates_)
  {
    bytes += g.MemoryBytes();
  }
  return bytes;
}

} // namespace segrc
