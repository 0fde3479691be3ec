#pragma once
/// @file MarginPixels.h
/// @brief Label or margin, per pixel: which pixels of a dilated MIP/MinIP frame take their value
/// from the margin shell (outside the object's own voxels) rather than from the object itself.

#include <cstdint>

#include "Camera.h"
#include "DisplayState.h"
#include "ObjectDistance.h"
#include "Renderer.h"
#include "Scene.h"
#include "segrc_core_export.h"

namespace segrc
{

/// Whether an object is drawn dilated in `display`: a label object with a margin above 0, a
/// tube with a factor above 1. Only those have a margin shell.
SEGRC_CORE_EXPORT bool DrawnDilated(const Scene& scene,
                                    const DisplayState& display,
                                    std::size_t object);

/// Whether a world point lies in an object's own region: for a label object, the voxel nearest
/// the point (in any of the scene's label layers) has the object's label; for a tube, the point
/// is within the tube's own radius (without the factor) of its centreline, at the nearest point
/// of the polyline with the radius interpolated there.
class SEGRC_CORE_EXPORT OwnRegion
{
public:
  explicit OwnRegion(const Scene& scene);
  bool Contains(std::size_t object, const glm::dvec3& world) const;

private:
  const Scene& scene_;
  LabelVoxels voxels_;
};

/// DisplayState::showMargin: fills Frame::margin (one byte per pixel) of a MIP/MinIP frame just
/// rendered through `camera`: 1 where the pixel's owner is drawn dilated (DrawnDilated) and the
/// sample that gave the pixel's value (Frame::sampleDepth, on the pixel's ray) lies outside the
/// owner's own region (OwnRegion), 0 elsewhere (undrawn and block pixels included). Leaves it
/// empty when the state does not ask for it, for alpha compositing (no single sample gives a
/// pixel its colour) and for block mode. In parallel over fixed bands of rows.
SEGRC_CORE_EXPORT void FindMarginPixels(const Scene& scene,
                                        const Camera& camera,
                                        const DisplayState& display,
                                        Frame& frame);

/// Whether a marked pixel at (x, y) lies on the hatch's stripes: two pixels wide at 45 degrees,
/// every fourth diagonal, so that the other half of the shell's pixels keeps its grey.
inline bool OnMarginHatch(std::size_t x, std::size_t y)
{
  return ((x + y) & 3u) < 2u;
}

/// A stripe pixel's grey (0..1): halfway to white, or halfway to black where it is already
/// light, so the stripes show on the brightest finds too.
inline double MarginHatchGrey(double grey)
{
  return grey < 0.5 ? grey + 0.5 * (1.0 - grey) : 0.5 * grey;
}

} // namespace segrc
