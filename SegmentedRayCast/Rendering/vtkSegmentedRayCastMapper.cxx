#include "vtkSegmentedRayCastMapper.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include <vtkCommand.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLState.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>
#include <vtk_glew.h>

#include "StandardViews.h"
#include "vtkSegmentedRayCastConversions.h"

vtkStandardNewMacro(vtkSegmentedRayCastMapper);

namespace
{
using Clock = std::chrono::steady_clock;

double MsBetween(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// The viewport's camera on a grid of round(W/k) x round(H/k) pixels: the same position, focal
// point, view-up, angle (vertical) or parallel scale and clipping range, so the grid sees the
// viewport's view. Its aspect is the grid's, within half a grid pixel of the viewport's.
// A moving frame: an allocation under a second, VTK's own line between interactive and still
// renders (its interactor asks for 15 frames a second while moving, 0.0001 at rest).
bool Moving(vtkVolume* volume)
{
  return volume && volume->GetAllocatedRenderTime() < 1.0;
}

segrc::Camera GridCamera(const segrc::Camera& viewport, double k)
{
  segrc::Camera grid = viewport;
  grid.width = std::max(1, static_cast<int>(std::lround(viewport.width / k)));
  grid.height = std::max(1, static_cast<int>(std::lround(viewport.height / k)));
  return grid;
}

bool SameCamera(const segrc::Camera& a, const segrc::Camera& b)
{
  return a.position == b.position && a.focalPoint == b.focalPoint && a.viewUp == b.viewUp &&
         a.viewAngle == b.viewAngle && a.parallel == b.parallel &&
         a.parallelScale == b.parallelScale && a.clipNear == b.clipNear && a.clipFar == b.clipFar &&
         a.width == b.width && a.height == b.height;
}

// Whether two states' per-object overrides are the same but for their margins.
bool SameButMargins(std::map<std::size_t, segrc::ObjectDisplay> a,
                    std::map<std::size_t, segrc::ObjectDisplay> b)
{
  for (auto* objects : { &a, &b })
  {
    for (auto o = objects->begin(); o != objects->end();)
    {
      o->second.labelMarginMm.reset();
      const bool empty = !o->second.tubeFactor && !o->second.transfer;
      o = empty ? objects->erase(o) : std::next(o);
    }
  }
  return a == b;
}

using Rect = vtkSegmentedRayCastMapper::Rect;

// The pixels a box can cover: its 8 corners projected, one pixel to spare; the whole viewport
// when a corner is not in front of the eye (its projection would not bound the box's).
Rect ScreenRect(const segrc::Camera& camera, const segrc::Bounds& box)
{
  Rect whole{ 0, 0, camera.width - 1, camera.height - 1 };
  if (box.Empty())
  {
    return {};
  }
  const segrc::ViewFrame view(camera);
  double lo[2] = { 1e300, 1e300 };
  double hi[2] = { -1e300, -1e300 };
  for (int c = 0; c < 8; ++c)
  {
    const glm::dvec3 corner(
      (c & 1) ? box.hi.x : box.lo.x, (c & 2) ? box.hi.y : box.lo.y, (c & 4) ? box.hi.z : box.lo.z);
    const glm::dvec3 p = view.Project(corner);
    if (!view.parallel && !(p.z > 1e-9))
    {
      return whole;
    }
    for (int a = 0; a < 2; ++a)
    {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  if (!std::isfinite(lo[0] + lo[1] + hi[0] + hi[1]))
  {
    return whole;
  }
  auto clamp = [](double v, int n) { return static_cast<int>(std::clamp(v, -1.0, n + 1.0)); };
  Rect r;
  r.x0 = std::max(0, clamp(std::floor(lo[0]) - 1, camera.width));
  r.x1 = std::min(camera.width - 1, clamp(std::ceil(hi[0]) + 1, camera.width));
  r.y0 = std::max(0, clamp(std::floor(lo[1]) - 1, camera.height));
  r.y1 = std::min(camera.height - 1, clamp(std::ceil(hi[1]) + 1, camera.height));
  return r;
}

// The first and last viewport columns (rows) that show grid column (row) `cell`, from the
// ascending map of viewport pixels to grid pixels.
int FirstShowing(const std::vector<int>& cellOf, int cell)
{
  return static_cast<int>(std::lower_bound(cellOf.begin(), cellOf.end(), cell) - cellOf.begin());
}

int LastShowing(const std::vector<int>& cellOf, int cell)
{
  return static_cast<int>(std::upper_bound(cellOf.begin(), cellOf.end(), cell) - cellOf.begin()) -
         1;
}

// The grid pixels a frame's colours cover (alpha above 0): all it draws over the window.
Rect DrawnCells(const std::vector<std::uint8_t>& rgba, int width, int height)
{
  Rect r{ width, height, -1, -1 };
  for (int y = 0; y < height; ++y)
  {
    const std::uint8_t* row = rgba.data() + 4 * static_cast<std::size_t>(y) * width;
    int x0 = 0;
    while (x0 < width && row[4 * x0 + 3] == 0)
    {
      ++x0;
    }
    if (x0 == width)
    {
      continue;
    }
    int x1 = width - 1;
    while (row[4 * x1 + 3] == 0)
    {
      --x1;
    }
    r = { std::min(r.x0, x0), std::min(r.y0, y), std::max(r.x1, x1), y };
  }
  return r;
}
} // namespace

//----------------------------------------------------------------------------
vtkSegmentedRayCastMapper::vtkSegmentedRayCastMapper()
{
  this->WindowEnd->SetCallback(&vtkSegmentedRayCastMapper::OnWindowEnd);
  this->WindowEnd->SetClientData(this);
  this->Coarse.renderer.SetMarginReuse(true);
}

//----------------------------------------------------------------------------
vtkSegmentedRayCastMapper::~vtkSegmentedRayCastMapper()
{
  if (this->Watched)
  {
    this->Watched->RemoveObserver(this->WindowEnd);
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::WatchWindow(vtkRenderWindow* window)
{
  if (window == this->Watched)
  {
    return;
  }
  if (this->Watched)
  {
    this->Watched->RemoveObserver(this->WindowEnd);
  }
  this->Watched = window;
  if (window)
  {
    window->AddObserver(vtkCommand::EndEvent, this->WindowEnd);
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::OnWindowEnd(vtkObject*, unsigned long, void* mapper, void*)
{
  // OpenGL draws the frame when the window swaps (or copies out) its buffers, after Render()
  // returned; the window's frame ends after that, so the frame's cost ends here.
  auto* self = static_cast<vtkSegmentedRayCastMapper*>(mapper);
  if (self->FrameOpen)
  {
    self->FrameOpen = false;
    FrameCosts& costs = self->Costs[self->FrameMoving ? 1 : 0];
    costs.last.fixedMs =
      std::max(0.0, MsBetween(self->FrameStart, Clock::now()) - self->FrameScaledMs);
    if (self->FrameFresh)
    {
      costs.fresh = costs.last;
    }
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Scene: " << this->Scene << "\n"
     << indent << "Display: " << segrc::FormatPanelLine(this->Display) << ", window/level "
     << this->Display.window << " / " << this->Display.level << "\n"
     << indent << "ComposeWithGeometry: " << this->ComposeWithGeometry << "\n"
     << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n"
     << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n"
     << indent << "MinimumImageSampleDistance: " << this->MinimumImageSampleDistance << "\n"
     << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n"
     << indent << "InteractiveSampleDistance: " << this->InteractiveSampleDistance << "\n"
     << indent << "CoarseSpheresWhileMoving: " << this->CoarseSpheresWhileMoving << "\n"
     << indent << "LastGridSize: " << this->LastGridSize[0] << " x " << this->LastGridSize[1]
     << "\n";
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::Modified()
{
  ++this->SceneChanges;
  this->Superclass::Modified();
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::SetBudgetValue(float& property, float value)
{
  // 1 to 100 viewport pixels per ray: VTK's casters' range, but for supersampling (below 1).
  const float clamped = std::clamp(value, 1.0f, 100.0f);
  if (property != clamped)
  {
    property = clamped;
    this->Superclass::Modified(); // kept frames still show what they showed
  }
}

void vtkSegmentedRayCastMapper::SetImageSampleDistance(float k)
{
  this->SetBudgetValue(this->ImageSampleDistance, k);
}

void vtkSegmentedRayCastMapper::SetMinimumImageSampleDistance(float k)
{
  this->SetBudgetValue(this->MinimumImageSampleDistance, k);
}

void vtkSegmentedRayCastMapper::SetMaximumImageSampleDistance(float k)
{
  this->SetBudgetValue(this->MaximumImageSampleDistance, k);
}

void vtkSegmentedRayCastMapper::SetAutoAdjustSampleDistances(vtkTypeBool on)
{
  if (this->AutoAdjustSampleDistances != on)
  {
    this->AutoAdjustSampleDistances = on;
    this->Superclass::Modified();
  }
}

void vtkSegmentedRayCastMapper::SetInteractiveSampleDistance(float mm)
{
  const float kept = std::max(mm, 0.0f);
  if (this->InteractiveSampleDistance != kept)
  {
    this->InteractiveSampleDistance = kept; // a moving frame's display differs: it casts afresh
    this->Superclass::Modified();
  }
}

void vtkSegmentedRayCastMapper::SetCoarseSpheresWhileMoving(vtkTypeBool on)
{
  if (this->CoarseSpheresWhileMoving != on)
  {
    this->CoarseSpheresWhileMoving = on;
    this->Superclass::Modified(); // the next moving frame's spheres differ: it casts afresh
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::SetScene(const segrc::Scene* scene)
{
  if (scene == this->Scene)
  {
    return;
  }
  this->Scene = scene;
  // vtkVolume renders only a mapper with an input, so the grey image becomes one: a
  // vtkImageData over the volume's own buffer (not copied, not freed by VTK).
  if (scene && !scene->Image().Empty())
  {
    this->SetInputData(segrc::ImageDataOverVolume(scene->Image()));
  }
  else
  {
    this->SetInputData(static_cast<vtkImageData*>(nullptr));
  }
  this->Modified();
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::SetDisplayState(const segrc::DisplayState& display)
{
  display.Validate();
  if (display != this->Display)
  {
    this->Display = display;
    // Not counted as a scene change: a kept frame knows its display state.
    this->Superclass::Modified();
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::SetPieces(const segrc::Slab* slab, segrc::PixelExchange* exchange)
{
  const bool on = slab != nullptr && exchange != nullptr;
  if ((on ? slab : nullptr) != this->Slab || (on ? exchange : nullptr) != this->Exchange)
  {
    this->Slab = on ? slab : nullptr;
    this->Exchange = on ? exchange : nullptr;
    this->Modified();
  }
}

//----------------------------------------------------------------------------
int vtkSegmentedRayCastMapper::FillInputPortInformation(int port, vtkInformation* info)
{
  // Without a scene there is no input; that is not an error.
  this->Superclass::FillInputPortInformation(port, info);
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::GetBounds(double bounds[6])
{
  const double* b = this->GetBounds();
  std::copy(b, b + 6, bounds);
}

//----------------------------------------------------------------------------
double* vtkSegmentedRayCastMapper::GetBounds()
{
  if (!this->Scene || this->Scene->Image().Empty())
  {
    vtkMath::UninitializeBounds(this->Bounds);
    return this->Bounds;
  }
  // The block of voxel centres, as vtkImageData reports it (of the whole study for a piece:
  // every rank must draw, and cull, the same).
  const segrc::Grid& g = this->Slab ? this->Slab->whole : this->Scene->Image().GetGrid();
  glm::dvec3 lo(1e300);
  glm::dvec3 hi(-1e300);
  for (int c = 0; c < 8; ++c)
  {
    const glm::dvec3 p = g.WorldFromIndex(
      { (c & 1) ? g.dims.x - 1 : 0, (c & 2) ? g.dims.y - 1 : 0, (c & 4) ? g.dims.z - 1 : 0 });
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  for (int a = 0; a < 3; ++a)
  {
    this->Bounds[2 * a] = lo[a];
    this->Bounds[2 * a + 1] = hi[a];
  }
  return this->Bounds;
}

//----------------------------------------------------------------------------
double vtkSegmentedRayCastMapper::ChooseSampleDistance(vtkVolume* volume,
                                                       const segrc::Camera& viewport,
                                                       bool& moving)
{
  double k = this->ImageSampleDistance;
  if (this->AutoAdjustSampleDistances)
  {
    // vtkProp's own default allocation (10 s) when no volume says otherwise.
    const double allocatedMs = 1000.0 * (volume ? volume->GetAllocatedRenderTime() : 10.0);
    if (!this->HoldsSampleDistance(allocatedMs, viewport))
    {
      k = this->SampleDistanceFor(allocatedMs, viewport.width, viewport.height);
    }
  }
  // Every rank casts the same grid (the frame is composed pixel by pixel): the coarsest any of
  // them asked for, so no rank overruns its allocation, and moving when any of them is, so
  // that every rank samples its rays at the same step. One collective per frame, as the
  // frame's own reductions are.
  if (this->Slab)
  {
    std::vector<double> agreed{ k, moving ? 1.0 : 0.0 };
    this->Exchange->AllMax(agreed);
    k = agreed[0];
    moving = agreed[1] > 0.0;
  }
  if (this->AutoAdjustSampleDistances)
  {
    // As VTK's casters do, without Modified(): the value reports the k chosen, it is not a
    // change of the mapper.
    this->ImageSampleDistance = static_cast<float>(k);
  }
  return k;
}

//----------------------------------------------------------------------------
segrc::DisplayState vtkSegmentedRayCastMapper::DisplayFor(bool moving) const
{
  // A moving frame steps along its rays at the interactive distance, as VTK's caster does while
  // its allocation is under a second; exact MIP/MinIP is stepped there too (its samples are
  // anchored to the ray, so margin drags still reuse the last frame's extremes).
  segrc::DisplayState display = this->Display;
  if (!moving || !this->AutoAdjustSampleDistances || !this->Scene || this->Scene->Image().Empty())
  {
    return display;
  }
  const double still = display.sampleStepMm > 0.0 ? display.sampleStepMm
                                                  : segrc::DefaultSampleStep(this->Scene->Image());
  const double interactive =
    this->InteractiveSampleDistance > 0.0f ? this->InteractiveSampleDistance : 2.0 * still;
  display.sampleStepMm = std::min(interactive, segrc::DisplayLimits::kMaxSampleStepMm);
  display.sampling = segrc::Sampling::Step;
  return display;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastMapper::HoldsSampleDistance(double allocatedMs,
                                                    const segrc::Camera& viewport) const
{
  // While only the margin moves, the last moving frame's grid is kept as long as that frame
  // kept to its allocation (a quarter over is noise): the same grid is what lets the next frame
  // reuse the last one and cast only the spans' new ends. A frame under 3/4 of its allocation
  // whose grid is much coarser than a fresh frame could afford (the first frame of a drag,
  // chosen from another kind of frame, or from before the view changed) gives way to that
  // finer grid, cast afresh.
  const double msDrawn = 1000.0 * this->TimeToDraw;
  if (allocatedMs >= 1000.0 || !this->Coarse.valid || this->Slab || msDrawn > 1.25 * allocatedMs)
  {
    return false;
  }
  const segrc::Camera grid = GridCamera(viewport, this->ImageSampleDistance);
  if (Compare(this->Coarse.key, this->KeyFor(grid, this->HasOpaqueDepth, true)) !=
        FrameChange::MarginOnly ||
      !this->MarginsGrow(this->Coarse.key.display))
  {
    return false;
  }
  return msDrawn > 0.75 * allocatedMs ||
         this->SampleDistanceFor(allocatedMs, viewport.width, viewport.height) >
           0.8 * this->ImageSampleDistance;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastMapper::MarginsGrow(const segrc::DisplayState& kept) const
{
  // Only growing margins let a frame reuse the kept extremes; a shrinking one is cast afresh,
  // at a fresh frame's cost, so its grid is chosen anew.
  for (std::size_t o = 0; o < this->Scene->Objects().size(); ++o)
  {
    if (this->Display.LabelMarginOf(o) < kept.LabelMarginOf(o) ||
        this->Display.TubeFactorOf(o) < kept.TubeFactorOf(o))
    {
      return false;
    }
  }
  return true;
}

//----------------------------------------------------------------------------
double vtkSegmentedRayCastMapper::SampleDistanceFor(double allocatedMs, int width, int height) const
{
  const double lo = this->MinimumImageSampleDistance;
  const double hi = std::max(lo, static_cast<double>(this->MaximumImageSampleDistance));
  // A new grid is cast afresh: its cost is a fresh frame's, not that of the reusing frames of a
  // margin drag, which cost a fraction of it; and a moving frame's (stepped at the interactive
  // step, on cells) when one was measured, else a still one's.
  const FrameCosts& costs = this->CostsFor(allocatedMs < 1000.0);
  const FrameCost& cost = costs.fresh.measured ? costs.fresh : costs.last;
  const double msPerPixel = FreshMsPerPixel(costs);
  if (!cost.measured)
  {
    // Nothing measured yet: a still frame measures the full cost; a moving one starts in the
    // middle of the range and is corrected from the next frame on.
    return allocatedMs >= 1000.0 ? lo : 0.5 * (lo + hi);
  }
  const double forPixels = allocatedMs - cost.fixedMs;
  if (forPixels <= 0.0)
  {
    return hi; // the part that does not shrink already takes the allocation
  }
  if (msPerPixel <= 0.0)
  {
    return lo;
  }
  // The frame's pixel part goes with the grid's pixels, (W/k) (H/k). While moving (an
  // allocation under a second, VTK's own line between interactive and still renders) a frame
  // takes at most twice the grid pixels of the one before: one frame that ran fast (the
  // machine's noise, a view that happened to be cheap) then costs at most about twice the
  // budget, where it could otherwise ask for the full viewport; going coarser is never held
  // back.
  double gridPixels = forPixels / msPerPixel;
  if (allocatedMs < 1000.0)
  {
    gridPixels = std::min(gridPixels,
                          2.0 * static_cast<double>(this->LastGridSize[0]) *
                            static_cast<double>(this->LastGridSize[1]));
  }
  const double viewportPixels = static_cast<double>(width) * static_cast<double>(height);
  return std::clamp(std::sqrt(viewportPixels / gridPixels), lo, hi);
}

//----------------------------------------------------------------------------
const vtkSegmentedRayCastMapper::FrameCosts& vtkSegmentedRayCastMapper::CostsFor(bool moving) const
{
  const FrameCosts& own = this->Costs[moving ? 1 : 0];
  return own.last.measured ? own : this->Costs[moving ? 0 : 1];
}

//----------------------------------------------------------------------------
double vtkSegmentedRayCastMapper::FreshMsPerPixel(const FrameCosts& costs)
{
  // A fresh frame's cost per grid pixel now. After frames that reused the last fresh one (a
  // growing margin) that fresh frame's cost is out of date: its margin was smaller, and the
  // turn-back frame of a drag, cast afresh on a grid chosen from it, ran to twice the budget.
  // So the z-buffer's part is the last frame's (every frame rebuilds it), and the rest is the
  // fresh frame's grown with the spans a fresh cast would walk.
  if (!costs.fresh.measured || !costs.last.measured)
  {
    return costs.fresh.measured ? costs.fresh.msPerPixel : costs.last.msPerPixel;
  }
  const FrameCost& fresh = costs.fresh;
  const double growth =
    fresh.spanPerPixel > 0.0 ? costs.last.spanPerPixel / fresh.spanPerPixel : 1.0;
  const double rest = std::max(0.0, fresh.msPerPixel - fresh.zbufMsPerPixel);
  return costs.last.zbufMsPerPixel + rest * growth;
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::MapGridPixels(int width, int height, const segrc::Camera& grid)
{
  // Viewport pixel x shows the grid pixel its centre x + 0.5 falls in, floor((x + 0.5) gw / W),
  // in integers so that the blend, the depth and the pick agree exactly.
  auto map = [](std::vector<int>& cells, int n, int gridN)
  {
    cells.resize(static_cast<std::size_t>(n));
    for (int x = 0; x < n; ++x)
    {
      cells[static_cast<std::size_t>(x)] =
        static_cast<int>((2LL * x + 1) * gridN / (2LL * static_cast<long long>(n)));
    }
  };
  map(this->GridColumn, width, grid.width);
  map(this->GridRow, height, grid.height);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastMapper::CaptureDepth(vtkRenderer* renderer,
                                             const segrc::Camera& viewport,
                                             const segrc::Camera& grid)
{
  // As vtkFixedPointVolumeRayCastMapper does: only when opaque props were drawn before us.
  if (!this->ComposeWithGeometry || renderer->GetNumberOfPropsRendered() == 0)
  {
    return false;
  }
  // Only where something can be drawn: the grid rectangle of the drawn objects' box (in block
  // mode, the image block's), read on every viewport pixel those grid pixels are shown on.
  // Elsewhere no sphere and no ray exists, so the depth there is never read and is left at
  // +infinity; reading it back from the window would cost as much as the frame's own rays at a
  // small margin.
  const segrc::Bounds box = this->Display.mode == segrc::RenderMode::Block
                              ? segrc::GridBounds(this->Scene->Image().GetGrid())
                              : this->Scene->DrawnBounds(this->Display);
  const Rect cells = ScreenRect(grid, box);
  const bool full = grid.width == viewport.width && grid.height == viewport.height;
  std::vector<float>& depth = full ? this->OpaqueDepth : this->GridDepth;
  depth.assign(static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height),
               std::numeric_limits<float>::infinity());
  this->DepthRect = { 0, 0, -1, -1 }; // nothing read yet
  if (cells.Empty())
  {
    return true;
  }
  const Rect read = this->ShowingCells(cells);
  if (!this->ReadDepth(renderer, viewport, read.x0, read.y0, read.x1, read.y1))
  {
    return false;
  }
  if (full)
  {
    this->ViewportDepth(depth);
  }
  else
  {
    this->DownsampleDepth(grid);
  }
  return true;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastMapper::ReadDepth(vtkRenderer* renderer,
                                          const segrc::Camera& viewport,
                                          int x0,
                                          int y0,
                                          int x1,
                                          int y1)
{
  const int w = x1 - x0 + 1;
  const int h = y1 - y0 + 1;
  this->ZBuffer.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  const int wx = this->LastOrigin[0] + x0;
  const int wy = this->LastOrigin[1] + y0;
  if (!renderer->GetRenderWindow()->GetZbufferData(
        wx, wy, wx + w - 1, wy + h - 1, this->ZBuffer.data()))
  {
    return false;
  }
  segrc::ViewDepthFromZBuffer(
    viewport, this->ZBuffer.data(), this->ZBuffer.size(), this->RectDepth);
  this->DepthRect = { x0, y0, x1, y1 };
  return true;
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::ViewportDepth(std::vector<float>& depth) const
{
  const Rect rect{ this->DepthRect[0], this->DepthRect[1], this->DepthRect[2], this->DepthRect[3] };
  depth.assign(static_cast<std::size_t>(this->LastCamera.width) *
                 static_cast<std::size_t>(this->LastCamera.height),
               std::numeric_limits<float>::infinity());
  if (rect.Empty())
  {
    return;
  }
  const int w = rect.x1 - rect.x0 + 1;
  for (int y = rect.y0; y <= rect.y1; ++y)
  {
    std::copy_n(this->RectDepth.data() + static_cast<std::size_t>(y - rect.y0) * w,
                w,
                depth.data() + static_cast<std::size_t>(y) * this->LastCamera.width + rect.x0);
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::DownsampleDepth(const segrc::Camera& grid)
{
  // A grid pixel's colour is shown on every viewport pixel it covers, so it takes the nearest
  // opaque depth among them: its ray then stops at the nearest surface anywhere under it, and
  // the volume is never drawn over a surface that hides it at any viewport pixel. The cost is
  // on the other side of a silhouette of a surface in front: a grid pixel the silhouette
  // crosses is cut for all its viewport pixels, so the volume there may stop up to one grid
  // pixel short of the surface's edge. The farthest depth would instead draw the volume over
  // the front surface there, and a mean would stop rays at a depth where nothing is.
  const Rect rect{ this->DepthRect[0], this->DepthRect[1], this->DepthRect[2], this->DepthRect[3] };
  const int w = rect.x1 - rect.x0 + 1;
  for (int y = rect.y0; y <= rect.y1; ++y)
  {
    const float* row = this->RectDepth.data() + static_cast<std::size_t>(y - rect.y0) * w;
    float* cells = this->GridDepth.data() +
                   static_cast<std::size_t>(this->GridRow[static_cast<std::size_t>(y)]) *
                     static_cast<std::size_t>(grid.width);
    for (int x = rect.x0; x <= rect.x1; ++x)
    {
      float& cell = cells[this->GridColumn[static_cast<std::size_t>(x)]];
      cell = std::min(cell, row[x - rect.x0]);
    }
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  if (!this->Scene || this->Scene->Image().Empty())
  {
    return;
  }
  const Clock::time_point start = Clock::now();
  vtkRenderWindow* window = renderer->GetRenderWindow();

  // Phase 1: the camera and viewport as VTK has them now, and the grid of this frame's k (in
  // pieces mode agreed on by every rank, before anything could make one rank stop early).
  int width = 0;
  int height = 0;
  renderer->GetTiledSizeAndOrigin(&width, &height, &this->LastOrigin[0], &this->LastOrigin[1]);
  if (width <= 0 || height <= 0)
  {
    return;
  }
  const segrc::Camera viewport = segrc::CameraFromVtk(renderer->GetActiveCamera(), width, height);
  bool moving = Moving(volume);
  const segrc::Camera grid =
    GridCamera(viewport, this->ChooseSampleDistance(volume, viewport, moving));
  const bool full = grid.width == width && grid.height == height;
  this->LastCamera = viewport;
  this->LastGridCamera = grid;
  this->MapGridPixels(width, height, grid);
  if (window && window->CheckAbortStatus())
  {
    return;
  }

  // Phase 2: the depth of the opaque geometry drawn so far, on the grid.
  this->HasOpaqueDepth = !this->Slab && this->CaptureDepth(renderer, viewport, grid);
  const std::vector<float>* opaque =
    this->HasOpaqueDepth ? (full ? &this->OpaqueDepth : &this->GridDepth) : nullptr;
  if (window && window->CheckAbortStatus())
  {
    return;
  }

  // Phase 3: the core renders, on the grid.
  double scaledMs = 0.0;
  if (!this->RenderCore(grid, full, moving, opaque, scaledMs) ||
      (window && window->CheckAbortStatus()))
  {
    return;
  }

  // Phase 4: over the frame (occlusion was resolved per pixel above), stretched to the viewport.
  // Only the viewport pixels that show a drawn grid pixel are stretched and drawn.
  std::vector<std::uint8_t>& colours = full ? this->Rgba : this->GridRgba;
  this->ShowOnlyBand(colours, grid.width, grid.height);
  const Rect drawn = this->ShowingCells(DrawnCells(colours, grid.width, grid.height));
  if (!full)
  {
    this->StretchToViewport(width, height, grid.width, drawn);
  }
  this->BlendOver(window, width, height, drawn);

  // Phase 5: what this frame cost, for the next frame's k (and, as VTK's mappers report it,
  // for VTK: TimeToDraw, in seconds). The rest of the window's frame is added when it ends.
  const double totalMs = MsBetween(start, Clock::now());
  this->TimeToDraw = 1e-3 * totalMs;
  FrameCosts& costs = this->Costs[moving ? 1 : 0];
  FrameCost& cost = costs.last;
  cost.measured = true;
  cost.gridPixels = static_cast<double>(grid.width) * static_cast<double>(grid.height);
  cost.msPerPixel = scaledMs / cost.gridPixels;
  cost.fixedMs = std::max(0.0, totalMs - scaledMs);
  const segrc::FrameStats& stats = this->Last->frame->stats;
  cost.zbufMsPerPixel = stats.rasterMs / cost.gridPixels;
  cost.spanPerPixel = stats.spanMm / cost.gridPixels;
  this->FrameFresh = this->Last && this->Last->frame && this->Last->frame->stats.reusedPixels == 0;
  if (this->FrameFresh)
  {
    costs.fresh = cost;
  }
  this->FrameMoving = moving;
  this->WatchWindow(window);
  this->FrameOpen = window != nullptr;
  this->FrameStart = start;
  this->FrameScaledMs = scaledMs;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastMapper::RenderCore(const segrc::Camera& grid,
                                           bool full,
                                           bool moving,
                                           const std::vector<float>* opaque,
                                           double& scaledMs)
{
  Slot& slot = full && !moving ? this->Full : this->Coarse;
  ++this->Renders;
  if (&slot == &this->Coarse && !this->Slab)
  {
    // Grids change size with k: reserved for the viewport, growing takes no new memory.
    slot.renderer.Reserve(this->LastCamera.width, this->LastCamera.height);
    this->GridRgba.reserve(4 * static_cast<std::size_t>(this->LastCamera.width) *
                           static_cast<std::size_t>(this->LastCamera.height));
  }
  slot.valid = false;
  slot.renderer.SetCoarseSpheres(moving && this->CoarseSpheresWhileMoving);
  const segrc::DisplayState display = this->DisplayFor(moving);
  try
  {
    const Clock::time_point start = Clock::now();
    slot.frame = this->Slab
                   ? &slot.pieces.Render(*this->Scene, *this->Slab, grid, display, *this->Exchange)
                   : &slot.renderer.Render(*this->Scene, grid, display, opaque);
    const Clock::time_point cast = Clock::now();
    segrc::ToRgba8(*slot.frame,
                   *this->Scene,
                   this->Display.window,
                   this->Display.level,
                   full ? this->Rgba : this->GridRgba,
                   this->Display.tint);
    // What shrinks with the grid: all but the gathering of the spheres (which depends on the
    // objects and margins alone).
    scaledMs = MsBetween(start, cast) - slot.frame->stats.gatherMs + MsBetween(cast, Clock::now());
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "rendering failed: " << e.what());
    return false;
  }
  slot.key = this->KeyFor(grid, opaque != nullptr, moving);
  slot.render = this->Renders;
  slot.valid = true;
  this->Last = &slot;
  this->LastGridSize[0] = grid.width;
  this->LastGridSize[1] = grid.height;
  return true;
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::ShowOnlyBand(std::vector<std::uint8_t>& rgba,
                                             int gridWidth,
                                             int gridHeight)
{
  // A rank of a split study shows only its band of rows (the others transparent): every rank
  // holds the whole frame, and a parallel view composites the ranks' windows in order, each
  // pixel then coming from one rank alone. The bands split the grid's rows, so once stretched
  // they still split the viewport's.
  if (!this->Slab || this->Exchange->Ranks() <= 1)
  {
    return;
  }
  const int ranks = this->Exchange->Ranks();
  const int rank = this->Exchange->Rank();
  const auto band0 = static_cast<std::size_t>(static_cast<long>(gridHeight) * rank / ranks);
  const auto band1 = static_cast<std::size_t>(static_cast<long>(gridHeight) * (rank + 1) / ranks);
  const auto row = static_cast<std::size_t>(gridWidth) * 4;
  std::fill(rgba.begin(), rgba.begin() + band0 * row, std::uint8_t(0));
  std::fill(rgba.begin() + band1 * row, rgba.end(), std::uint8_t(0));
}

//----------------------------------------------------------------------------
Rect vtkSegmentedRayCastMapper::ShowingCells(const Rect& cells) const
{
  if (cells.Empty())
  {
    return {};
  }
  return { FirstShowing(this->GridColumn, cells.x0),
           FirstShowing(this->GridRow, cells.y0),
           LastShowing(this->GridColumn, cells.x1),
           LastShowing(this->GridRow, cells.y1) };
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::StretchToViewport(int width,
                                                  int height,
                                                  int gridWidth,
                                                  const Rect& drawn)
{
  // Nearest: each viewport pixel takes its grid pixel's colour whole (no blur across an
  // object's edge, and what a pixel shows is what its pick returns). Rows that show the same
  // grid row are copies of the one before. Only the pixels in `drawn` are written: no other
  // pixel is drawn.
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  this->Rgba.resize(row * static_cast<std::size_t>(height));
  const std::size_t x0 = 4 * static_cast<std::size_t>(std::max(drawn.x0, 0));
  const std::size_t span =
    drawn.Empty() ? 0 : 4 * static_cast<std::size_t>(drawn.x1 - drawn.x0 + 1);
  for (int y = drawn.y0; y <= drawn.y1; ++y)
  {
    std::uint8_t* out = this->Rgba.data() + static_cast<std::size_t>(y) * row;
    const int cellRow = this->GridRow[static_cast<std::size_t>(y)];
    if (y > drawn.y0 && cellRow == this->GridRow[static_cast<std::size_t>(y) - 1])
    {
      std::memcpy(out + x0, out + x0 - row, span);
      continue;
    }
    const std::uint8_t* cells =
      this->GridRgba.data() + static_cast<std::size_t>(cellRow) * gridWidth * 4;
    for (int x = drawn.x0; x <= drawn.x1; ++x)
    {
      std::memcpy(out + 4 * static_cast<std::size_t>(x),
                  cells +
                    4 * static_cast<std::size_t>(this->GridColumn[static_cast<std::size_t>(x)]),
                  4);
    }
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::BlendOver(vtkRenderWindow* window,
                                          int width,
                                          int height,
                                          const Rect& drawn)
{
  if (drawn.Empty())
  {
    return;
  }
  // With OpenGL the frame goes to the window as a texture drawn 1:1 at pixel centres (so each
  // pixel is exactly its own ray: no filtering can smear an edge) and is blended there with
  // premultiplied "over", out = src + (1 - src.a) dst: no read-back of the window's pixels,
  // which cost more than the blend. The whole viewport is uploaded, so the texture keeps its
  // size from frame to frame (a rectangle that changed size each frame made the driver
  // reallocate, and memory crept up), but only the drawn rectangle of it is drawn: Mesa's
  // llvmpipe spent about 3 ms of an 800x800 window's frame blending the transparent rest. A
  // grid frame was stretched to the viewport above, for the same reason and because OpenGL's
  // own stretch of a texture (vtkTextureObject::CopyToFrameBuffer) maps texel centres to the
  // viewport's edges, half a grid pixel off the grid's camera there. The same goes for
  // vtkRayCastImageDisplayHelper, which is not used.
  if (auto* gl = vtkOpenGLRenderWindow::SafeDownCast(window))
  {
    this->DrawOver(gl, width, height, drawn);
    return;
  }
  // Any other window: read its pixels, blend here, write them back.
  const int x0 = this->LastOrigin[0] + drawn.x0;
  const int y0 = this->LastOrigin[1] + drawn.y0;
  const int w = drawn.x1 - drawn.x0 + 1;
  const int h = drawn.y1 - drawn.y0 + 1;
  this->Under->SetNumberOfComponents(4);
  window->GetRGBACharPixelData(x0, y0, x0 + w - 1, y0 + h - 1, 0, this->Under);
  unsigned char* under = this->Under->GetPointer(0);
  for (int y = 0; y < h; ++y)
  {
    const std::uint8_t* src =
      this->Rgba.data() + 4 * (static_cast<std::size_t>(y + drawn.y0) * width + drawn.x0);
    unsigned char* dst = under + 4 * static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x)
    {
      const unsigned a = src[4 * x + 3];
      for (int k = 0; a != 0 && k < 4; ++k)
      {
        const unsigned d = dst[4 * x + k];
        dst[4 * x + k] = static_cast<unsigned char>(
          std::min(255u, src[4 * x + k] + (d * (255u - a) + 127u) / 255u));
      }
    }
  }
  window->SetRGBACharPixelData(x0, y0, x0 + w - 1, y0 + h - 1, this->Under, 0, 0);
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::DrawOver(vtkOpenGLRenderWindow* gl,
                                         int width,
                                         int height,
                                         const Rect& drawn)
{
  // What vtkOpenGLRenderWindow::SetRGBACharPixelData does (to the back buffer, blending), with
  // its generic DrawPixels to draw only part of the texture; each state is restored.
  gl->MakeCurrent();
  vtkOpenGLState* state = gl->GetState();
  vtkOpenGLState::ScopedglBlendFuncSeparate savedBlend(state);
  vtkOpenGLState::ScopedglEnableDisable savedBlending(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable savedDepthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglDepthMask savedDepthMask(state);
  state->PushDrawFramebufferBinding();
  if (vtkOpenGLFramebufferObject* target = gl->GetRenderFramebuffer())
  {
    target->Bind(GL_DRAW_FRAMEBUFFER);
    target->ActivateDrawBuffer(0);
  }
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  const int x0 = this->LastOrigin[0];
  const int y0 = this->LastOrigin[1];
  gl->DrawPixels(x0 + drawn.x0,
                 y0 + drawn.y0,
                 x0 + drawn.x1,
                 y0 + drawn.y1,
                 drawn.x0,
                 drawn.y0,
                 drawn.x1,
                 drawn.y1,
                 width,
                 height,
                 4,
                 VTK_UNSIGNED_CHAR,
                 this->Rgba.data());
  state->PopDrawFramebufferBinding();
}

//----------------------------------------------------------------------------
vtkSegmentedRayCastMapper::FrameKey vtkSegmentedRayCastMapper::KeyFor(const segrc::Camera& camera,
                                                                      bool opaque,
                                                                      bool moving) const
{
  return FrameKey{ camera, this->DisplayFor(moving), this->SceneChanges, opaque };
}

//----------------------------------------------------------------------------
vtkSegmentedRayCastMapper::FrameChange vtkSegmentedRayCastMapper::Compare(const FrameKey& kept,
                                                                          const FrameKey& next)
{
  if (!SameCamera(kept.camera, next.camera) || kept.sceneChanges != next.sceneChanges ||
      kept.opaque || next.opaque)
  {
    return FrameChange::Other;
  }
  const unsigned changes = kept.display.Changes(next.display);
  if (changes == 0)
  {
    return FrameChange::None;
  }
  if ((changes & ~unsigned(segrc::kMarginField | segrc::kOverridesField)) != 0)
  {
    return FrameChange::Other;
  }
  return SameButMargins(kept.display.objects, next.display.objects) ? FrameChange::MarginOnly
                                                                    : FrameChange::Other;
}

//----------------------------------------------------------------------------
const segrc::Frame* vtkSegmentedRayCastMapper::FullFrameForPick() const
{
  // The kept full frame, when it is the last render's (or a pick's since) or shows what a full
  // render would now.
  const bool current =
    this->Full.valid &&
    (this->Full.render == this->Renders ||
     Compare(this->Full.key, this->KeyFor(this->LastCamera, this->HasOpaqueDepth, false)) ==
       FrameChange::None);
  if (current)
  {
    return this->Full.frame;
  }
  // Otherwise it is rendered now, with the opaque depth of the last render. A piece's frame
  // takes every rank, which one rank's pick cannot ask for.
  if (this->Slab || !this->Scene || this->Scene->Image().Empty() || this->Renders == 0)
  {
    return nullptr;
  }
  std::vector<float> opaque;
  if (this->HasOpaqueDepth)
  {
    this->ViewportDepth(opaque);
  }
  try
  {
    this->Full.frame = &this->Full.renderer.Render(
      *this->Scene, this->LastCamera, this->Display, this->HasOpaqueDepth ? &opaque : nullptr);
  }
  catch (const std::exception&)
  {
    this->Full.valid = false;
    return nullptr;
  }
  this->Full.key = this->KeyFor(this->LastCamera, this->HasOpaqueDepth, false);
  this->Full.render = this->Renders;
  this->Full.valid = true;
  return this->Full.frame;
}

//----------------------------------------------------------------------------
segrc::PickResult vtkSegmentedRayCastMapper::PickDisplay(int x, int y) const
{
  const int px = x - this->LastOrigin[0];
  const int py = y - this->LastOrigin[1];
  if (const segrc::Frame* full = this->FullFrameForPick())
  {
    return segrc::Pick(*full, this->LastCamera, px, py);
  }
  // Pieces mode at k > 1: the grid pixel shown there.
  if (!this->Last || px < 0 || py < 0 || px >= static_cast<int>(this->GridColumn.size()) ||
      py >= static_cast<int>(this->GridRow.size()))
  {
    return segrc::PickResult{};
  }
  return segrc::Pick(*this->Last->frame,
                     this->LastGridCamera,
                     this->GridColumn[static_cast<std::size_t>(px)],
                     this->GridRow[static_cast<std::size_t>(py)]);
}

//----------------------------------------------------------------------------
const segrc::Frame& vtkSegmentedRayCastMapper::GetLastFrame() const
{
  return this->Last && this->Last->valid ? *this->Last->frame : this->Full.renderer.LastFrame();
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::ReleaseGraphicsResources(vtkWindow*)
{
  // No graphics resources: the frame is blended into the window's pixels on the CPU.
}
