// segrc_soak: many frames in one process, as a long session in the viewer makes them. Each frame
// draws a random camera (perspective or parallel, any direction, zoom), mode, compositing,
// margin and tube factor, and hides or shows random objects and subtrees, all through the
// module's logic. It runs twice: through the core renderer, and through vtkSegmentedRayCastMapper
// in a vtkRenderWindow (offscreen; under xvfb-run without a display). It passes when memory after
// the warm-up grows less than 2 MiB and the median frame time of the last tenth is within 1.2x
// of the first tenth's.
//   segrc_soak [--frames N] [--size WxH] [--phantom NXxNYxNZ] [--seed S] [--only core|window]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>

#include "Renderer.h"
#include "SegmentedRayCastLogic.h"
#include "vtkSegmentedRayCastMapper.h"

namespace
{
using namespace segrc;
using Clock = std::chrono::steady_clock;

// Resident memory of this process in bytes (/proc/self/statm: pages).
double ResidentBytes()
{
  std::ifstream statm("/proc/self/statm");
  long total = 0;
  long resident = 0;
  statm >> total >> resident;
  return static_cast<double>(resident) * 4096.0;
}

double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// One frame's random changes to the display state, made through the logic as the viewer does.
void ChangeState(SegmentedRayCastLogic& logic, std::mt19937& rng)
{
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  logic.SetMode(unit(rng) < 0.5 ? RenderMode::Superficial : RenderMode::Deep);
  const double c = unit(rng);
  logic.SetCompositing(c < 0.4   ? Compositing::MaximumIntensity
                       : c < 0.7 ? Compositing::MinimumIntensity
                                 : Compositing::Alpha);
  logic.SetLabelMargin(unit(rng) < 0.3 ? 0.0 : 4.0 * unit(rng));
  logic.SetTubeFactor(0.5 + 2.5 * unit(rng));
  const Scene& scene = logic.GetScene();
  const double action = unit(rng);
  if (action < 0.3 && !scene.Objects().empty())
  {
    const auto o =
      static_cast<std::size_t>(unit(rng) * static_cast<double>(scene.Objects().size()));
    logic.SetObjectVisible(std::min(o, scene.Objects().size() - 1), unit(rng) < 0.5);
  }
  else if (action < 0.5 && !scene.Tubes().Tubes().empty())
  {
    const auto& tubes = scene.Tubes().Tubes();
    const auto t = std::min(
      tubes.size() - 1, static_cast<std::size_t>(unit(rng) * static_cast<double>(tubes.size())));
    logic.SetSubtreeVisible(tubes[t].id, unit(rng) < 0.5);
  }
  else if (action < 0.55)
  {
    logic.ShowAll();
  }
  else if (action < 0.6)
  {
    logic.UndoVisibility();
  }
}

// A random camera looking at the image block's centre from any direction.
Camera RandomCamera(const Grid& grid, int width, int height, std::mt19937& rng)
{
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const glm::dvec3 centre = grid.WorldFromIndex(0.5 * glm::dvec3(grid.dims - 1));
  const double size = glm::length(glm::dvec3(grid.dims) * grid.spacing);
  const double z = 2.0 * unit(rng) - 1.0;
  const double phi = 6.283185307179586 * unit(rng);
  const glm::dvec3 direction(
    std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.focalPoint = centre;
  camera.position = centre + (1.5 + unit(rng)) * size * direction;
  camera.viewUp = std::abs(direction.z) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  const double zoom = 0.8 + 2.5 * unit(rng);
  camera.parallel = unit(rng) < 0.3;
  camera.parallelScale = 0.5 * size / zoom;
  camera.viewAngle = 30.0 / zoom;
  camera.clipNear = 0.01 * size;
  camera.clipFar = 5.0 * size;
  return camera;
}

struct Result
{
  double residentAfterWarmUp = 0;
  double residentAtEnd = 0;
  double firstTenthMs = 0;
  double lastTenthMs = 0;
};

bool Report(const char* name, const Result& r, int frames)
{
  const double growthMiB = (r.residentAtEnd - r.residentAfterWarmUp) / (1024.0 * 1024.0);
  const double ratio = r.firstTenthMs > 0 ? r.lastTenthMs / r.firstTenthMs : 0.0;
  const bool ok = growthMiB < 2.0 && ratio <= 1.2;
  std::printf("soak %s: %d frames, resident %.1f MiB after warm-up, %.1f MiB at the end (growth "
              "%.2f MiB), median frame %.2f ms first tenth, %.2f ms last tenth (ratio %.2f): %s\n",
              name,
              frames,
              r.residentAfterWarmUp / 1048576.0,
              r.residentAtEnd / 1048576.0,
              growthMiB,
              r.firstTenthMs,
              r.lastTenthMs,
              ratio,
              ok ? "ok" : "FAILED");
  return ok;
}

// Runs `frames` frames of `draw`; the first tenth is also the warm-up.
template<typename Draw>
Result Run(int frames, Draw draw)
{
  std::vector<double> ms;
  Result r;
  const int tenth = std::max(1, frames / 10);
  for (int f = 0; f < frames; ++f)
  {
    const auto start = Clock::now();
    draw();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    if (f + 1 == tenth)
    {
      r.residentAfterWarmUp = ResidentBytes();
    }
  }
  r.residentAtEnd = ResidentBytes();
  r.firstTenthMs = Median(std::vector<double>(ms.begin(), ms.begin() + tenth));
  r.lastTenthMs = Median(std::vector<double>(ms.end() - tenth, ms.end()));
  return r;
}

int Main(int argc, char** argv)
{
  int frames = 10000;
  int width = 256;
  int height = 256;
  glm::ivec3 phantom(256, 256, 100);
  unsigned seed = 2002;
  std::string only;
  for (int a = 1; a + 1 < argc; a += 2)
  {
    const std::string option = argv[a];
    const std::string value = argv[a + 1];
    if (option == "--frames")
      frames = std::stoi(value);
    else if (option == "--size")
      std::sscanf(value.c_str(), "%dx%d", &width, &height);
    else if (option == "--phantom")
      std::sscanf(value.c_str(), "%dx%dx%d", &phantom.x, &phantom.y, &phantom.z);
    else if (option == "--seed")
      seed = static_cast<unsigned>(std::stoul(value));
    else if (option == "--only")
      only = value;
    else
    {
      std::cerr << "segrc_soak: unknown option " << option << "\n";
      return 2;
    }
  }
  SegmentedRayCastLogic logic;
  logic.LoadPhantom(phantom);
  const Grid grid = logic.GetScene().Image().GetGrid();
  bool ok = true;

  if (only.empty() || only == "core")
  {
    std::mt19937 rng(seed);
    FrameRenderer renderer;
    std::size_t marked = 0;
    const Result r =
      Run(frames,
          [&]
          {
            ChangeState(logic, rng);
            const Frame& frame = renderer.Render(
              logic.GetScene(), RandomCamera(grid, width, height, rng), logic.Display());
            marked += frame.stats.markedPixels;
          });
    ok = Report("core", r, frames) && ok;
    std::printf("soak core: %zu pixels cast in all\n", marked);
  }
  if (only.empty() || only == "window")
  {
    std::mt19937 rng(seed + 1);
    vtkNew<vtkSegmentedRayCastMapper> mapper;
    mapper->SetScene(&logic.GetScene());
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    vtkNew<vtkRenderer> renderer;
    renderer->AddVolume(volume);
    vtkNew<vtkRenderWindow> window;
    window->SetOffScreenRendering(1);
    window->SetMultiSamples(0);
    window->SetSize(width, height);
    window->AddRenderer(renderer);
    const Result r = Run(frames,
                         [&]
                         {
                           ChangeState(logic, rng);
                           const Camera c = RandomCamera(grid, width, height, rng);
                           vtkCamera* camera = renderer->GetActiveCamera();
                           camera->SetPosition(c.position.x, c.position.y, c.position.z);
                           camera->SetFocalPoint(c.focalPoint.x, c.focalPoint.y, c.focalPoint.z);
                           camera->SetViewUp(c.viewUp.x, c.viewUp.y, c.viewUp.z);
                           camera->SetParallelProjection(c.parallel);
                           camera->SetParallelScale(c.parallelScale);
                           camera->SetViewAngle(c.viewAngle);
                           renderer->ResetCameraClippingRange();
                           mapper->SetDisplayState(logic.Display());
                           window->Render();
                         });
    ok = Report("window", r, frames) && ok;
  }
  return ok ? 0 : 1;
}
} // namespace

int main(int argc, char** argv)
{
  try
  {
    return Main(argc, argv);
  }
  catch (const std::exception& e)
  {
    std::cerr << "segrc_soak: error: " << e.what() << "\n";
    return 1;
  }
}
