#pragma once
/// @file vtkSegmentedRayCastConversions.h
/// @brief The one place where VTK's camera and depth buffer become the core's.

#include <vector>

#include <vtkSmartPointer.h>

#include "Camera.h"
#include "Volume.h"
#include "segrc_rendering_export.h"

class vtkCamera;
class vtkImageData;
class vtkRenderer;

namespace segrc
{

/// The core camera for a vtkCamera and a viewport of width x height pixels. VTK's clipping range,
/// view angle (vertical; UseHorizontalViewAngle is not supported), parallel scale and projection
/// carry over one to one; window centre, view shear and off-axis projection are not supported.
SEGRC_RENDERING_EXPORT Camera CameraFromVtk(vtkCamera* camera, int width, int height);

/// The core camera of a renderer's active camera and its (tiled) viewport size.
SEGRC_RENDERING_EXPORT Camera CameraFromRenderer(vtkRenderer* renderer);

/// Depth-buffer values (0 near .. 1 far, as glReadPixels gives them) to view depth in mm along
/// the direction of projection, for the camera's clipping range and projection.
SEGRC_RENDERING_EXPORT void ViewDepthFromZBuffer(const Camera& camera,
                                                 const float* zbuffer,
                                                 std::size_t count,
                                                 std::vector<float>& depth);

/// A vtkImageData over the volume's own pixels (not copied, not freed by VTK), in their own type,
/// with the grid's dimensions, spacing, origin and direction; empty volume, nullptr.
SEGRC_RENDERING_EXPORT vtkSmartPointer<vtkImageData> ImageDataOverVolume(const Volume& image);

} // namespace segrc
