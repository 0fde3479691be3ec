// What a first picture of a new scan depends on: the block view (the paper's comparison), the
// camera framing the drawn objects, the grey mapping from their intensities, a threshold object
// for a scan with no segmentation, and tree colours that tell trees apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "BoundaryVoxels.h"
#include "DataWindow.h"
#include "Error.h"
#include "Parallel.h"
#include "ReferenceRenderer.h"
#include "Renderer.h"
#include "StandardViews.h"
#include "Threshold.h"

using namespace segrc;

namespace
{
// A 30^3 grid of noise with one bright ball (label 1) off-centre: a small object in a big block.
struct SmallObject
{
  LabelMap labels;
  Scene scene;
};

SmallObject MakeSmallObject(const glm::dvec3& centre = { 20, 8, 12 }, double radius = 3.0)
{
  Grid g;
  g.dims = { 30, 30, 30 };
  g.spacing = { 1.0, 1.2, 0.9 };
  g.origin = { -15, -18, -13 };
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto values = std::make_shared<std::vector<float>>(g.VoxelCount());
  auto labels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
      {
        const bool inside = glm::distance(glm::dvec3(i, j, k), centre) < radius;
        (*values)[g.LinearIndex(i, j, k)] =
          static_cast<float>(inside ? 800.0 + 100.0 * unit(rng) : 100.0 * unit(rng));
        (*labels)[g.LinearIndex(i, j, k)] = inside ? 1 : 0;
      }
  SmallObject s{ LabelMap::FromVector(g, labels), Scene(Volume::FromVector(g, values)) };
  s.labels.DiscoverObjects();
  s.scene.SetLabels(s.labels, ExtractBoundaryVoxels(s.labels));
  return s;
}

// The box of the pixels an object owns.
struct PixelBox
{
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
PixelBox Owned(const Frame& f)
{
  PixelBox b;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x)
      if (f.object[f.Index(x, y)] >= 0)
      {
        b.x0 = std::min(b.x0, x);
        b.y0 = std::min(b.y0, y);
        b.x1 = std::max(b.x1, x);
        b.y1 = std::max(b.y1, y);
      }
  return b;
}
} // namespace

TEST(BlockMode, MatchesTheBruteForceBlockMip)
{
  SmallObject s = MakeSmallObject();
  for (const bool parallel : { false, true })
  {
    RenderSettings settings;
    settings.camera =
      MakeStandardView(GridBounds(s.scene.Image().GetGrid()), StandardView::Left, 45, 38, parallel);
    settings.camera = Azimuth(settings.camera, 33.0);
    settings.display.mode = RenderMode::Block;
    const Frame f = Render(s.scene, settings);
    const std::vector<double> reference = test::ReferenceBlockMip(s.scene.Image(), settings);
    std::size_t block = 0;
    for (std::size_t p = 0; p < reference.size(); ++p)
    {
      if (f.object[p] == kBlockObject)
      {
        ++block;
        EXPECT_NEAR(f.value[p], reference[p], 1e-3 * std::max(1.0, reference[p])) << p;
      }
      else
      {
        EXPECT_EQ(f.object[p], kNoObject);
        EXPECT_EQ(reference[p], 0.0) << p; // a pixel off the block has nothing to show
      }
    }
    EXPECT_GT(block, f.value.size() / 2); // the block fills the framed view
    EXPECT_EQ(f.stats.spheres, 0u);
    // Objects do not matter to the block: hiding the only one changes nothing.
    s.scene.Object(0).visible = false;
    const Frame hidden = Render(s.scene, settings);
    EXPECT_TRUE(hidden.value == f.value);
    s.scene.Object(0).visible = true;
    // The picture tints the block white, and picking finds no object there.
    const std::vector<std::uint8_t> rgba = ToRgba8(f, s.scene, 1000.0, 500.0);
    const std::size_t centre = f.Index(f.width / 2, f.height / 2);
    EXPECT_EQ(rgba[4 * centre], rgba[4 * centre + 1]);
    EXPECT_FALSE(Pick(f, settings.camera, f.width / 2, f.height / 2).hit);
  }
}

TEST(BlockMode, AlphaAndMinIpCompositeTheBlockTheSameOnAnyThreadCount)
{
  SmallObject s = MakeSmallObject();
  RenderSettings settings;
  settings.camera =
    MakeStandardView(GridBounds(s.scene.Image().GetGrid()), StandardView::Anterior, 50, 40);
  settings.display.mode = RenderMode::Block;
  settings.display.window = 900.0;
  settings.display.level = 450.0;
  for (const Compositing c : { Compositing::Alpha, Compositing::MinimumIntensity })
  {
    settings.display.compositing = c;
    const unsigned saved = GetThreadCount();
    SetThreadCount(1);
    const Frame one = Render(s.scene, settings);
    SetThreadCount(3);
    const Frame three = Render(s.scene, settings);
    SetThreadCount(saved);
    // Exact equality (no NaN here); MinIP frames have no colours, so rgba is empty then.
    EXPECT_EQ(one.object, three.object);
    EXPECT_TRUE(one.value == three.value);
    EXPECT_TRUE(one.rgba == three.rgba);
    EXPECT_EQ(one.rgba.empty(), c != Compositing::Alpha);
    if (c == Compositing::Alpha)
    {
      const glm::vec4 densest =
        *std::max_element(one.rgba.begin(),
                          one.rgba.end(),
                          [](const glm::vec4& a, const glm::vec4& b) { return a.a < b.a; });
      EXPECT_GT(densest.a, 0.1f);
      EXPECT_NEAR(densest.r, densest.g, 1e-6); // the block composites in white
    }
  }
}

TEST(Framing, TheDrawnObjectFillsTheViewFromAnyDirection)
{
  const SmallObject s = MakeSmallObject();
  const DisplayState display;
  const Bounds bounds = s.scene.DrawnBounds(display);
  ASSERT_FALSE(bounds.Empty());
  const int w = 80, h = 60;
  for (const bool parallel : { false, true })
    for (const StandardView view :
         { StandardView::Anterior, StandardView::Left, StandardView::Superior })
      for (const double turn : { 0.0, 40.0, 125.0 })
      {
        SCOPED_TRACE(testing::Message() << (parallel ? "parallel " : "perspective ")
                                        << static_cast<int>(view) << " turned " << turn);
        Camera camera = MakeStandardView(bounds, view, w, h, parallel);
        camera = FrameBounds(Azimuth(camera, turn), bounds);
        RenderSettings settings{ camera, display, nullptr };
        const PixelBox box = Owned(Render(s.scene, settings));
        ASSERT_GE(box.x1, 0);
        // Inside the view, with the border left free ...
        EXPECT_GE(box.x0, 1);
        EXPECT_GE(box.y0, 1);
        EXPECT_LE(box.x1, w - 2);
        EXPECT_LE(box.y1, h - 2);
        // ... and filling it on the tighter side: a box framed loosely would be far smaller.
        const double fill = std::max((box.x1 - box.x0 + 1.0) / w, (box.y1 - box.y0 + 1.0) / h);
        EXPECT_GT(fill, 0.5);
      }
}

TEST(Framing, TheMarginGrowsWhatIsFramedAndEmptyBoundsKeepTheCamera)
{
  const SmallObject s = MakeSmallObject();
  DisplayState display;
  const Bounds plain = s.scene.DrawnBounds(display);
  display.labelMarginMm = 4.0;
  const Bounds dilated = s.scene.DrawnBounds(display);
  EXPECT_NEAR(dilated.hi.x - dilated.lo.x, plain.hi.x - plain.lo.x + 8.0, 1e-9);
  Scene hidden = s.scene;
  hidden.Object(0).visible = false;
  EXPECT_TRUE(hidden.DrawnBounds(display).Empty());
  EXPECT_FALSE(hidden.DrawnBounds(display, 0).Empty()); // one object, drawn or not
  Camera camera;
  const Camera same = FrameBounds(camera, Bounds{});
  EXPECT_EQ(same.position, camera.position);
}

TEST(DataWindow, PercentilesOfTheDrawnObjectsNotOfTheBlock)
{
  SmallObject s = MakeSmallObject();
  const DataWindow w = ComputeDataWindow(s.scene, { &s.labels });
  EXPECT_TRUE(w.fromObjects);
  EXPECT_EQ(w.samples, s.scene.Boundary().objects[0].voxelCount);
  // The ball holds 800..900: the window spans it (within a histogram bin of 900/4096).
  EXPECT_NEAR(w.low, 801.0, 3.0);
  EXPECT_NEAR(w.high, 899.0, 3.0);
  EXPECT_NEAR(w.level, 0.5 * (w.low + w.high), 1e-9);
  // Nothing drawn: the whole image (mostly the 0..100 noise).
  s.scene.Object(0).visible = false;
  const DataWindow all = ComputeDataWindow(s.scene, { &s.labels });
  EXPECT_FALSE(all.fromObjects);
  EXPECT_EQ(all.samples, s.scene.Image().GetGrid().VoxelCount());
  EXPECT_LT(all.low, 5.0);
  EXPECT_NEAR(all.high, 99.0, 3.0); // the ball is under 1% of the block
}

TEST(Threshold, MakesOneObjectAndCanKeepTheLargestComponent)
{
  const SmallObject s = MakeSmallObject();
  const Volume& image = s.scene.Image();
  ThresholdSpec spec = ParseThreshold("700", "--threshold");
  EXPECT_TRUE(std::isinf(spec.high));
  LabelMap ball = ThresholdImage(image, spec);
  ASSERT_EQ(ball.Objects().size(), 1u);
  EXPECT_EQ(ball.Objects()[0].name, "threshold 700..inf");
  EXPECT_TRUE(std::equal(ball.Voxels(),
                         ball.Voxels() + image.GetGrid().VoxelCount(),
                         s.labels.Voxels())); // exactly the bright ball
  // 0..50 of the noise: specks everywhere; the largest component is one of them, connected.
  spec = ParseThreshold("0:50", "--threshold");
  const LabelMap all = ThresholdImage(image, spec);
  spec.largestComponent = true;
  const LabelMap largest = ThresholdImage(image, spec);
  const auto count = [&](const LabelMap& l)
  { return std::count(l.Voxels(), l.Voxels() + image.GetGrid().VoxelCount(), 1); };
  EXPECT_LT(count(largest), count(all));
  EXPECT_GT(count(largest), 0);
  for (std::size_t v = 0; v < image.GetGrid().VoxelCount(); ++v)
  {
    if (largest.Voxels()[v])
    {
      ASSERT_EQ(all.Voxels()[v], 1); // a subset of the thresholded voxels
    }
  }
  // Errors name the option and the image's range.
  EXPECT_THROW(ParseThreshold("9:1", "--threshold"), Error);
  EXPECT_THROW(ParseThreshold("abc", "--threshold"), Error);
  try
  {
    ThresholdImage(image, ParseThreshold("5000", "--threshold"));
    FAIL();
  }
  catch (const Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("no voxel of the image is in that range"),
              std::string::npos);
  }
}

TEST(TreeColours, EachTreeItsOwnDistinctColour)
{
  std::vector<Tube> tubes(5);
  for (int t = 0; t < 5; ++t)
  {
    tubes[t].id = t + 1;
    tubes[t].parentId = t == 1 ? 1 : t == 3 ? 3 : -1; // trees {1,2}, {3,4}, {5}
    tubes[t].points = { { glm::dvec3(t, 0, 0), 1.0 }, { glm::dvec3(t, 1, 0), 1.0 } };
  }
  VesselTree tree = VesselTree::Build(tubes, "test");
  ASSERT_TRUE(ColorTreesDistinctly(tree));
  EXPECT_EQ(tree.FindTube(1)->color, tree.FindTube(2)->color);
  EXPECT_EQ(tree.FindTube(3)->color, tree.FindTube(4)->color);
  EXPECT_NE(tree.FindTube(1)->color, tree.FindTube(3)->color);
  EXPECT_NE(tree.FindTube(3)->color, tree.FindTube(5)->color);
  for (std::size_t i = 0; i < 100; ++i)
  {
    const glm::vec4 c = DistinctColor(i);
    EXPECT_GT(0.299 * c.r + 0.587 * c.g + 0.114 * c.b, 0.5) << i; // light on a dark panel
    EXPECT_GT(glm::distance(glm::vec3(c), glm::vec3(DistinctColor(i + 1))), 0.25f) << i;
  }
  // A file that coloured its trees keeps them.
  tree.SetTubeColor(5, { 0.1f, 0.2f, 0.3f, 1.0f });
  EXPECT_FALSE(ColorTreesDistinctly(tree));
}

TEST(Framing, ATurntableKeepsAnElongatedObjectInEveryFrame)
{
  // A long rod along x: framed from the front it fills the width; turned 90 degrees it would
  // come at the camera end-on. Every frame of the turntable must hold it whole.
  const SmallObject s = MakeSmallObject({ 15, 15, 15 }, 4.0);
  Scene scene = s.scene;
  const DisplayState display;
  Bounds bounds = scene.DrawnBounds(display);
  bounds.lo.x -= 12.0; // stretch the box as a rod would
  bounds.hi.x += 12.0;
  const int w = 64, h = 48;
  for (const bool parallel : { false, true })
  {
    const Camera start = MakeStandardView(bounds, StandardView::Anterior, w, h, parallel);
    const Camera turntable = FrameTurntable(start, bounds, 8);
    for (int f = 0; f < 8; ++f)
    {
      const Camera c = Azimuth(turntable, 45.0 * f);
      for (int corner = 0; corner < 8; ++corner)
      {
        const glm::dvec3 p((corner & 1) ? bounds.hi.x : bounds.lo.x,
                           (corner & 2) ? bounds.hi.y : bounds.lo.y,
                           (corner & 4) ? bounds.hi.z : bounds.lo.z);
        const glm::dvec3 q = c.Project(p);
        EXPECT_GE(q.x, 0.0) << f;
        EXPECT_LE(q.x, w) << f;
        EXPECT_GE(q.y, 0.0) << f;
        EXPECT_LE(q.y, h) << f;
        EXPECT_GT(q.z, c.clipNear) << f;
        EXPECT_LT(q.z, c.clipFar) << f;
      }
    }
  }
}

TEST(DataWindow, PresetsSpreadOverTheWindow)
{
  // The same preset over a narrower window turns more of the ball opaque sooner.
  const SmallObject s = MakeSmallObject();
  RenderSettings settings;
  settings.camera =
    MakeStandardView(s.scene.DrawnBounds(settings.display), StandardView::Anterior, 32, 32);
  settings.display.compositing = Compositing::Alpha;
  settings.display.window = 1000.0;
  settings.display.level = 500.0;
  const Frame wide = Render(s.scene, settings);
  settings.display.window = 100.0;
  settings.display.level = 800.0;
  const Frame narrow = Render(s.scene, settings);
  const std::size_t centre = wide.Index(16, 16);
  ASSERT_GE(wide.object[centre], 0);
  EXPECT_GT(narrow.rgba[centre].a, wide.rgba[centre].a);
}
