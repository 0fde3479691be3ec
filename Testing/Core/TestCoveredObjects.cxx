// Nested labels own no pixel in deep mode (the outer one is in front everywhere): the frame
// says which, and which object covers them, so the user knows what to hide.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "CoveredObjects.h"
#include "Renderer.h"

namespace segrc
{
namespace
{
struct NestedScene
{
  LabelMap labels;
  Scene scene;
};

// Cubes nested in each other around the centre (label 1 half-width 12 mm, 2: 6 mm, 3: 3 mm) and
// a separate cube beside them (label 4): labels 2 and 3 are inside label 1.
std::unique_ptr<NestedScene> MakeNested()
{
  Grid g;
  g.dims = { 48, 32, 32 };
  g.origin = { -15.5, -15.5, -15.5 };
  auto grey = std::make_shared<std::vector<float>>(g.VoxelCount(), 100.0f);
  auto labels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
      {
        const glm::dvec3 p = g.WorldFromIndex(glm::dvec3(i, j, k));
        const double r = std::max({ std::abs(p.x), std::abs(p.y), std::abs(p.z) });
        const double beside = std::max({ std::abs(p.x - 24.0), std::abs(p.y), std::abs(p.z) });
        std::uint16_t& l = (*labels)[g.LinearIndex(i, j, k)];
        l = r < 3 ? 3 : r < 6 ? 2 : r < 12 ? 1 : beside < 4 ? 4 : 0;
      }
  auto n = std::make_unique<NestedScene>();
  n->labels = LabelMap::FromVector(g, labels);
  n->labels.DiscoverObjects();
  n->scene = Scene(Volume::FromVector(g, grey));
  n->scene.SetLabels(n->labels, ExtractBoundaryVoxels(n->labels));
  n->scene.Object(1).name = "enhancing";
  n->scene.Object(2).name = "necrosis";
  return n;
}

RenderSettings FromTheFront()
{
  RenderSettings s;
  s.camera.position = { 4.0, 0.0, 100.0 };
  s.camera.focalPoint = { 4.0, 0.0, 0.0 };
  s.camera.viewUp = { 0.0, 1.0, 0.0 };
  s.camera.parallel = true;
  s.camera.parallelScale = 24.0;
  s.camera.clipNear = 40.0;
  s.camera.clipFar = 160.0;
  s.camera.width = 96;
  s.camera.height = 96;
  s.display.mode = RenderMode::Deep;
  s.display.window = 100.0;
  s.display.level = 50.0;
  return s;
}
} // namespace

TEST(CoveredObjects, NestedLabelsAreNamedWithTheObjectInFront)
{
  const auto n = MakeNested();
  const RenderSettings s = FromTheFront();
  const Frame f = Render(n->scene, s);
  const std::vector<CoveredObject> covered = FindCoveredObjects(f, n->scene, s.camera);
  ASSERT_EQ(covered.size(), 2u);
  EXPECT_EQ(covered[0].object, 1u); // label 2
  EXPECT_EQ(covered[1].object, 2u); // label 3
  for (const CoveredObject& c : covered)
  {
    EXPECT_EQ(c.ownPixels, 0u);
    EXPECT_GT(c.footprintPixels, 10u);
    EXPECT_EQ(c.coveredBy, 0); // label 1 is in front of both
  }
  const std::size_t drawn = static_cast<std::size_t>(
    std::count_if(f.object.begin(), f.object.end(), [](int o) { return o >= 0; }));
  ASSERT_EQ(drawn, 2800u); // labels 1 and 4, as this frame draws them
  EXPECT_EQ(DescribeCoveredObject(covered[1], n->scene, drawn),
            "label 3 (necrosis) owns 0 of 2,800 drawn pixels: it lies inside or behind label 1; "
            "hide label 1 to see it");
}

TEST(CoveredObjects, HidingTheOuterLabelUncoversTheNextOne)
{
  auto n = MakeNested();
  n->scene.Object(0).visible = false;
  const RenderSettings s = FromTheFront();
  const Frame f = Render(n->scene, s);
  const std::vector<CoveredObject> covered = FindCoveredObjects(f, n->scene, s.camera);
  ASSERT_EQ(covered.size(), 1u);
  EXPECT_EQ(covered[0].object, 2u);
  EXPECT_EQ(covered[0].coveredBy, 1); // now label 2 is in front of label 3
}

TEST(CoveredObjects, ObjectsSideBySideAreNotReported)
{
  auto n = MakeNested();
  n->scene.Object(1).visible = false;
  n->scene.Object(2).visible = false;
  const RenderSettings s = FromTheFront();
  const Frame f = Render(n->scene, s);
  EXPECT_TRUE(FindCoveredObjects(f, n->scene, s.camera).empty());
}

} // namespace segrc
