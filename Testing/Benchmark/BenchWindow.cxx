// The in-window section of segrc_bench_render: vtkSegmentedRayCastMapper in a vtkRenderWindow
// at 800^2 (on the X display: Xvfb under xvfb-run), the view reset onto the objects and zoomed
// 1.8x as a user would, each mode at margins 0 and 3 mm; then in the same window and camera
// vtkFixedPointVolumeRayCastMapper and vtkGPUVolumeRayCastMapper in block MIP at the same step.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include "BenchSections.h"
#include "BoundaryVoxels.h"
#include "Parallel.h"
#include "Phantom.h"
#include "StandardViews.h"
#include "vtkSegmentedRayCastConversions.h"
#include "vtkSegmentedRayCastMapper.h"

using namespace segrc;
using Clock = std::chrono::steady_clock;

namespace bench
{

namespace
{
constexpr int kSize = 800;

// The median time of window->Render() over `frames` frames after one warm-up and, when `mapper`
// is given, the medians of its core frame's phases and of the rest of each frame.
struct WindowTimes
{
  double ms = 0.0;
  double coreMs = 0.0;
  double zbufMs = 0.0;
  double castMs = 0.0;
  double restMs = 0.0;
};

double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

WindowTimes TimeWindowFrames(vtkRenderWindow* window,
                             vtkRenderer* renderer,
                             int frames,
                             vtkSegmentedRayCastMapper* mapper = nullptr)
{
  window->Render();
  std::vector<double> total, core, zbuf, cast, rest;
  for (int f = 0; f < frames; ++f)
  {
    renderer->GetActiveCamera()->Azimuth(0.0);
    renderer->Modified();
    const auto start = Clock::now();
    window->Render();
    total.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    if (mapper)
    {
      const FrameStats& s = mapper->GetLastFrame().stats;
      core.push_back(s.gatherMs + s.rasterMs + s.castMs);
      zbuf.push_back(s.gatherMs + s.rasterMs);
      cast.push_back(s.castMs);
      rest.push_back(total.back() - core.back());
    }
  }
  WindowTimes t;
  t.ms = Median(total);
  if (mapper)
  {
    t.coreMs = Median(core);
    t.zbufMs = Median(zbuf);
    t.castMs = Median(cast);
    t.restMs = Median(rest);
  }
  return t;
}
} // namespace

Ratios TimeWindow(const Options& options)
{
  Ratios worst;
  const Phantom phantom = MakePhantom({ 256, 256, 100 });
  Scene scene(phantom.image);
  scene.SetLabels(phantom.labels, ExtractBoundaryVoxels(phantom.labels));
  scene.SetTubes(phantom.tubes);
  const double step = DefaultSampleStep(phantom.image);
  const Volume::Range range = phantom.image.ComputeRange();

  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  window->SetSize(kSize, kSize);
  window->SetMultiSamples(0);
  vtkNew<vtkSegmentedRayCastMapper> mapper;
  mapper->SetScene(&scene);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  vtkNew<vtkVolumeProperty> property;
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range.min, 0.0);
  opacity->AddPoint(range.max, 1.0);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
  volume->SetProperty(property);
  renderer->AddVolume(volume);
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Zoom(1.8);
  renderer->ResetCameraClippingRange();

  std::printf("\nin a window, %dx%d (phantom 256x256x100, step %.2f mm, reset camera zoomed "
              "1.8x):\n",
              kSize,
              kSize,
              step);
  std::printf("%-34s %9s %9s %9s %9s %9s %10s\n",
              "case",
              "ms/frame",
              "core ms",
              "zbuf ms",
              "cast ms",
              "mapper ms",
              "ns/pixel");
  std::printf("(mapper ms: the frame less the core's phases and VTK's own frame: depth capture, "
              "colour conversion, blending)\n");
  struct Row
  {
    std::string name;
    std::string mode;
    double ms;
  };
  std::vector<Row> rows;
  // VTK's own cost of a frame in this window (clear, swap), with no volume in it.
  renderer->RemoveVolume(volume);
  const double empty = TimeWindowFrames(window, renderer, options.frames).ms;
  renderer->AddVolume(volume);
  std::printf(
    "%-34s %9.2f   (no volume: VTK's own frame, clear and swap)\n", "window, nothing drawn", empty);
  // The fixed cost of a volume that draws nothing: the mapper's per-pixel clears and scans, and
  // VTK's own work for a volume prop.
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
    scene.Object(o).visible = false;
  mapper->Modified();
  const WindowTimes hidden = TimeWindowFrames(window, renderer, options.frames, mapper);
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
    scene.Object(o).visible = true;
  mapper->Modified();
  std::printf("%-34s %9.2f   (every object hidden: %.1f ns/pixel beyond VTK's own frame)\n",
              "mapper, nothing to draw",
              hidden.ms,
              1e6 * (hidden.ms - empty) / (kSize * kSize));
  // An opaque surface in a corner of the view makes the mapper capture the depth buffer.
  vtkNew<vtkSphereSource> ball;
  const Bounds box = GridBounds(phantom.image.GetGrid());
  ball->SetCenter(box.lo.x, box.lo.y, box.hi.z);
  ball->SetRadius(8.0);
  ball->SetThetaResolution(32);
  ball->SetPhiResolution(32);
  vtkNew<vtkPolyDataMapper> ballMapper;
  ballMapper->SetInputConnection(ball->GetOutputPort());
  vtkNew<vtkActor> surface;
  surface->SetMapper(ballMapper);
  for (const int withSurface : { 0, 1 })
    for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
      for (const double margin : { 0.0, 3.0 })
      {
        if (withSurface && margin > 0.0)
          continue;
        if (withSurface)
          renderer->AddActor(surface);
        else
          renderer->RemoveActor(surface);
        DisplayState d;
        d.mode = mode;
        d.sampling = Sampling::Step;
        d.sampleStepMm = step;
        d.labelMarginMm = margin;
        d.window = range.max - range.min;
        d.level = 0.5 * (range.max + range.min);
        mapper->SetDisplayState(d);
        const WindowTimes t = TimeWindowFrames(window, renderer, options.frames, mapper);
        const double ms = t.ms;
        const std::string modeName = mode == RenderMode::Deep ? "deep" : "superficial";
        char name[64];
        std::snprintf(name,
                      sizeof name,
                      "mapper %s +%gmm%s",
                      modeName.c_str(),
                      margin,
                      withSurface ? ", a surface" : "");
        std::printf("%-34s %9.2f %9.2f %9.2f %9.2f %9.2f %10.1f\n",
                    name,
                    ms,
                    t.coreMs,
                    t.zbufMs,
                    t.castMs,
                    t.restMs - empty,
                    1e6 * (t.restMs - empty) / (kSize * kSize));
        rows.push_back({ name, modeName, ms });
      }
  renderer->RemoveActor(surface);

  // VTK's block MIP in the same window and camera.
  const vtkSmartPointer<vtkImageData> data = ImageDataOverVolume(phantom.image);
  vtkNew<vtkFixedPointVolumeRayCastMapper> fixed;
  fixed->SetInputData(data);
  SetUpBlockMip(fixed, step);
  volume->SetMapper(fixed);
  const double fixedMs = TimeWindowFrames(window, renderer, options.frames).ms;
  vtkNew<vtkGPUVolumeRayCastMapper> gpu;
  gpu->SetInputData(data);
  gpu->SetBlendModeToMaximumIntensity();
  gpu->AutoAdjustSampleDistancesOff();
  gpu->LockSampleDistanceToInputSpacingOff();
  gpu->SetSampleDistance(static_cast<float>(step));
  gpu->SetImageSampleDistance(1.0f);
  volume->SetMapper(gpu);
  const double gpuMs = TimeWindowFrames(window, renderer, options.frames).ms;
  volume->SetMapper(mapper);
  const double best = std::min(fixedMs, gpuMs);
  std::printf("%-34s %9.2f\n%-34s %9.2f\n",
              "vtkFixedPointVolumeRayCastMapper",
              fixedMs,
              "vtkGPUVolumeRayCastMapper",
              gpuMs);
  for (const Row& r : rows)
  {
    std::printf("  %-32s ratio to the faster VTK mapper %.1f\n", r.name.c_str(), best / r.ms);
    worst[r.mode].push_back(best / r.ms);
  }
  return worst;
}

} // namespace bench
