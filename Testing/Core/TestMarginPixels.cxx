// Label or margin, per pixel (DisplayState::showMargin): the renderer's flag against where the
// brute-force reference's extreme lies, the frame left as it was with the option off, and the
// hatch the grey mappings draw.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "BoundaryVoxels.h"
#include "FrameCompare.h"
#include "MarginPixels.h"
#include "ReferenceRenderer.h"
#include "Renderer.h"
#include "StandardViews.h"

using namespace segrc;

namespace
{
// Noise over an oblique, anisotropic grid (so the extreme along a ray is seldom tied), a blob
// label and a straight tube beside it.
struct ShellScene
{
  LabelMap labels;
  Scene scene;
  glm::dvec3 tubeA, tubeB;
  double tubeRadius = 1.2;
};

ShellScene MakeShellScene()
{
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Grid g;
  g.dims = { 24, 20, 16 };
  g.spacing = { 1.0, 1.2, 0.9 };
  g.origin = { -12.0, -11.0, -7.0 };
  g.direction =
    glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(20.0), glm::dvec3(0.3, 0.2, 1.0)));
  auto values = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount());
  for (auto& v : *values)
    v = static_cast<std::uint16_t>(unit(rng) * 1000.0);
  auto voxels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
        if (glm::distance(glm::dvec3(i, j, k), glm::dvec3(9, 10, 8)) < 4.5)
          (*voxels)[g.LinearIndex(i, j, k)] = 1;
  ShellScene s{ LabelMap::FromVector(g, voxels), Scene(Volume::FromVector(g, values)), {}, {} };
  s.labels.DiscoverObjects();
  s.scene.SetLabels(s.labels, ExtractBoundaryVoxels(s.labels));
  s.tubeA = g.WorldFromIndex({ 17.0, 4.0, 4.0 });
  s.tubeB = g.WorldFromIndex({ 18.0, 16.0, 11.0 });
  Tube tube;
  tube.id = 1;
  for (int p = 0; p <= 10; ++p)
    tube.points.push_back({ s.tubeA + (p / 10.0) * (s.tubeB - s.tubeA), s.tubeRadius });
  s.scene.SetTubes(VesselTree::Build({ tube }, "shell"));
  return s;
}

// The reference's own answer, from its sample point: the label map's nearest voxel, or the
// distance to the tube's axis.
bool ReferenceInShell(const ShellScene& s, const test::ReferencePixel& r)
{
  if (s.scene.Object(static_cast<std::size_t>(r.object)).kind == ObjectKind::Tube)
  {
    const glm::dvec3 ab = s.tubeB - s.tubeA;
    const double t = std::clamp(glm::dot(r.sampleWorld - s.tubeA, ab) / glm::dot(ab, ab), 0.0, 1.0);
    return glm::distance(r.sampleWorld, s.tubeA + t * ab) > s.tubeRadius;
  }
  const Grid& g = s.labels.GetGrid();
  const glm::dvec3 index = g.IndexFromWorld(r.sampleWorld);
  const glm::ivec3 nearest(std::lround(index.x), std::lround(index.y), std::lround(index.z));
  return s.labels.At(nearest.x, nearest.y, nearest.z) != 1;
}

struct Agreement
{
  std::size_t drawn = 0, tube = 0, shell = 0, ties = 0, tiedApart = 0;
};

// Every drawn pixel's flag must be the reference's, except where the extreme is tied between
// two places (the renderer's sample has the reference's value within rounding but lies
// elsewhere): counted, and only there may they differ.
Agreement Compare(const ShellScene& s, const RenderSettings& settings)
{
  const Frame frame = Render(s.scene, settings);
  const auto reference = test::ReferenceRender(s.scene, s.labels, settings);
  Agreement a;
  EXPECT_EQ(frame.margin.size(), frame.object.size());
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x)
    {
      const std::size_t p = frame.Index(x, y);
      const test::ReferencePixel& r = reference[p];
      EXPECT_EQ(frame.object[p], r.object) << x << "," << y;
      if (r.object < 0)
      {
        EXPECT_EQ(frame.margin[p], 0) << x << "," << y;
        continue;
      }
      ++a.drawn;
      a.tube += s.scene.Object(static_cast<std::size_t>(r.object)).kind == ObjectKind::Tube;
      const bool shell = ReferenceInShell(s, r);
      a.shell += shell ? 1 : 0;
      const glm::dvec3 mine = Pick(frame, settings.camera, x, y).sampleWorld;
      const double there = s.scene.Image().SampleAtWorld(mine);
      const bool tied = std::abs(there - r.value) <= 2e-4 * std::max(1.0, std::abs(r.value)) &&
                        glm::distance(mine, r.sampleWorld) > 1e-2;
      a.ties += tied ? 1 : 0;
      if ((frame.margin[p] != 0) != shell)
      {
        EXPECT_TRUE(tied) << "pixel " << x << "," << y << ": the renderer says "
                          << (shell ? "object" : "shell") << ", the reference's extreme " << r.value
                          << " lies at " << r.sampleWorld.x << "," << r.sampleWorld.y << ","
                          << r.sampleWorld.z;
        ++a.tiedApart;
      }
    }
  return a;
}

RenderSettings ShellSettings(const ShellScene& s, RenderMode mode, Compositing compositing)
{
  RenderSettings settings;
  settings.display.mode = mode;
  settings.display.compositing = compositing;
  settings.display.labelMarginMm = 2.5;
  settings.display.tubeFactor = 1.8;
  settings.display.showMargin = true;
  // Framed on what is drawn, odd and non-square.
  settings.camera =
    MakeStandardView(s.scene.DrawnBounds(settings.display), StandardView::Anterior, 61, 50, false);
  settings.camera = Azimuth(settings.camera, 35.0);
  return settings;
}
} // namespace

TEST(MarginPixels, TheFlagIsWhereTheReferencesExtremeLies)
{
  const ShellScene s = MakeShellScene();
  for (const RenderMode mode : { RenderMode::Deep, RenderMode::Superficial })
    for (const Compositing compositing :
         { Compositing::MaximumIntensity, Compositing::MinimumIntensity })
      for (const Sampling sampling : { Sampling::Exact, Sampling::Step })
      {
        SCOPED_TRACE(testing::Message() << ModeName(mode) << " " << CompositingName(compositing)
                                        << " " << SamplingName(sampling));
        RenderSettings settings = ShellSettings(s, mode, compositing);
        settings.display.sampling = sampling;
        const Agreement a = Compare(s, settings);
        // Both kinds of pixel are there to be told apart, and ties are rare.
        EXPECT_GT(a.drawn, 300u);
        EXPECT_GT(a.tube, 50u);
        EXPECT_GT(a.drawn - a.tube, 200u);
        EXPECT_GT(a.shell, a.drawn / 10);
        EXPECT_LT(a.shell, a.drawn);
        EXPECT_LE(a.ties, a.drawn / 100);
        std::cout << ModeName(mode) << " " << CompositingName(compositing) << " "
                  << SamplingName(sampling) << ": " << a.drawn << " drawn (" << a.tube << " tube), "
                  << a.shell << " in the shell, " << a.ties << " tied, " << a.tiedApart
                  << " differing at a tie\n";
      }
}

TEST(MarginPixels, NothingIsMarkedUndilatedAndTheFrameIsUnchangedWithTheOptionOff)
{
  const ShellScene s = MakeShellScene();
  RenderSettings settings = ShellSettings(s, RenderMode::Deep, Compositing::MaximumIntensity);
  const Frame marked = Render(s.scene, settings);
  settings.display.showMargin = false;
  Frame plain = Render(s.scene, settings);
  EXPECT_TRUE(plain.margin.empty());
  // Only the flags differ.
  plain.margin = marked.margin;
  EXPECT_TRUE(test::SameFrame(plain, marked));

  // Undilated (margin 0, factor 1): no shell, no mark.
  settings.display.showMargin = true;
  settings.display.labelMarginMm = 0.0;
  settings.display.tubeFactor = 1.0;
  const Frame undilated = Render(s.scene, settings);
  ASSERT_EQ(undilated.margin.size(), undilated.object.size());
  EXPECT_EQ(std::count(undilated.margin.begin(), undilated.margin.end(), 1), 0);

  // Alpha compositing has no one sample per pixel: nothing is marked.
  settings.display.labelMarginMm = 2.5;
  settings.display.compositing = Compositing::Alpha;
  EXPECT_TRUE(Render(s.scene, settings).margin.empty());
}

TEST(MarginPixels, TheGreyMappingsHatchOnlyMarkedPixels)
{
  const ShellScene s = MakeShellScene();
  RenderSettings settings = ShellSettings(s, RenderMode::Deep, Compositing::MaximumIntensity);
  const Frame marked = Render(s.scene, settings);
  Frame plain = marked;
  plain.margin.clear();
  const double window = 800.0, level = 500.0;
  const auto greyMarked = ToGrey8(marked, window, level);
  const auto greyPlain = ToGrey8(plain, window, level);
  const auto rgbaMarked = ToRgba8(marked, s.scene, window, level, 0.5);
  const auto rgbaPlain = ToRgba8(plain, s.scene, window, level, 0.5);
  std::size_t striped = 0;
  for (int y = 0; y < marked.height; ++y)
    for (int x = 0; x < marked.width; ++x)
    {
      const std::size_t p = marked.Index(x, y);
      const bool stripe = marked.margin[p] != 0 && OnMarginHatch(x, y);
      striped += stripe ? 1 : 0;
      if (!stripe)
      {
        EXPECT_EQ(greyMarked[p], greyPlain[p]) << x << "," << y;
        for (std::size_t k = 0; k < 4; ++k)
          EXPECT_EQ(rgbaMarked[4 * p + k], rgbaPlain[4 * p + k]) << x << "," << y;
        continue;
      }
      // A stripe is at least a quarter of the range lighter or darker than the grey it hides.
      EXPECT_GE(std::abs(greyMarked[p] - greyPlain[p]), 63) << x << "," << y;
      EXPECT_NE(rgbaMarked[4 * p + 1], rgbaPlain[4 * p + 1]) << x << "," << y;
    }
  EXPECT_GT(striped, 50u);
}
