// A large label sphere is scanned only over the pixels where it can be the nearest (its cap,
// bounded from its neighbours): the frame must be bit-identical to scanning every
// footprint, in both modes, at every margin, in perspective and parallel views, on rotated and
// anisotropic grids, with the near plane cutting the dilated objects and with opaque geometry;
// and the z-buffer's work must shrink where the margin is large.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "BoundaryVoxels.h"
#include "FrameCompare.h"
#include "Phantom.h"
#include "Renderer.h"
#include "StandardViews.h"
#include "TestScenes.h"

using namespace segrc;

namespace
{
using test::SameFrame;

using test::FramePair;

// Renders with the shortcut under test on, then off.
constexpr auto kShortcut = &FrameRenderer::SetCapCulling;

// The z-buffer's work (FrameStats::footprintPixels, the pixels its spheres' rectangles hold) with
// and without culling.
struct Work
{
  std::size_t culled = 0;
  std::size_t full = 0;
};

// Asserts that culling tested fewer pixels than the full scan: at most `mostKept` of them. The
// cases here keep a few percent, except where the near plane cuts the spheres (those are
// scanned whole); the message gives the counts.
void ExpectLessWork(const Work& work, double mostKept, const std::string& what)
{
  EXPECT_GT(work.full, 0u) << what;
  EXPECT_LT(static_cast<double>(work.culled), mostKept * static_cast<double>(work.full))
    << what << ": " << work.culled << " pixels tested with culling, " << work.full << " without";
}

// Checks every mode and margin at one camera: the frames are the same, and at the largest margin
// (10 mm) culling tests at most `mostKept` of the pixels the full scan does, in both modes.
void ExpectSameAtEveryMargin(const Scene& scene,
                             const Camera& camera,
                             double mostKept,
                             const std::string& what)
{
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
    for (const double margin : { 0.0, 1.5, 3.0, 6.0, 10.0 })
    {
      DisplayState display;
      display.mode = mode;
      display.sampling = Sampling::Step;
      display.labelMarginMm = margin;
      const FramePair p = test::RenderOnAndOff(kShortcut, scene, camera, display);
      const std::string where = what + ", " + ModeName(mode) + ", margin " + std::to_string(margin);
      EXPECT_TRUE(SameFrame(p.on, p.off)) << where;
      EXPECT_GT(p.off.stats.markedPixels, 50u) << where;
      if (margin == 10.0)
        ExpectLessWork(
          { p.on.stats.footprintPixels, p.off.stats.footprintPixels }, mostKept, where);
    }
}

using test::Shapes;
} // namespace

TEST(CapCulling, PhantomFramesAreBitIdentical)
{
  const Phantom phantom = MakePhantom({ 128, 128, 50 });
  Scene scene(phantom.image);
  scene.SetLabels(phantom.labels, ExtractBoundaryVoxels(phantom.labels));
  const Grid& g = phantom.image.GetGrid();
  for (const StandardView view :
       { StandardView::Anterior, StandardView::Left, StandardView::Superior })
  {
    Camera camera = Azimuth(MakeStandardView(g, view, 160, 140), 23.0);
    camera.position += 0.3 * glm::length(camera.position - camera.focalPoint) * camera.viewUp;
    // Zoomed in three times (as vtkCamera::Zoom): framing the whole phantom in 160 x 140
    // pixels, even a 10 mm margin's spheres cover fewer pixels than the rasterizer bounds caps
    // for (500), and culling would be compared with itself.
    camera.viewAngle /= 3.0;
    camera.parallelScale /= 3.0;
    ExpectSameAtEveryMargin(scene, camera, 0.3, "perspective");
    camera.parallel = true;
    ExpectSameAtEveryMargin(scene, camera, 0.3, "parallel");
  }
}

// Dilated spheres whose footprints are a few hundred pixels, as on the coarse grid of a moving
// frame (the frame budget's): under the size where bounding caps pays whatever they keep, but
// their caps are a thin rim of them, so they are culled too.
TEST(CapCulling, DilatedSpheresOnACoarseGridAreCulledToo)
{
  const Phantom phantom = MakePhantom({ 128, 128, 50 });
  Scene scene(phantom.image);
  scene.SetLabels(phantom.labels, ExtractBoundaryVoxels(phantom.labels));
  Camera camera =
    Azimuth(MakeStandardView(phantom.image.GetGrid(), StandardView::Anterior, 160, 140), 23.0);
  camera.viewAngle /= 3.0;
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
    for (const double margin : { 4.0, 6.0 })
    {
      DisplayState display;
      display.mode = mode;
      display.labelMarginMm = margin;
      const FramePair p = test::RenderOnAndOff(kShortcut, scene, camera, display);
      const std::string where = std::string(ModeName(mode)) + ", margin " + std::to_string(margin);
      EXPECT_TRUE(SameFrame(p.on, p.off)) << where;
      const std::size_t passes = mode == RenderMode::Deep ? 2 : 1;
      const double average = static_cast<double>(p.off.stats.footprintPixels) /
                             static_cast<double>(passes * p.off.stats.spheres);
      EXPECT_LT(average, 500.0) << where << ": the footprints are not a few hundred pixels";
      EXPECT_GT(average, 100.0) << where << ": the footprints are not a few hundred pixels";
      ExpectLessWork({ p.on.stats.footprintPixels, p.off.stats.footprintPixels }, 0.3, where);
    }
}

TEST(CapCulling, RotatedAnisotropicGridsAreBitIdentical)
{
  const glm::dmat3 rotated =
    glm::dmat3(glm::rotate(glm::dmat4(1.0), 0.6, glm::normalize(glm::dvec3(1.0, 2.0, 0.5))));
  for (const auto& [spacing, direction] : { std::pair{ glm::dvec3(1.0), glm::dmat3(1.0) },
                                            std::pair{ glm::dvec3(0.7, 0.9, 1.6), glm::dmat3(1.0) },
                                            std::pair{ glm::dvec3(0.7, 0.9, 1.6), rotated } })
  {
    const auto shapes = Shapes(spacing, direction);
    Camera camera =
      MakeStandardView(shapes->scene.Image().GetGrid(), StandardView::Anterior, 150, 120);
    camera = Azimuth(camera, 37.0);
    ExpectSameAtEveryMargin(shapes->scene, camera, 0.3, "shapes");
  }
}

TEST(CapCulling, NearPlaneInsideTheDilatedObjectsAndOpaqueGeometry)
{
  const auto shapes = Shapes(glm::dvec3(1.0), glm::dmat3(1.0));
  Camera camera =
    MakeStandardView(shapes->scene.Image().GetGrid(), StandardView::Anterior, 120, 100);
  // The near plane through the middle of the objects: entries are clipped there and tie.
  const double distance = glm::length(camera.position - camera.focalPoint);
  camera.clipNear = distance - 3.0;
  camera.clipFar = distance + 40.0;
  // Spheres that reach the near plane are scanned whole (their entries are clipped there and
  // tie), so culling saves less here.
  ExpectSameAtEveryMargin(shapes->scene, camera, 0.9, "near plane cutting");
  // The eye close to the dilated spheres (their caps' boxes reach behind the eye's plane) with a
  // near plane just in front of it.
  camera.position = camera.focalPoint + 0.35 * (camera.position - camera.focalPoint);
  camera.clipNear = 0.1;
  camera.viewAngle = 60.0;
  ExpectSameAtEveryMargin(shapes->scene, camera, 0.3, "eye close to the objects");
  // Opaque geometry: a plane of view depth that cuts through the objects, at a margin whose
  // spheres are large enough here to be culled (at 5 mm none was, and the frames were compared
  // with themselves).
  camera = MakeStandardView(shapes->scene.Image().GetGrid(), StandardView::Left, 120, 100);
  std::vector<float> opaque(120 * 100);
  const double mid = glm::length(camera.position - camera.focalPoint);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 120; ++x)
      opaque[static_cast<std::size_t>(y) * 120 + x] = static_cast<float>(mid - 10.0 + 0.2 * x);
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
  {
    DisplayState display;
    display.mode = mode;
    display.sampling = Sampling::Step;
    display.labelMarginMm = 10.0;
    const FramePair p = test::RenderOnAndOff(kShortcut, shapes->scene, camera, display, &opaque);
    EXPECT_TRUE(SameFrame(p.on, p.off)) << ModeName(mode);
    ExpectLessWork(
      { p.on.stats.footprintPixels, p.off.stats.footprintPixels }, 0.3, "opaque geometry");
  }
}

TEST(CapCulling, AlphaCompositedFramesAreBitIdentical)
{
  // Alpha compositing draws into the frame's colours (Frame::rgba), which MIP leaves empty: the
  // same buffers under culling must give the same colours too.
  const auto shapes = Shapes(glm::dvec3(0.7, 0.9, 1.6), glm::dmat3(1.0));
  const Camera camera = Azimuth(
    MakeStandardView(shapes->scene.Image().GetGrid(), StandardView::Anterior, 150, 120), 37.0);
  const Volume::Range range = shapes->scene.ImageRange();
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
    for (const double margin : { 3.0, 10.0 })
    {
      DisplayState display;
      display.mode = mode;
      display.compositing = Compositing::Alpha;
      display.window = range.max - range.min;
      display.level = 0.5 * (range.max + range.min);
      display.labelMarginMm = margin;
      const FramePair p = test::RenderOnAndOff(kShortcut, shapes->scene, camera, display);
      const std::string where =
        std::string("alpha, ") + ModeName(mode) + ", margin " + std::to_string(margin);
      ASSERT_EQ(p.off.rgba.size(), 150u * 120u) << where;
      EXPECT_GT(p.off.stats.markedPixels, 50u) << where;
      EXPECT_TRUE(SameFrame(p.on, p.off)) << where;
      if (margin == 10.0)
        ExpectLessWork({ p.on.stats.footprintPixels, p.off.stats.footprintPixels }, 0.3, where);
    }
}
