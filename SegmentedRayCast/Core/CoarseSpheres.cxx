#include "CoarseSpheres.h"

#include <algorithm>
#include <string>
#include <utility>

#include "Error.h"

#include "Scene.h"

namespace segrc
{

namespace
{
// The cells' grid: cell I's centre is the label grid's index c I + (c - 1) / 2 on each axis.
Grid CellGrid(const Grid& labels, int size)
{
  Grid cells = labels;
  cells.dims = (labels.dims + (size - 1)) / size;
  cells.spacing = static_cast<double>(size) * labels.spacing;
  cells.origin = labels.WorldFromIndex(glm::dvec3(0.5 * (size - 1)));
  return cells;
}

// One object's cells, ascending, each with the first of its boundary voxels.
void ObjectCells(const Grid& labels,
                 const Grid& cells,
                 int size,
                 const std::uint32_t* voxels,
                 std::uint32_t count,
                 std::vector<std::uint32_t>& index,
                 std::vector<std::uint32_t>& point)
{
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs(count);
  for (std::uint32_t k = 0; k < count; ++k)
  {
    const glm::ivec3 v = labels.IndexFromLinear(voxels[k]);
    pairs[k] = { static_cast<std::uint32_t>(cells.LinearIndex(v.x / size, v.y / size, v.z / size)),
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

// The run of points from `first` (of a positive radius) that one sphere can stand for: each
// point within the reach of the run's middle point, max(halfDiagonal, kCoarseReach x factor x
// the smallest positive radius of the run), at most kRunPoints of them (so that a tube of many
// points in one place costs a bounded check per point). Returns the run's end (one past its
// last point) and its middle.
std::pair<std::size_t, std::size_t> RunFrom(const std::vector<TubePoint>& points,
                                            std::size_t first,
                                            double halfDiagonal,
                                            double factor)
{
  constexpr std::size_t kRunPoints = 64;
  std::size_t end = first + 1;
  std::size_t middle = first;
  double smallest = points[first].radiusInMm;
  while (end < points.size() && end - first < kRunPoints)
  {
    const double r = points[end].radiusInMm;
    const double least = r > 0.0 ? std::min(smallest, r) : smallest;
    const double reach = std::max(halfDiagonal, kCoarseReach * factor * least);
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
    smallest = least;
    ++end;
  }
  return { end, middle };
}

// One tube's runs of neighbouring points, each to stand for one sphere at its middle point.
void FindTubeRuns(const Tube& tube, double halfDiagonal, double factor, std::vector<PointRun>& runs)
{
  const std::vector<TubePoint>& points = tube.points;
  for (std::size_t first = 0; first < points.size();)
  {
    if (!(points[first].radiusInMm > 0.0))
    {
      ++first; // (as GatherSpheres: a point of no radius draws nothing)
      continue;
    }
    const auto [end, middle] = RunFrom(points, first, halfDiagonal, factor);
    runs.push_back({ static_cast<std::uint32_t>(first),
                     static_cast<std::uint32_t>(end),
                     static_cast<std::uint32_t>(middle) });
    first = end;
  }
}

// The sphere of a run at a tube factor: the radius that holds every sphere of its points.
Sphere RunSphere(const Tube& tube, const PointRun& run, double factor, std::uint32_t object)
{
  const glm::dvec3& centre = tube.points[run.middle].positionInWorld;
  double radius = 0.0;
  for (std::uint32_t p = run.first; p < run.end; ++p)
  {
    const double r = tube.points[p].radiusInMm * factor;
    if (r > 0.0)
    {
      radius = std::max(radius, glm::length(tube.points[p].positionInWorld - centre) + r);
    }
  }
  return { centre, radius, object, run.middle };
}
} // namespace

double CoarseBoundary::Reach() const
{
  return static_cast<double>(cellSize - 1) / static_cast<double>(cellSize) *
         cells.HalfVoxelDiagonal();
}

CoarseBoundary MakeCoarseBoundary(const Scene& scene, int cellSize)
{
  if (cellSize != 2 && cellSize != 4)
  {
    throw Error("coarse cells are 2 or 4 voxels wide, not " + std::to_string(cellSize));
  }
  CoarseBoundary coarse;
  coarse.cellSize = cellSize;
  coarse.scene = &scene;
  coarse.serial = scene.Serial();
  const Grid& labels = scene.LabelGrid();
  coarse.cells = CellGrid(labels, cellSize);
  // The cells, object by object, as the boundary voxels of the cells' grid: BoundaryNeighbours
  // then finds their masks as it does the voxels'.
  const BoundaryVoxels& boundary = scene.Boundary();
  BoundaryVoxels cells;
  coarse.first.push_back(0);
  for (const BoundaryObject& b : boundary.objects)
  {
    BoundaryObject& object = cells.objects.emplace_back();
    object.label = b.label;
    object.first = static_cast<std::uint32_t>(cells.indices.size());
    ObjectCells(labels,
                coarse.cells,
                cellSize,
                boundary.indices.data() + b.first,
                b.count,
                cells.indices,
                coarse.point);
    object.count = static_cast<std::uint32_t>(cells.indices.size()) - object.first;
    coarse.first.push_back(static_cast<std::uint32_t>(cells.indices.size()));
  }
  coarse.neighbours = BoundaryNeighbours(coarse.cells, cells);
  coarse.index = std::move(cells.indices);
  return coarse;
}

int CoarseCellSize(const Scene& scene, const DisplayState& display)
{
  const double halfDiagonal = scene.LabelGrid().HalfVoxelDiagonal();
  bool drawn = false;
  for (std::size_t o = 0; o < scene.Boundary().objects.size(); ++o)
  {
    const double radius = scene.VoxelSphereRadius() + display.LabelMarginOf(o);
    if (!scene.IsDrawn(o) || !(radius > 0.0))
    {
      continue;
    }
    if (!(3.0 * halfDiagonal <= std::max(halfDiagonal, kCoarseReach * radius)))
    {
      return 2;
    }
    drawn = true;
  }
  return drawn ? 4 : 2;
}

CoarseRuns MakeCoarseRuns(const Scene& scene, const DisplayState& display)
{
  CoarseRuns runs;
  runs.scene = &scene;
  runs.serial = scene.Serial();
  runs.runStart.push_back(0);
  const double halfDiagonal = scene.LabelGrid().HalfVoxelDiagonal();
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    const SceneObject& object = scene.Object(o);
    const double factor = object.kind == ObjectKind::Tube ? display.TubeFactorOf(o) : 0.0;
    if (object.kind == ObjectKind::Tube)
    {
      FindTubeRuns(*scene.Tubes().FindTube(object.tubeId), halfDiagonal, factor, runs.runs);
    }
    runs.factor.push_back(factor);
    runs.runStart.push_back(static_cast<std::uint32_t>(runs.runs.size()));
  }
  return runs;
}

bool CoarseRuns::Fit(const Scene& s, const DisplayState& display) const
{
  if (scene != &s || serial != s.Serial() || factor.size() != s.Objects().size())
  {
    return false;
  }
  for (std::size_t o = 0; o < factor.size(); ++o)
  {
    if (s.Object(o).kind == ObjectKind::Tube && !(factor[o] == display.TubeFactorOf(o)))
    {
      return false;
    }
  }
  return true;
}

void GatherCoarseSpheres(const Scene& scene,
                         const CoarseBoundary& coarse,
                         const CoarseRuns& runs,
                         const DisplayState& display,
                         std::vector<Sphere>& spheres)
{
  spheres.clear();
  const double grown = scene.VoxelSphereRadius() + coarse.Reach();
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
  for (std::size_t o = 0; o + 1 < runs.runStart.size(); ++o)
  {
    const SceneObject& object = scene.Object(o);
    if (object.kind != ObjectKind::Tube || !scene.IsDrawn(o))
    {
      continue;
    }
    const Tube& tube = *scene.Tubes().FindTube(object.tubeId);
    const double factor = display.TubeFactorOf(o);
    for (std::uint32_t r = runs.runStart[o]; r < runs.runStart[o + 1]; ++r)
    {
      const Sphere sphere = RunSphere(tube, runs.runs[r], factor, static_cast<std::uint32_t>(o));
      if (sphere.radius > 0.0)
      {
        spheres.push_back(sphere);
      }
    }
  }
}

} // namespace segrc
