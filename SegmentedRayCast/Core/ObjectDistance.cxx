#include "ObjectDistance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "Error.h"
#include "Parallel.h"

namespace segrc
{
namespace
{

const BoundaryObject& FindBoundary(const Scene& scene, std::uint16_t label)
{
  const BoundaryObject* object = scene.Boundary().FindObject(label);
  if (object == nullptr)
  {
    throw Error("no label object " + std::to_string(label) + " in the scene");
  }
  return *object;
}

// One line of the transform: out[q] = min over p of f[p] + ((q - p) s)^2. Infinite entries are
// no sites. v, z are scratch of n and n + 1 entries.
void Envelope(const double* f,
              double* out,
              int n,
              double s,
              std::vector<int>& v,
              std::vector<double>& z)
{
  const double inf = std::numeric_limits<double>::infinity();
  const double s2 = s * s;
  int k = -1;
  for (int q = 0; q < n; ++q)
  {
    if (!(f[q] < inf))
    {
      continue;
    }
    double cross = -inf;
    while (k >= 0)
    {
      const int p = v[static_cast<std::size_t>(k)];
      // Where the parabolas of sites p and q meet, in index units.
      cross = ((f[q] + s2 * q * q) - (f[p] + s2 * p * p)) / (2.0 * s2 * (q - p));
      if (cross <= z[static_cast<std::size_t>(k)])
      {
        --k;
        cross = -inf;
      }
      else
      {
        break;
      }
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = k == 0 ? -inf : cross;
    z[static_cast<std::size_t>(k) + 1] = inf;
  }
  if (k < 0)
  {
    std::copy(f, f + n, out); // no sites on this line: it stays infinite
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q)
  {
    while (z[static_cast<std::size_t>(j) + 1] < q)
    {
      ++j;
    }
    const int p = v[static_cast<std::size_t>(j)];
    const double d = s * (q - p);
    out[q] = d * d + f[p];
  }
}

} // namespace

LabelVoxels::LabelVoxels(const Scene& scene)
{
  // Scene::SetLabels and SetLabelLayers have put every layer on the label grid.
  for (const LabelMap& layer : scene.LabelLayers())
  {
    layers_.push_back(layer.Voxels());
  }
}

Bounds ObjectBounds(const Scene& scene, std::uint16_t label, double marginMm)
{
  const BoundaryObject& object = FindBoundary(scene, label);
  const Grid& grid = scene.LabelGrid();
  Bounds bounds;
  const double r = scene.VoxelSphereRadius() + marginMm;
  for (int c = 0; c < 8; ++c)
  {
    const glm::dvec3 corner((c & 1) ? object.boundsMax.x : object.boundsMin.x,
                            (c & 2) ? object.boundsMax.y : object.boundsMin.y,
                            (c & 4) ? object.boundsMax.z : object.boundsMin.z);
    bounds.Add(grid.WorldFromIndex(corner), r);
  }
  return bounds;
}

BoxIndex ObjectDistance::GrownBox(const Scene& scene, std::uint16_t label, double marginMm)
{
  const BoundaryObject& object = FindBoundary(scene, label);
  const Grid& grid = scene.LabelGrid();
  const double reach = scene.VoxelSphereRadius() + marginMm;
  glm::ivec3 grow;
  for (int a = 0; a < 3; ++a)
  {
    grow[a] = static_cast<int>(
      std::min(std::ceil(reach / grid.spacing[a]) + 1.0, static_cast<double>(grid.dims[a])));
  }
  BoxIndex box;
  box.gridDims = grid.dims;
  box.lo = glm::max(object.boundsMin - grow, glm::ivec3(0));
  box.hi = glm::min(object.boundsMax + grow, grid.dims - 1);
  return box;
}

ObjectDistance::ObjectDistance(const Scene& scene, std::uint16_t label, double marginMm)
{
  const BoundaryObject& object = FindBoundary(scene, label);
  const Grid& grid = scene.LabelGrid();
  box_ = GrownBox(scene, label, marginMm);
  const glm::ivec3 n = box_.Size();
  const std::size_t count = box_.Count();
  if (count == 0)
  {
    return;
  }
  squared_.assign(count, std::numeric_limits<float>::infinity());
  const auto& indices = scene.Boundary().indices;
  for (std::uint32_t i = object.first; i < object.first + object.count; ++i)
  {
    const glm::ivec3 p = grid.IndexFromLinear(indices[i]);
    squared_[box_.FromIndex(p)] = 0.0f;
  }
  // Axis by axis: lines along `axis`, addressed by the two other indices.
  const std::size_t stride[3] = { 1,
                                  static_cast<std::size_t>(n.x),
                                  static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y) };
  for (int axis = 0; axis < 3; ++axis)
  {
    const int a1 = axis == 0 ? 1 : 0;
    const int a2 = axis == 2 ? 1 : 2;
    const std::size_t lines = static_cast<std::size_t>(n[a1]) * static_cast<std::size_t>(n[a2]);
    const int length = n[axis];
    const double s = grid.spacing[axis];
    ParallelFor(lines,
                [&](std::size_t line)
                {
                  thread_local std::vector<double> f;
                  thread_local std::vector<double> g;
                  thread_local std::vector<int> v;
                  thread_local std::vector<double> z;
                  f.resize(static_cast<std::size_t>(length));
                  g.resize(static_cast<std::size_t>(length));
                  v.resize(static_cast<std::size_t>(length));
                  z.resize(static_cast<std::size_t>(length) + 1);
                  const std::size_t i1 = line % static_cast<std::size_t>(n[a1]);
                  const std::size_t i2 = line / static_cast<std::size_t>(n[a1]);
                  const std::size_t base = i1 * stride[a1] + i2 * stride[a2];
                  for (int q = 0; q < length; ++q)
                    f[static_cast<std::size_t>(q)] = squared_[base + q * stride[axis]];
                  Envelope(f.data(), g.data(), length, s, v, z);
                  for (int q = 0; q < length; ++q)
                    squared_[base + q * stride[axis]] =
                      static_cast<float>(g[static_cast<std::size_t>(q)]);
                });
  }
}

} // namespace segrc
