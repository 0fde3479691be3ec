// segrc_bench_render: frame times of segmented ray casting against VTK's block ray casters on
// the same view, volume and sample step, in the same run. Sections: the 512x512x108 phantom
// from far away (main), zoomed until one object fills about 60% of the viewport at each margin
// (zoomed), real data from ../shared/data (real), exact against stepped MIP (sampling), growth
// with viewport and margin (growth), gated deep rays and the depth cue (gated), the VTK mapper in
// a window (window), the mapper's frame budget under VTK's interactive rates (interactive), and a
// 1024^3 study (scale, only on request). Needs a display: run it under xvfb-run -a.
//
//   xvfb-run -a build/bin/segrc_bench_render [--quick] [--frames N] [--shared DIR]
//                                            [--only SECTION]... [--scale] [--no-brick-skipping]
//                                            [--no-cap-culling]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "BenchSections.h"
#include "BoundaryVoxels.h"
#include "Parallel.h"
#include "Phantom.h"
#include "SampleEight.h"
#include "StandardViews.h"

using namespace segrc;
using namespace bench;

namespace
{
const char* kUsage =
  "usage: segrc_bench_render [--quick] [--frames N] [--shared DIR] [--only SECTION]...\n"
  "                          [--scale] [--trace] [--no-brick-skipping] [--no-cap-culling]\n"
  "                          [--interactive-step MM]\n"
  "sections: main zoomed real sampling growth gated window interactive scale\n";

bool ParseOptions(int argc, char** argv, Options& options)
{
  options.shared = SEGRC_SHARED_DATA_DIR;
  for (int a = 1; a < argc; ++a)
  {
    const std::string arg = argv[a];
    if (arg == "--quick")
      options.quick = true;
    else if (arg == "--frames" && a + 1 < argc)
      options.frames = std::max(1, std::atoi(argv[++a]));
    else if (arg == "--shared" && a + 1 < argc)
      options.shared = argv[++a];
    else if (arg == "--only" && a + 1 < argc)
      options.only.push_back(argv[++a]);
    else if (arg == "--scale")
      options.scale = true;
    else if (arg == "--trace")
      options.trace = true;
    else if (arg == "--interactive-step" && a + 1 < argc)
      options.interactiveStepMm = std::max(0.0, std::atof(argv[++a]));
    else if (arg == "--no-brick-skipping")
      options.brickSkipping = false;
    else if (arg == "--no-cap-culling")
      options.capCulling = false;
    else
    {
      std::fputs(kUsage, stderr);
      return false;
    }
  }
  return true;
}

void SetKinds(Scene& scene, bool labels, bool tubes)
{
  ShowOnly(scene,
           [&](std::size_t o)
           { return scene.Object(o).kind == ObjectKind::Label ? labels : tubes; });
}

DisplayState Stepped(RenderMode mode, double step)
{
  DisplayState d;
  d.mode = mode;
  d.sampling = Sampling::Step; // as VTK samples
  d.sampleStepMm = step;
  return d;
}

const char* Name(RenderMode mode)
{
  return mode == RenderMode::Deep ? "deep" : "superficial";
}

// The main cases at one camera: each mode, label objects or tubes, without and with dilation
// (labels +3 mm, tubes x2), stepped; `run(display, name, mode)` times one.
template<typename Run>
void ForEachMainCase(Scene& scene, double step, int size, Run&& run)
{
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
    for (const int kind : { 0, 1 })
      for (const int dilated : { 0, 1 })
      {
        DisplayState d = Stepped(mode, step);
        d.labelMarginMm = dilated ? 3.0 : 0.0;
        d.tubeFactor = dilated ? 2.0 : 1.0;
        SetKinds(scene, kind == 0, kind == 1);
        const std::string name = std::string(Name(mode)) + " " + (kind == 0 ? "labels" : "tubes") +
                                 (dilated ? (kind == 0 ? " +3mm" : " x2") : "") + " " +
                                 std::to_string(size) + "^2";
        run(d, name, Name(mode));
      }
  SetKinds(scene, true, true);
}

std::vector<int> Sizes(const Options& options)
{
  return options.quick ? std::vector<int>{ 512 } : std::vector<int>{ 512, 1024 };
}

// Today's cases: the whole block from far away.
void TimeMain(const Phantom& phantom,
              Scene& scene,
              double step,
              const Options& options,
              Ratios& ratios)
{
  VtkBlockMip vtk(phantom.image, step);
  PrintHeader("phantom, whole block from far away");
  for (const int size : Sizes(options))
  {
    const Camera camera = FarView(phantom.image.GetGrid(), size, { 0.15, -1.0, 0.25 });
    const double vtkMs = vtk.Render(camera, options.frames);
    ForEachMainCase(scene,
                    step,
                    size,
                    [&](const DisplayState& d, const std::string& name, const std::string& mode) {
                      PrintRow(name, mode, TimeFrames(scene, camera, d, options), vtkMs, ratios);
                    });
  }
}

// One object (or the tree) filling about 60% of the viewport, as a user zooms in to check it,
// at each margin (labels, mm) or factor (tubes); the others hidden. Returns the organ's frame
// times at 512^2 by mode and margin, for the dilation cost.
std::map<std::string, std::map<double, double>> TimeZoomed(const Phantom& phantom,
                                                           Scene& scene,
                                                           double step,
                                                           const Options& options,
                                                           Ratios& ratios)
{
  std::map<std::string, std::map<double, double>> organ;
  VtkBlockMip vtk(phantom.image, step);
  PrintHeader("phantom, zoomed: one object fills ~60%");
  struct Target
  {
    std::string name;
    int object; // -1: the tree
  };
  std::vector<Target> targets;
  for (const char* name : { "organ", "kidney", "tumour" })
  {
    for (std::size_t o = 0; o < scene.Objects().size(); ++o)
      if (scene.Object(o).name == name)
        targets.push_back({ name, static_cast<int>(o) });
  }
  targets.push_back({ "tree", -1 });
  for (const Target& target : targets)
  {
    ShowOnly(scene,
             [&](std::size_t o)
             {
               return target.object < 0 ? scene.Object(o).kind == ObjectKind::Tube
                                        : static_cast<int>(o) == target.object;
             });
    for (const int size : Sizes(options))
    {
      Camera start = MakeStandardView(phantom.image.GetGrid(), StandardView::Anterior, size, size);
      start = Azimuth(start, 20.0);
      double filled = 0.0;
      const Camera camera = FilledView(scene, start, 0.6, &filled);
      const double vtkMs = vtk.Render(camera, options.frames);
      const std::vector<double> dilations = target.object < 0
                                              ? std::vector<double>{ 1.0, 2.0, 4.0 }
                                              : std::vector<double>{ 0.0, 1.5, 3.0, 6.0 };
      for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
        for (const double dilation : dilations)
        {
          DisplayState d = Stepped(mode, step);
          // Tubes grow by a factor, labels by a margin in mm.
          const bool tree = target.object < 0;
          (tree ? d.tubeFactor : d.labelMarginMm) = dilation;
          char label[96];
          std::snprintf(label,
                        sizeof label,
                        tree ? "%s %s x%g %d^2 (fill %.0f%%)" : "%s %s +%gmm %d^2 (fill %.0f%%)",
                        Name(mode),
                        target.name.c_str(),
                        dilation,
                        size,
                        100.0 * filled);
          const Timed t = TimeFrames(scene, camera, d, options);
          PrintRow(label, Name(mode), t, vtkMs, ratios);
          if (target.name == "organ" && size == 512)
            organ[Name(mode)][dilation] = t.ms;
        }
    }
  }
  SetKinds(scene, true, true);
  return organ;
}

// Exact against stepped MIP (half the smallest spacing), the main cases side by side; the
// exact/step ratios go into `ratios` by mode.
void TimeSampling(const Phantom& phantom,
                  Scene& scene,
                  double step,
                  const Options& options,
                  Ratios& ratios)
{
  std::printf("\n%-46s %10s %10s %12s\n", "MIP sampling", "step ms", "exact ms", "exact/step");
  for (const int size : Sizes(options))
  {
    const Camera camera = FarView(phantom.image.GetGrid(), size, { 0.15, -1.0, 0.25 });
    ForEachMainCase(
      scene,
      step,
      size,
      [&](DisplayState d, const std::string& name, const std::string& mode)
      {
        const double stepped = TimeFrames(scene, camera, d, options).ms;
        d.sampling = Sampling::Exact;
        const double exact = TimeFrames(scene, camera, d, options).ms;
        ratios[mode].push_back(exact / stepped);
        std::printf("%-46s %10.2f %10.2f %12.2f\n", name.c_str(), stepped, exact, exact / stepped);
      });
  }
}

// Gated deep rays and the depth cue against plain deep MIP (exact, far view, labels and tubes):
// the gates' one-time build (first frame) and memory, then warm frames. Returns gated/span by
// margin.
std::vector<double> TimeGated(const Phantom& phantom, Scene& scene, const Options& options)
{
  std::printf("\n%-34s %10s %10s %12s %10s %12s %10s\n",
              "deep MIP (exact), far view",
              "span ms",
              "gated ms",
              "first gated",
              "gates MiB",
              "depth-cued",
              "gated/span");
  SetKinds(scene, true, true);
  std::vector<double> ratios;
  for (const int size : Sizes(options))
  {
    const Camera camera = FarView(phantom.image.GetGrid(), size, { 0.15, -1.0, 0.25 });
    for (const double margin : { 0.0, 3.0 })
    {
      DisplayState d;
      d.labelMarginMm = margin;
      const double span = TimeFrames(scene, camera, d, options).ms;
      DisplayState cue = d;
      cue.depthCue = true;
      const double cued = TimeFrames(scene, camera, cue, options).ms;
      d.deepRays = DeepRays::Gated;
      FrameRenderer first;
      const auto start = std::chrono::steady_clock::now();
      const std::size_t gateBytes = first.Render(scene, camera, d).stats.gateBytes;
      const double firstMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      const double gated = TimeFrames(scene, camera, d, options).ms;
      ratios.push_back(gated / span);
      char name[64];
      std::snprintf(name, sizeof name, "%d^2, margin %.0f mm", size, margin);
      std::printf("%-34s %10.2f %10.2f %12.2f %10.1f %12.2f %10.2f\n",
                  name,
                  span,
                  gated,
                  firstMs,
                  static_cast<double>(gateBytes) / 1048576.0,
                  cued,
                  gated / span);
    }
  }
  return ratios;
}

// Frame time against viewport size, and against the margin (far view, default sampling).
void TimeGrowth(const Phantom& phantom, Scene& scene, const Options& options)
{
  std::printf("\nframe time against viewport size (deep MIP, labels and tubes, far view):\n");
  SetKinds(scene, true, true);
  for (const int size : { 256, 512, 1024 })
  {
    DisplayState d;
    const Timed r =
      TimeFrames(scene, FarView(phantom.image.GetGrid(), size, { 0.15, -1.0, 0.25 }), d, options);
    std::printf("  %4d^2: %8.2f ms (gather %.2f, z-buffer %.2f, cast %.2f), %zu marked pixels\n",
                size,
                r.ms,
                r.stats.gatherMs,
                r.stats.rasterMs,
                r.stats.castMs,
                r.stats.markedPixels);
  }
  for (const double dilation : { 0.0, 1.5, 3.0, 6.0 })
  {
    DisplayState d;
    d.mode = RenderMode::Superficial;
    d.labelMarginMm = dilation;
    const Timed r =
      TimeFrames(scene, FarView(phantom.image.GetGrid(), 512, { 0.15, -1.0, 0.25 }), d, options);
    std::printf("  superficial 512^2, margin %.1f mm: %8.2f ms (z-buffer %.2f), %zu spheres, %zu "
                "marked pixels\n",
                dilation,
                r.ms,
                r.stats.rasterMs,
                r.stats.spheres,
                r.stats.markedPixels);
  }
}
} // namespace

int main(int argc, char** argv)
{
  Options options;
  if (!ParseOptions(argc, argv, options))
  {
    return 2;
  }
  std::printf("threads %u%s%s\n",
              GetThreadCount(),
              options.brickSkipping ? "" : ", no brick skipping",
              options.capCulling ? "" : ", no cap culling");
  {
    // Which sampling path the frames take, and what a sample cost each way (SampleEight.h).
    const raycast::SamplePathTimes times = raycast::MeasureSamplePaths();
    char eight[64] = "no AVX2";
    if (times.eight > 0.0)
    {
      std::snprintf(eight, sizeof eight, "%.2f eight at a time", times.eight);
    }
    std::printf("sampling %s (probe, ns a sample: %.2f four at a time, %s)\n",
                raycast::EightWide() ? "eight at a time (AVX2)" : "four at a time (SSE2)",
                times.four,
                eight);
  }
  const glm::ivec3 dims = options.quick ? glm::ivec3(256, 256, 100) : glm::ivec3(512, 512, 108);
  const Phantom phantom = MakePhantom(dims);
  Scene scene(phantom.image);
  scene.SetLabels(phantom.labels, ExtractBoundaryVoxels(phantom.labels));
  scene.SetTubes(phantom.tubes);
  const double step = DefaultSampleStep(phantom.image);
  std::printf("phantom %dx%dx%d, int16, %.1f MiB; %zu boundary voxels, %zu tube points; sample "
              "step %.3f mm; median of %d frames\n",
              dims.x,
              dims.y,
              dims.z,
              static_cast<double>(phantom.image.MemoryBytes()) / 1048576.0,
              scene.Boundary().indices.size(),
              phantom.tubes.PointCount(),
              step,
              options.frames);

  Ratios ratios;
  std::map<std::string, std::map<double, double>> organ;
  Ratios sampling;
  Ratios window;
  if (options.Runs("main"))
    TimeMain(phantom, scene, step, options, ratios);
  if (options.Runs("zoomed"))
    organ = TimeZoomed(phantom, scene, step, options, ratios);
  if (options.Runs("real"))
    TimeRealData(options, ratios);
  if (options.Runs("sampling"))
    TimeSampling(phantom, scene, step, options, sampling);
  if (options.Runs("growth"))
    TimeGrowth(phantom, scene, options);
  std::vector<double> gated;
  if (options.Runs("gated"))
    gated = TimeGated(phantom, scene, options);
  if (options.Runs("window"))
    window = TimeWindow(options);
  InteractiveSummary interactive;
  if (options.Runs("interactive"))
    interactive = TimeInteractive(options);
  if (options.Runs("scale"))
    TimeScale(options);

  std::printf("\n");
  if (!sampling.empty())
    std::printf("exact_vs_step superficial=%.2f deep=%.2f\n",
                GeometricMean(sampling["superficial"]),
                GeometricMean(sampling["deep"]));
  if (!gated.empty())
    std::printf("gated_vs_span deep=%.2f\n", GeometricMean(gated));
  if (!window.empty())
    std::printf("window_ratio_vs_vtk superficial=%.1f deep=%.1f\n",
                Smallest(window["superficial"]),
                Smallest(window["deep"]));
  if (!ratios.empty())
  {
    std::printf("ratio_vs_vtk superficial=%.1f deep=%.1f\n",
                GeometricMean(ratios["superficial"]),
                GeometricMean(ratios["deep"]));
    std::printf("ratio_vs_vtk_min superficial=%.1f deep=%.1f\n",
                Smallest(ratios["superficial"]),
                Smallest(ratios["deep"]));
  }
  if (!organ.empty())
  {
    auto cost = [&](const char* mode) { return organ[mode][6.0] / organ[mode][0.0]; };
    std::printf(
      "dilation_cost +6mm/+0mm superficial=%.2f deep=%.2f\n", cost("superficial"), cost("deep"));
  }
  if (interactive.ran)
  {
    std::printf("interactive_ms budget=%.1f median=%.1f worst=%.1f\n",
                interactive.budgetMs,
                interactive.worstMedianMs,
                interactive.worstFrameMs);
    std::printf(
      "interactive_isd worst=%.2f vtk=%.2f\n", interactive.worstMedianK, interactive.vtkMedianK);
    std::printf("interactive_still_identical %s\n", interactive.stillIdentical ? "yes" : "no");
    std::printf("margin_drag_vs_fresh deep=%.2f superficial=%.2f\n",
                interactive.dragDeep,
                interactive.dragSuperficial);
  }
  return 0;
}
