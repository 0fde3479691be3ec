#pragma once
/// @file vtkSegmentedRayCastMapper.h

#include <array>
#include <chrono>
#include <memory>
#include <vector>

#include <vtkCallbackCommand.h>
#include <vtkNew.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolumeMapper.h>
#include <vtkWeakPointer.h>

// VTK's Python wrapper sees only the VTK-facing part: parsing the core's headers (GLM's above
// all) would take it minutes, and it cannot wrap their types anyway.
#ifndef __VTK_WRAP__
#include "PieceRendering.h"
#include "Renderer.h"
#endif
#include "segrc_rendering_export.h"

class vtkOpenGLRenderWindow;
class vtkRenderWindow;

/**
 * @class vtkSegmentedRayCastMapper
 * @brief Renders a segrc::Scene (ray casting only through segmented objects) into any VTK
 * renderer, composed by depth with the opaque geometry drawn before it.
 *
 * Render() is a list of phases: read the vtkCamera and viewport as they are; capture the depth
 * buffer of the opaque props already rendered (surfaces, image slices) and turn it into view
 * depth, which ends every ray and hides every sphere behind it; render through the core; blend the
 * result over the frame's pixels (premultiplied alpha, pixel for pixel). So volume-rendered pixels
 * behind a surface are hidden, those in front are composited over it, and a partially opaque object
 * (its colour's alpha below 1, or alpha compositing) lets the surfaces behind it show.
 *
 * The scene is not owned and is read at each render; call Modified() after changing it. The
 * volume's own matrix is not applied (the scene is in world coordinates). MIP/MinIP pixels are
 * grey through the window/level, tinted with the object's colour, at the object colour's alpha.
 *
 * A frame budget, as VTK's ray casters keep one: with AutoAdjustSampleDistances on, each render
 * reads the volume's allocated render time (what vtkRenderer hands it from the window's
 * DesiredUpdateRate: VTK's interactor asks for 15 frames a second while the user moves and
 * 0.0001 at rest) and casts one ray per k x k pixels, k (the image sample distance) chosen from
 * what the frames before it cost. The frame is cast through a camera of round(W/k) x round(H/k)
 * pixels with the same view (the z-buffer and the rays run on that grid) and shown stretched
 * over the viewport, each viewport pixel taking the grid pixel its centre falls in (nearest, so
 * every pixel shows one ray's colour, and picks what it shows). At rest the allocation is huge,
 * k is the minimum (1), and the frame is the core's own, bit for bit.
 *
 * @sa segrc::FrameRenderer, vtkFixedPointVolumeRayCastMapper
 */
class SEGRC_RENDERING_EXPORT vtkSegmentedRayCastMapper : public vtkVolumeMapper
{
public:
  static vtkSegmentedRayCastMapper* New();
  vtkTypeMacro(vtkSegmentedRayCastMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The scene to draw (not owned; nullptr draws nothing). Its grey image also becomes the
  /// mapper's input, as a vtkImageData over the same buffer (no copy).
#ifndef __VTK_WRAP__
  void SetScene(const segrc::Scene* scene);
  const segrc::Scene* GetScene() const
  {
    return this->Scene;
  }

  /// How to draw (mode, compositing, dilation, sampling, window/level, transfer functions); the
  /// camera is taken from the renderer. Whoever owns the state (the module's logic) sets it when
  /// it changes; the mapper reads it at each render and copies nothing per frame. Throws
  /// segrc::Error, changing nothing, for a state out of its limits.
  void SetDisplayState(const segrc::DisplayState& display);
  const segrc::DisplayState& GetDisplayState() const
  {
    return this->Display;
  }

  /// Renders one rank's piece of a split study (segrc::PieceRenderer) instead: the scene is
  /// the rank's piece, `slab` says which (not owned), and the frame is composed with the other
  /// ranks' through `exchange` (not owned), so every rank's mapper must render the same frames in
  /// the same order (ParaView's parallel render views do). The bounds become the whole study's.
  /// Opaque geometry is not composed in this mode (each rank has only its own). nullptr for
  /// either goes back to whole scenes.
  void SetPieces(const segrc::Slab* slab, segrc::PixelExchange* exchange);

  /// A rectangle of pixels (x0, y0, x1, y1 inclusive); empty when x1 < x0 or y1 < y0.
  struct Rect
  {
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
    bool Empty() const { return x1 < x0 || y1 < y0; }
  };
#endif

  ///@{
  /// Compose with the opaque geometry of the renderer (on by default).
  vtkSetMacro(ComposeWithGeometry, bool);
  vtkGetMacro(ComposeWithGeometry, bool);
  vtkBooleanMacro(ComposeWithGeometry, bool);
  ///@}

  ///@{
  /// Choose the image sample distance from the allocated render time at each render (on by
  /// default), as vtkFixedPointVolumeRayCastMapper does: k = sqrt(P / G), P the viewport's
  /// pixels and G the grid pixels the allocation pays for, after the part of a frame that does
  /// not shrink with the grid (gathering the spheres, reading the depth buffer, showing the
  /// frame, and what the window does after the mapper until its frame ends, OpenGL drawing the
  /// frame at the swap among it), both measured on the last frame of the same kind (moving or
  /// still, which sample and draw differently; the other kind's until one was measured);
  /// clamped to [Minimum, Maximum]ImageSampleDistance.
  /// While moving (an allocation under a second) a frame casts at most twice the grid pixels of
  /// the frame before. Before any frame was measured: the minimum for an allocation of a second
  /// or more, else the middle of the range. In pieces mode the ranks cast the largest k any of
  /// them chose.
  void SetAutoAdjustSampleDistances(vtkTypeBool on);
  vtkGetMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkBooleanMacro(AutoAdjustSampleDistances, vtkTypeBool);
  ///@}

  ///@{
  /// Viewport pixels per ray along each axis: 1 casts every pixel, 2 one ray per 2 x 2 pixels; it
  /// may be fractional. Used as set when AutoAdjustSampleDistances is off; while it is on, each
  /// render sets it to the k it chose (as VTK's casters do).
  void SetImageSampleDistance(float k);
  vtkGetMacro(ImageSampleDistance, float);
  ///@}

  ///@{
  /// The range AutoAdjustSampleDistances chooses in: 1 and 10 by default, as VTK's (each 1 to
  /// 100; a minimum above the maximum wins).
  void SetMinimumImageSampleDistance(float k);
  vtkGetMacro(MinimumImageSampleDistance, float);
  void SetMaximumImageSampleDistance(float k);
  vtkGetMacro(MaximumImageSampleDistance, float);
  ///@}

  ///@{
  /// The step along the rays (mm) of moving frames (an allocation under a second) while
  /// AutoAdjustSampleDistances is on, as vtkFixedPointVolumeRayCastMapper's
  /// InteractiveSampleDistance: 0, the default, is twice the still frames' step (the display
  /// state's, or half the image's smallest spacing), VTK's own ratio (its defaults are 1 and 2).
  /// Exact MIP/MinIP is sampled in such steps while moving too (about a third of its cost;
  /// margin drags still reuse the last frame's extremes); still frames sample as the display
  /// state says. In pieces mode every rank casts a moving frame when any rank does. Negative
  /// values are taken as 0.
  void SetInteractiveSampleDistance(float mm);
  vtkGetMacro(InteractiveSampleDistance, float);
  ///@}

  ///@{
  /// Moving frames (an allocation under a second) in deep mode draw label objects from the
  /// spheres of their boundary voxels' 2x2x2 cells (4x4x4 at large margins) and tubes from runs
  /// of their points (segrc::FrameRenderer::SetCoarseSpheres), on by default: about a quarter
  /// (a sixteenth) as many label spheres and a third as many tube spheres or fewer, each holding
  /// those it stands for, so the z-buffer's cost (most of a coarse grid's frame) falls with
  /// them. Objects then look up to half a voxel diagonal fatter while moving, or up to a quarter
  /// of their dilated radius when that is more; still frames, picks and pieces mode use the
  /// voxels.
  void SetCoarseSpheresWhileMoving(vtkTypeBool on);
  vtkGetMacro(CoarseSpheresWhileMoving, vtkTypeBool);
  vtkBooleanMacro(CoarseSpheresWhileMoving, vtkTypeBool);
  ///@}

  /// The grid the last frame was cast on (pixels; the viewport's size when k = 1), 0 x 0 before
  /// the first frame.
  vtkGetVector2Macro(LastGridSize, int);

  /// What the last frame shows at a display position (window pixels, origin bottom-left): the
  /// viewport's full-resolution frame at that pixel, whatever k the last frame had. That is the
  /// last full frame when it was rendered from the same camera and state (and, with opaque
  /// geometry, is the last frame); otherwise the full frame is rendered once, here, and kept. In
  /// pieces mode (where a frame takes every rank) it is the last frame's grid pixel instead.
#ifndef __VTK_WRAP__
  segrc::PickResult PickDisplay(int x, int y) const;
  /// The last frame and the camera it was cast through (its grid's size; valid after a render).
  const segrc::Frame& GetLastFrame() const;
  const segrc::Camera& GetLastCamera() const
  {
    return this->LastGridCamera;
  }
  /// The viewport's camera at the last render (the grid's at k = 1).
  const segrc::Camera& GetLastViewportCamera() const
  {
    return this->LastCamera;
  }
#endif

  void Render(vtkRenderer* renderer, vtkVolume* volume) override;
  /// Counts the change (see FrameKey): anything but SetDisplayState and the budget's setters may
  /// have changed the scene.
  void Modified() override;
  double* GetBounds() override;
  void GetBounds(double bounds[6]) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

protected:
  vtkSegmentedRayCastMapper();
  ~vtkSegmentedRayCastMapper() override;
  /// The input follows the scene and is optional.
  int FillInputPortInformation(int port, vtkInformation* info) override;

private:
  vtkSegmentedRayCastMapper(const vtkSegmentedRayCastMapper&) = delete;
  void operator=(const vtkSegmentedRayCastMapper&) = delete;

  bool ComposeWithGeometry = true;
  vtkTypeBool AutoAdjustSampleDistances = 1;
  vtkTypeBool CoarseSpheresWhileMoving = 1;
  float ImageSampleDistance = 1.0f;
  float MinimumImageSampleDistance = 1.0f;
  float MaximumImageSampleDistance = 10.0f;
  float InteractiveSampleDistance = 0.0f;
  int LastGridSize[2] = { 0, 0 };
#ifndef __VTK_WRAP__
  /// What a kept frame was rendered from, to tell whether it still shows what a render would:
  /// the grid's camera, the display state, the count of other changes (Modified() calls not
  /// from SetDisplayState) and whether opaque geometry was composed (its depth may change with
  /// no call here, so such a frame stands only until the next render).
  struct FrameKey
  {
    segrc::Camera camera;
    segrc::DisplayState display;
    std::uint64_t sceneChanges = 0;
    bool opaque = false;
  };
  /// How a frame to render differs from a kept one. MarginOnly: the same camera (grid), scene
  /// and state but for the margins (DisplayState::labelMarginMm and per-object ones), where
  /// an incremental cast could reuse the kept frame.
  enum class FrameChange
  {
    None,
    MarginOnly,
    Other
  };
  static FrameChange Compare(const FrameKey& kept, const FrameKey& next);
  /// Sets a budget property: a change of the mapper, not of what a frame shows.
  void SetBudgetValue(float& property, float value);

  /// A renderer with its last frame: one for still frames and picks (every pixel, cast
  /// afresh), one for moving frames (any k), so moving frames never overwrite the full frame a
  /// pick reads. The moving one reuses its last frame when only the margins grew
  /// (segrc::FrameRenderer::SetMarginReuse): a margin drag casts only the spans' new ends.
  struct Slot
  {
    segrc::FrameRenderer renderer;
    segrc::PieceRenderer pieces;
    const segrc::Frame* frame = nullptr;
    FrameKey key;
    std::uint64_t render = 0; ///< the Render() count at which it was made
    bool valid = false;       ///< false until a frame, and after a failed one
  };

  /// What the last frame cost, split as the budget needs it: the part that shrinks with the
  /// grid (the z-buffer, the cast and the colour conversion), per grid pixel, and the rest (ms);
  /// and its grid's pixel count.
  struct FrameCost
  {
    bool measured = false;
    double msPerPixel = 0.0;
    double fixedMs = 0.0;
    double gridPixels = 0.0;
    double zbufMsPerPixel = 0.0; // the z-buffer's part of msPerPixel
    double spanPerPixel = 0.0;   // FrameStats::spanMm per grid pixel
  };
  /// The last frame of a kind (still or moving: they sample and draw differently, so one
  /// kind's cost does not tell the other's) and the last of that kind cast afresh (no pixel
  /// reused): what a new grid costs.
  struct FrameCosts
  {
    FrameCost last;
    FrameCost fresh;
  };

  double ChooseSampleDistance(vtkVolume* volume, const segrc::Camera& viewport, bool& moving);
  segrc::DisplayState DisplayFor(bool moving) const;
  bool HoldsSampleDistance(double allocatedMs, const segrc::Camera& viewport) const;
  double SampleDistanceFor(double allocatedMs, int width, int height) const;
  const FrameCosts& CostsFor(bool moving) const;
  static double FreshMsPerPixel(const FrameCosts& costs);
  bool MarginsGrow(const segrc::DisplayState& kept) const;
  void MapGridPixels(int width, int height, const segrc::Camera& grid);
  bool CaptureDepth(vtkRenderer* renderer,
                    const segrc::Camera& viewport,
                    const segrc::Camera& grid);
  bool ReadDepth(vtkRenderer* renderer,
                 const segrc::Camera& viewport,
                 int x0,
                 int y0,
                 int x1,
                 int y1);
  void ViewportDepth(std::vector<float>& depth) const;
  void DownsampleDepth(const segrc::Camera& grid);
  bool RenderCore(const segrc::Camera& grid,
                  bool full,
                  bool moving,
                  const std::vector<float>* opaque,
                  double& scaledMs);
  void ShowOnlyBand(std::vector<std::uint8_t>& rgba, int gridWidth, int gridHeight);
  /// The viewport pixels that show the grid pixels of `cells`.
  Rect ShowingCells(const Rect& cells) const;
  void StretchToViewport(int width, int height, int gridWidth, const Rect& drawn);
  void BlendOver(vtkRenderWindow* window, int width, int height, const Rect& drawn);
  void DrawOver(vtkOpenGLRenderWindow* window, int width, int height, const Rect& drawn);
  FrameKey KeyFor(const segrc::Camera& camera, bool opaque, bool moving) const;
  const segrc::Frame* FullFrameForPick() const;
  /// The window's EndEvent (after its swap) ends the measured cost of the frame rendered in it.
  void WatchWindow(vtkRenderWindow* window);
  static void OnWindowEnd(vtkObject* caller, unsigned long event, void* mapper, void* data);

  const segrc::Scene* Scene = nullptr;
  segrc::DisplayState Display;
  const segrc::Slab* Slab = nullptr;
  segrc::PixelExchange* Exchange = nullptr;
  // Mutable: a pick renders the full frame when the kept one does not show the last render.
  mutable Slot Full;
  Slot Coarse;
  const Slot* Last = nullptr;
  std::uint64_t SceneChanges = 0;
  std::uint64_t Renders = 0;
  FrameCosts Costs[2];      ///< still frames' [0] and moving frames' [1]
  bool FrameFresh = false;  ///< the last frame was cast afresh
  bool FrameMoving = false; ///< the last frame was a moving one
  vtkNew<vtkCallbackCommand> WindowEnd;
  vtkWeakPointer<vtkRenderWindow> Watched;
  bool FrameOpen = false; ///< a frame was rendered and its window's frame has not ended yet
  std::chrono::steady_clock::time_point FrameStart;
  double FrameScaledMs = 0.0;
  segrc::Camera LastCamera;
  segrc::Camera LastGridCamera;
  int LastOrigin[2] = { 0, 0 };
  /// Per viewport column (row): the grid column (row) its pixel centre falls in.
  std::vector<int> GridColumn;
  std::vector<int> GridRow;
  std::vector<float> ZBuffer;
  /// The view depth of the viewport pixels last read, in DepthRect (x0, y0, x1, y1, inclusive).
  std::vector<float> RectDepth;
  std::array<int, 4> DepthRect{ 0, 0, -1, -1 };
  /// The opaque geometry's view depth per viewport pixel (as last captured) and per grid pixel.
  std::vector<float> OpaqueDepth;
  std::vector<float> GridDepth;
  bool HasOpaqueDepth = false;
  std::vector<std::uint8_t> GridRgba;
  std::vector<std::uint8_t> Rgba;
  vtkNew<vtkUnsignedCharArray> Under;
#endif
};
