#pragma once
/// @file StandardViews.h
/// @brief The six named views of a volume (as 3D Slicer names them), framed to fit it.

#include <optional>
#include <string>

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

/// A perspective camera (30 degree view angle) looking at the centre of the grid's block from the
/// named side, far enough that the whole block fits, with the clipping range around the block.
SEGRC_CORE_EXPORT Camera MakeStandardView(const Grid& grid,
                                          StandardView view,
                                          int width,
                                          int height);

/// The camera turned about the axis through its focal point along its view-up by `degrees`
/// (VTK's Azimuth).
SEGRC_CORE_EXPORT Camera Azimuth(const Camera& camera, double degrees);

} // namespace segrc
