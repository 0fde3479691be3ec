// segrc_bench_render: frame times of segmented ray casting on the 512x512x108 phantom (and the
// UNC vessel networks of ../shared/data when present), against VTK's block ray caster
// (vtkFixedPointVolumeRayCastMapper, MIP) on the same view, volume and sample step, in the
// same run. Needs a display: run it under xvfb-run -a.
//
//   xvfb-run -a build/bin/segrc_bench_render [--quick] [--frames N] [--shared DIR]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <vtkCamera.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkShortArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include "BoundaryVoxels.h"
#include "Parallel.h"
#include "Phantom.h"
#include "Renderer.h"
#include "Study.h"

using namespace segrc;
using Clock = std::chrono::steady_clock;

namespace
{
struct Options
{
  int frames = 5;
  bool quick = false;
  bool brickSkipping = true;
  std::string shared = SEGRC_SHARED_DATA_DIR;
};

// --no-brick-skipping, for the whole run.
bool gBrickSkipping = true;

double Ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// The anterior view of the phantom (from -y, LPS), perspective, framing the whole block.
Camera StandardView(const Grid& g, int size, const glm::dvec3& from)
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

// VTK's block MIP of the same int16 volume (shared, not copied) on the same camera.
class VtkBlockMip
{
public:
  VtkBlockMip(const Volume& image, double step)
  {
    const Grid& g = image.GetGrid();
    data_->SetDimensions(g.dims.x, g.dims.y, g.dims.z);
    data_->SetSpacing(g.spacing.x, g.spacing.y, g.spacing.z);
    data_->SetOrigin(g.origin.x, g.origin.y, g.origin.z);
    vtkNew<vtkShortArray> scalars;
    scalars->SetArray(const_cast<std::int16_t*>(image.Data<std::int16_t>()),
                      static_cast<vtkIdType>(g.VoxelCount()),
                      1);
    data_->GetPointData()->SetScalars(scalars);
    mapper_->SetInputData(data_);
    mapper_->SetBlendModeToMaximumIntensity();
    mapper_->AutoAdjustSampleDistancesOff();
    mapper_->LockSampleDistanceToInputSpacingOff();
    mapper_->SetSampleDistance(static_cast<float>(step));
    mapper_->SetInteractiveSampleDistance(static_cast<float>(step));
    mapper_->SetImageSampleDistance(1.0f);
    mapper_->SetNumberOfThreads(static_cast<int>(GetThreadCount()));
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0, 0.0);
    opacity->AddPoint(800, 1.0);
    property_->SetScalarOpacity(opacity);
    property_->SetInterpolationTypeToLinear();
    volume_->SetMapper(mapper_);
    volume_->SetProperty(property_);
    renderer_->AddVolume(volume_);
    window_->AddRenderer(renderer_);
    window_->SetOffScreenRendering(1);
    window_->SetMultiSamples(0);
  }

  double Render(const Camera& c, int frames)
  {
    window_->SetSize(c.width, c.height);
    vtkCamera* cam = renderer_->GetActiveCamera();
    cam->SetPosition(c.position.x, c.position.y, c.position.z);
    cam->SetFocalPoint(c.focalPoint.x, c.focalPoint.y, c.focalPoint.z);
    cam->SetViewUp(c.viewUp.x, c.viewUp.y, c.viewUp.z);
    cam->SetViewAngle(c.viewAngle);
    cam->SetClippingRange(c.clipNear, c.clipFar);
    window_->Render(); // first frame builds VTK's min-max structures
    std::vector<double> times;
    for (int f = 0; f < frames; ++f)
    {
      cam->Azimuth(0.0); // a new frame, same view
      renderer_->Modified();
      const auto start = Clock::now();
      window_->Render();
      times.push_back(Ms(start, Clock::now()));
    }
    std::sort(times.begin(), times.end());
    return times[times.size() / 2];
  }

private:
  vtkNew<vtkImageData> data_;
  vtkNew<vtkFixedPointVolumeRayCastMapper> mapper_;
  vtkNew<vtkVolumeProperty> property_;
  vtkNew<vtkVolume> volume_;
  vtkNew<vtkRenderer> renderer_;
  vtkNew<vtkRenderWindow> window_;
};

struct Case
{
  std::string name;
  RenderSettings settings;
  std::vector<int> visibleKinds; // 0 labels, 1 tubes
};

struct Result
{
  double ms = 0;
  Frame frame;
};

// Frame times as an interactive view sees them: one FrameRenderer, buffers reused.
Result Time(const Scene& scene, const RenderSettings& s, int frames)
{
  Result r;
  FrameRenderer renderer;
  renderer.SetBrickSkipping(gBrickSkipping);
  renderer.Render(scene, s.camera, s.display); // warm-up
  std::vector<double> times;
  for (int f = 0; f < frames; ++f)
  {
    const auto start = Clock::now();
    const Frame& frame = renderer.Render(scene, s.camera, s.display);
    times.push_back(Ms(start, Clock::now()));
    r.frame.stats = frame.stats;
  }
  std::sort(times.begin(), times.end());
  r.ms = times[times.size() / 2];
  return r;
}

void SetKinds(Scene& scene, bool labels, bool tubes)
{
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    scene.Object(o).visible = scene.Object(o).kind == ObjectKind::Label ? labels : tubes;
  }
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
} // namespace

namespace
{
// The command line: --quick (a smaller phantom, one size), --frames N, --shared DIR.
bool ParseOptions(int argc, char** argv, Options& options)
{
  for (int a = 1; a < argc; ++a)
  {
    const std::string arg = argv[a];
    if (arg == "--quick")
      options.quick = true;
    else if (arg == "--frames" && a + 1 < argc)
      options.frames = std::max(1, std::atoi(argv[++a]));
    else if (arg == "--no-brick-skipping")
      options.brickSkipping = false;
    else if (arg == "--shared" && a + 1 < argc)
      options.shared = argv[++a];
    else
    {
      std::fprintf(stderr, "usage: segrc_bench_render [--quick] [--frames N] [--shared DIR]\n");
      return false;
    }
  }
  return true;
}

// The main cases at one camera: each mode, label objects or tubes, without and with dilation
// (labels +3 mm, tubes x2), stepped; `run(settings, name, mode)` times one.
template<typename Run>
void ForEachMainCase(Scene& scene, const Camera& camera, double step, int size, Run&& run)
{
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
    for (const int kind : { 0, 1 })
      for (const int dilated : { 0, 1 })
      {
        RenderSettings s;
        s.camera = camera;
        s.display.mode = mode;
        s.display.sampling = Sampling::Step;
        s.display.sampleStepMm = step;
        s.display.labelMarginMm = dilated ? 3.0 : 0.0;
        s.display.tubeFactor = dilated ? 2.0 : 1.0;
        SetKinds(scene, kind == 0, kind == 1);
        const std::string modeName = mode == RenderMode::Deep ? "deep" : "superficial";
        const std::string name = modeName + " " + (kind == 0 ? "labels" : "tubes") +
                                 (dilated ? (kind == 0 ? " +3mm" : " x2") : "") + " " +
                                 std::to_string(size) + "^2";
        run(s, name, modeName);
      }
}

// Every mode, object kind and dilation at each size, against VTK's block MIP of the same view;
// the ratios go into `ratios` by mode.
void TimeAgainstVtk(const Phantom& phantom,
                    Scene& scene,
                    double step,
                    const Options& options,
                    std::map<std::string, std::vector<double>>& ratios)
{
  VtkBlockMip vtk(phantom.image, step);
  std::printf("\n%-44s %9s %9s %12s %9s %8s %9s\n",
              "case",
              "ms/frame",
              "spheres",
              "Msamples/s",
              "vtk ms",
              "ratio",
              "buf MiB");
  const std::vector<int> sizes =
    options.quick ? std::vector<int>{ 512 } : std::vector<int>{ 512, 1024 };
  for (const int size : sizes)
  {
    const Camera camera = StandardView(phantom.image.GetGrid(), size, { 0.15, -1.0, 0.25 });
    const double vtkMs = vtk.Render(camera, options.frames);
    ForEachMainCase(scene,
                    camera,
                    step,
                    size,
                    [&](const RenderSettings& s, const std::string& name, const std::string& mode)
                    {
                      const Result r = Time(scene, s, options.frames); // stepped, as VTK samples
                      const double ratio = vtkMs / r.ms;
                      ratios[mode].push_back(ratio);
                      std::printf("%-44s %9.2f %9zu %12.1f %9.1f %8.1f %9.1f\n",
                                  name.c_str(),
                                  r.ms,
                                  r.frame.stats.spheres,
                                  static_cast<double>(r.frame.stats.samples) / (r.ms * 1000.0),
                                  vtkMs,
                                  ratio,
                                  static_cast<double>(r.frame.stats.bufferBytes) / 1048576.0);
                    });
  }
}

// Frame time against viewport size and point count, and against the margin.
void TimeGrowth(const Phantom& phantom, Scene& scene, const Options& options)
{
  // Growth with the number of points: the same view with 1/4, 1/2 and all of the label objects.
  std::printf("\nframe time against viewport size and point count (deep MIP, labels and tubes):\n");
  SetKinds(scene, true, true);
  for (const int size : { 256, 512, 1024 })
  {
    RenderSettings s;
    s.camera = StandardView(phantom.image.GetGrid(), size, { 0.15, -1.0, 0.25 });
    const Result r = Time(scene, s, options.frames);
    std::printf("  %4d^2: %8.2f ms (gather %.2f, z-buffer %.2f, cast %.2f), %zu marked pixels\n",
                size,
                r.ms,
                r.frame.stats.gatherMs,
                r.frame.stats.rasterMs,
                r.frame.stats.castMs,
                r.frame.stats.markedPixels);
  }
  for (const double dilation : { 0.0, 1.5, 3.0, 6.0 })
  {
    RenderSettings s;
    s.camera = StandardView(phantom.image.GetGrid(), 512, { 0.15, -1.0, 0.25 });
    s.display.mode = RenderMode::Superficial;
    s.display.labelMarginMm = dilation;
    const Result r = Time(scene, s, options.frames);
    std::printf("  superficial, margin %.1f mm: %8.2f ms, %zu spheres, %zu marked pixels\n",
                dilation,
                r.ms,
                r.frame.stats.spheres,
                r.frame.stats.markedPixels);
  }
}

// Exact against stepped MIP (half the smallest spacing), the same cases side by side; the
// exact/step ratios go into `ratios` by mode.
void TimeSampling(const Phantom& phantom,
                  Scene& scene,
                  double step,
                  const Options& options,
                  std::map<std::string, std::vector<double>>& ratios)
{
  std::printf("\n%-44s %10s %10s %12s\n", "MIP sampling", "step ms", "exact ms", "exact/step");
  const std::vector<int> sizes =
    options.quick ? std::vector<int>{ 512 } : std::vector<int>{ 512, 1024 };
  for (const int size : sizes)
  {
    const Camera camera = StandardView(phantom.image.GetGrid(), size, { 0.15, -1.0, 0.25 });
    ForEachMainCase(
      scene,
      camera,
      step,
      size,
      [&](RenderSettings s, const std::string& name, const std::string& mode)
      {
        const double stepped = Time(scene, s, options.frames).ms;
        s.display.sampling = Sampling::Exact;
        const double exact = Time(scene, s, options.frames).ms;
        ratios[mode].push_back(exact / stepped);
        std::printf("%-44s %10.2f %10.2f %12.2f\n", name.c_str(), stepped, exact, exact / stepped);
      });
  }
  SetKinds(scene, true, true);
}

// The real UNC vessel networks over a grey volume made from their own vessel masks.
void TimeUncNetworks(const Options& options)
{
  const std::string unc = options.shared + "/tubetk_unc_mra";
  if (!options.quick && std::filesystem::exists(unc + "/labels-002.nii.gz"))
  {
    std::printf("\nUNC vessel networks (tubes over a grey volume made from the vessel mask):\n");
    for (const char* id : { "002", "003", "004" })
    {
      StudyFiles files;
      files.image = unc + "/labels-" + id + ".nii.gz";
      files.tubes = unc + "/VascularNetworkFixed-" + id + ".vtp";
      files.tubeOptions.radiusUnit = RadiusUnit::Voxel;
      const Study study = LoadStudy(files);
      const Grid& g = study.image.GetGrid();
      auto grey = std::make_shared<std::vector<std::int16_t>>(g.VoxelCount());
      study.image.Visit(
        [&](const auto* mask)
        {
          for (std::size_t v = 0; v < grey->size(); ++v)
            (*grey)[v] = static_cast<std::int16_t>(mask[v] > 0 ? 700 : 60);
        });
      const Volume image = Volume::FromVector(g, grey);
      Scene uncScene(image);
      uncScene.SetTubes(study.tubes);
      VtkBlockMip uncVtk(image, DefaultSampleStep(image));
      const Camera camera = StandardView(g, 512, { 0.0, -1.0, 0.2 });
      const double vtkMs = uncVtk.Render(camera, options.frames);
      for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
      {
        RenderSettings s;
        s.camera = camera;
        s.display.mode = mode;
        const Result r = Time(uncScene, s, options.frames);
        std::printf("  %s %-12s %8.2f ms, %zu spheres, vtk %.1f ms, ratio %.1f\n",
                    id,
                    mode == RenderMode::Deep ? "deep" : "superficial",
                    r.ms,
                    r.frame.stats.spheres,
                    vtkMs,
                    vtkMs / r.ms);
      }
    }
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
  gBrickSkipping = options.brickSkipping;
  std::printf("threads %u\n", GetThreadCount());
  const glm::ivec3 dims = options.quick ? glm::ivec3(256, 256, 100) : glm::ivec3(512, 512, 108);
  const Phantom phantom = MakePhantom(dims);
  Scene scene(phantom.image);
  scene.SetLabels(phantom.labels, ExtractBoundaryVoxels(phantom.labels));
  scene.SetTubes(phantom.tubes);
  const double step = DefaultSampleStep(phantom.image);
  std::printf("phantom %dx%dx%d, int16, %.1f MiB; %zu boundary voxels, %zu tube points; sample "
              "step %.3f mm\n",
              dims.x,
              dims.y,
              dims.z,
              static_cast<double>(phantom.image.MemoryBytes()) / 1048576.0,
              scene.Boundary().indices.size(),
              phantom.tubes.PointCount(),
              step);

  std::map<std::string, std::vector<double>> ratios;
  TimeAgainstVtk(phantom, scene, step, options, ratios);
  std::map<std::string, std::vector<double>> sampling;
  TimeSampling(phantom, scene, step, options, sampling);
  TimeGrowth(phantom, scene, options);
  TimeUncNetworks(options);
  std::printf("\nratio_vs_vtk superficial=%.1f deep=%.1f\n",
              GeometricMean(ratios["superficial"]),
              GeometricMean(ratios["deep"]));
  std::printf("exact_vs_step superficial=%.2f deep=%.2f\n",
              GeometricMean(sampling["superficial"]),
              GeometricMean(sampling["deep"]));
  return 0;
}
