// The scale section of segrc_bench_render (--scale or --only scale): a 1024^3 int16 phantom
// (2 GiB) with its label map (2 GiB) and a random vessel tree of over a million tube points,
// made in memory: set-up time, memory beyond the volume and labels, frame times at 1024^2.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>

#include <unistd.h>

#include "BenchSections.h"
#include "BoundaryVoxels.h"
#include "Phantom.h"
#include "StandardViews.h"

#include <glm/geometric.hpp>

using namespace segrc;
using Clock = std::chrono::steady_clock;

namespace bench
{

namespace
{
double Seconds(Clock::time_point a)
{
  return std::chrono::duration<double>(Clock::now() - a).count();
}

double MiB(std::size_t bytes)
{
  return static_cast<double>(bytes) / 1048576.0;
}

// The process's resident memory, from /proc/self/statm (0 where there is none).
std::size_t ResidentBytes()
{
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  std::size_t resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

// A vessel tree of at least `points` centreline points inside the grid's block: tubes of 500
// points, 0.1 mm apart (half the 1024^3 phantom's voxel), each a smooth random walk that
// starts from a point of an earlier tube (its parent), radii tapering from 1.5 to 0.3 mm.
// Deterministic (fixed seed).
VesselTree RandomTree(const Grid& grid, std::size_t points)
{
  std::mt19937 rng(1024);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Bounds box = GridBounds(grid);
  const glm::dvec3 centre = box.Centre();
  const glm::dvec3 half = 0.45 * (box.hi - box.lo);
  std::vector<Tube> tubes;
  std::size_t made = 0;
  constexpr int kPoints = 500;
  while (made < points)
  {
    Tube t;
    t.id = static_cast<int>(tubes.size()) + 1;
    glm::dvec3 p = centre;
    double radius = 1.5;
    if (!tubes.empty())
    {
      const Tube& parent = tubes[rng() % tubes.size()];
      t.parentId = parent.id;
      t.parentPoint = static_cast<int>(rng() % parent.points.size());
      p = parent.points[static_cast<std::size_t>(t.parentPoint)].positionInWorld;
      radius = 0.8 * parent.points[static_cast<std::size_t>(t.parentPoint)].radiusInMm;
    }
    glm::dvec3 heading = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)) + 1e-9);
    for (int k = 0; k < kPoints; ++k)
    {
      t.points.push_back({ p, std::max(radius, 0.3) });
      heading = glm::normalize(heading + 0.05 * glm::dvec3(unit(rng), unit(rng), unit(rng)));
      // Turn back towards the centre near the block's faces.
      const glm::dvec3 off = (p - centre) / half;
      if (glm::length(off) > 0.9)
        heading = glm::normalize(heading - 0.2 * off);
      p += 0.1 * heading;
      radius *= 0.999;
    }
    made += t.points.size();
    tubes.push_back(std::move(t));
  }
  return VesselTree::Build(std::move(tubes), "random vessel tree");
}
} // namespace

void TimeScale(const Options& options)
{
  const glm::ivec3 dims(1024, 1024, 1024);
  std::printf("\nscale: phantom %dx%dx%d int16 (%.0f MiB) with a uint16 label map (%.0f MiB)\n",
              dims.x,
              dims.y,
              dims.z,
              MiB(2ull * 1024 * 1024 * 1024),
              MiB(2ull * 1024 * 1024 * 1024));
  auto start = Clock::now();
  const Phantom phantom = MakePhantom(dims);
  std::printf("  phantom made in %.1f s\n", Seconds(start));

  start = Clock::now();
  BoundaryVoxels boundary = ExtractBoundaryVoxels(phantom.labels);
  const double boundarySeconds = Seconds(start);
  const std::size_t boundaryBytes = boundary.indices.capacity() * sizeof(boundary.indices[0]);
  const std::size_t boundaryCount = boundary.indices.size();
  start = Clock::now();
  Scene scene(phantom.image); // the image's range and brick bounds
  const double sceneSeconds = Seconds(start);
  start = Clock::now();
  // The boundary voxels' neighbour masks: of their own object, and of the other objects.
  scene.SetLabels(phantom.labels, std::move(boundary));
  const double masksSeconds = Seconds(start);
  start = Clock::now();
  scene.SetTubes(RandomTree(phantom.image.GetGrid(), 1000000));
  const double treeSeconds = Seconds(start);
  std::printf("  set-up: boundary voxels %.2f s (%zu, %.1f MiB), scene (range, brick bounds) "
              "%.2f s (%.1f MiB), neighbour masks %.2f s (%.1f MiB); a random vessel tree of %zu "
              "points in %zu tubes (%.1f MiB), "
              "made and checked in %.2f s\n",
              boundarySeconds,
              boundaryCount,
              MiB(boundaryBytes),
              sceneSeconds,
              MiB(scene.Bricks().MemoryBytes()),
              masksSeconds,
              MiB(2 * boundaryCount * sizeof(std::uint32_t)),
              scene.Tubes().PointCount(),
              scene.Tubes().Tubes().size(),
              MiB(scene.Tubes().PointCount() * sizeof(TubePoint)),
              treeSeconds);

  const double step = DefaultSampleStep(phantom.image);
  const double volumeAndLabels =
    MiB(phantom.image.MemoryBytes() + phantom.labels.GetGrid().VoxelCount() * 2);
  const Camera camera =
    Azimuth(MakeStandardView(phantom.image.GetGrid(), StandardView::Anterior, 1024, 1024), 20.0);
  std::printf("  %-40s %9s %9s %9s %10s %8s\n",
              "1024^2",
              "ms/frame",
              "zbuf ms",
              "cast ms",
              "marked px",
              "buf MiB");
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
    for (const int kind : { 0, 1 })
      for (const double dilation : { 0.0, 3.0 })
      {
        ShowOnly(scene,
                 [&](std::size_t o)
                 { return (scene.Object(o).kind == ObjectKind::Label) == (kind == 0); });
        DisplayState d;
        d.mode = mode;
        d.sampling = Sampling::Step;
        d.sampleStepMm = step;
        d.labelMarginMm = dilation;
        d.tubeFactor = dilation > 0.0 ? 2.0 : 1.0;
        Options few = options;
        few.frames = std::min(options.frames, 3);
        const Timed t = TimeFrames(scene, camera, d, few);
        char name[64];
        std::snprintf(name,
                      sizeof name,
                      "%s %s %s",
                      mode == RenderMode::Deep ? "deep" : "superficial",
                      kind == 0 ? "labels" : "tubes",
                      dilation > 0.0 ? (kind == 0 ? "+3mm" : "x2") : "");
        std::printf("  %-40s %9.1f %9.1f %9.1f %10zu %8.1f\n",
                    name,
                    t.ms,
                    t.stats.gatherMs + t.stats.rasterMs,
                    t.stats.castMs,
                    t.stats.markedPixels,
                    MiB(t.stats.bufferBytes));
      }
  std::printf("  resident %.0f MiB, of which %.0f MiB beyond the volume and the label map "
              "(boundary voxels, brick bounds, tree, the frame's spheres and footprints, buffers, "
              "the program and its libraries)\n",
              MiB(ResidentBytes()),
              MiB(ResidentBytes()) - volumeAndLabels);
}

} // namespace bench
