#include "vtkSegmentedRayCastMapper.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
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
// A rectangle of viewport pixels, inclusive; empty when x1 < x0.
struct Rect
{
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool Empty() const { return x1 < x0 || y1 < y0; }
};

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
} // namespace

//----------------------------------------------------------------------------
vtkSegmentedRayCastMapper::vtkSegmentedRayCastMapper() = default;

//----------------------------------------------------------------------------
vtkSegmentedRayCastMapper::~vtkSegmentedRayCastMapper() = default;

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Scene: " << this->Scene << "\n"
     << indent << "Display: " << segrc::FormatPanelLine(this->Display) << ", window/level "
     << this->Display.window << " / " << this->Display.level << "\n"
     << indent << "ComposeWithGeometry: " << this->ComposeWithGeometry << "\n";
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
    this->Modified();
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
bool vtkSegmentedRayCastMapper::CaptureDepth(vtkRenderer* renderer, const segrc::Camera& camera)
{
  // As vtkFixedPointVolumeRayCastMapper does: only when opaque props were drawn before us.
  if (!this->ComposeWithGeometry || renderer->GetNumberOfPropsRendered() == 0)
  {
    return false;
  }
  // Only where something can be drawn: the viewport rectangle of the drawn objects' box (in
  // block mode, the image block's). Elsewhere no sphere and no ray exists, so the depth there is
  // never read and is left at +infinity; reading it back from the window would cost as much as
  // the frame's own rays at a small margin.
  const segrc::Bounds box = this->Display.mode == segrc::RenderMode::Block
                              ? segrc::GridBounds(this->Scene->Image().GetGrid())
                              : this->Scene->DrawnBounds(this->Display);
  const Rect rect = ScreenRect(camera, box);
  const std::size_t count =
    static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height);
  this->OpaqueDepth.assign(count, std::numeric_limits<float>::infinity());
  if (rect.Empty())
  {
    return true;
  }
  const int w = rect.x1 - rect.x0 + 1;
  const int h = rect.y1 - rect.y0 + 1;
  this->ZBuffer.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  const int x0 = this->LastOrigin[0] + rect.x0;
  const int y0 = this->LastOrigin[1] + rect.y0;
  if (!renderer->GetRenderWindow()->GetZbufferData(
        x0, y0, x0 + w - 1, y0 + h - 1, this->ZBuffer.data()))
  {
    return false;
  }
  segrc::ViewDepthFromZBuffer(camera, this->ZBuffer.data(), this->ZBuffer.size(), this->RectDepth);
  for (int y = 0; y < h; ++y)
  {
    std::copy_n(this->RectDepth.data() + static_cast<std::size_t>(y) * w,
                w,
                this->OpaqueDepth.data() + static_cast<std::size_t>(rect.y0 + y) * camera.width +
                  rect.x0);
  }
  return true;
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  if (!this->Scene || this->Scene->Image().Empty())
  {
    return;
  }
  vtkRenderWindow* window = renderer->GetRenderWindow();

  // Phase 1: the camera and viewport as VTK has them now.
  int width = 0;
  int height = 0;
  renderer->GetTiledSizeAndOrigin(&width, &height, &this->LastOrigin[0], &this->LastOrigin[1]);
  if (width <= 0 || height <= 0)
  {
    return;
  }
  const segrc::Camera camera = segrc::CameraFromVtk(renderer->GetActiveCamera(), width, height);
  this->LastCamera = camera;
  if (window && window->CheckAbortStatus())
  {
    return;
  }

  // Phase 2: the depth of the opaque geometry drawn so far.
  const std::vector<float>* opaque =
    !this->Slab && this->CaptureDepth(renderer, camera) ? &this->OpaqueDepth : nullptr;
  if (window && window->CheckAbortStatus())
  {
    return;
  }

  // Phase 3: the core renders.
  try
  {
    this->Last =
      this->Slab
        ? &this->Pieces.Render(*this->Scene, *this->Slab, camera, this->Display, *this->Exchange)
        : &this->Renderer.Render(*this->Scene, camera, this->Display, opaque);
    segrc::ToRgba8(
      *this->Last, *this->Scene, this->Display.window, this->Display.level, this->Rgba);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "rendering failed: " << e.what());
    return;
  }
  if (window && window->CheckAbortStatus())
  {
    return;
  }

  // A rank of a split study shows only its band of rows (the others transparent): every rank
  // holds the whole frame, and a parallel view composites the ranks' windows in order, each
  // pixel then coming from one rank alone.
  if (this->Slab && this->Exchange->Ranks() > 1)
  {
    const int ranks = this->Exchange->Ranks();
    const int rank = this->Exchange->Rank();
    const auto band0 = static_cast<std::size_t>(static_cast<long>(height) * rank / ranks);
    const auto band1 = static_cast<std::size_t>(static_cast<long>(height) * (rank + 1) / ranks);
    const auto row = static_cast<std::size_t>(width) * 4;
    std::fill(this->Rgba.begin(), this->Rgba.begin() + band0 * row, std::uint8_t(0));
    std::fill(this->Rgba.begin() + band1 * row, this->Rgba.end(), std::uint8_t(0));
  }

  // Phase 4: over the frame (occlusion was resolved per pixel above).
  (void)volume;
  this->BlendOver(window, width, height);
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::BlendOver(vtkRenderWindow* window, int width, int height)
{
  if (this->GetLastFrame().stats.markedPixels == 0)
  {
    return;
  }
  const int x0 = this->LastOrigin[0];
  const int y0 = this->LastOrigin[1];
  // With OpenGL the frame goes to the window as a texture drawn 1:1 at pixel centres (so each
  // pixel is exactly its own ray: no filtering can smear an edge) and is blended there with
  // premultiplied "over", out = src + (1 - src.a) dst: no read-back of the window's pixels,
  // which cost more than the blend. The whole viewport goes, so the texture keeps its size from
  // frame to frame (a rectangle that changed size each frame made the driver reallocate, and
  // memory crept up). vtkRayCastImageDisplayHelper is not used: its texture's texel centres
  // drift by up to half a pixel across the viewport.
  if (auto* gl = vtkOpenGLRenderWindow::SafeDownCast(window))
  {
    vtkOpenGLState* state = gl->GetState();
    vtkOpenGLState::ScopedglBlendFuncSeparate savedBlend(state);
    vtkOpenGLState::ScopedglEnableDisable savedEnable(state, GL_BLEND);
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl->SetRGBACharPixelData(
      x0, y0, x0 + width - 1, y0 + height - 1, this->Rgba.data(), 0, /*blend=*/1);
    return;
  }
  // Any other window: read its pixels, blend here, write them back.
  this->Under->SetNumberOfComponents(4);
  window->GetRGBACharPixelData(x0, y0, x0 + width - 1, y0 + height - 1, 0, this->Under);
  unsigned char* under = this->Under->GetPointer(0);
  const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  for (std::size_t p = 0; p < count; ++p)
  {
    const unsigned a = this->Rgba[4 * p + 3];
    if (a == 0)
    {
      continue;
    }
    for (std::size_t k = 0; k < 4; ++k)
    {
      const unsigned src = this->Rgba[4 * p + k];
      const unsigned dst = under[4 * p + k];
      under[4 * p + k] =
        static_cast<unsigned char>(std::min(255u, src + (dst * (255u - a) + 127u) / 255u));
    }
  }
  window->SetRGBACharPixelData(x0, y0, x0 + width - 1, y0 + height - 1, this->Under, 0, 0);
}

//----------------------------------------------------------------------------
segrc::PickResult vtkSegmentedRayCastMapper::PickDisplay(int x, int y) const
{
  return segrc::Pick(
    this->GetLastFrame(), this->LastCamera, x - this->LastOrigin[0], y - this->LastOrigin[1]);
}

//----------------------------------------------------------------------------
const segrc::Frame& vtkSegmentedRayCastMapper::GetLastFrame() const
{
  return this->Last ? *this->Last : this->Renderer.LastFrame();
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastMapper::ReleaseGraphicsResources(vtkWindow*)
{
  // No graphics resources: the frame is blended into the window's pixels on the CPU.
}
