// The in-window section of segrc_bench_render: vtkSegmentedRayCastMapper in a vtkRenderWindow
// at 800^2 (on the X display: Xvfb under xvfb-run), the view reset onto the objects and zoomed
// 1.8x as a user would, each mode at margins 0 and 3 mm; then in the same window and camera
// vtkFixedPointVolumeRayCastMapper and vtkGPUVolumeRayCastMapper in block MIP at the same step.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include <vtkCamera.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include "BenchSections.h"
#include "BoundaryVoxels.h"
#include "Parallel.h"
#include "Phantom.h"
#include "vtkSegmentedRayCastMapper.h"

using namespace segrc;
using Clock = std::chrono::steady_clock;

namespace bench
{

namespace
{
constexpr int kSize = 800;

// The median time of window->Render() over `frames` frames after one warm-up.
double TimeWindowFrames(vtkRenderWindow* window, vtkRenderer* renderer, int frames)
{
  window->Render();
  std::vector<double> times;
  for (int f = 0; f < frames; ++f)
  {
    renderer->GetActiveCamera()->Azimuth(0.0);
    renderer->Modified();
    const auto start = Clock::now();
    window->Render();
    times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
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
              "window ms",
              "ns/pixel");
  struct Row
  {
    std::string name;
    std::string mode;
    double ms;
  };
  std::vector<Row> rows;
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
    for (const double margin : { 0.0, 3.0 })
    {
      DisplayState d;
      d.mode = mode;
      d.sampling = Sampling::Step;
      d.sampleStepMm = step;
      d.labelMarginMm = margin;
      d.window = range.max - range.min;
      d.level = 0.5 * (range.max + range.min);
      mapper->SetDisplayState(d);
      const double ms = TimeWindowFrames(window, renderer, options.frames);
      const FrameStats& s = mapper->GetLastFrame().stats;
      const double core = s.gatherMs + s.rasterMs + s.castMs;
      const std::string modeName = mode == RenderMode::Deep ? "deep" : "superficial";
      char name[64];
      std::snprintf(name, sizeof name, "mapper %s +%gmm", modeName.c_str(), margin);
      std::printf("%-34s %9.2f %9.2f %9.2f %9.2f %9.2f %10.1f\n",
                  name,
                  ms,
                  core,
                  s.gatherMs + s.rasterMs,
                  s.castMs,
                  ms - core,
                  1e6 * (ms - core) / (kSize * kSize));
      rows.push_back({ name, modeName, ms });
    }

  // VTK's block MIP in the same window and camera.
  vtkNew<vtkImageData> data;
  const Grid& g = phantom.image.GetGrid();
  data->SetDimensions(g.dims.x, g.dims.y, g.dims.z);
  data->SetSpacing(g.spacing.x, g.spacing.y, g.spacing.z);
  data->SetOrigin(g.origin.x, g.origin.y, g.origin.z);
  data->GetPointData()->SetScalars(WrapVoxels(phantom.image));
  vtkNew<vtkFixedPointVolumeRayCastMapper> fixed;
  fixed->SetInputData(data);
  fixed->SetBlendModeToMaximumIntensity();
  fixed->AutoAdjustSampleDistancesOff();
  fixed->LockSampleDistanceToInputSpacingOff();
  fixed->SetSampleDistance(static_cast<float>(step));
  fixed->SetInteractiveSampleDistance(static_cast<float>(step));
  fixed->SetImageSampleDistance(1.0f);
  fixed->SetNumberOfThreads(static_cast<int>(GetThreadCount()));
  volume->SetMapper(fixed);
  const double fixedMs = TimeWindowFrames(window, renderer, options.frames);
  vtkNew<vtkGPUVolumeRayCastMapper> gpu;
  gpu->SetInputData(data);
  gpu->SetBlendModeToMaximumIntensity();
  gpu->AutoAdjustSampleDistancesOff();
  gpu->LockSampleDistanceToInputSpacingOff();
  gpu->SetSampleDistance(static_cast<float>(step));
  gpu->SetImageSampleDistance(1.0f);
  volume->SetMapper(gpu);
  const double gpuMs = TimeWindowFrames(window, renderer, options.frames);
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
