#pragma once
/// @file StandardViews.h
/// @brief The six named views of a volume (as 3D Slicer names them), framed to fit it.

#include <optional>
#include <string>

#include "Bounds.h"
#include "Camera.h"
#include "Grid.h"
#include "segrc_core_export.h"

namespace segrc
{

/// Where the camera looks from, in patient terms (LPS world: anterior is -y, left is +x,
/// superior is +z). Anterior, posterior, left and right views have superior up; superior and
/// inferior views have anterior up.
enum class StandardView
{
  Anterior,
  Posterior,
  Left,
  Right,
  Superior,
  Inferior
};

/// "anterior", "posterior", "left", "right", "superior", "inferior" (or their first letters).
SEGRC_CORE_EXPORT std::optional<StandardView> ParseStandardView(const std::string& name);

/// ParseStandardView, or a segrc::Error ("unknown view \"NAME\" (anterior, ...)") for a name
/// it does not know: what --view and the study's SetView say.
SEGRC_CORE_EXPORT StandardView StandardViewNamed(const std::string& name);

/// The view's full name ("anterior", ...).
SEGRC_CORE_EXPORT const char* StandardViewName(StandardView view);

/// A perspective camera (30 degree view angle) looking at the centre of the grid's block from the
/// named side, far enough that the whole block fits, with the clipping range around the block.
SEGRC_CORE_EXPORT Camera MakeStandardView(const Grid& grid,
                                          StandardView view,
                                          int width,
                                          int height);

/// The box of the grid's voxels (each reaching half a voxel beyond its centre), in world space.
SEGRC_CORE_EXPORT Bounds GridBounds(const Grid& grid);

/// The camera moved (not turned) so that `bounds` fills its view with `border` (a fraction of
/// the view) to spare on the tighter side: the focal point goes to the box's centre; under
/// perspective the camera keeps its direction and view angle and steps back or in, under
/// parallel projection the scale changes. The clipping range is set around the box. Works for
/// any view direction; an empty box leaves the camera as it is.
SEGRC_CORE_EXPORT Camera FrameBounds(const Camera& camera,
                                     const Bounds& bounds,
                                     double border = 0.05);

/// FrameBounds for a turntable about the camera's view-up: the distance (or parallel scale)
/// that frames the box at every one of `frames` azimuths, so no frame cuts the objects off.
SEGRC_CORE_EXPORT Camera FrameTurntable(const Camera& camera, const Bounds& bounds, int frames);

/// The named view of a box: as MakeStandardView(grid) for orientation, framed with FrameBounds.
SEGRC_CORE_EXPORT Camera MakeStandardView(const Bounds& bounds,
                                          StandardView view,
                                          int width,
                                          int height,
                                          bool parallel = false);

/// The camera turned about the axis through its focal point along its view-up by `degrees`
/// (VTK's Azimuth).
SEGRC_CORE_EXPORT Camera Azimuth(const Camera& camera, double degrees);

} // namespace segrc
