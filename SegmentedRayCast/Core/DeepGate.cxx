#include "DeepGate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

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
  const LabelVoxels labels(scene);
  for (std::size_t b = 0; b < gate.value.size(); ++b)
  {
    gate.value[b] =
      labels.Has(gate.box.Linear(b), so.label) ? 0.0f : static_cast<float>(distance.Squared(b));
  }
  gate.reach = marginMm;
  return gate;
}

namespace
{
// A tube point's sphere at a factor, in index space (an axis-aligned ellipsoid there: the
// direction is orthonormal), clipped to the grid; false when it misses the grid.
bool PointExtent(const Grid& grid,
                 const TubePoint& p,
                 double factor,
                 glm::ivec3& lo,
                 glm::ivec3& hi)
{
  if (!(p.radiusInMm > 0.0))
  {
    return false;
  }
  const glm::dvec3 c = grid.IndexFromWorld(p.positionInWorld);
  const glm::dvec3 r = (factor * p.radiusInMm) / grid.spacing;
  lo = glm::max(glm::ivec3(glm::ceil(c - r)), glm::ivec3(0));
  hi = glm::min(glm::ivec3(glm::floor(c + r)), grid.dims - 1);
  return glm::all(glm::lessThanEqual(lo, hi));
}

const Tube& FindTube(const Scene& scene, std::size_t object)
{
  const Tube* tube = scene.Tubes().FindTube(scene.Object(object).tubeId);
  if (tube == nullptr)
  {
    throw Error("gate: no tube " + std::to_string(scene.Object(object).tubeId) + " in the scene");
  }
  return *tube;
}

// The box of a tube's gate: every point's sphere at the factor.
BoxIndex TubeGateBox(const Scene& scene, std::size_t object, double factor)
{
  const Grid& grid = scene.Image().GetGrid();
  BoxIndex box;
  box.gridDims = grid.dims;
  box.lo = grid.dims;
  box.hi = glm::ivec3(-1);
  for (const TubePoint& p : FindTube(scene, object).points)
  {
    glm::ivec3 lo, hi;
    if (PointExtent(grid, p, factor, lo, hi))
    {
      box.lo = glm::min(box.lo, lo);
      box.hi = glm::max(box.hi, hi);
    }
  }
  return box;
}

// The reach a gate is built for: the frame's margin or factor with headroom, so that dragging a
// slider rebuilds it rarely.
double LabelReach(double margin)
{
  return std::max(margin + 2.0, 1.5 * margin);
}
double TubeReach(double factor)
{
  return 1.5 * factor;
}
} // namespace

GateMap BuildTubeGate(const Scene& scene, std::size_t object, double factor)
{
  const Grid& grid = scene.Image().GetGrid();
  GateMap gate;
  gate.box = TubeGateBox(scene, object, factor);
  gate.value.assign(gate.box.Count(), std::numeric_limits<float>::infinity());
  for (const TubePoint& p : FindTube(scene, object).points)
  {
    glm::ivec3 lo, hi;
    if (!PointExtent(grid, p, factor, lo, hi))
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
  // First what every drawn object's gate will take (kept or rebuilt), against the budget.
  double need = 0.0;
  for (std::size_t o = 0; o < n; ++o)
  {
    if (!scene.IsDrawn(o))
    {
      gates_[o] = GateMap(); // a hidden object's gate is freed; showing it builds it again
      continue;
    }
    const SceneObject& so = scene.Object(o);
    const bool label = so.kind == ObjectKind::Label;
    const double wanted = label ? display.LabelMarginOf(o) : display.TubeFactorOf(o);
    if (gates_[o].reach >= wanted)
    {
      need += static_cast<double>(gates_[o].MemoryBytes());
      continue;
    }
    const BoxIndex box = label ? ObjectDistance::GrownBox(scene, so.label, LabelReach(wanted))
                               : TubeGateBox(scene, o, TubeReach(wanted));
    need += 4.0 * static_cast<double>(box.Count());
  }
  if (need > static_cast<double>(budget_))
  {
    gates_.assign(n, GateMap());
    std::ostringstream out;
    out.precision(3);
    out << "gated deep rays: the drawn objects' gates would need " << need / 1073741824.0
        << " GiB, more than the " << static_cast<double>(budget_) / 1073741824.0
        << " GiB allowed: lower the margin or the tube factor, or hide objects";
    throw Error(out.str());
  }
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
        gate = BuildLabelGate(scene, o, LabelReach(margin));
      }
      const double r = scene.VoxelSphereRadius() + margin;
      thresholds_[o] = r * r;
    }
    else
    {
      const double factor = display.TubeFactorOf(o);
      if (gate.reach < factor)
      {
        gate = BuildTubeGate(scene, o, TubeReach(factor));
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
