#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "BoundaryVoxels.h"
#include "Error.h"
#include "FrameCompare.h"
#include "Parallel.h"
#include "ReferenceRenderer.h"
#include "Renderer.h"
#include "StandardViews.h"
#include "TestScenes.h"
#include "TransferFunctionPresets.h"

using namespace segrc;

namespace
{
// A small random scene: an oblique, anisotropic grid of random intensities, three label blobs
// and a two-tube vessel tree running through them.
struct RandomScene
{
  LabelMap labels;
  Scene scene;
};

RandomScene MakeRandomScene(unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Grid g;
  g.dims = { 22, 18, 14 };
  g.spacing = { 1.0, 1.25, 0.8 };
  g.origin = { -10.0, -11.0, -5.0 };
  g.direction =
    glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(25.0), glm::dvec3(0.2, 0.3, 1.0)));
  auto values = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount());
  for (auto& v : *values)
    v = static_cast<std::uint16_t>(unit(rng) * 1000.0);
  auto labelVoxels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  for (int blob = 0; blob < 3; ++blob)
  {
    const glm::dvec3 c(3 + unit(rng) * 16, 3 + unit(rng) * 12, 3 + unit(rng) * 8);
    const double r = 2.0 + unit(rng) * 3.0;
    for (int k = 0; k < g.dims.z; ++k)
      for (int j = 0; j < g.dims.y; ++j)
        for (int i = 0; i < g.dims.x; ++i)
          if (glm::distance(glm::dvec3(i, j, k), c) < r)
            (*labelVoxels)[g.LinearIndex(i, j, k)] = static_cast<std::uint16_t>(blob + 1);
  }
  RandomScene s{ LabelMap::FromVector(g, labelVoxels), Scene(Volume::FromVector(g, values)) };
  s.labels.DiscoverObjects();
  s.scene.SetLabels(s.labels, ExtractBoundaryVoxels(s.labels));
  std::vector<Tube> tubes(2);
  for (int t = 0; t < 2; ++t)
  {
    tubes[static_cast<std::size_t>(t)].id = t + 1;
    tubes[static_cast<std::size_t>(t)].parentId = t == 0 ? -1 : 1;
    tubes[static_cast<std::size_t>(t)].parentPoint = t == 0 ? -1 : 5;
    glm::dvec3 p = g.WorldFromIndex({ 2 + unit(rng) * 6, 2 + unit(rng) * 6, 2 + unit(rng) * 4 });
    const glm::dvec3 heading =
      glm::normalize(glm::dvec3(unit(rng) - 0.3, unit(rng) - 0.3, unit(rng) - 0.5));
    for (int k = 0; k < 12; ++k)
    {
      tubes[static_cast<std::size_t>(t)].points.push_back({ p, 0.6 + unit(rng) * 1.2 });
      p += 1.0 * heading + 0.4 * glm::dvec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
    }
  }
  s.scene.SetTubes(VesselTree::Build(tubes, "random"));
  return s;
}

Camera RandomCamera(std::mt19937& rng, bool parallel)
{
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Camera c;
  c.focalPoint = { unit(rng) * 2, unit(rng) * 2, unit(rng) * 2 };
  glm::dvec3 dir = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
  c.position = c.focalPoint + 60.0 * dir;
  c.viewUp = glm::normalize(glm::cross(dir, glm::dvec3(unit(rng), unit(rng), unit(rng))));
  c.viewAngle = 30.0;
  c.parallel = parallel;
  c.parallelScale = 16.0;
  c.clipNear = 30.0;
  c.clipFar = 95.0;
  c.width = 41; // odd and non-square on purpose
  c.height = 36;
  return c;
}

void ExpectMatchesReference(const RandomScene& s, const RenderSettings& settings)
{
  const Frame frame = Render(s.scene, settings);
  const auto reference = test::ReferenceRender(s.scene, s.labels, settings);
  std::size_t covered = 0;
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x)
    {
      const std::size_t p = frame.Index(x, y);
      const test::ReferencePixel& r = reference[p];
      ASSERT_EQ(frame.object[p], r.object) << "pixel " << x << "," << y;
      if (r.object < 0)
        continue;
      ++covered;
      EXPECT_EQ(frame.point[p], r.point) << "pixel " << x << "," << y;
      EXPECT_NEAR(frame.viewDepth[p], r.depth, 1e-4 * std::max(1.0, r.depth))
        << "pixel " << x << "," << y;
      // The renderer interpolates in float from index-space steps, the reference in double from
      // world positions: 1e-3 relative covers float rounding of 0..1000 data.
      EXPECT_NEAR(frame.value[p], r.value, 1e-3 * std::max(1.0, std::abs(r.value)))
        << "pixel " << x << "," << y;
      // Where the value was found: stepped, the reference's sample; exact, a point where the
      // interpolant takes the value (two places can reach it within rounding, so the reference's
      // point need not be the same one).
      if (settings.display.sampling == Sampling::Step)
      {
        EXPECT_NEAR(frame.sampleDepth[p], r.sampleDepth, 1e-4 * std::max(1.0, r.sampleDepth))
          << "pixel " << x << "," << y;
      }
      else
      {
        const Ray ray = settings.camera.PixelRay(x, y);
        const double t = frame.sampleDepth[p] / glm::dot(ray.direction, settings.camera.Forward());
        EXPECT_NEAR(s.scene.Image().SampleAtWorld(ray.At(t)),
                    frame.value[p],
                    1e-3 * std::max(1.0, std::abs(r.value)))
          << "pixel " << x << "," << y;
      }
    }
  EXPECT_GT(covered, 20u);
}
} // namespace

TEST(Renderer, MatchesBruteForceReference)
{
  for (unsigned seed = 1; seed <= 6; ++seed)
  {
    RandomScene s = MakeRandomScene(seed);
    std::mt19937 rng(seed * 7919);
    for (const bool parallel : { false, true })
      for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
      {
        SCOPED_TRACE(testing::Message()
                     << "seed " << seed << (parallel ? " parallel" : " perspective")
                     << (mode == RenderMode::Deep ? " deep" : " superficial"));
        RenderSettings settings;
        settings.camera = RandomCamera(rng, parallel);
        settings.display.mode = mode;
        settings.display.labelMarginMm = seed % 2 ? 0.0 : 1.5;
        settings.display.tubeFactor = seed % 3 ? 1.0 : 1.6;
        settings.display.compositing =
          seed == 4 ? Compositing::MinimumIntensity : Compositing::MaximumIntensity;
        ExpectMatchesReference(s, settings);
      }
  }
}

TEST(Renderer, GatedDeepRaysMatchTheBruteForceReference)
{
  // Gated deep rays: only samples inside the owner (its voxels, or its dilated spheres) count.
  std::size_t differ = 0;
  for (unsigned seed = 1; seed <= 4; ++seed)
  {
    RandomScene s = MakeRandomScene(seed);
    std::mt19937 rng(seed * 104729);
    for (const bool parallel : { false, true })
      for (const Sampling sampling : { Sampling::Step, Sampling::Exact })
      {
        SCOPED_TRACE(testing::Message() << "seed " << seed << (parallel ? " parallel" : "") << " "
                                        << SamplingName(sampling));
        RenderSettings settings;
        settings.camera = RandomCamera(rng, parallel);
        settings.display.mode = RenderMode::Deep;
        settings.display.deepRays = DeepRays::Gated;
        settings.display.sampling = sampling;
        settings.display.labelMarginMm = seed % 2 ? 0.0 : 1.5;
        settings.display.tubeFactor = seed % 3 ? 1.0 : 1.6;
        settings.display.compositing =
          seed == 4 ? Compositing::MinimumIntensity : Compositing::MaximumIntensity;
        ExpectMatchesReference(s, settings);
        const Frame gated = Render(s.scene, settings);
        settings.display.deepRays = DeepRays::Span;
        const Frame span = Render(s.scene, settings);
        for (std::size_t p = 0; p < gated.value.size(); ++p)
          differ += gated.value[p] != span.value[p] ? 1 : 0;
      }
  }
  // The random blobs and tubes are concave together: some rays cross gaps the gate leaves out.
  EXPECT_GT(differ, 50u);
}

TEST(Renderer, HiddenObjectsAndSubtreesCastNoRay)
{
  RandomScene s = MakeRandomScene(11);
  std::mt19937 rng(5);
  RenderSettings settings;
  settings.camera = RandomCamera(rng, false);
  s.scene.Object(1).visible = false;           // a label object
  s.scene.Tubes().SetSubtreeVisible(1, false); // both tubes
  const Frame frame = Render(s.scene, settings);
  for (const std::int32_t o : frame.object)
  {
    EXPECT_NE(o, 1);
    if (o >= 0)
    {
      EXPECT_EQ(s.scene.Object(static_cast<std::size_t>(o)).kind, ObjectKind::Label);
    }
  }
  ExpectMatchesReference(s, settings);
  s.scene.Tubes().SetTubeVisible(2, true); // the child alone comes back
  const Frame again = Render(s.scene, settings);
  const int child = s.scene.FindTubeObject(2);
  EXPECT_NE(std::find(again.object.begin(), again.object.end(), child), again.object.end());
  EXPECT_EQ(std::find(again.object.begin(), again.object.end(), s.scene.FindTubeObject(1)),
            again.object.end());
}

// A 9x9x9 volume of the constant 10 around the origin, with one tube (id 1) of `points`.
static Scene ConstantSceneWithTube(std::vector<TubePoint> points)
{
  Grid g;
  g.dims = { 9, 9, 9 };
  g.origin = { -4, -4, -4 };
  auto values = std::make_shared<std::vector<std::uint8_t>>(g.VoxelCount(), 10);
  Scene scene(Volume::FromVector(g, values));
  Tube t;
  t.id = 1;
  t.points = std::move(points);
  scene.SetTubes(VesselTree::Build({ t }, "tube"));
  return scene;
}

TEST(Renderer, OneSphereHasTheKnownDiscAndDepth)
{
  const Scene scene = ConstantSceneWithTube({ { { 0.5, -0.25, 1.0 }, 3.0 } });
  RenderSettings s;
  s.camera.parallel = true;
  s.camera.parallelScale = 8.0;
  s.camera.position = { 0, 0, 50 };
  s.camera.focalPoint = { 0, 0, 0 };
  s.camera.clipNear = 1;
  s.camera.clipFar = 100;
  s.camera.width = s.camera.height = 64; // 0.25 mm pixels
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
  {
    s.display.mode = mode;
    const Frame f = Render(scene, s);
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
      {
        const double wx = -8.0 + (x + 0.5) * 0.25;
        const double wy = -8.0 + (y + 0.5) * 0.25;
        const double d2 = (wx - 0.5) * (wx - 0.5) + (wy + 0.25) * (wy + 0.25);
        const std::size_t p = f.Index(x, y);
        ASSERT_EQ(f.object[p] == 0, d2 <= 9.0) << x << "," << y;
        if (f.object[p] == 0)
        {
          // Tube sphere: front at the centre's depth minus r (49 - 3), wherever the disc is hit.
          EXPECT_NEAR(f.viewDepth[p], 46.0, 1e-5);
          EXPECT_FLOAT_EQ(f.value[p], 10.0f); // constant volume: MIP is the constant
        }
      }
  }
}

TEST(Renderer, LabelCoveringTheVolumeIsAPlainBlockMip)
{
  Grid g;
  g.dims = { 12, 10, 8 };
  g.spacing = { 1.0, 0.9, 1.3 };
  g.origin = { -5, -4, -5 };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto values = std::make_shared<std::vector<float>>(g.VoxelCount());
  for (auto& v : *values)
    v = static_cast<float>(unit(rng) * 100.0);
  LabelMap labels =
    LabelMap::FromVector(g, std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 1));
  labels.DiscoverObjects();
  Scene scene(Volume::FromVector(g, values));
  scene.SetLabels(labels, ExtractBoundaryVoxels(labels));
  for (const bool parallel : { true, false })
  {
    std::mt19937 cameraRng(parallel ? 1 : 2);
    RenderSettings s;
    s.camera = RandomCamera(cameraRng, parallel);
    s.camera.clipNear = 1.0;
    s.display.mode = RenderMode::Deep;
    const Frame f = Render(scene, s);
    const std::vector<double> block = test::ReferenceBlockMip(scene.Image(), s);
    std::size_t compared = 0;
    for (std::size_t p = 0; p < block.size(); ++p)
    {
      if (block[p] > 0.0)
      {
        ASSERT_EQ(f.object[p], 0);
        EXPECT_NEAR(f.value[p], block[p], 1e-3) << p;
        ++compared;
      }
    }
    EXPECT_GT(compared, 100u);
  }
}

TEST(Renderer, LargerDilationNeverLowersDeepMip)
{
  RandomScene s = MakeRandomScene(21);
  for (std::size_t o = 1; o < s.scene.Objects().size(); ++o)
    s.scene.Object(o).visible = false; // one visible object
  std::mt19937 rng(8);
  RenderSettings settings;
  settings.camera = RandomCamera(rng, false);
  Frame previous = Render(s.scene, settings);
  for (const double margin : { 0.5, 1.0, 2.0, 3.0 })
  {
    settings.display.labelMarginMm = margin;
    const Frame f = Render(s.scene, settings);
    for (std::size_t p = 0; p < f.value.size(); ++p)
      ASSERT_GE(f.value[p], previous.value[p]) << "margin " << margin << " pixel " << p;
    previous = f;
  }
}

TEST(Renderer, PickingReturnsTheNearestObject)
{
  RandomScene s = MakeRandomScene(31);
  std::mt19937 rng(13);
  RenderSettings settings;
  settings.camera = RandomCamera(rng, false);
  const Frame f = Render(s.scene, settings);
  const auto reference = test::ReferenceRender(s.scene, s.labels, settings);
  for (int y = 0; y < f.height; y += 3)
    for (int x = 0; x < f.width; x += 3)
    {
      const PickResult pick = Pick(f, settings.camera, x, y);
      const test::ReferencePixel& r = reference[f.Index(x, y)];
      ASSERT_EQ(pick.hit, r.object >= 0);
      if (!pick.hit)
        continue;
      EXPECT_EQ(pick.object, r.object);
      EXPECT_EQ(pick.point, r.point);
      EXPECT_NEAR(settings.camera.ViewDepth(pick.world), r.depth, 1e-3);
      // The picked world point lies on the surface of the picked sphere.
      const Sphere sphere =
        s.scene.PointSphere(static_cast<std::uint32_t>(pick.object), pick.point);
      const bool tube =
        s.scene.Object(static_cast<std::size_t>(pick.object)).kind == ObjectKind::Tube;
      if (!tube)
      {
        EXPECT_NEAR(glm::distance(pick.world, sphere.center), sphere.radius, 1e-3);
      }
    }
  EXPECT_FALSE(Pick(f, settings.camera, -1, 0).hit);
}

TEST(Renderer, BitIdenticalOnAnyThreadCount)
{
  RandomScene s = MakeRandomScene(41);
  std::mt19937 rng(17);
  RenderSettings settings;
  settings.camera = RandomCamera(rng, false);
  settings.camera.width = 97;
  settings.camera.height = 70;
  settings.display.compositing = Compositing::Alpha;
  const unsigned saved = GetThreadCount();
  SetThreadCount(1);
  const Frame one = Render(s.scene, settings);
  for (unsigned threads : { 2u, 5u })
  {
    SetThreadCount(threads);
    const Frame many = Render(s.scene, settings);
    EXPECT_EQ(0,
              std::memcmp(one.rgba.data(), many.rgba.data(), one.rgba.size() * sizeof(glm::vec4)));
    EXPECT_EQ(0,
              std::memcmp(
                one.viewDepth.data(), many.viewDepth.data(), one.viewDepth.size() * sizeof(float)));
    EXPECT_EQ(one.object, many.object);
  }
  SetThreadCount(saved);
}

TEST(Renderer, AlphaCompositingSeesInsideBrightParenchyma)
{
  // A bright slab (500) hides a dark core (100) from MIP; an opacity ramp that shows low values
  // and makes high ones nearly transparent reveals it.
  Grid g;
  g.dims = { 16, 16, 16 };
  auto values = std::make_shared<std::vector<std::int16_t>>(g.VoxelCount(), 500);
  for (int k = 6; k < 10; ++k)
    for (int j = 6; j < 10; ++j)
      for (int i = 6; i < 10; ++i)
        (*values)[g.LinearIndex(i, j, k)] = 100;
  LabelMap labels =
    LabelMap::FromVector(g, std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 1));
  labels.DiscoverObjects();
  Scene scene(Volume::FromVector(g, values));
  scene.SetLabels(labels, ExtractBoundaryVoxels(labels));
  RenderSettings s;
  s.display.objects[0].transfer =
    TransferFunction({ { 100, { 1, 0, 0, 0.8f } }, { 500, { 1, 1, 1, 0.01f } } });
  s.camera.parallel = true;
  s.camera.parallelScale = 10;
  s.camera.position = { 7.5, 7.5, 60 };
  s.camera.focalPoint = { 7.5, 7.5, 7.5 };
  s.camera.clipFar = 200;
  s.camera.width = s.camera.height = 40;
  s.display.compositing = Compositing::MaximumIntensity;
  const Frame mip = Render(scene, s);
  s.display.compositing = Compositing::Alpha;
  const Frame alpha = Render(scene, s);
  const std::size_t centre = mip.Index(20, 20);
  const std::size_t edge = mip.Index(20, 12); // over the slab, away from the core
  EXPECT_FLOAT_EQ(mip.value[centre], 500.0f); // MIP cannot see the core
  // The colour is premultiplied: divided by alpha it is the composited colour itself.
  const glm::vec4 core = alpha.rgba[centre];
  const glm::vec4 slab = alpha.rgba[edge];
  EXPECT_GT(core.a, 0.5f);
  EXPECT_LE(core.r, core.a);        // premultiplied: no channel above alpha
  EXPECT_LT(core.b / core.a, 0.5f); // red core shows through
  EXPECT_GT(slab.b / slab.a, 0.9f); // white slab elsewhere
  EXPECT_LT(slab.a, core.a);
}

TEST(Renderer, RejectsBadCameraAndStep)
{
  RandomScene s = MakeRandomScene(2);
  RenderSettings settings;
  settings.camera.position = settings.camera.focalPoint;
  EXPECT_THROW(Render(s.scene, settings), Error);
  settings.camera = Camera();
  settings.camera.width = 0;
  EXPECT_THROW(Render(s.scene, settings), Error);
  settings.camera = Camera();
  settings.display.sampleStepMm = 1e-9;
  EXPECT_THROW(Render(s.scene, settings), Error);
}

TEST(Renderer, PerObjectDilationOverridesTheFramesValue)
{
  RandomScene s = MakeRandomScene(51);
  std::mt19937 rng(19);
  RenderSettings global;
  global.camera = RandomCamera(rng, true);
  global.display.labelMarginMm = 2.0;
  global.display.tubeFactor = 1.5;
  const Frame all = Render(s.scene, global);
  RenderSettings plain = global;
  plain.display.labelMarginMm = 0.0;
  plain.display.tubeFactor = 1.0;
  for (std::size_t o = 0; o < s.scene.Objects().size(); ++o)
  {
    if (s.scene.Object(o).kind == ObjectKind::Label)
      plain.display.objects[o].labelMarginMm = 2.0;
    else
      plain.display.objects[o].tubeFactor = 1.5;
  }
  const Frame each = Render(s.scene, plain);
  EXPECT_EQ(all.object, each.object);
  EXPECT_EQ(0, std::memcmp(all.value.data(), each.value.data(), all.value.size() * sizeof(float)));
  ExpectMatchesReference(s, plain);
}

TEST(Renderer, WindowLevelMapsToEightBits)
{
  Frame f;
  f.width = 4;
  f.height = 1;
  f.value = { 0.0f, 100.0f, 150.0f, 300.0f };
  f.object = { -1, 0, 0, 0 };
  f.viewDepth.assign(4, 1.0f);
  f.point.assign(4, 0);
  const std::vector<std::uint8_t> grey = ToGrey8(f, 100.0, 150.0); // 100 -> 0, 200 -> 255
  EXPECT_EQ(grey, (std::vector<std::uint8_t>{ 0, 0, 128, 255 }));
  Grid g;
  g.dims = { 2, 2, 2 };
  Scene scene(Volume::FromVector(g, std::make_shared<std::vector<std::uint8_t>>(8, 1)));
  Tube t;
  t.id = 1;
  t.color = { 1.0f, 0.5f, 0.0f, 1.0f };
  t.points = { { { 0, 0, 0 }, 1.0 } };
  scene.SetTubes(VesselTree::Build({ t }, "t"));
  const std::vector<std::uint8_t> rgba = ToRgba8(f, scene, 100.0, 150.0);
  // The top of the window is white whatever the colour (the tint keeps the grey's lightness).
  EXPECT_EQ(rgba[4 * 3 + 0], 255);
  EXPECT_EQ(rgba[4 * 3 + 1], 255);
  EXPECT_EQ(rgba[4 * 3 + 2], 255);
  EXPECT_EQ(rgba[4 * 3 + 3], 255);
  EXPECT_GT(rgba[4 * 2 + 0], rgba[4 * 2 + 2]); // mid-grey takes the orange's hue
  EXPECT_EQ(rgba[3], 0);                       // nothing drawn: transparent
}

TEST(Renderer, OpaqueDepthActsAsAFarClipPerPixel)
{
  RandomScene s = MakeRandomScene(61);
  std::mt19937 rng(23);
  RenderSettings clipped;
  clipped.camera = RandomCamera(rng, false);
  clipped.camera.clipFar = 62.0; // cuts through the scene (the camera is 60 mm from its centre)
  RenderSettings withDepth = clipped;
  withDepth.camera.clipFar = 95.0;
  const std::vector<float> wall(
    static_cast<std::size_t>(clipped.camera.width * clipped.camera.height), 62.0f);
  withDepth.opaqueDepth = &wall;
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
  {
    clipped.display.mode = withDepth.display.mode = mode;
    const Frame a = Render(s.scene, clipped);
    const Frame b = Render(s.scene, withDepth);
    EXPECT_EQ(a.object, b.object);
    EXPECT_EQ(0, std::memcmp(a.value.data(), b.value.data(), a.value.size() * sizeof(float)));
    ExpectMatchesReference(s, clipped);
  }
  // A wall in front of everything hides everything.
  const std::vector<float> near(wall.size(), 31.0f);
  withDepth.opaqueDepth = &near;
  const Frame hidden = Render(s.scene, withDepth);
  EXPECT_EQ(std::count(hidden.object.begin(), hidden.object.end(), -1),
            static_cast<long>(hidden.object.size()));
  std::vector<float> wrong(3, 1.0f);
  withDepth.opaqueDepth = &wrong;
  EXPECT_THROW(Render(s.scene, withDepth), Error);
}

TEST(Renderer, TransferFunctionPresets)
{
  for (const std::string& name : TransferFunctionPresetNames())
  {
    const auto tf = MakeTransferFunctionPreset(name, 0.0f, 1000.0f, { 1.0f, 0.5f, 0.25f });
    ASSERT_TRUE(tf.has_value()) << name;
    EXPECT_FALSE(tf->Empty());
  }
  EXPECT_FALSE(MakeTransferFunctionPreset("neon", 0.0f, 1.0f, glm::vec3(1.0f)).has_value());
  // "dark" shows what is dark, "bright" what is bright.
  const auto dark = *MakeTransferFunctionPreset("dark", 0.0f, 1000.0f, glm::vec3(1.0f));
  const auto bright = *MakeTransferFunctionPreset("bright", 0.0f, 1000.0f, glm::vec3(1.0f));
  EXPECT_GT(dark.Evaluate(100.0f).a, 0.5f);
  EXPECT_FLOAT_EQ(dark.Evaluate(900.0f).a, 0.0f);
  EXPECT_FLOAT_EQ(bright.Evaluate(100.0f).a, 0.0f);
  EXPECT_GT(bright.Evaluate(900.0f).a, 0.5f);
  // Between nodes the colour is interpolated linearly.
  const TransferFunction tf({ { 0.0f, { 0, 0, 0, 0 } }, { 10.0f, { 1, 1, 1, 1 } } });
  EXPECT_FLOAT_EQ(tf.Evaluate(2.5f).r, 0.25f);
  EXPECT_FLOAT_EQ(tf.Evaluate(-5.0f).a, 0.0f);
  EXPECT_FLOAT_EQ(tf.Evaluate(50.0f).a, 1.0f);
}

// The footprint of a sphere far from the view axis, seen through the narrowest view angle and
// at the largest coordinates allowed, lies far outside int range in pixels: it must be clamped
// to the viewport, not overflow (the sanitizer pass runs this), and draw nothing wrong.
TEST(Renderer, ExtremeButAllowedGeometryStaysInRange)
{
  const Scene scene = ConstantSceneWithTube(
    { { { 9e5, -9e5, 1.0 }, 2.0 }, { { 0.0, 0.0, 0.0 }, 1e5 }, { { 0.0, 0.0, 1.0 }, 1.0 } });
  for (const bool parallel : { false, true })
  {
    RenderSettings s;
    s.camera.parallel = parallel;
    s.camera.viewAngle = CameraLimits::kMinViewAngle;
    s.camera.parallelScale = CameraLimits::kMinParallelScale;
    s.camera.position = { 0, 0, 50 };
    s.camera.focalPoint = { 0, 0, 0 };
    s.camera.clipNear = 1e-3;
    s.camera.clipFar = 1e7;
    s.camera.width = s.camera.height = 16;
    const Frame f = Render(scene, s);
    for (std::size_t p = 0; p < f.object.size(); ++p)
    {
      EXPECT_EQ(f.object[p], 0) << p; // inside the huge sphere: every pixel is the tube's
    }
  }
}

// Every drawn pixel has a value it was given: a label that fills the volume (its spheres reach
// past the block of voxel centres on every face) and superficial voxel chords shorter than the
// step. Intensities are 1..1000, so a pixel drawn without a sample would show as 0.
TEST(Renderer, NoDrawnPixelWithoutASample)
{
  Grid g;
  g.dims = { 40, 40, 40 };
  g.spacing = { 1.0, 1.0, 1.0 };
  g.origin = { -20, -20, -20 };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto values = std::make_shared<std::vector<float>>(g.VoxelCount());
  for (auto& v : *values)
    v = static_cast<float>(1.0 + unit(rng) * 999.0);
  auto voxels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 1);
  LabelMap labels = LabelMap::FromVector(g, voxels);
  labels.DiscoverObjects();
  Scene scene(Volume::FromVector(g, values));
  scene.SetLabels(labels, ExtractBoundaryVoxels(labels));
  std::mt19937 cameraRng(5);
  for (const RenderMode mode : { RenderMode::Deep, RenderMode::Superficial })
    for (const bool parallel : { false, true })
    {
      SCOPED_TRACE(testing::Message() << (mode == RenderMode::Deep ? "deep" : "superficial")
                                      << (parallel ? " parallel" : " perspective"));
      RenderSettings s;
      s.camera = RandomCamera(cameraRng, parallel);
      s.camera.position =
        s.camera.focalPoint + 110.0 * glm::normalize(s.camera.position - s.camera.focalPoint);
      s.camera.clipNear = 40.0;
      s.camera.clipFar = 180.0;
      s.camera.parallelScale = 30.0;
      s.display.mode = mode;
      s.display.sampleStepMm = 0.9; // longer than many superficial chords
      const Frame f = Render(scene, s);
      const auto reference = test::ReferenceRender(scene, labels, s);
      std::size_t drawn = 0;
      for (std::size_t p = 0; p < reference.size(); ++p)
      {
        ASSERT_EQ(f.object[p], reference[p].object) << p; // the same coverage, exactly
        if (f.object[p] < 0)
        {
          EXPECT_TRUE(std::isinf(f.viewDepth[p])) << p;
          continue;
        }
        ++drawn;
        EXPECT_GE(reference[p].samples, 1u) << p;
        EXPECT_GE(f.value[p], 1.0f) << p; // sampled, never the 0 of "no sample"
        EXPECT_NEAR(f.value[p], reference[p].value, 1e-3 * reference[p].value) << p;
      }
      EXPECT_GT(drawn, 150u);
    }
}

// A renderer reserved for a viewport renders grids of any size within it, growing and
// shrinking as a frame budget's k changes, in the memory it reserved: no buffer moves. Each
// frame is still the one a fresh renderer gives.
TEST(Renderer, AReservedRendererGrowsItsFramesInPlace)
{
  const test::PhantomScene& shared = test::SharedPhantom();
  const Scene& scene = shared.scene;
  const Camera viewport = MakeStandardView(scene.Image().GetGrid(), StandardView::Anterior, 96, 80);
  DisplayState display;
  display.mode = RenderMode::Deep;
  display.sampling = Sampling::Step;
  display.labelMarginMm = 1.5;
  FrameRenderer renderer;
  renderer.SetMarginReuse(true);
  renderer.Reserve(viewport.width, viewport.height);
  const float* value = nullptr;
  std::set<const std::int32_t*> objects;
  for (const int width : { 40, 60, 96, 50, 96, 90 })
  {
    Camera grid = viewport;
    grid.width = width;
    grid.height = width * viewport.height / viewport.width;
    const Frame& frame = renderer.Render(scene, grid, display);
    EXPECT_TRUE(test::SameFrame(frame, FrameRenderer().Render(scene, grid, display))) << width;
    if (value)
    {
      EXPECT_EQ(frame.value.data(), value) << width;
    }
    value = frame.value.data();
    objects.insert(frame.object.data());
  }
  // The ids trade places with the z-buffer's each frame: two buffers, both reserved.
  EXPECT_EQ(objects.size(), 2u);
}
