#pragma once
/// @file CoarseSpheres.h
/// @brief Fewer, larger spheres for moving frames: each label object seen as the 2x2x2 cells of
/// its boundary voxels instead of the voxels themselves, each tube as runs of its points.
///
/// A frame's z-buffer costs about a microsecond per sphere (its footprint and caps) before it
/// touches a pixel, so on the coarse grid of a moving frame a dilated organ's 40,000 spheres cost
/// most of the frame however few pixels they cover. A cell's sphere has the cell's centre and
/// the voxel sphere's radius grown by half the voxel's diagonal (the farthest a voxel centre of
/// the cell lies from it), so it holds the sphere of every boundary voxel in the cell: the
/// coarse union holds the fine one, and a coarse frame draws every pixel the fine frame draws,
/// its fronts no farther and its deep backs no nearer. Objects look up to half a voxel diagonal
/// fatter; still frames use the voxels themselves. A tube's neighbouring points within half a
/// voxel diagonal of a run's middle point become one sphere there, of the radius that holds each
/// of their spheres (and so their spans, which are 2r long about the ray's point nearest the
/// centre): the zoomed tree at x4 draws 231 spheres for its 690 points.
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
/// `middle`: every point of the run lies within half a voxel diagonal of it (at most 64 points).
struct PointRun
{
  std::uint32_t first = 0;
  std::uint32_t end = 0;
  std::uint32_t middle = 0;
};

/// @brief The label objects' boundary cells and the tubes' runs of points: cell (I, J, K) holds
/// voxels 2I..2I+1, 2J..2J+1, 2K..2K+1 of the label grid. Margin- and factor-independent: built
/// once per scene (its Serial()). 12 bytes per cell, and a boundary surface has about a quarter as
/// many cells as voxels.
struct SEGRC_CORE_EXPORT CoarseBoundary
{
  /// The cells as a grid: the label grid's direction, twice its spacing, origin at the first
  /// cell's centre. Its neighbour offsets are what the cells' masks and cap planes are on.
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
  /// Per tube object (runStart, one entry per scene object and one more; empty for labels): its
  /// runs of points, [runStart[o], runStart[o + 1]) of `runs`. 12 bytes per run.
  std::vector<PointRun> runs;
  std::vector<std::uint32_t> runStart;
  std::uint64_t serial = 0; ///< the Scene::Serial() it was built from
  const Scene* scene = nullptr;

  std::size_t MemoryBytes() const
  {
    return (index.capacity() + point.capacity() + neighbours.capacity() + first.capacity() +
            runStart.capacity()) *
             sizeof(std::uint32_t) +
           runs.capacity() * sizeof(PointRun);
  }
};

/// Builds the cells of every label object of `scene` (their masks in parallel; the result does
/// not depend on the thread count) and the runs of every tube.
SEGRC_CORE_EXPORT CoarseBoundary MakeCoarseBoundary(const Scene& scene);

/// As Scene::GatherSpheres, with each drawn label object's spheres those of its cells (radius:
/// the voxel sphere's plus the object's margin plus half the voxel diagonal) and each drawn
/// tube's those of its runs of points (the label grid's half voxel diagonal, the image's for a
/// scene without labels; point id: the run's middle point).
/// A cell sphere's front bound is its own object's neighbours only (Sphere::frontNeighbours =
/// neighbours): looser than the voxels' own, never wrong.
SEGRC_CORE_EXPORT void GatherCoarseSpheres(const Scene& scene,
                                           const CoarseBoundary& coarse,
                                           const DisplayState& display,
                                           std::vector<Sphere>& spheres);

} // namespace segrc
