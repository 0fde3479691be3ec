// The paper's cases on the built-in phantom: what a user checks by eye, asserted on pixels.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "BoundaryVoxels.h"
#include "Phantom.h"
#include "Renderer.h"

using namespace segrc;

namespace
{
struct PhantomScene
{
  Phantom phantom;
  Scene scene;
};

PhantomScene& Shared()
{
  static PhantomScene s = []
  {
    PhantomScene p{ MakePhantom(), Scene() };
    p.scene = Scene(p.phantom.image);
    p.scene.SetLabels(p.phantom.labels, ExtractBoundaryVoxels(p.phantom.labels));
    p.scene.SetTubes(p.phantom.tubes);
    return p;
  }();
  return s;
}

// Only the named objects drawn; everything else hidden.
void ShowOnly(Scene& scene, std::initializer_list<int> objects)
{
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
    scene.Object(o).visible = false;
  for (int o : objects)
    scene.Object(static_cast<std::size_t>(o)).visible = true;
}

// Parallel view of `centre` from `from` (a unit direction), 0.4 mm pixels.
Camera View(const glm::dvec3& centre,
            const glm::dvec3& from,
            const glm::dvec3& up,
            double halfHeight = 40.0)
{
  Camera c;
  c.parallel = true;
  c.focalPoint = centre;
  c.position = centre + 300.0 * from;
  c.viewUp = up;
  c.parallelScale = halfHeight;
  c.clipNear = 100;
  c.clipFar = 500;
  c.width = c.height = static_cast<int>(halfHeight / 0.2);
  return c;
}

float ValueAt(const Frame& f, const Camera& c, const glm::dvec3& world)
{
  const glm::dvec3 p = c.Project(world);
  return f.value[f.Index(static_cast<int>(p.x), static_cast<int>(p.y))];
}

std::int32_t ObjectAt(const Frame& f, const Camera& c, const glm::dvec3& world)
{
  const glm::dvec3 p = c.Project(world);
  return f.object[f.Index(static_cast<int>(p.x), static_cast<int>(p.y))];
}
} // namespace

TEST(PaperCases, TortuousVesselIsContinuousInDeepModeUnderDilation)
{
  PhantomScene& s = Shared();
  const int tortuous = s.scene.FindTubeObject(PhantomTube::Tortuous);
  ShowOnly(s.scene, { tortuous });
  const Tube& tube = *s.phantom.tubes.FindTube(PhantomTube::Tortuous);
  const glm::dvec3 mid = tube.points[tube.points.size() / 2].positionInWorld;
  RenderSettings settings;
  settings.camera = View(mid, glm::normalize(glm::dvec3(1, 0.2, 0.1)), { 0, 0, 1 });
  settings.display.tubeFactor = 2.5;
  auto brightFraction = [&](RenderMode mode)
  {
    settings.display.mode = mode;
    const Frame f = Render(s.scene, settings);
    std::size_t bright = 0;
    for (const TubePoint& p : tube.points)
      bright += ValueAt(f, settings.camera, p.positionInWorld) > 450.0f ? 1 : 0;
    return static_cast<double>(bright) / static_cast<double>(tube.points.size());
  };
  const double deep = brightFraction(RenderMode::Deep);
  const double superficial = brightFraction(RenderMode::Superficial);
  EXPECT_GE(deep, 0.99);
  EXPECT_LE(superficial, deep);
}

TEST(PaperCases, DilatingTheOrganRevealsTheMissedVessel)
{
  PhantomScene& s = Shared();
  const auto& l = s.phantom.layout;
  ShowOnly(s.scene, { s.scene.FindLabelObject(1) });
  const glm::dvec3 vessel =
    l.organCentre - glm::dvec3(l.organSemiAxes.x + l.missedVesselGap + l.missedVesselRadius, 0, 0);
  RenderSettings settings;
  settings.display.mode = RenderMode::Deep;
  settings.camera = View(l.organCentre, { 0, -1, 0 }, { 0, 0, 1 }, 50.0); // look along +y
  settings.display.labelMarginMm = 0.0;
  const Frame plain = Render(s.scene, settings);
  EXPECT_EQ(ObjectAt(plain, settings.camera, vessel), -1); // outside the segmentation
  settings.display.labelMarginMm = 4.0;
  const Frame dilated = Render(s.scene, settings);
  EXPECT_EQ(ObjectAt(dilated, settings.camera, vessel), s.scene.FindLabelObject(1));
  EXPECT_GT(ValueAt(dilated, settings.camera, vessel), 550.0f);
}

TEST(PaperCases, DilatingTheKidneyRevealsTheHilum)
{
  PhantomScene& s = Shared();
  const auto& l = s.phantom.layout;
  ShowOnly(s.scene, { s.scene.FindLabelObject(2) });
  const glm::dvec3 hilum = l.hilumCentre;
  RenderSettings settings;
  settings.display.mode = RenderMode::Deep;
  settings.camera = View(l.kidneyCentre, { 1, 0, 0 }, { 0, 0, 1 }); // from the lateral side
  const Frame plain = Render(s.scene, settings);
  EXPECT_LT(ValueAt(plain, settings.camera, hilum), 450.0f); // cortex and noise only
  settings.display.labelMarginMm = 6.0;
  const Frame dilated = Render(s.scene, settings);
  EXPECT_GT(ValueAt(dilated, settings.camera, hilum), 550.0f); // the renal vessel in the hilum
}

TEST(PaperCases, TheOneVoxelTailIsThere)
{
  PhantomScene& s = Shared();
  const auto& l = s.phantom.layout;
  const int tumour = s.scene.FindLabelObject(3);
  ShowOnly(s.scene, { tumour });
  RenderSettings settings;
  settings.camera = View(l.tumourCentre + glm::dvec3(15, 0, 0), { 0, 0, 1 }, { 0, 1, 0 });
  for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
  {
    settings.display.mode = mode;
    const Frame f = Render(s.scene, settings);
    for (double along = 2.0; along < l.tailLength - 1.0; along += 2.0)
    {
      const glm::dvec3 onTail = l.tumourCentre + glm::dvec3(l.tumourRadius + along, 0, 0);
      EXPECT_EQ(ObjectAt(f, settings.camera, onTail), tumour) << along;
      // Interpolation spreads one voxel of 400 over its background (60) neighbours.
      EXPECT_GT(ValueAt(f, settings.camera, onTail), 200.0f) << along;
      // A millimetre and a half to the side there is no tumour.
      EXPECT_EQ(ObjectAt(f, settings.camera, onTail + glm::dvec3(0, 1.5, 0)), -1) << along;
    }
  }
}

TEST(PaperCases, OrganVesselsShowInDeepModeNotInTheShell)
{
  PhantomScene& s = Shared();
  const auto& l = s.phantom.layout;
  ShowOnly(s.scene, { s.scene.FindLabelObject(1) });
  RenderSettings settings;
  settings.camera = View(l.organCentre, { 0, 0, 1 }, { 0, 1, 0 });
  // The first inner vessel crosses the organ's centre region at (0, 2.5, 0) from the centre.
  const glm::dvec3 inner = l.organCentre + glm::dvec3(0, 2.5, 0);
  settings.display.mode = RenderMode::Deep;
  EXPECT_GT(ValueAt(Render(s.scene, settings), settings.camera, inner), 450.0f);
  settings.display.mode = RenderMode::Superficial;
  EXPECT_LT(ValueAt(Render(s.scene, settings), settings.camera, inner), 350.0f);
}
