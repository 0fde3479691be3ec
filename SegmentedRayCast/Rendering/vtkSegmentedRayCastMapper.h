#pragma once
/// @file vtkSegmentedRayCastMapper.h

#include <memory>
#include <vector>

#include <vtkNew.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolumeMapper.h>

// VTK's Python wrapper sees only the VTK-facing part: parsing the core's headers (GLM's above
// all) would take it minutes, and it cannot wrap their types anyway.
#ifndef __VTK_WRAP__
#include "PieceRendering.h"
#include "Renderer.h"
#endif
#include "segrc_rendering_export.h"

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
#endif

  ///@{
  /// Compose with the opaque geometry of the renderer (on by default).
  vtkSetMacro(ComposeWithGeometry, bool);
  vtkGetMacro(ComposeWithGeometry, bool);
  vtkBooleanMacro(ComposeWithGeometry, bool);
  ///@}

  /// What the last frame shows at a display position (window pixels, origin bottom-left).
#ifndef __VTK_WRAP__
  segrc::PickResult PickDisplay(int x, int y) const;
  /// The last frame and its camera (valid after a render).
  const segrc::Frame& GetLastFrame() const;
  const segrc::Camera& GetLastCamera() const
  {
    return this->LastCamera;
  }
#endif

  void Render(vtkRenderer* renderer, vtkVolume* volume) override;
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
#ifndef __VTK_WRAP__
  bool CaptureDepth(vtkRenderer* renderer, const segrc::Camera& camera);
  void BlendOver(vtkRenderWindow* window, int width, int height);

  const segrc::Scene* Scene = nullptr;
  segrc::DisplayState Display;
  segrc::FrameRenderer Renderer;
  const segrc::Slab* Slab = nullptr;
  segrc::PixelExchange* Exchange = nullptr;
  segrc::PieceRenderer Pieces;
  const segrc::Frame* Last = nullptr;
  segrc::Camera LastCamera;
  int LastOrigin[2] = { 0, 0 };
  std::vector<float> ZBuffer;
  std::vector<float> RectDepth;
  std::vector<float> OpaqueDepth;
  std::vector<std::uint8_t> Rgba;
  vtkNew<vtkUnsignedCharArray> Under;
#endif
};
