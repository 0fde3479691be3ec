// Stepped MIP and MinIP step over bricks that cannot change them: the bricks' bounds hold every
// sample taken in them, and frames are bit-identical with and without skipping, in every mode,
// on integer and float images (negative values and NaN voxels included), on any thread count;
// rows walk the bricks only while walking them pays.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include <glm/geometric.hpp>

#include "BoundaryVoxels.h"
#include "BrickExtremes.h"
#include "FrameCompare.h"
#include "Parallel.h"
#include "Phantom.h"
#include "RayCasting.h"
#include "Renderer.h"
#include "StandardViews.h"

using namespace segrc;

namespace
{
// A float image of noise around a few bright blobs, with negative values and NaN voxels.
Volume NoisyFloatImage(const glm::ivec3& dims, unsigned seed)
{
  Grid g;
  g.dims = dims;
  g.spacing = { 0.8, 0.8, 1.3 };
  auto values = std::make_shared<std::vector<float>>(g.VoxelCount());
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(-20.0f, 15.0f);
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i)
      {
        const double r2 = (i - 20.0) * (i - 20.0) + (j - 30.0) * (j - 30.0) + (k - 9.0) * (k - 9.0);
        float v = noise(rng) + static_cast<float>(900.0 * std::exp(-r2 / 40.0));
        if (rng() % 997 == 0)
          v = std::nanf("");
        (*values)[g.LinearIndex(i, j, k)] = v;
      }
  return Volume::FromVector(g, values);
}

// A bright ball (values 200-249) of radius 10 on a flat background of 10, in a 64^3 grid.
Volume BrightBall()
{
  Grid g;
  g.dims = { 64, 64, 64 };
  auto values = std::make_shared<std::vector<std::uint8_t>>(g.VoxelCount(), 10);
  for (int k = 0; k < 64; ++k)
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i)
        if ((i - 32) * (i - 32) + (j - 32) * (j - 32) + (k - 32) * (k - 32) < 100)
          (*values)[g.LinearIndex(i, j, k)] = static_cast<std::uint8_t>(200 + (i + j + k) % 50);
  return Volume::FromVector(g, values);
}

using test::SameFrame;

using test::FramePair;

// Renders with the shortcut under test on, then off.
constexpr auto kShortcut = &FrameRenderer::SetBrickSkipping;
} // namespace

TEST(BrickSkipping, BoundsHoldEverySampleOfTheirBricks)
{
  const Volume image = NoisyFloatImage({ 43, 37, 19 }, 7);
  const BrickExtremes bricks = BrickExtremes::Compute(image);
  EXPECT_EQ(bricks.bricks, glm::ivec3(6, 5, 3));
  EXPECT_EQ(bricks.MemoryBytes(), 6u * 5u * 3u * 8u);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const glm::ivec3 n = image.GetGrid().dims;
  for (int s = 0; s < 20000; ++s)
  {
    const glm::dvec3 p(unit(rng) * (n.x - 1), unit(rng) * (n.y - 1), unit(rng) * (n.z - 1));
    const float v = image.SampleAtIndex(p);
    if (std::isnan(v))
      continue;
    glm::ivec3 b;
    for (int a = 0; a < 3; ++a)
      b[a] = std::min(static_cast<int>(p[a]), n[a] - 2) / BrickExtremes::kCells;
    const std::size_t i = bricks.Index(b);
    ASSERT_LE(v, bricks.max[i]) << "sample at " << p.x << " " << p.y << " " << p.z;
    ASSERT_GE(v, bricks.min[i]);
  }
}

TEST(BrickSkipping, PhantomFramesAreBitIdenticalAndTakeFewerSamples)
{
  const Phantom phantom = MakePhantom({ 128, 128, 50 });
  Scene scene(phantom.image);
  scene.SetLabels(phantom.labels, ExtractBoundaryVoxels(phantom.labels));
  scene.SetTubes(phantom.tubes);
  const Camera camera = MakeStandardView(phantom.image.GetGrid(), StandardView::Anterior, 160, 120);
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep, RenderMode::Block })
    for (const Compositing c : { Compositing::MaximumIntensity, Compositing::MinimumIntensity })
      for (const double margin : { 0.0, 3.0 })
      {
        DisplayState display;
        display.mode = mode;
        display.compositing = c;
        display.sampling = Sampling::Step;
        display.labelMarginMm = margin;
        display.tubeFactor = margin > 0.0 ? 2.0 : 1.0;
        const FramePair p = test::RenderOnAndOff(kShortcut, scene, camera, display);
        SCOPED_TRACE(std::string(ModeName(mode)) + " " + CompositingName(c) + " margin " +
                     std::to_string(margin));
        EXPECT_TRUE(SameFrame(p.on, p.off));
        EXPECT_GT(p.on.stats.markedPixels, 100u);
        // A deep or block ray crosses bricks that cannot beat its brightest (the phantom's
        // noise, sigma 15, keeps most bricks in play: the share is small here).
        if (mode != RenderMode::Superficial)
        {
          EXPECT_LT(p.on.stats.samples, p.off.stats.samples);
        }
      }
}

TEST(BrickSkipping, FloatImagesWithNanAndNegativeValuesAreBitIdentical)
{
  const Volume image = NoisyFloatImage({ 43, 37, 19 }, 11);
  Scene scene(image);
  for (const StandardView view :
       { StandardView::Anterior, StandardView::Left, StandardView::Superior })
    for (const Compositing c : { Compositing::MaximumIntensity, Compositing::MinimumIntensity })
    {
      // Oblique rays, so that they cross bricks through their edges and corners.
      Camera camera = Azimuth(MakeStandardView(image.GetGrid(), view, 97, 83), 17.0);
      camera.position += 0.2 * glm::length(camera.position - camera.focalPoint) * camera.viewUp;
      DisplayState display;
      display.mode = RenderMode::Block;
      display.compositing = c;
      display.sampling = Sampling::Step;
      display.sampleStepMm = 0.37;
      const FramePair p = test::RenderOnAndOff(kShortcut, scene, camera, display);
      EXPECT_TRUE(SameFrame(p.on, p.off));
      EXPECT_LT(p.on.stats.samples, p.off.stats.samples);
    }
}

TEST(BrickSkipping, ABrightBallOnACleanBackgroundSkipsMostSamples)
{
  const Volume image = BrightBall();
  const Grid& g = image.GetGrid();
  Scene scene(image);
  DisplayState display;
  display.mode = RenderMode::Block;
  display.sampling = Sampling::Step;
  for (const Compositing c : { Compositing::MaximumIntensity, Compositing::MinimumIntensity })
  {
    display.compositing = c;
    const FramePair p = test::RenderOnAndOff(
      kShortcut, scene, MakeStandardView(g, StandardView::Anterior, 64, 64), display);
    EXPECT_TRUE(SameFrame(p.on, p.off));
    EXPECT_LT(p.on.stats.samples, p.off.stats.samples / 3) << CompositingName(c);
  }
}

// Walking the bricks is judged frame by frame on the rays that walked them. Through noisy
// tissue (the phantom's organ, deep) it leaves out too few samples for what it costs, so after
// the first frame only every 16th row walks them; over a bright ball on a clean background it
// leaves out most, so every row does, and a renderer that had stopped walking them starts
// again. Every frame is the frame without skipping, bit for bit.
TEST(BrickSkipping, RowsWalkTheBricksOnlyWhileWalkingThemPays)
{
  const Phantom phantom = MakePhantom({ 128, 128, 50 });
  Scene tissue(phantom.image);
  tissue.SetLabels(phantom.labels, ExtractBoundaryVoxels(phantom.labels));
  for (std::size_t o = 0; o < tissue.Objects().size(); ++o)
    tissue.Object(o).visible = tissue.Object(o).name == "organ";
  Camera zoomed = MakeStandardView(phantom.image.GetGrid(), StandardView::Anterior, 128, 128);
  zoomed.viewAngle /= 2.5;
  DisplayState deep;
  deep.mode = RenderMode::Deep;
  deep.sampling = Sampling::Step;
  deep.labelMarginMm = 3.0;
  FrameRenderer unskipped;
  unskipped.SetBrickSkipping(false);
  const Frame reference = unskipped.Render(tissue, zoomed, deep);
  EXPECT_FALSE(reference.stats.bricksEverywhere);
  EXPECT_EQ(reference.stats.bricksWalked, 0u);
  FrameRenderer renderer;
  const Frame first = renderer.Render(tissue, zoomed, deep);
  EXPECT_TRUE(first.stats.bricksEverywhere);
  EXPECT_TRUE(SameFrame(first, reference));
  for (int f = 0; f < 2; ++f)
  {
    const Frame& next = renderer.Render(tissue, zoomed, deep);
    EXPECT_FALSE(next.stats.bricksEverywhere) << "frame " << f + 2;
    EXPECT_GT(next.stats.bricksWalked, 0u) << "frame " << f + 2;
    EXPECT_LT(next.stats.bricksWalked, first.stats.bricksWalked / 8) << "frame " << f + 2;
    EXPECT_TRUE(SameFrame(next, reference)) << "frame " << f + 2;
  }

  const Volume image = BrightBall();
  const Grid& g = image.GetGrid();
  const Scene ball(image);
  DisplayState block;
  block.mode = RenderMode::Block;
  block.sampling = Sampling::Step;
  const Camera front = MakeStandardView(g, StandardView::Anterior, 64, 64);
  const Frame whole = unskipped.Render(ball, front, block);
  // The renderer had stopped: its next frame's probes find that walking pays here.
  const Frame probed = renderer.Render(ball, front, block);
  EXPECT_FALSE(probed.stats.bricksEverywhere);
  EXPECT_TRUE(SameFrame(probed, whole));
  for (int f = 0; f < 2; ++f)
  {
    const Frame& next = renderer.Render(ball, front, block);
    EXPECT_TRUE(next.stats.bricksEverywhere) << "frame " << f + 2;
    EXPECT_LT(next.stats.samples, whole.stats.samples / 3) << "frame " << f + 2;
    EXPECT_TRUE(SameFrame(next, whole)) << "frame " << f + 2;
  }
}

TEST(BrickSkipping, SameFrameOnAnyThreadCount)
{
  const Phantom phantom = MakePhantom({ 96, 96, 40 });
  Scene scene(phantom.image);
  scene.SetLabels(phantom.labels, ExtractBoundaryVoxels(phantom.labels));
  const Camera camera = MakeStandardView(phantom.image.GetGrid(), StandardView::Left, 128, 96);
  DisplayState display;
  display.mode = RenderMode::Deep;
  display.sampling = Sampling::Step;
  display.labelMarginMm = 2.0;
  const unsigned before = GetThreadCount();
  SetThreadCount(1);
  const Frame one = Render(scene, { camera, display });
  for (const unsigned threads : { 2u, 5u })
  {
    SetThreadCount(threads);
    EXPECT_TRUE(SameFrame(one, Render(scene, { camera, display }))) << threads << " threads";
  }
  SetThreadCount(before);
}

// The brick walk, ray by ray: rays in every direction, along the axes (zero components, and a
// negative zero), starting on brick faces and on the block's faces, short and long, through a
// ball whose bricks are tight enough to be left out. MarchBricks gives March's value and t.
TEST(BrickSkipping, TheBrickWalkGivesMarchsValueOnEveryRay)
{
  Grid g;
  g.dims = { 41, 35, 27 };
  auto values = std::make_shared<std::vector<std::int16_t>>(g.VoxelCount());
  std::mt19937 rng(5);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
      {
        const int r2 = (i - 20) * (i - 20) + (j - 17) * (j - 17) + (k - 13) * (k - 13);
        (*values)[g.LinearIndex(i, j, k)] =
          static_cast<std::int16_t>((r2 < 60 ? 900 : -400) + static_cast<int>(rng() % 40));
      }
  const Volume image = Volume::FromVector(g, values);
  const BrickExtremes bricks = BrickExtremes::Compute(image);
  const raycast::Block block(g);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<raycast::BrickRun> runs;
  std::size_t skipped = 0;
  std::size_t all = 0;
  for (int ray = 0; ray < 3000; ++ray)
  {
    glm::dvec3 o(u(rng) * 40.0, u(rng) * 34.0, u(rng) * 26.0);
    glm::dvec3 d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    switch (ray % 6)
    {
      case 1: // along an axis, both ways, with zero and negative-zero components
        d = { 0.0, -0.0, ray % 12 == 1 ? 1.0 : -1.0 };
        break;
      case 2: // in a plane of two axes, from a brick face
        d.z = 0.0;
        o.x = 8.0 * std::floor(o.x / 8.0);
        break;
      case 3: // from the block's face
        o.y = 0.0;
        break;
      default:
        break;
    }
    const std::optional<Interval> span = block.Clip(o, d, { -1e3, 1e3 });
    if (!span)
      continue;
    const double step = 0.05 + 0.6 * u(rng);
    for (const bool maximum : { true, false })
    {
      if (maximum)
      {
        raycast::MaximumPolicy plain;
        raycast::MaximumPolicy walked;
        const std::size_t n = raycast::March(values->data(), g.dims, o, d, *span, step, plain);
        const std::size_t m =
          raycast::MarchBricks(values->data(), g.dims, bricks, o, d, *span, step, walked, runs);
        ASSERT_EQ(plain.value, walked.value) << "ray " << ray;
        ASSERT_EQ(plain.at, walked.at) << "ray " << ray;
        all += n;
        skipped += n - m;
      }
      else
      {
        raycast::MinimumPolicy plain;
        raycast::MinimumPolicy walked;
        raycast::March(values->data(), g.dims, o, d, *span, step, plain);
        raycast::MarchBricks(values->data(), g.dims, bricks, o, d, *span, step, walked, runs);
        ASSERT_EQ(plain.value, walked.value) << "ray " << ray;
        ASSERT_EQ(plain.at, walked.at) << "ray " << ray;
      }
    }
  }
  // Rays through the ball leave out the background's bricks once they have seen it (the rays
  // that miss it see only noise, whose bricks all reach the same bound): about 8% of all.
  EXPECT_GT(skipped, all / 20);
}
