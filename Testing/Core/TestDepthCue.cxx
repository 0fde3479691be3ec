// Depth-cued MIP: each pixel keeps the view depth of the sample that gave its value, the pick
// reports it, and with the cue on the grey mappings dim a pixel by where that sample lies in its
// object, so that a bright rod at the back of an object reads as farther than one at the front.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "BoundaryVoxels.h"
#include "Renderer.h"

using namespace segrc;

namespace
{
// A box labelled whole (200 inside), with two bright rods (900) along x inside it: one near the
// front (z = +8, at y = -6) and one near the back (z = -8, at y = +6) for a camera on +z.
struct RodScene
{
  LabelMap labels;
  Scene scene;
};

std::unique_ptr<RodScene> MakeRods()
{
  Grid g;
  g.dims = { 32, 32, 32 };
  g.origin = { -15.5, -15.5, -15.5 };
  auto grey = std::make_shared<std::vector<float>>(g.VoxelCount(), 50.0f);
  auto labels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
      {
        const glm::dvec3 p = g.WorldFromIndex(glm::dvec3(i, j, k));
        const std::size_t v = g.LinearIndex(i, j, k);
        if (std::abs(p.x) < 12 && std::abs(p.y) < 12 && std::abs(p.z) < 12)
        {
          (*labels)[v] = 1;
          (*grey)[v] = 200.0f;
        }
        if (std::abs(p.x) < 9 &&
            (std::hypot(p.y + 6, p.z - 8) < 1.6 || std::hypot(p.y - 6, p.z + 8) < 1.6))
          (*grey)[v] = 900.0f;
      }
  auto r = std::make_unique<RodScene>();
  r->labels = LabelMap::FromVector(g, labels);
  r->labels.DiscoverObjects();
  r->scene = Scene(Volume::FromVector(g, grey));
  r->scene.SetLabels(r->labels, ExtractBoundaryVoxels(r->labels));
  return r;
}

RenderSettings FromTheFront(bool cue)
{
  RenderSettings s;
  s.camera.position = { 0.0, 0.0, 80.0 };
  s.camera.focalPoint = { 0.0, 0.0, 0.0 };
  s.camera.viewUp = { 0.0, 1.0, 0.0 };
  s.camera.parallel = true;
  s.camera.parallelScale = 16.0;
  s.camera.clipNear = 40.0;
  s.camera.clipFar = 120.0;
  s.camera.width = 64;
  s.camera.height = 64;
  s.display.mode = RenderMode::Deep;
  s.display.depthCue = cue;
  s.display.window = 900.0;
  s.display.level = 450.0;
  return s;
}

// The pixel over world (0, y) in the 64x64 view of 32 mm.
std::size_t PixelAt(const Frame& f, double y)
{
  return f.Index(32, static_cast<int>(std::floor(32.0 + y * 2.0)));
}
} // namespace

TEST(DepthCue, TheFrameAndThePickKeepTheDepthOfTheMipSample)
{
  const auto r = MakeRods();
  for (const Sampling sampling : { Sampling::Step, Sampling::Exact })
  {
    RenderSettings s = FromTheFront(false);
    s.display.sampling = sampling;
    const Frame f = Render(r->scene, s);
    const std::size_t front = PixelAt(f, -6.0);
    const std::size_t back = PixelAt(f, 6.0);
    ASSERT_EQ(f.object[front], 0);
    ASSERT_EQ(f.object[back], 0);
    EXPECT_NEAR(f.value[front], 900.0f, 5.0f);
    EXPECT_NEAR(f.value[back], 900.0f, 5.0f);
    // The camera is 80 mm from the centre: the rods lie at depths 72 and 88.
    EXPECT_NEAR(f.sampleDepth[front], 72.0, 1.7) << SamplingName(sampling);
    EXPECT_NEAR(f.sampleDepth[back], 88.0, 1.7) << SamplingName(sampling);
    // Where nothing is drawn there is no sample.
    EXPECT_TRUE(std::isinf(f.sampleDepth[f.Index(0, 0)]));
    const PickResult pick = Pick(f, s.camera, 32, static_cast<int>(32.0 + 6.0 * 2.0));
    ASSERT_TRUE(pick.hit);
    ASSERT_TRUE(pick.hasSample);
    EXPECT_NEAR(pick.sampleWorld.z, -8.0, 1.7);
    EXPECT_NEAR(pick.sampleWorld.y, 6.0, 0.6);
    EXPECT_NEAR(pick.viewDepth, 68.0, 0.6) << "the box's front";
  }
}

TEST(DepthCue, TheFarRodIsDimmerOnlyWithTheCue)
{
  const auto r = MakeRods();
  const Frame plain = Render(r->scene, FromTheFront(false));
  const Frame cued = Render(r->scene, FromTheFront(true));
  EXPECT_EQ(plain.value, cued.value) << "the cue changes the picture, not the values";
  EXPECT_FALSE(plain.depthCued);
  ASSERT_TRUE(cued.depthCued);
  const std::size_t front = PixelAt(cued, -6.0);
  const std::size_t back = PixelAt(cued, 6.0);
  const auto plainGrey = ToGrey8(plain, 900.0, 450.0);
  const auto cuedGrey = ToGrey8(cued, 900.0, 450.0);
  EXPECT_EQ(plainGrey[front], plainGrey[back]);
  EXPECT_GT(cuedGrey[front], cuedGrey[back] + 60);
  // The farthest sample of the object is dimmed the most, to 1 - kDepthCueStrength.
  EXPECT_NEAR(DepthCueFactor(cued, back), 1.0 - kDepthCueStrength, 0.05);
  EXPECT_GT(DepthCueFactor(cued, front), 0.7);
  // The tinted picture keeps the grey's lightness, so the far rod reads darker in colour too
  // (a channel need not: a red object's red stays high while its lightness falls).
  const auto rgba = ToRgba8(cued, r->scene, 900.0, 450.0);
  auto lightness = [&](std::size_t p)
  { return OkLabLightness(glm::dvec3(rgba[4 * p], rgba[4 * p + 1], rgba[4 * p + 2]) / 255.0); };
  EXPECT_GT(lightness(front), lightness(back) + 0.1);
}

TEST(DepthCue, AlphaCompositingHasNoSampleDepth)
{
  const auto r = MakeRods();
  RenderSettings s = FromTheFront(true);
  s.display.compositing = Compositing::Alpha;
  const Frame f = Render(r->scene, s);
  EXPECT_TRUE(f.sampleDepth.empty());
  EXPECT_FALSE(f.depthCued);
  EXPECT_FALSE(Pick(f, s.camera, 32, 44).hasSample);
}

TEST(DepthCue, TheTubesOfOneTreeShareTheirDepthRange)
{
  // A root tube near the camera (z = +6) and its child far from it (z = -6), in a constant
  // image: each pixel's sample is its tube's front. Cued per tube, both would stay bright; cued
  // over the tree, the child reads as farther.
  Grid g;
  g.dims = { 32, 32, 32 };
  g.origin = { -15.5, -15.5, -15.5 };
  Scene scene(Volume::FromVector(g, std::make_shared<std::vector<float>>(g.VoxelCount(), 100.0f)));
  std::vector<Tube> tubes(2);
  for (int t = 0; t < 2; ++t)
  {
    tubes[static_cast<std::size_t>(t)].id = t + 1;
    tubes[static_cast<std::size_t>(t)].parentId = t == 0 ? -1 : 1;
    for (int k = 0; k < 20; ++k)
      tubes[static_cast<std::size_t>(t)].points.push_back(
        { { -10.0 + k, t == 0 ? -5.0 : 5.0, t == 0 ? 6.0 : -6.0 }, 2.0 });
  }
  scene.SetTubes(VesselTree::Build(tubes, "two tubes"));
  const Frame f = Render(scene, FromTheFront(true));
  const std::size_t near = PixelAt(f, -5.0);
  const std::size_t far = PixelAt(f, 5.0);
  ASSERT_EQ(f.object[near], scene.FindTubeObject(1));
  ASSERT_EQ(f.object[far], scene.FindTubeObject(2));
  EXPECT_GT(DepthCueFactor(f, near), 0.9);
  EXPECT_LT(DepthCueFactor(f, far), 0.6);
}
