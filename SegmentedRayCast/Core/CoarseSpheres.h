#pragma once
/// @file CoarseSpheres.h
/// @brief Fewer, larger spheres for moving frames: each label object seen as the 2x2x2 (at large
/// margins 4x4x4) cells of its boundary voxels instead of the voxels themselves, each tube as
/// runs of its points.
///
/// A frame's z-buffer costs about a microsecond per sphere (its footprint and caps) before it
/// touches a pixel, so on the coarse grid of a moving frame a dilated organ's 40,000 spheres cost
/// most of the frame however few pixels they cover. A cell's sphere has the cell's centre and
/// the voxel sphere's radius grown by the farthest a voxel centre of the cell lies from it
/// (half a voxel diagonal for 2x2x2 cells, three halves for 4x4x4), so it holds the sphere of
/// every boundary voxel in the cell: the coarse union holds the fine one, and a coarse frame
/// draws every pixel the fine frame draws, its fronts no farther and its deep backs no nearer.
/// Objects look that much fatter while moving: half a voxel diagonal, or at most a quarter of
/// their dilated voxel radius when that is more (kCoarseReach); still frames use the voxels
/// themselves. A tube's neighbouring points near a run's middle point become one sphere there,
/// of the radius that holds each of their spheres (and so their spans, which are 2r long about
/// the ray's point nearest the centre); how near grows with their radius (CoarseRuns).
#include <cstdint>
#include <vector>

#include "DisplayState.h"
#include "Geometry.h"
#include "Grid.h"
#include "segrc_core_export.h"

namespace segrc
{

class Scene;

/// A run of a tube's points, [first, end), that one coarse sphere stands for, centred on point
/// `middle`: every point of the run lies within the run's reach of it (at most 64 points).
struct PointRun
{
  std::uint32_t first = 0;
  std::uint32_t end = 0;
  std::uint32_t middle = 0;
};

/// How much farther out than the spheres it holds a coarse sphere may reach: a quarter of
/// their dilated radius, or half a label voxel diagonal when that is more (a 2x2x2 cell's
/// reach, always allowed).
constexpr double kCoarseReach = 0.25;

/// @brief The label objects' boundary cells of one size: cell (I, J, K) holds voxels
/// cI..cI+c-1 on each axis of the label grid, c = cellSize (2 or 4). Margin- and
/// factor-independent: built once per scene (its Serial()) and size. 12 bytes per cell; a
/// boundary surface has about 1/c^2 as many cells as voxels.
struct SEGRC_CORE_EXPORT CoarseBoundary
{
  int cellSize = 2;
  /// The cells as a grid: the label grid's direction, cellSize times its spacing, origin at the
  /// first cell's centre. Its neighbour offsets are what the cells' masks and cap planes are on.
  Grid cells;
  /// Per label object (in Scene order), its cells' range [first[o], first[o + 1]).
  std::vector<std::uint32_t> first;
  /// Per cell: its linear index in `cells`, ascending within an object.
  std::vector<std::uint32_t> index;
  /// Per cell: the first boundary voxel of the object in it (a label-grid linear index, what a
  /// label sphere's point id is), so ids stay the scene's.
  std::vector<std::uint32_t> point;
  /// Per cell: bit k set when the cell at NeighbourOffset(k) is a boundary cell of the same
  /// object (Sphere::neighbours on the cells' grid).
  std::vector<std::uint32_t> neighbours;
  std::uint64_t serial = 0; ///< the Scene::Serial() it was built from
  const Scene* scene = nullptr;

  /// How much farther out than its voxels' spheres a cell's sphere reaches: the distance from
  /// the cell's centre to its farthest voxel centre, (cellSize - 1) half voxel diagonals.
  double Reach() const;
  std::size_t MemoryBytes() const
  {
    return (index.capacity() + point.capacity() + neighbours.capacity() + first.capacity()) *
           sizeof(std::uint32_t);
  }
};

/// @brief The tubes' runs of points at the tube factors they were found for: each run's points
/// lie within max(half a label voxel diagonal, kCoarseReach x the smallest dilated radius among
/// them) of its middle point, so a run's sphere reaches at most that much beyond its points'
/// spheres. A tube of thick vessels shown at a large factor thus draws far fewer spheres than
/// one of thin vessels. 12 bytes per run; found again when a tube factor changes.
struct SEGRC_CORE_EXPORT CoarseRuns
{
  /// Per scene object (runStart, one entry per object and one more): its runs,
  /// [runStart[o], runStart[o + 1]) of `runs`; none for label objects.
  std::vector<PointRun> runs;
  std::vector<std::uint32_t> runStart;
  /// Per scene object: the tube factor its runs were found at (0 for label objects).
  std::vector<double> factor;
  std::uint64_t serial = 0; ///< the Scene::Serial() it was built from
  const Scene* scene = nullptr;

  /// Whether these runs are the ones `display` asks for on `scene`.
  bool Fit(const Scene& scene, const DisplayState& display) const;
  std::size_t MemoryBytes() const
  {
    return runs.capacity() * sizeof(PointRun) + runStart.capacity() * sizeof(std::uint32_t) +
           factor.capacity() * sizeof(double);
  }
};

/// Builds the cells of size `cellSize` (2 or 4) of every label object of `scene` (their masks
/// in parallel; the result does not depend on the thread count).
SEGRC_CORE_EXPORT CoarseBoundary MakeCoarseBoundary(const Scene& scene, int cellSize = 2);

/// The cell size for a frame of `display`: 4 when every drawn label object's voxel spheres,
/// dilated, are large enough that 4x4x4 cells reach no farther beyond them than kCoarseReach of
/// their radius (on the phantom, margins of 6 mm and more), else 2. One size per frame, since
/// the cells' lattice is the frame's.
SEGRC_CORE_EXPORT int CoarseCellSize(const Scene& scene, const DisplayState& display);

/// Finds the runs of every tube of `scene` at its tube factor in `display`.
SEGRC_CORE_EXPORT CoarseRuns MakeCoarseRuns(const Scene& scene, const DisplayState& display);

/// As Scene::GatherSpheres, with each drawn label object's spheres those of its cells (radius:
/// the voxel sphere's plus the object's margin plus the cells' Reach()) and each drawn tube's
/// those of its runs of points (point id: the run's middle point; radius: the least that holds
/// each of its points' spheres).
/// A cell sphere's front bound is its own object's neighbours only (Sphere::frontNeighbours =
/// neighbours): looser than the voxels' own, never wrong.
SEGRC_CORE_EXPORT void GatherCoarseSpheres(const Scene& scene,
                                           const CoarseBoundary& coarse,
                                           const CoarseRuns& runs,
                                           const DisplayState& display,
                                           std::vector<Sphere>& spheres);

} // namespace segrc
