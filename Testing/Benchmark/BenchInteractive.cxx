// The interactive section of segrc_bench_render: vtkSegmentedRayCastMapper in an 800^2 window
// (offscreen on the X display: Xvfb under xvfb-run) driven as VTK's interactor drives a window.
// Each case starts from a still frame; the window then asks for 15 frames a second (what
// vtkInteractorStyle does when a button goes down) through 30 frames of a camera azimuth of 3
// degrees each, then for 0.0001 (the still rate, at the release) and one still frame. The label
// cases also drag their margin from 0 to 6 mm in 0.25 mm steps with the camera fixed, back to 0,
// then a still frame; and once more at k = 1, the growing half against fresh frames at the same
// margins. vtkFixedPointVolumeRayCastMapper (block MIP, its own AutoAdjustSampleDistances on)
// makes the same rotation in the same window, camera and rates.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <numeric>

#include <vtkCamera.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include "BenchSections.h"
#include "BoundaryVoxels.h"
#include "Error.h"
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
constexpr double kMovingRate = 15.0;  // vtkRenderWindowInteractor's DesiredUpdateRate
constexpr double kStillRate = 0.0001; // and its StillUpdateRate
constexpr int kRotationFrames = 30;
constexpr double kDegreesPerFrame = 3.0;
constexpr double kDragTopMm = 6.0;
constexpr double kDragStepMm = 0.25;

double MsSince(Clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double Mean(const std::vector<double>& v)
{
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// The largest frame after the first two (which follow a change of rate, before the budget has
// a moving frame to measure).
double WorstAfterTwo(const std::vector<double>& v)
{
  return v.size() > 2 ? *std::max_element(v.begin() + 2, v.end()) : 0.0;
}

// The margins of a drag: up from 0 to the top in steps, then back down to 0.
std::vector<double> DragMargins(bool down)
{
  const int steps = static_cast<int>(std::lround(kDragTopMm / kDragStepMm));
  std::vector<double> mm;
  for (int s = 1; s <= steps; ++s)
    mm.push_back(s * kDragStepMm);
  if (down)
    for (int s = steps - 1; s >= 0; --s)
      mm.push_back(s * kDragStepMm);
  return mm;
}

template<typename T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b)
{
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// A case's view: the scene, which of its objects it shows, and the camera it starts from.
struct View
{
  std::string name;
  Scene* scene = nullptr;
  std::function<void(Scene&)> show;
  Camera camera;
  double step = 0.0;
};

// What one interaction cost: each moving frame's time, k and z-buffer time, the still frame at
// the end (and the time from the end of the last moving frame to it shown), and whether that
// still frame was the core's full frame, bit for bit.
struct Motion
{
  std::vector<double> ms;
  std::vector<double> k;
  std::vector<double> zbufMs;   // the core's z-buffer (gathering and rasterising the spheres)
  std::vector<double> castMs;   // the core's cast
  std::vector<double> ownMs;    // the mapper's own part of the frame (its TimeToDraw)
  std::vector<double> marginMm; // the drag's margin (0 in a rotation)
  std::vector<std::size_t> reusedPixels; // pixels whose kept extreme was reused
  double stillMs = 0.0;
  double toStillMs = 0.0;
  bool identical = true;
};

// The window, its renderer, the mapper's volume and VTK's.
struct Stage
{
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkSegmentedRayCastMapper> mapper;
  vtkNew<vtkVolume> volume;
  vtkNew<vtkFixedPointVolumeRayCastMapper> fixed;
  vtkNew<vtkVolume> fixedVolume;
  vtkNew<vtkVolumeProperty> fixedProperty;
  vtkSmartPointer<vtkImageData> fixedData;
  const Volume* fixedImage = nullptr;

  Stage()
  {
    window->AddRenderer(renderer);
    window->SetSize(kSize, kSize);
    window->SetMultiSamples(0);
    volume->SetMapper(mapper);
    renderer->AddVolume(volume);
    fixedVolume->SetMapper(fixed);
    fixedVolume->SetProperty(fixedProperty);
  }
  double ZBufferMs() const
  {
    const FrameStats& stats = mapper->GetLastFrame().stats;
    return stats.gatherMs + stats.rasterMs;
  }
  // Sets the rate as the interactor does and renders; the frame's time as VTK gives it to us.
  double Frame(double rate)
  {
    window->SetDesiredUpdateRate(rate);
    const Clock::time_point start = Clock::now();
    window->Render();
    return MsSince(start);
  }
  void Look(const Camera& c)
  {
    vtkCamera* v = renderer->GetActiveCamera();
    v->SetPosition(c.position.x, c.position.y, c.position.z);
    v->SetFocalPoint(c.focalPoint.x, c.focalPoint.y, c.focalPoint.z);
    v->SetViewUp(c.viewUp.x, c.viewUp.y, c.viewUp.z);
    v->SetViewAngle(c.viewAngle);
    v->SetClippingRange(c.clipNear, c.clipFar);
  }
  void Show(const View& view, const DisplayState& display)
  {
    view.show(*view.scene);
    mapper->SetScene(view.scene);
    mapper->SetDisplayState(display);
    mapper->Modified(); // the visibility changed
    Look(view.camera);
  }
  // The still frame is the core's own frame for the same state and camera, bit for bit.
  bool StillIsTheCoresFrame(const Scene& scene, const DisplayState& display)
  {
    FrameRenderer core;
    const segrc::Frame& want = core.Render(scene, CameraFromRenderer(renderer), display);
    const segrc::Frame& got = mapper->GetLastFrame();
    return got.width == want.width && got.height == want.height &&
           SameBits(got.value, want.value) && SameBits(got.rgba, want.rgba) &&
           SameBits(got.viewDepth, want.viewDepth) && SameBits(got.sampleDepth, want.sampleDepth) &&
           SameBits(got.object, want.object) && SameBits(got.point, want.point);
  }
  // VTK's block MIP of the image in place of the mapper (or back, image nullptr).
  void UseVtk(const Volume* image, double step)
  {
    renderer->RemoveVolume(image ? volume.GetPointer() : fixedVolume.GetPointer());
    if (!image)
    {
      renderer->AddVolume(volume);
      return;
    }
    if (fixedImage != image)
    {
      fixedData = ImageDataOverVolume(*image);
      PlaceForFixedPoint(image->GetGrid(), fixedData, fixedVolume);
      fixed->SetInputData(fixedData);
      SetUpRampOpacity(*image, fixedProperty);
      fixedImage = image;
    }
    SetUpBlockMip(fixed, step);
    // While moving VTK's caster steps at its InteractiveSampleDistance: the mapper's moving
    // step, so that both take the same samples along a ray at rest and while moving.
    const float set = mapper->GetInteractiveSampleDistance();
    fixed->SetInteractiveSampleDistance(set > 0.0f ? set : static_cast<float>(2.0 * step));
    fixed->AutoAdjustSampleDistancesOn();
    renderer->AddVolume(fixedVolume);
  }
};

void FinishStill(Stage& s, const Scene& scene, const DisplayState& display, Motion& m)
{
  const Clock::time_point released = Clock::now();
  m.stillMs = s.Frame(kStillRate);
  m.toStillMs = MsSince(released);
  m.identical = s.StillIsTheCoresFrame(scene, display);
}

Motion Rotate(Stage& s, const View& view, const DisplayState& display)
{
  s.Show(view, display);
  s.Frame(kStillRate); // the picture the user starts from
  Motion m;
  for (int f = 0; f < kRotationFrames; ++f)
  {
    s.renderer->GetActiveCamera()->Azimuth(kDegreesPerFrame);
    m.ms.push_back(s.Frame(kMovingRate));
    m.k.push_back(s.mapper->GetImageSampleDistance());
    m.zbufMs.push_back(s.ZBufferMs());
    m.castMs.push_back(s.mapper->GetLastFrame().stats.castMs);
    m.ownMs.push_back(1e3 * s.mapper->GetTimeToDraw());
    m.marginMm.push_back(display.labelMarginMm);
    m.reusedPixels.push_back(s.mapper->GetLastFrame().stats.reusedPixels);
  }
  FinishStill(s, *view.scene, display, m);
  return m;
}

Motion Drag(Stage& s, const View& view, DisplayState display)
{
  display.labelMarginMm = 0.0;
  s.Show(view, display);
  s.Frame(kStillRate);
  Motion m;
  for (const double mm : DragMargins(true))
  {
    display.labelMarginMm = mm;
    s.mapper->SetDisplayState(display);
    m.ms.push_back(s.Frame(kMovingRate));
    m.k.push_back(s.mapper->GetImageSampleDistance());
    m.zbufMs.push_back(s.ZBufferMs());
    m.castMs.push_back(s.mapper->GetLastFrame().stats.castMs);
    m.ownMs.push_back(1e3 * s.mapper->GetTimeToDraw());
    m.marginMm.push_back(mm);
    m.reusedPixels.push_back(s.mapper->GetLastFrame().stats.reusedPixels);
  }
  FinishStill(s, *view.scene, display, m);
  return m;
}

Motion RotateVtk(Stage& s, const View& view)
{
  s.UseVtk(&view.scene->Image(), view.step);
  s.Look(view.camera);
  s.Frame(kStillRate);
  Motion m;
  for (int f = 0; f < kRotationFrames; ++f)
  {
    s.renderer->GetActiveCamera()->Azimuth(kDegreesPerFrame);
    m.ms.push_back(s.Frame(kMovingRate));
    m.k.push_back(s.fixed->GetImageSampleDistance());
  }
  m.stillMs = s.Frame(kStillRate);
  s.UseVtk(nullptr, 0.0);
  return m;
}

// The growing half of a drag at k = 1 against fresh frames at the same margins: what casting
// only what changed saves (until it does, the two cost the same). Also the fresh frame's
// z-buffer (gathering and rasterising the spheres) at the top margin, of its whole frame.
struct DragCost
{
  double dragMs = 0.0;
  double freshMs = 0.0;
  double zbufTopMs = 0.0;
  double frameTopMs = 0.0;
  double Ratio() const { return freshMs > 0.0 ? dragMs / freshMs : 0.0; }
};

// A frame after one from another camera, so that nothing of the frame before can be reused.
double FreshFrame(Stage& s, const DisplayState& display)
{
  s.mapper->SetDisplayState(display);
  vtkCamera* c = s.renderer->GetActiveCamera();
  double position[3], focal[3], up[3];
  c->GetPosition(position);
  c->GetFocalPoint(focal);
  c->GetViewUp(up);
  c->Azimuth(1.0);
  s.Frame(kMovingRate);
  c->SetPosition(position);
  c->SetFocalPoint(focal);
  c->SetViewUp(up);
  return s.Frame(kMovingRate);
}

DragCost DragAgainstFresh(Stage& s, const View& view, DisplayState display)
{
  s.mapper->AutoAdjustSampleDistancesOff();
  s.mapper->SetImageSampleDistance(1.0f);
  display.labelMarginMm = 0.0;
  s.Show(view, display);
  s.Frame(kMovingRate);
  std::vector<double> drag, fresh;
  for (const double mm : DragMargins(false))
  {
    display.labelMarginMm = mm;
    s.mapper->SetDisplayState(display);
    drag.push_back(s.Frame(kMovingRate));
  }
  for (const double mm : DragMargins(false))
  {
    display.labelMarginMm = mm;
    fresh.push_back(FreshFrame(s, display));
  }
  const FrameStats& top = s.mapper->GetLastFrame().stats;
  DragCost c{ Mean(drag), Mean(fresh), top.gatherMs + top.rasterMs, fresh.back() };
  s.mapper->AutoAdjustSampleDistancesOn();
  return c;
}

std::string KRange(const std::vector<double>& k)
{
  char text[48];
  const auto [lo, hi] = std::minmax_element(k.begin(), k.end());
  std::snprintf(text, sizeof text, "%.2f (%.2f-%.2f)", Median(k), *lo, *hi);
  return text;
}

// --trace: one line per moving frame.
void PrintTrace(const Motion& m)
{
  for (std::size_t f = 0; f < m.ms.size(); ++f)
  {
    std::printf("    frame %2zu  margin %5.2f mm  %7.1f ms  k %5.2f  own %6.1f  zbuf %6.1f  "
                "cast %6.1f  reused %zu\n",
                f,
                m.marginMm[f],
                m.ms[f],
                m.k[f],
                m.ownMs[f],
                m.zbufMs[f],
                m.castMs[f],
                m.reusedPixels[f]);
  }
}

void PrintMotion(const std::string& name, const Motion& m)
{
  std::printf("%-30s %8.1f %8.1f %19s %6.1f %6.1f %9.1f %9.1f %5s",
              name.c_str(),
              Median(m.ms),
              WorstAfterTwo(m.ms),
              KRange(m.k).c_str(),
              Median(m.ownMs),
              Median(m.zbufMs),
              m.stillMs,
              m.toStillMs,
              m.identical ? "yes" : "no");
}

// Adds a moving case to the summary: its median and worst frame, its median k against VTK's in
// the same view.
void Account(const Motion& m, double vtkK, InteractiveSummary& sum)
{
  sum.worstMedianMs = std::max(sum.worstMedianMs, Median(m.ms));
  sum.worstFrameMs = std::max(sum.worstFrameMs, WorstAfterTwo(m.ms));
  if (Median(m.k) >= sum.worstMedianK)
  {
    sum.worstMedianK = Median(m.k);
    sum.vtkMedianK = vtkK;
  }
  sum.stillIdentical = sum.stillIdentical && m.identical;
}

// A display of the zoomed section's kind: stepped at the image's default step (as the figures
// the cases are chosen from), the grey window over the image's range.
DisplayState Display(const View& view, RenderMode mode, double margin, double factor)
{
  DisplayState d;
  d.mode = mode;
  d.sampling = Sampling::Step;
  d.sampleStepMm = view.step;
  d.labelMarginMm = margin;
  d.tubeFactor = factor;
  const Volume::Range range = view.scene->Image().ComputeRange();
  d.window = range.max - range.min;
  d.level = 0.5 * (range.max + range.min);
  return d;
}

// The phantom's views: one object (or the tree) filling about 60% of the viewport, as the
// zoomed section frames it.
std::vector<View> PhantomViews(Scene& scene)
{
  std::vector<View> views;
  for (const char* name : { "organ", "kidney", "tree" })
  {
    View v;
    v.name = name;
    v.scene = &scene;
    const std::string target = name;
    v.show = [target](Scene& s)
    {
      ShowOnly(s,
               [&](std::size_t o) {
                 return target == "tree" ? s.Object(o).kind == ObjectKind::Tube
                                         : s.Object(o).name == target;
               });
    };
    v.show(scene);
    Camera start = MakeStandardView(scene.Image().GetGrid(), StandardView::Anterior, kSize, kSize);
    v.camera = FilledView(scene, Azimuth(start, 20.0), 0.6);
    v.step = DefaultSampleStep(scene.Image());
    views.push_back(v);
  }
  return views;
}

// A real data set's view: everything it has, framed as its first picture is.
View RealView(const std::string& name, const RealData& data)
{
  View v;
  v.name = name;
  v.scene = data.scene.get();
  v.show = [](Scene& s) { ShowOnly(s, [](std::size_t) { return true; }); };
  v.camera = MakeStandardView(v.scene->DrawnBounds(DisplayState()), data.view, kSize, kSize);
  v.step = DefaultSampleStep(v.scene->Image());
  return v;
}

void PrintHeaders()
{
  std::printf("\ninteractive, %dx%d window, %.0f frames/s while moving (budget %.1f ms), still "
              "rate %g; %d frames of %.0f degrees, then one still frame; margin drags 0-%.0f-0 mm "
              "in %.2f mm steps\n",
              kSize,
              kSize,
              kMovingRate,
              1000.0 / kMovingRate,
              kStillRate,
              kRotationFrames,
              kDegreesPerFrame,
              kDragTopMm,
              kDragStepMm);
  std::printf("(ms: the window's frame, median and worst after the first two while moving; k: "
              "median (range); own: the mapper's part of the frame and zbuf the core's z-buffer, "
              "median ms while moving; to still: from the last move to the still frame shown; "
              "same: the still frame is the core's, bit for bit)\n");
  std::printf("%-30s %8s %8s %19s %6s %6s %9s %9s %5s | %8s %8s %6s %6s\n",
              "rotation",
              "ms",
              "worst",
              "k",
              "own",
              "zbuf",
              "still ms",
              "to still",
              "same",
              "vtk ms",
              "worst",
              "vtk k",
              "k/vtk");
}
// VTK's own frame in this window with nothing in it (clear, swap): the part of every window
// frame outside any mapper's allocation.
void PrintEmptyFrame(Stage& s)
{
  s.renderer->RemoveVolume(s.volume);
  std::vector<double> ms;
  for (int f = 0; f < kRotationFrames; ++f)
    ms.push_back(s.Frame(kMovingRate));
  s.renderer->AddVolume(s.volume);
  std::printf("%-30s %8.1f   (VTK's own frame with nothing in it: clear and swap)\n",
              "window, nothing drawn",
              Median(ms));
}

const View* FindView(const std::vector<View>& views, const std::string& prefix)
{
  for (const View& v : views)
    if (v.name.rfind(prefix, 0) == 0)
      return &v;
  return nullptr;
}

// The rotations the issue names, deep: VTK's rotation first in each view, then the mapper's.
// Returns VTK's median k by view.
std::map<std::string, double> RunRotations(Stage& stage,
                                           const std::vector<View>& views,
                                           bool trace,
                                           InteractiveSummary& sum)
{
  struct Rotation
  {
    const char* view;
    double margin;
    double factor;
  };
  const Rotation rotations[] = { { "organ", 0.0, 1.0 },  { "organ", 6.0, 1.0 },
                                 { "kidney", 6.0, 1.0 }, { "tree", 0.0, 4.0 },
                                 { "UNC", 0.0, 2.0 },    { "MR crop", 3.0, 1.0 } };
  std::map<std::string, Motion> vtk;
  for (const Rotation& r : rotations)
  {
    const View* view = FindView(views, r.view);
    if (!view)
      continue;
    if (!vtk.count(view->name))
      vtk[view->name] = RotateVtk(stage, *view);
    const Motion m = Rotate(stage, *view, Display(*view, RenderMode::Deep, r.margin, r.factor));
    char name[64];
    std::snprintf(name,
                  sizeof name,
                  r.factor != 1.0 ? "%s deep x%g" : "%s deep +%gmm",
                  view->name.c_str(),
                  r.factor != 1.0 ? r.factor : r.margin);
    PrintMotion(name, m);
    const Motion& v = vtk[view->name];
    std::printf(" | %8.1f %8.1f %6.2f %6.2f\n",
                Median(v.ms),
                WorstAfterTwo(v.ms),
                Median(v.k),
                Median(m.k) / Median(v.k));
    if (trace)
      PrintTrace(m);
    std::fflush(stdout);
    Account(m, Median(v.k), sum);
  }
  std::map<std::string, double> vtkK;
  for (const auto& [name, m] : vtk)
    vtkK[name] = Median(m.k);
  for (const auto& [name, m] : vtk)
    std::printf("  vtkFixedPointVolumeRayCastMapper in the %s view: still frame %.1f ms\n",
                name.c_str(),
                m.stillMs);
  return vtkK;
}

// The margin drags (the label views, deep and superficial; the MR crop deep), each then at
// k = 1 against fresh frames.
void RunDrags(Stage& stage,
              const std::vector<View>& views,
              const std::map<std::string, double>& vtkK,
              bool trace,
              InteractiveSummary& sum)
{
  std::printf("%-30s %8s %8s %19s %6s %6s %9s %9s %5s | %8s %8s %6s %15s\n",
              "margin drag",
              "ms",
              "worst",
              "k",
              "own",
              "zbuf",
              "still ms",
              "to still",
              "same",
              "k=1 ms",
              "fresh ms",
              "ratio",
              "zbuf/frame 6mm");
  const std::pair<const char*, RenderMode> drags[] = { { "organ", RenderMode::Deep },
                                                       { "organ", RenderMode::Superficial },
                                                       { "kidney", RenderMode::Deep },
                                                       { "kidney", RenderMode::Superficial },
                                                       { "MR crop", RenderMode::Deep } };
  for (const auto& [viewName, mode] : drags)
  {
    const View* view = FindView(views, viewName);
    if (!view)
      continue;
    // Drags sample exactly (MIP's default): the extreme over a span is then the extreme over its
    // pieces, which is what lets a growing margin cast only the spans' new ends.
    DisplayState display = Display(*view, mode, 0.0, 1.0);
    display.sampling = Sampling::Exact;
    const Motion m = Drag(stage, *view, display);
    const DragCost c = DragAgainstFresh(stage, *view, display);
    const bool deep = mode == RenderMode::Deep;
    PrintMotion(view->name + (deep ? " deep" : " superficial"), m);
    std::printf(" | %8.1f %8.1f %6.2f %6.1f / %6.1f\n",
                c.dragMs,
                c.freshMs,
                c.Ratio(),
                c.zbufTopMs,
                c.frameTopMs);
    if (trace)
      PrintTrace(m);
    std::fflush(stdout);
    const auto vtk = vtkK.find(view->name);
    Account(m, vtk == vtkK.end() ? 0.0 : vtk->second, sum);
    if (view->name != "MR crop") // its ratio is in its row
    {
      double& worst = deep ? sum.dragDeep : sum.dragSuperficial;
      worst = std::max(worst, c.Ratio());
    }
  }
}
} // namespace

InteractiveSummary TimeInteractive(const Options& options)
{
  InteractiveSummary sum;
  sum.ran = true;
  sum.budgetMs = 1000.0 / kMovingRate;
  const glm::ivec3 dims = options.quick ? glm::ivec3(256, 256, 100) : glm::ivec3(512, 512, 108);
  const Phantom phantom = MakePhantom(dims);
  Scene scene(phantom.image);
  scene.SetLabels(phantom.labels, ExtractBoundaryVoxels(phantom.labels));
  scene.SetTubes(phantom.tubes);
  std::vector<View> views = PhantomViews(scene);
  // Real data where present (not in a quick run).
  std::vector<RealData> real;
  const std::string unc = options.shared + "/tubetk_unc_mra";
  const std::string mr = options.shared + "/itksnap_mricrop";
  for (const std::string id : { "002", "003", "004" })
    if (!options.quick && real.empty() &&
        std::filesystem::exists(unc + "/labels-" + id + ".nii.gz"))
    {
      try
      {
        real.push_back(Unc(unc, id));
        views.push_back(RealView("UNC " + id + " network", real.back()));
      }
      catch (const Error& e)
      {
        std::printf("  skipped UNC %s: %s\n", id.c_str(), e.what());
      }
    }
  if (!options.quick && real.empty())
    std::printf("  no UNC network in %s: its case is skipped\n", unc.c_str());
  if (!options.quick && !std::filesystem::exists(mr + "/MRIcrop-orig.gipl.gz"))
    std::printf("  no MR crop in %s: its cases are skipped\n", mr.c_str());
  if (!options.quick && std::filesystem::exists(mr + "/MRIcrop-orig.gipl.gz"))
  {
    try
    {
      real.push_back(MrCrop(mr));
      views.push_back(RealView("MR crop", real.back()));
    }
    catch (const Error& e)
    {
      std::printf("  skipped the MR crop: %s\n", e.what());
    }
  }
  Stage stage;
  stage.mapper->SetInteractiveSampleDistance(static_cast<float>(options.interactiveStepMm));
  if (options.interactiveStepMm > 0.0)
  {
    std::printf("moving frames step every %.2f mm (--interactive-step)\n",
                options.interactiveStepMm);
  }
  PrintHeaders();
  PrintEmptyFrame(stage);
  const std::map<std::string, double> vtkK = RunRotations(stage, views, options.trace, sum);
  RunDrags(stage, views, vtkK, options.trace, sum);
  return sum;
}

} // namespace bench
