#include "CoarseSpheres.h"

#include <algorithm>
#include <utility>

#include "Parallel.h"
#include "Scene.h"

namespace segrc
{

namespace
{
// The cells' grid: cell I's centre is the label grid's index 2 I + 1/2 on each axis.
Grid CellGrid(const Grid& labels)
{
  Grid cells = labels;
  cells.dims = (labels.dims + 1) / 2;
  cells.spacing = 2.0 * labels.spacing;
  cells.origin = labels.WorldFromIndex(glm::dvec3(0.5));
  return cells;
}

// One object's cells, ascending, each with the first of its boundary voxels.
void ObjectCells(const Grid& labels,
                 const Grid& cells,
                 const std::uint32_t* voxels,
                 std::uint32_t count,
                 std::vector<std::uint32_t>& index,
                 std::vector<std::uint32_t>& point)
{
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs(count);
  for (std::uint32_t k = 0; k < count; ++k)
  {
    const glm::ivec3 v = labels.IndexFromLinear(voxels[k]);
    pairs[k] = { static_cast<std::uint32_t>(cells.LinearIndex(v.x / 2, v.y / 2, v.z / 2)),
                 voxels[k] };
  }
  std::sort(pairs.begin(), pairs.end());
  for (std::size_t k = 0; k < pairs.size(); ++k)
  {
    if (k == 0 || pairs[k].first != pairs[k - 1].first)
    {
      index.push_back(pairs[k].first);
      point.push_back(pairs[k].second);
    }
  }
}

// Each cell's mask of neighbouring cells of the same object (binary search in its ascending
// cells), over cells [from, to).
void CellNeighbours(const Grid& cells,
                    const std::vector<std::uint32_t>& index,
                    std::size_t from,
                    std::size_t to,
                    std::vector<std::uint32_t>& masks)
{
  const auto begin = index.begin() + static_cast<std::ptrdiff_t>(from);
  const auto end = index.begin() + static_cast<std::ptrdiff_t>(to);
  ParallelFor((to - from + 4095) / 4096,
              [&](std::size_t chunk)
              {
                const std::size_t c0 = from + chunk * 4096;
                const std::size_t c1 = std::min(to, c0 + 4096);
                for (std::size_t c = c0; c < c1; ++c)
                {
                  const glm::ivec3 v = cells.IndexFromLinear(index[c]);
                  std::uint32_t mask = 0;
                  for (int n = 0; n < 26; ++n)
                  {
                    const glm::ivec3 w = v + NeighbourOffset(n);
                    if (w.x < 0 || w.y < 0 || w.z < 0 || w.x >= cells.dims.x ||
                        w.y >= cells.dims.y || w.z >= cells.dims.z)
                    {
                      continue;
                    }
                    const auto linear =
                      static_cast<std::uint32_t>(cells.LinearIndex(w.x, w.y, w.z));
                    if (std::binary_search(begin, end, linear))
                    {
                      mask |= 1u << n;
                    }
                  }
                  masks[c] = mask;
                }
              });
}

// The run of points from `first` that one sphere can stand for: each point within `reach` of
// the run's middle point, at most kRunPoints of them (so that a tube of many points in one
// place costs a bounded check per point). Returns the run's end (one past its last point) and
// its middle.
std::pair<std::size_t, std::size_t> PointRun(const std::vector<TubePoint>& points,
                                             std::size_t first,
                                             double reach)
{
  constexpr std::size_t kRunPoints = 64;
  std::size_t end = first + 1;
  std::size_t middle = first;
  while (end < points.size() && end - first < kRunPoints)
  {
    const std::size_t m = (first + end) / 2;
    bool holds = true;
    for (std::size_t p = first; p <= end && holds; ++p)
    {
      holds = glm::length(points[p].positionInWorld - points[m].positionInWorld) <= reach;
    }
    if (!holds)
    {
      break;
    }
    middle = m;
    ++end;
  }
  return { end, middle };
}

// One tube's spheres, each standing for a run of neighbouring points: at the run's middle point,
// with the radius that holds every point's sphere of the run.
void AppendTubeRuns(const Tube& tube,
                    std::uint32_t object,
                    double factor,
                    double reach,
                    std::vector<Sphere>& spheres)
{
  const std::vector<TubePoint>& points = tube.points;
  for (std::size_t first = 0; first < points.size();)
  {
    if (!(points[first].radiusInMm * factor > 0.0))
    {
      ++first; // (as GatherSpheres: a point of no radius draws nothing)
      continue;
    }
    auto [end, middle] = PointRun(points, first, reach);
    double radius = 0.0;
    for (std::size_t p = first; p < end; ++p)
    {
      const double r = points[p].radiusInMm * factor;
      if (r > 0.0)
      {
        radius = std::max(
          radius, glm::length(points[p].positionInWorld - points[middle].positionInWorld) + r);
      }
    }
    spheres.push_back(
      { points[middle].positionInWorld, radius, object, static_cast<std::uint32_t>(middle) });
    first = end;
  }
}
} // namespace

CoarseBoundary MakeCoarseBoundary(const Scene& scene)
{
  CoarseBoundary coarse;
  coarse.scene = &scene;
  coarse.serial = scene.Serial();
  const Grid& labels = scene.LabelGrid();
  coarse.cells = CellGrid(labels);
  const BoundaryVoxels& boundary = scene.Boundary();
  coarse.first.push_back(0);
  for (const BoundaryObject& b : boundary.objects)
  {
    ObjectCells(
      labels, coarse.cells, boundary.indices.data() + b.first, b.count, coarse.index, coarse.point);
    coarse.first.push_back(static_cast<std::uint32_t>(coarse.index.size()));
  }
  coarse.neighbours.assign(coarse.index.size(), 0);
  for (std::size_t o = 0; o + 1 < coarse.first.size(); ++o)
  {
    CellNeighbours(
      coarse.cells, coarse.index, coarse.first[o], coarse.first[o + 1], coarse.neighbours);
  }
  return coarse;
}

void GatherCoarseSpheres(const Scene& scene,
                         const CoarseBoundary& coarse,
                         const DisplayState& display,
                         std::vector<Sphere>& spheres)
{
  spheres.clear();
  const double grown = scene.VoxelSphereRadius() + scene.LabelGrid().HalfVoxelDiagonal();
  for (std::size_t o = 0; o + 1 < coarse.first.size(); ++o)
  {
    const double r = grown + display.LabelMarginOf(o);
    if (!scene.IsDrawn(o) || !(scene.VoxelSphereRadius() + display.LabelMarginOf(o) > 0.0))
    {
      continue; // (as GatherSpheres: an object whose voxel spheres vanish draws nothing)
    }
    const auto object = static_cast<std::uint32_t>(o);
    for (std::uint32_t c = coarse.first[o]; c < coarse.first[o + 1]; ++c)
    {
      const glm::dvec3 centre =
        coarse.cells.WorldFromIndex(glm::dvec3(coarse.cells.IndexFromLinear(coarse.index[c])));
      spheres.push_back(
        { centre, r, object, coarse.point[c], coarse.neighbours[c], coarse.neighbours[c] });
    }
  }
  // Tubes: runs of points within half a voxel diagonal of their middle point.
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    const SceneObject& object = scene.Object(o);
    if (object.kind == ObjectKind::Tube && scene.IsDrawn(o))
    {
      AppendTubeRuns(*scene.Tubes().FindTube(object.tubeId),
                     static_cast<std::uint32_t>(o),
                     display.TubeFactorOf(o),
                     scene.LabelGrid().HalfVoxelDiagonal(),
                     spheres);
    }
  }
}

} // namespace segrc
