// The exact (step-free) MIP and MinIP: closed-form cases, the refined dense reference, thread
// counts, dilation, and that it never falls below any stepped sample.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "BoundaryVoxels.h"
#include "Parallel.h"
#include "ReferenceRenderer.h"
#include "Renderer.h"
#include "StandardViews.h"

using namespace segrc;

namespace
{
template<typename F>
Scene ImageScene(const glm::ivec3& dims, F value, LabelMap* labels = nullptr)
{
  Grid g;
  g.dims = dims;
  auto values = std::make_shared<std::vector<float>>(g.VoxelCount());
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i)
        (*values)[g.LinearIndex(i, j, k)] = static_cast<float>(value(i, j, k));
  Scene scene(Volume::FromVector(g, values));
  if (labels)
  {
    *labels =
      LabelMap::FromVector(g, std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 1));
    labels->DiscoverObjects();
    scene.SetLabels(*labels, ExtractBoundaryVoxels(*labels));
  }
  return scene;
}

// A parallel camera looking down -z (or along `forward`) at one pixel's ray through `through`.
Camera OneRay(const glm::dvec3& through, const glm::dvec3& forward)
{
  Camera c;
  c.parallel = true;
  c.parallelScale = 1e-3;
  c.width = 1;
  c.height = 1;
  c.focalPoint = through;
  c.position = through - 50.0 * glm::normalize(forward);
  c.viewUp = std::abs(forward.z) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  c.clipNear = 1.0;
  c.clipFar = 200.0;
  return c;
}

float BlockValue(const Scene& scene,
                 const Camera& camera,
                 Compositing compositing,
                 Sampling sampling)
{
  RenderSettings s;
  s.camera = camera;
  s.display.mode = RenderMode::Block;
  s.display.compositing = compositing;
  s.display.sampling = sampling;
  s.display.sampleStepMm = 0.7;
  return Render(scene, s).value[0];
}
} // namespace

TEST(ExactMip, ClosedFormCases)
{
  // A linear ramp along x: the maximum over a ray is at its far end, exactly.
  const Scene ramp = ImageScene({ 9, 5, 5 }, [](int i, int, int) { return 10.0 * i; });
  const Camera oblique = OneRay({ 4.0, 2.0, 2.0 }, { 1.0, 0.37, 0.21 });
  const float exact = BlockValue(ramp, oblique, Compositing::MaximumIntensity, Sampling::Exact);
  // Where the ray leaves the block: x = 8 unless y or z leave first.
  const double tx = (8.0 - 4.0) / 1.0;
  const double ty = (4.0 - 2.0) / 0.37;
  const double tz = (4.0 - 2.0) / 0.21;
  const double t = std::min({ tx, ty, tz });
  EXPECT_NEAR(exact, 10.0 * (4.0 + t), 1e-3);
  EXPECT_NEAR(BlockValue(ramp, oblique, Compositing::MinimumIntensity, Sampling::Exact),
              10.0 * (4.0 - std::min({ 4.0 / 1.0, 2.0 / 0.37, 2.0 / 0.21 })),
              1e-3);

  // One bright voxel: a ray through its centre meets its value; one 0.3 voxels beside it meets
  // the trilinear value there. A step of 0.7 mm misses both.
  const Scene bright = ImageScene(
    { 7, 7, 7 }, [](int i, int j, int k) { return i == 3 && j == 3 && k == 3 ? 100 : 0; });
  EXPECT_NEAR(BlockValue(bright,
                         OneRay({ 3, 3, 3 }, { 0.3, 0.2, 1.0 }),
                         Compositing::MaximumIntensity,
                         Sampling::Exact),
              100.0,
              1e-3);
  EXPECT_NEAR(
    BlockValue(
      bright, OneRay({ 3.3, 3, 3 }, { 0, 0, 1 }), Compositing::MaximumIntensity, Sampling::Exact),
    70.0,
    1e-3);

  // A cell with 0 at two opposite corners and 1 at the six others: along its diagonal the
  // interpolant is 3s(1-s), whose maximum 0.75 lies inside the cell, at no corner.
  const Scene cell =
    ImageScene({ 2, 2, 2 },
               [](int i, int j, int k) { return (i + j + k == 0 || i + j + k == 3) ? 0.0 : 1.0; });
  EXPECT_NEAR(
    BlockValue(
      cell, OneRay({ 0.5, 0.5, 0.5 }, { 1, 1, 1 }), Compositing::MaximumIntensity, Sampling::Exact),
    0.75,
    1e-6);
  EXPECT_NEAR(
    BlockValue(
      cell, OneRay({ 0.5, 0.5, 0.5 }, { 1, 1, 1 }), Compositing::MinimumIntensity, Sampling::Exact),
    0.0,
    1e-6);
}

TEST(ExactMip, MatchesTheRefinedReferenceAndNeverFallsBelowASample)
{
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  LabelMap labels;
  const Scene scene = ImageScene(
    { 14, 12, 10 }, [&](int, int, int) { return unit(rng) * 1000.0; }, &labels);
  std::mt19937 cameraRng(3);
  for (const RenderMode mode : { RenderMode::Deep, RenderMode::Superficial })
    for (const Compositing compositing :
         { Compositing::MaximumIntensity, Compositing::MinimumIntensity })
      for (const bool parallel : { false, true })
      {
        SCOPED_TRACE(testing::Message() << static_cast<int>(mode) << " "
                                        << static_cast<int>(compositing) << " " << parallel);
        RenderSettings s;
        s.camera = MakeStandardView(
          GridBounds(scene.Image().GetGrid()), StandardView::Left, 24, 20, parallel);
        s.camera = Azimuth(s.camera, 20.0 + 40.0 * unit(cameraRng));
        s.display.mode = mode;
        s.display.compositing = compositing;
        s.display.sampling = Sampling::Exact;
        const Frame exact = Render(scene, s);
        const auto reference = test::ReferenceRender(scene, labels, s);
        s.display.sampling = Sampling::Step;
        const Frame stepped = Render(scene, s);
        std::size_t drawn = 0;
        for (std::size_t p = 0; p < reference.size(); ++p)
        {
          ASSERT_EQ(exact.object[p], reference[p].object) << p;
          ASSERT_EQ(exact.object[p], stepped.object[p]) << p;
          if (exact.object[p] < 0)
            continue;
          ++drawn;
          // The refined reference approaches the extreme from inside: exact is at least as far.
          EXPECT_NEAR(exact.value[p], reference[p].value, 2e-4 * std::max(1.0, reference[p].value))
            << p;
          if (compositing == Compositing::MaximumIntensity)
            EXPECT_GE(exact.value[p], stepped.value[p] - 1e-3f) << p;
          else
            EXPECT_LE(exact.value[p], stepped.value[p] + 1e-3f) << p;
        }
        EXPECT_GT(drawn, 100u);
      }
}

TEST(ExactMip, BitIdenticalOnAnyThreadCountAndDilationNeverLowersIt)
{
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Grid g;
  g.dims = { 20, 20, 16 };
  auto values = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount());
  for (auto& v : *values)
    v = static_cast<std::uint16_t>(unit(rng) * 4000.0);
  auto voxels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  for (int k = 4; k < 12; ++k)
    for (int j = 5; j < 14; ++j)
      for (int i = 6; i < 13; ++i)
        (*voxels)[g.LinearIndex(i, j, k)] = 1;
  LabelMap labels = LabelMap::FromVector(g, voxels);
  labels.DiscoverObjects();
  Scene scene(Volume::FromVector(g, values));
  scene.SetLabels(labels, ExtractBoundaryVoxels(labels));
  RenderSettings s;
  s.camera = MakeStandardView(GridBounds(g), StandardView::Anterior, 48, 40);
  s.camera = Azimuth(s.camera, 30.0);
  s.display.sampling = Sampling::Exact;
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
  {
    s.display.mode = mode;
    s.display.labelMarginMm = 0.0;
    const unsigned saved = GetThreadCount();
    SetThreadCount(1);
    const Frame one = Render(scene, s);
    SetThreadCount(4);
    const Frame four = Render(scene, s);
    SetThreadCount(saved);
    EXPECT_TRUE(one.value == four.value);
    EXPECT_EQ(one.object, four.object);
    if (mode == RenderMode::Deep)
    {
      s.display.labelMarginMm = 1.5;
      const Frame dilated = Render(scene, s);
      for (std::size_t p = 0; p < one.value.size(); ++p)
      {
        if (one.object[p] >= 0 && dilated.object[p] == one.object[p])
        {
          EXPECT_GE(dilated.value[p], one.value[p]) << p;
        }
      }
    }
  }
}
