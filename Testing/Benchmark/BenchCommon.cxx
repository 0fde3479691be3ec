#include "BenchCommon.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>
#include <vtkCamera.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkShortArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedShortArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include "Parallel.h"
#include "StandardViews.h"
#include "vtkSegmentedRayCastConversions.h"

using namespace segrc;
using Clock = std::chrono::steady_clock;

namespace bench
{

namespace
{
double Ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double Median(std::vector<double> times)
{
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}
} // namespace

bool Options::Runs(const std::string& section) const
{
  if (only.empty())
  {
    return section != "scale" || scale;
  }
  return std::find(only.begin(), only.end(), section) != only.end();
}

Timed TimeFrames(const Scene& scene,
                 const Camera& camera,
                 const DisplayState& display,
                 const Options& options)
{
  Timed r;
  FrameRenderer renderer;
  renderer.SetBrickSkipping(options.brickSkipping);
  renderer.SetCapCulling(options.capCulling);
  renderer.Render(scene, camera, display); // warm-up
  // The median frame, and its own stats (so that its phases add up to no more than its time).
  std::vector<std::pair<double, FrameStats>> frames;
  for (int f = 0; f < options.frames; ++f)
  {
    const auto start = Clock::now();
    const Frame& frame = renderer.Render(scene, camera, display);
    frames.emplace_back(Ms(start, Clock::now()), frame.stats);
  }
  std::sort(
    frames.begin(), frames.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  r.ms = frames[frames.size() / 2].first;
  r.stats = frames[frames.size() / 2].second;
  return r;
}

Camera FarView(const Grid& g, int size, const glm::dvec3& from)
{
  const glm::dvec3 centre = g.WorldFromIndex(0.5 * (glm::dvec3(g.dims) - 1.0));
  const double extent = glm::length(glm::dvec3(g.dims) * g.spacing);
  Camera c;
  c.focalPoint = centre;
  c.position = centre + 1.6 * extent * glm::normalize(from);
  c.viewUp = std::abs(glm::normalize(from).z) > 0.9 ? glm::dvec3(0, -1, 0) : glm::dvec3(0, 0, 1);
  c.viewAngle = 30.0;
  c.clipNear = 1.6 * extent - extent;
  c.clipFar = 1.6 * extent + extent;
  c.width = c.height = size;
  return c;
}

Camera FilledView(const Scene& scene, const Camera& start, double fill, double* achieved)
{
  DisplayState display;
  display.mode = RenderMode::Superficial;
  const Bounds box = scene.DrawnBounds(display);
  Camera camera = FrameBounds(start, box);
  // Coverage is measured on a small viewport of the same shape; in perspective the covered area
  // goes with 1/distance^2 about the focal point.
  Camera probe = camera;
  const double aspect = static_cast<double>(camera.width) / camera.height;
  probe.width = 160;
  probe.height = std::max(1, static_cast<int>(std::lround(160 / aspect)));
  const double reach = 0.5 * glm::length(box.hi - box.lo) + 8.0;
  double covered = 0.0;
  for (int round = 0; round < 6; ++round)
  {
    const Frame frame = Render(scene, { probe, display });
    covered = static_cast<double>(frame.stats.markedPixels) /
              (static_cast<double>(probe.width) * probe.height);
    if (covered <= 0.0 || std::abs(covered - fill) < 0.03)
    {
      break;
    }
    const glm::dvec3 back = probe.position - probe.focalPoint;
    const double distance = glm::length(back) * std::sqrt(covered / fill);
    probe.position = probe.focalPoint + distance * glm::normalize(back);
    probe.clipNear = std::max(0.01 * distance, distance - reach);
    probe.clipFar = distance + reach;
  }
  if (achieved)
  {
    *achieved = covered;
  }
  probe.width = camera.width;
  probe.height = camera.height;
  return probe;
}

void SetUpBlockMip(vtkFixedPointVolumeRayCastMapper* mapper, double step)
{
  mapper->SetBlendModeToMaximumIntensity();
  mapper->AutoAdjustSampleDistancesOff();
  mapper->LockSampleDistanceToInputSpacingOff();
  mapper->SetSampleDistance(static_cast<float>(step));
  mapper->SetInteractiveSampleDistance(static_cast<float>(step));
  mapper->SetImageSampleDistance(1.0f);
  mapper->SetNumberOfThreads(static_cast<int>(GetThreadCount()));
}

void PlaceForFixedPoint(const Grid& g, vtkImageData* data, vtkVolume* volume)
{
  // The fixed-point mapper ignores an image's own direction: the image goes in without it and
  // the volume's matrix carries it, world = origin + direction (p - origin), p being where VTK
  // puts a voxel.
  const double identity[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  data->SetDirectionMatrix(identity);
  vtkNew<vtkMatrix4x4> matrix;
  for (int r = 0; r < 3; ++r)
  {
    double shift = g.origin[r];
    for (int c = 0; c < 3; ++c)
    {
      matrix->SetElement(r, c, g.direction[c][r]); // glm is column-major
      shift -= g.direction[c][r] * g.origin[c];
    }
    matrix->SetElement(r, 3, shift);
  }
  volume->SetUserMatrix(matrix);
}

void SetUpRampOpacity(const Volume& image, vtkVolumeProperty* property)
{
  const Volume::Range range = image.ComputeRange();
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range.min, 0.0);
  opacity->AddPoint(range.max, 1.0);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
}

VtkBlockMip::VtkBlockMip(const Volume& image, double step)
  : data_(ImageDataOverVolume(image))
  , mapper_(vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New())
  , property_(vtkSmartPointer<vtkVolumeProperty>::New())
  , volume_(vtkSmartPointer<vtkVolume>::New())
  , renderer_(vtkSmartPointer<vtkRenderer>::New())
  , window_(vtkSmartPointer<vtkRenderWindow>::New())
{
  PlaceForFixedPoint(image.GetGrid(), data_, volume_);
  mapper_->SetInputData(data_);
  SetUpBlockMip(mapper_, step);
  SetUpRampOpacity(image, property_);
  volume_->SetMapper(mapper_);
  volume_->SetProperty(property_);
  renderer_->AddVolume(volume_);
  window_->AddRenderer(renderer_);
  window_->SetOffScreenRendering(1);
  window_->SetMultiSamples(0);
}

VtkBlockMip::~VtkBlockMip() = default;

double VtkBlockMip::Render(const Camera& c, int frames)
{
  window_->SetSize(c.width, c.height);
  vtkCamera* cam = renderer_->GetActiveCamera();
  cam->SetPosition(c.position.x, c.position.y, c.position.z);
  cam->SetFocalPoint(c.focalPoint.x, c.focalPoint.y, c.focalPoint.z);
  cam->SetViewUp(c.viewUp.x, c.viewUp.y, c.viewUp.z);
  cam->SetViewAngle(c.viewAngle);
  cam->SetClippingRange(c.clipNear, c.clipFar);
  window_->Render(); // the first frame builds VTK's min-max structures
  std::vector<double> times;
  for (int f = 0; f < frames; ++f)
  {
    cam->Azimuth(0.0); // a new frame, same view
    renderer_->Modified();
    const auto start = Clock::now();
    window_->Render();
    times.push_back(Ms(start, Clock::now()));
  }
  return Median(times);
}

void PrintHeader(const char* title)
{
  std::printf("\n%-46s %9s %8s %8s %9s %8s %10s %10s %8s\n",
              title,
              "ms/frame",
              "zbuf ms",
              "zbuf Mpx",
              "vtk ms",
              "ratio",
              "marked px",
              "Msamples",
              "buf MiB");
}

void PrintRow(const std::string& name,
              const std::string& mode,
              const Timed& t,
              double vtkMs,
              Ratios& ratios)
{
  const double ratio = vtkMs / t.ms;
  ratios[mode].push_back(ratio);
  std::printf("%-46s %9.2f %8.2f %8.2f %9.1f %8.1f %10zu %10.2f %8.1f\n",
              name.c_str(),
              t.ms,
              t.stats.gatherMs + t.stats.rasterMs,
              static_cast<double>(t.stats.footprintPixels) / 1e6,
              vtkMs,
              ratio,
              t.stats.markedPixels,
              static_cast<double>(t.stats.samples) / 1e6,
              static_cast<double>(t.stats.bufferBytes) / 1048576.0);
  std::fflush(stdout);
}

double GeometricMean(const std::vector<double>& v)
{
  double log = 0;
  for (double x : v)
  {
    log += std::log(x);
  }
  return v.empty() ? 0.0 : std::exp(log / static_cast<double>(v.size()));
}

double Smallest(const std::vector<double>& v)
{
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}

} // namespace bench
