// Gated deep rays (DeepRays::Gated): a deep ray's samples count only inside its owner grown by
// its margin, not in the gaps of a concave object. A C-shaped object with a bright rod in its
// gap shows the rod with span rays and not with gated ones, until the margin grows over the rod.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "BoundaryVoxels.h"
#include "Error.h"
#include "Parallel.h"
#include "Renderer.h"
#include "StandardViews.h"

using namespace segrc;

namespace
{
constexpr float kRod = 900.0f;
constexpr float kObject = 300.0f;

// A C in the xy plane (a thick ring open towards +x) with a bright rod along z at its centre,
// in no object. 1 mm voxels.
struct CScene
{
  LabelMap labels;
  Scene scene;
};

std::unique_ptr<CScene> MakeC()
{
  Grid g;
  g.dims = { 40, 40, 24 };
  g.origin = { -19.5, -19.5, -11.5 };
  auto grey = std::make_shared<std::vector<float>>(g.VoxelCount(), 100.0f);
  auto labels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
      {
        const glm::dvec3 p = g.WorldFromIndex(glm::dvec3(i, j, k));
        const std::size_t v = g.LinearIndex(i, j, k);
        const double ring = std::hypot(std::hypot(p.x, p.y) - 12.0, p.z);
        const double angle = std::atan2(p.y, p.x);
        if (ring < 4.0 && std::abs(angle) > 0.6)
        {
          (*labels)[v] = 1;
          (*grey)[v] = kObject;
        }
        if (std::hypot(p.x, p.y) < 1.6 && std::abs(p.z) < 8.0)
          (*grey)[v] = kRod;
      }
  auto c = std::make_unique<CScene>();
  c->labels = LabelMap::FromVector(g, labels);
  c->labels.DiscoverObjects();
  c->scene = Scene(Volume::FromVector(g, grey));
  c->scene.SetLabels(c->labels, ExtractBoundaryVoxels(c->labels));
  return c;
}

// Looking along +y through both arms of the C and the rod between them.
Camera ThroughTheGap()
{
  Camera camera;
  camera.position = { 0.0, -80.0, 0.0 };
  camera.focalPoint = { 0.0, 0.0, 0.0 };
  camera.viewUp = { 0.0, 0.0, 1.0 };
  camera.parallel = true;
  camera.parallelScale = 20.0;
  camera.clipNear = 40.0;
  camera.clipFar = 120.0;
  camera.width = 41;
  camera.height = 25;
  return camera;
}

float Centre(const Frame& f)
{
  return f.value[f.Index(f.width / 2, f.height / 2)];
}
} // namespace

TEST(GatedDeepRays, SpanShowsTheRodInTheGapAndGatedDoesNot)
{
  const auto c = MakeC();
  for (const Sampling sampling : { Sampling::Step, Sampling::Exact })
  {
    SCOPED_TRACE(SamplingName(sampling));
    RenderSettings s;
    s.camera = ThroughTheGap();
    s.display.mode = RenderMode::Deep;
    s.display.sampling = sampling;
    const Frame span = Render(c->scene, s);
    s.display.deepRays = DeepRays::Gated;
    const Frame gated = Render(c->scene, s);
    const std::size_t centre = span.Index(span.width / 2, span.height / 2);
    ASSERT_EQ(span.object[centre], 0);
    EXPECT_EQ(gated.object, span.object) << "gating changes values, not owners";
    EXPECT_GT(Centre(span), 0.95f * kRod);
    EXPECT_LT(Centre(gated), 1.05f * kObject);
    EXPECT_GT(Centre(gated), 0.95f * kObject);
    EXPECT_GT(gated.stats.gateBytes, 0u);
    EXPECT_EQ(span.stats.gateBytes, 0u);
    // Grown by 6 mm, the C reaches over the rod: gated rays count it again.
    s.display.labelMarginMm = 6.0;
    EXPECT_GT(Centre(Render(c->scene, s)), 0.95f * kRod);
  }
}

TEST(GatedDeepRays, AlphaCompositingIsGatedToo)
{
  const auto c = MakeC();
  RenderSettings s;
  s.camera = ThroughTheGap();
  s.display.mode = RenderMode::Deep;
  s.display.compositing = Compositing::Alpha;
  s.display.window = 1000.0;
  s.display.level = 500.0;
  const Frame span = Render(c->scene, s);
  s.display.deepRays = DeepRays::Gated;
  const Frame gated = Render(c->scene, s);
  const std::size_t centre = span.Index(span.width / 2, span.height / 2);
  // The ramp makes the rod far more opaque and brighter than the object's walls.
  EXPECT_GT(span.rgba[centre].r, gated.rgba[centre].r + 0.05f);
}

TEST(GatedDeepRays, GatesAreKeptAcrossMarginsAndThreadCounts)
{
  const auto c = MakeC();
  RenderSettings s;
  s.camera = ThroughTheGap();
  s.display.mode = RenderMode::Deep;
  s.display.deepRays = DeepRays::Gated;
  s.display.sampling = Sampling::Step;
  FrameRenderer renderer;
  std::vector<float> values;
  for (const double margin : { 1.0, 2.5, 8.0, 1.0 }) // 8 mm rebuilds the gate, 1 mm reuses it
  {
    s.display.labelMarginMm = margin;
    const Frame& kept = renderer.Render(c->scene, s.camera, s.display);
    SetThreadCount(1);
    const Frame fresh = Render(c->scene, s);
    SetThreadCount(0);
    EXPECT_EQ(kept.value, fresh.value) << "margin " << margin;
    if (margin == 1.0)
      values = kept.value;
  }
  s.display.labelMarginMm = 1.0;
  EXPECT_EQ(renderer.Render(c->scene, s.camera, s.display).value, values);
}

TEST(GatedDeepRays, SuperficialAndBlockModesIgnoreTheGate)
{
  const auto c = MakeC();
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Block })
  {
    RenderSettings s;
    s.camera = ThroughTheGap();
    s.display.mode = mode;
    const Frame span = Render(c->scene, s);
    s.display.deepRays = DeepRays::Gated;
    const Frame gated = Render(c->scene, s);
    EXPECT_EQ(span.value, gated.value) << ModeName(mode);
    EXPECT_EQ(gated.stats.gateBytes, 0u);
  }
}

TEST(GatedDeepRays, GatesBeyondTheirBudgetAreRefusedNotAllocated)
{
  const auto c = MakeC();
  RenderSettings s;
  s.camera = ThroughTheGap();
  s.display.mode = RenderMode::Deep;
  s.display.deepRays = DeepRays::Gated;
  FrameRenderer renderer;
  renderer.SetGateBudget(1000); // bytes: far less than the C's box
  try
  {
    renderer.Render(c->scene, s.camera, s.display);
    ADD_FAILURE() << "no error";
  }
  catch (const Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("gated deep rays: the drawn objects' gates would need"),
              std::string::npos)
      << e.what();
  }
  // With room for them, the same renderer draws.
  renderer.SetGateBudget(std::size_t(1) << 30);
  EXPECT_GT(renderer.Render(c->scene, s.camera, s.display).stats.gateBytes, 0u);
}
