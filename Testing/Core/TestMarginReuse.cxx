// Margin reuse (FrameRenderer::SetMarginReuse): while a label margin grows, a pixel whose owner
// (and superficial front sphere) stays casts only the new ends of its span. Every frame of a
// drag must match a fresh renderer's frame at the same margin (the same ids and view depths,
// values within rounding, sample depths within 1e-3 mm), reuse must really happen (most drawn
// pixels, far fewer samples), and anything else (a shrinking margin, a camera move, a hidden
// object) must cast afresh, bit-identical to a fresh frame, on any thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>

#include "BoundaryVoxels.h"
#include "FrameCompare.h"
#include "Parallel.h"
#include "Phantom.h"
#include "Renderer.h"
#include "StandardViews.h"
#include "TestScenes.h"

using namespace segrc;

namespace
{
using test::SameFrame;

using test::SharedPhantom;

// A scene of the phantom showing only `name`'s object (all of them when empty).
Scene ShowOnly(const std::string& name)
{
  Scene scene = SharedPhantom().scene;
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
    scene.Object(o).visible = name.empty() || scene.Object(o).name == name;
  return scene;
}

std::size_t ObjectNamed(const Scene& scene, const std::string& name)
{
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
    if (scene.Object(o).name == name)
      return o;
  ADD_FAILURE() << "no object " << name;
  return 0;
}

// The anterior view turned by 20 degrees, framing what the scene draws (zoomed onto it when
// only one object is shown).
Camera ViewOf(const Scene& scene, int size)
{
  const Camera start = Azimuth(
    MakeStandardView(SharedPhantom().phantom.image.GetGrid(), StandardView::Anterior, size, size),
    20.0);
  return FrameBounds(start, scene.DrawnBounds(DisplayState()), 0.15);
}

// A reused frame against a fresh one: ids and view depths bit for bit, values within 1e-5
// relative, sample depths within 1e-3 mm.
void ExpectMatchesFresh(const Frame& reused, const Frame& fresh, const std::string& what)
{
  ASSERT_EQ(reused.object, fresh.object) << what;
  ASSERT_EQ(reused.point, fresh.point) << what;
  ASSERT_EQ(0,
            std::memcmp(reused.viewDepth.data(),
                        fresh.viewDepth.data(),
                        fresh.viewDepth.size() * sizeof(float)))
    << what;
  std::size_t badValues = 0;
  std::size_t badDepths = 0;
  for (std::size_t p = 0; p < fresh.value.size(); ++p)
  {
    const float v = reused.value[p];
    const float f = fresh.value[p];
    if (!(std::abs(v - f) <= 1e-5f * std::max(std::abs(f), 1.0f)) && !(v == f))
      ++badValues;
    const float d = reused.sampleDepth[p];
    const float e = fresh.sampleDepth[p];
    if (!(d == e) && !(std::abs(d - e) <= 1e-3f))
      ++badDepths;
  }
  EXPECT_EQ(badValues, 0u) << what;
  EXPECT_EQ(badDepths, 0u) << what;
}

// What a drag showed: its frames, and the drawn pixels, reused pixels and samples of its growing
// frames after the first, with the fresh frames' samples.
struct Drag
{
  std::vector<Frame> frames;
  std::size_t drawn = 0;
  std::size_t reused = 0;
  std::size_t samples = 0;
  std::size_t freshSamples = 0;
};

DisplayState AtMargin(DisplayState display, double margin, int ownObject)
{
  if (ownObject >= 0)
    display.objects[static_cast<std::size_t>(ownObject)].labelMarginMm = margin;
  else
    display.labelMarginMm = margin;
  return display;
}

// The margin from 0 to 6 mm in 0.25 mm steps with reuse on (the global margin, or object
// `ownObject`'s own), each frame against a fresh renderer's; then back down to 0, every frame
// fresh and bit-identical.
Drag DragMargin(const Scene& scene,
                const Camera& camera,
                const DisplayState& base,
                int ownObject,
                const std::string& what,
                bool coarse = false)
{
  Drag drag;
  FrameRenderer renderer;
  renderer.SetMarginReuse(true);
  renderer.SetCoarseSpheres(coarse);
  auto freshFrame = [&](const DisplayState& display)
  {
    FrameRenderer fresh;
    fresh.SetCoarseSpheres(coarse);
    return fresh.Render(scene, camera, display);
  };
  for (int step = 0; step <= 24; ++step)
  {
    const DisplayState display = AtMargin(base, 0.25 * step, ownObject);
    const Frame& frame = renderer.Render(scene, camera, display);
    const Frame fresh = freshFrame(display);
    const std::string where = what + ", margin " + std::to_string(0.25 * step);
    ExpectMatchesFresh(frame, fresh, where);
    EXPECT_EQ(frame.stats.reusedPixels + frame.stats.freshPixels, fresh.stats.markedPixels)
      << where;
    if (step > 0)
    {
      drag.drawn += frame.stats.markedPixels;
      drag.reused += frame.stats.reusedPixels;
      drag.samples += frame.stats.samples;
      drag.freshSamples += fresh.stats.samples;
    }
    drag.frames.push_back(frame);
  }
  for (int step = 22; step >= 0; step -= 2)
  {
    const DisplayState display = AtMargin(base, 0.25 * step, ownObject);
    const Frame& frame = renderer.Render(scene, camera, display);
    const Frame fresh = freshFrame(display);
    EXPECT_TRUE(SameFrame(frame, fresh)) << what << ", shrinking to " << 0.25 * step;
    EXPECT_EQ(frame.stats.reusedPixels, 0u) << what << ", shrinking to " << 0.25 * step;
    drag.frames.push_back(frame);
  }
  return drag;
}

// Reuse really happened: most drawn pixels of the growing frames were reused (here 98% deep, 83%
// superficial), and they took far fewer samples than fresh frames: at most `mostSamples` of
// theirs (here 10% deep; 49% superficial, whose spans are short, so their new ends are much of
// them).
void ExpectReuse(const Drag& drag, double mostSamples, const std::string& what)
{
  EXPECT_GT(drag.drawn, 1000u) << what;
  EXPECT_GT(static_cast<double>(drag.reused), 0.75 * static_cast<double>(drag.drawn))
    << what << ": " << drag.reused << " of " << drag.drawn << " drawn pixels reused";
  EXPECT_LT(static_cast<double>(drag.samples), mostSamples * static_cast<double>(drag.freshSamples))
    << what << ": " << drag.samples << " samples reusing, " << drag.freshSamples << " fresh";
}

void ExpectDragOnThreads(const Scene& scene,
                         const Camera& camera,
                         const DisplayState& base,
                         double mostSamples,
                         const std::string& what,
                         bool coarse = false)
{
  const unsigned threads = GetThreadCount();
  std::vector<Drag> drags;
  for (const unsigned count : { 1u, 2u, 5u })
  {
    SetThreadCount(count);
    drags.push_back(DragMargin(scene, camera, base, -1, what, coarse));
    ExpectReuse(drags.back(), mostSamples, what + ", " + std::to_string(count) + " threads");
  }
  SetThreadCount(threads);
  for (std::size_t i = 1; i < drags.size(); ++i)
    for (std::size_t f = 0; f < drags[0].frames.size(); ++f)
      EXPECT_TRUE(SameFrame(drags[0].frames[f], drags[i].frames[f]))
        << what << ": frame " << f << " differs between 1 and " << (i == 1 ? 2 : 5) << " threads";
}
} // namespace

TEST(MarginReuse, ZoomedOrganDeep)
{
  const Scene scene = ShowOnly("organ");
  DisplayState display;
  display.mode = RenderMode::Deep;
  ExpectDragOnThreads(scene, ViewOf(scene, 128), display, 0.2, "organ deep");
}

// A moving frame's coarse spheres (FrameRenderer::SetCoarseSpheres) are gathered anew at each
// margin as the voxels' are: reuse holds on them the same way.
TEST(MarginReuse, ZoomedOrganDeepOnCoarseSpheres)
{
  const Scene scene = ShowOnly("organ");
  DisplayState display;
  display.mode = RenderMode::Deep;
  ExpectDragOnThreads(scene, ViewOf(scene, 96), display, 0.2, "organ deep, coarse", true);
}

// Stepped samples lie at multiples of the step along each ray, so a longer span takes the
// same samples and more: reuse combines them as it combines exact pieces (the mapper's moving
// frames are stepped). A span too short to hold a step is sampled at its middle and cast
// afresh once it grows.
TEST(MarginReuse, ZoomedOrganDeepStepped)
{
  const Scene scene = ShowOnly("organ");
  DisplayState display;
  display.mode = RenderMode::Deep;
  display.sampling = Sampling::Step;
  display.sampleStepMm = 2.0 * DefaultSampleStep(scene.Image());
  ExpectDragOnThreads(scene, ViewOf(scene, 96), display, 0.2, "organ deep, stepped", true);
}

TEST(MarginReuse, ZoomedKidneySuperficialStepped)
{
  const Scene scene = ShowOnly("kidney");
  DisplayState display;
  display.mode = RenderMode::Superficial;
  display.sampling = Sampling::Step;
  display.compositing = Compositing::MinimumIntensity;
  ExpectDragOnThreads(scene, ViewOf(scene, 96), display, 0.7, "kidney superficial MinIP, stepped");
}

TEST(MarginReuse, ZoomedKidneySuperficial)
{
  const Scene scene = ShowOnly("kidney");
  DisplayState display;
  display.mode = RenderMode::Superficial;
  const Camera camera = ViewOf(scene, 128);
  ExpectDragOnThreads(scene, camera, display, 0.6, "kidney superficial");
  // The kidney's own margin growing over a global one of 1 mm.
  display.labelMarginMm = 1.0;
  const Drag own = DragMargin(scene,
                              camera,
                              display,
                              static_cast<int>(ObjectNamed(scene, "kidney")),
                              "kidney superficial, own margin");
  ExpectReuse(own, 0.6, "kidney superficial, own margin");
}

TEST(MarginReuse, WholePhantomDeepMinimum)
{
  const Scene scene = ShowOnly("");
  DisplayState display;
  display.mode = RenderMode::Deep;
  const Camera camera = ViewOf(scene, 120);
  ExpectDragOnThreads(scene, camera, display, 0.2, "phantom deep");
  display.compositing = Compositing::MinimumIntensity;
  const Drag minimum = DragMargin(scene, camera, display, -1, "phantom deep MinIP");
  ExpectReuse(minimum, 0.2, "phantom deep MinIP");
}

TEST(MarginReuse, AnyOtherChangeCastsAfresh)
{
  Scene scene = ShowOnly("");
  DisplayState display;
  display.mode = RenderMode::Deep;
  Camera camera = ViewOf(scene, 100);
  FrameRenderer renderer;
  renderer.SetMarginReuse(true);
  const std::vector<float>* opaque = nullptr;
  const auto expectFresh = [&](const DisplayState& d, const std::string& what)
  {
    const Frame& frame = renderer.Render(scene, camera, d, opaque);
    EXPECT_TRUE(SameFrame(frame, FrameRenderer().Render(scene, camera, d, opaque))) << what;
    EXPECT_EQ(frame.stats.reusedPixels, 0u) << what;
    EXPECT_EQ(frame.stats.freshPixels, frame.stats.markedPixels) << what;
  };
  const auto expectReused = [&](const DisplayState& d, const std::string& what)
  {
    const Frame& frame = renderer.Render(scene, camera, d, opaque);
    ExpectMatchesFresh(frame, FrameRenderer().Render(scene, camera, d, opaque), what);
    EXPECT_GT(frame.stats.reusedPixels, frame.stats.markedPixels / 2) << what;
  };
  expectFresh(AtMargin(display, 1.0, -1), "first frame");
  expectReused(AtMargin(display, 2.0, -1), "growing");
  camera = Azimuth(camera, 1.0);
  expectFresh(AtMargin(display, 3.0, -1), "camera turned");
  expectReused(AtMargin(display, 4.0, -1), "growing after the turn");
  camera.width -= 10; // the mapper's image sample distance changed
  expectFresh(AtMargin(display, 4.5, -1), "grid size changed");
  scene.Object(ObjectNamed(scene, "kidney")).visible = false;
  expectFresh(AtMargin(display, 5.0, -1), "object hidden");
  DisplayState stepped = AtMargin(display, 5.5, -1);
  stepped.sampling = Sampling::Step;
  expectFresh(stepped, "stepped sampling");
  expectFresh(AtMargin(display, 6.0, -1), "after stepped sampling");
  DisplayState gated = AtMargin(display, 6.5, -1);
  gated.deepRays = DeepRays::Gated;
  expectFresh(gated, "gated deep rays");
  DisplayState own = AtMargin(display, 7.0, -1);
  expectFresh(own, "after gated rays");
  own.objects[0].labelMarginMm = 6.0;
  expectFresh(own, "one object's margin shrinking");
  // Opaque geometry through the middle of the objects: reused while it stays, not once it moves.
  const double middle = glm::length(camera.position - camera.focalPoint);
  std::vector<float> plane(static_cast<std::size_t>(camera.width) * camera.height,
                           static_cast<float>(middle));
  opaque = &plane;
  expectFresh(own, "opaque depth given");
  own.labelMarginMm = 7.5;
  expectReused(own, "growing in front of opaque geometry");
  plane[plane.size() / 2 + camera.width / 2] -= 5.0f;
  own.labelMarginMm = 8.0;
  expectFresh(own, "opaque depth changed");
  renderer.SetMarginReuse(false);
  own.labelMarginMm = 8.5;
  expectFresh(own, "reuse off");
}
