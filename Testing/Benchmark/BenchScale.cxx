// The scale section of segrc_bench_render (--scale or --only scale): a 1024^3 int16 phantom
// (2 GiB) with its label map (2 GiB) and the phantom's tree resampled to over a million tube
// points, made in memory: set-up time, memory beyond the volume and labels, frame times at 1024^2.
#include <chrono>
#include <cstdio>

#include "BenchSections.h"
#include "BoundaryVoxels.h"
#include "Phantom.h"
#include "StandardViews.h"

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

// The tree with every tube resampled `times` times as densely (points linearly interpolated
// between neighbours, radii too): the same vessels with more centreline points.
VesselTree Densify(const VesselTree& tree, int times)
{
  std::vector<Tube> dense;
  for (const Tube& tube : tree.Tubes())
  {
    Tube t = tube;
    t.points.clear();
    if (t.parentPoint >= 0)
      t.parentPoint *= times; // the parent's point i is now its point i * times
    for (std::size_t i = 0; i + 1 < tube.points.size(); ++i)
      for (int k = 0; k < times; ++k)
      {
        const double f = static_cast<double>(k) / times;
        TubePoint p;
        p.positionInWorld =
          (1.0 - f) * tube.points[i].positionInWorld + f * tube.points[i + 1].positionInWorld;
        p.radiusInMm = (1.0 - f) * tube.points[i].radiusInMm + f * tube.points[i + 1].radiusInMm;
        t.points.push_back(p);
      }
    if (!tube.points.empty())
      t.points.push_back(tube.points.back());
    dense.push_back(std::move(t));
  }
  return VesselTree::Build(std::move(dense), "densified phantom tree");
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
  scene.SetLabels(phantom.labels, std::move(boundary));
  int times = 1;
  while (phantom.tubes.PointCount() * static_cast<std::size_t>(times) < 1000000)
    ++times;
  scene.SetTubes(Densify(phantom.tubes, times));
  std::printf("  set-up: boundary voxels %.2f s (%zu, %.1f MiB), scene (range, brick bounds) "
              "%.2f s (%.1f MiB); tree %zu points (%.1f MiB)\n",
              boundarySeconds,
              boundaryCount,
              MiB(boundaryBytes),
              sceneSeconds,
              MiB(scene.Bricks().MemoryBytes()),
              scene.Tubes().PointCount(),
              MiB(scene.Tubes().PointCount() * sizeof(TubePoint)));

  const double step = DefaultSampleStep(phantom.image);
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
}

} // namespace bench
