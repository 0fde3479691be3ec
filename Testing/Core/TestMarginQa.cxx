// The margin QA report: its distance map against brute force, its shells against the renderer's
// dilation, and its verdicts on objects whose misses are known: the phantom's missed vessel and
// hilum are flagged, its tumour and complete synthetic objects are not, a label drawn inside the
// object's edge is flagged all round.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "BoundaryVoxels.h"
#include "Error.h"
#include "MarginQa.h"
#include "ObjectDistance.h"
#include "Parallel.h"
#include "Phantom.h"

using namespace segrc;

namespace
{

struct PhantomScene
{
  Phantom phantom;
  Scene scene;
};

std::unique_ptr<PhantomScene> MakePhantomScene()
{
  auto s = std::make_unique<PhantomScene>();
  s->phantom = MakePhantom();
  s->scene = Scene(s->phantom.image);
  s->scene.SetLabels(s->phantom.labels, ExtractBoundaryVoxels(s->phantom.labels));
  s->scene.SetTubes(s->phantom.tubes);
  return s;
}

const ObjectQa& Find(const QaReport& report, std::uint16_t label)
{
  for (const ObjectQa& o : report.objects)
    if (o.label == label)
      return o;
  throw Error("no such object in the report");
}

std::vector<const ShellStructure*> Flagged(const ObjectQa& o)
{
  std::vector<const ShellStructure*> out;
  for (const ShellStructure& s : o.structures)
    if (s.flagged)
      out.push_back(&s);
  return out;
}

// A ball scene: a bright ball (value `ball` inside radius `imageRadius`, partial volume at its
// edge) in noisy background, labelled 1 out to `labelRadius`; optionally a bright rod beside it,
// labelled 2 when `rodLabelled`.
struct BallScene
{
  LabelMap labels;
  Scene scene;
};

std::unique_ptr<BallScene> MakeBall(double imageRadius,
                                    double labelRadius,
                                    bool rod,
                                    bool rodLabelled,
                                    const glm::dvec3& spacing = glm::dvec3(1.0))
{
  Grid g;
  g.dims = { 48, 48, 40 };
  g.spacing = spacing;
  g.origin = -(spacing * (glm::dvec3(g.dims) * 0.5));
  auto grey = std::make_shared<std::vector<float>>(g.VoxelCount());
  auto labels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  std::mt19937 random(7);
  std::normal_distribution<float> noise(0.0f, 10.0f);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
      {
        const std::size_t v = g.LinearIndex(i, j, k);
        const glm::dvec3 p = g.WorldFromIndex(glm::dvec3(i, j, k));
        const double r = glm::length(p);
        const double cover = std::clamp(imageRadius + 0.5 - r, 0.0, 1.0);
        float value = static_cast<float>(60.0 + cover * 340.0);
        // The rod: along z, its wall 2 mm from the ball's surface at +x, radius 1.5 mm.
        const double rodDistance = std::hypot(p.x - (imageRadius + 3.5), p.y);
        if (rod && rodDistance < 1.5 && std::abs(p.z) < 10.0)
          value = 700.0f;
        (*grey)[v] = value + noise(random);
        if (r <= labelRadius)
          (*labels)[v] = 1;
        else if (rod && rodLabelled && rodDistance < 2.5 && std::abs(p.z) < 11.0)
          (*labels)[v] = 2;
      }
  auto s = std::make_unique<BallScene>();
  s->labels = LabelMap::FromVector(g, labels);
  s->labels.DiscoverObjects();
  s->scene = Scene(Volume::FromVector(g, grey));
  s->scene.SetLabels(s->labels, ExtractBoundaryVoxels(s->labels));
  return s;
}

} // namespace

TEST(MarginQa, DistanceMapIsExactOnAnisotropicGrids)
{
  const auto ball = MakeBall(6.0, 6.0, false, false, { 0.7, 1.1, 1.9 });
  const Scene& scene = ball->scene;
  const Grid& g = scene.LabelGrid();
  const ObjectDistance distance(scene, 1, 4.0);
  const BoundaryObject& object = *scene.Boundary().FindObject(1);
  std::vector<glm::dvec3> centres;
  for (std::uint32_t i = object.first; i < object.first + object.count; ++i)
    centres.push_back(g.WorldFromIndex(glm::dvec3(g.IndexFromLinear(scene.Boundary().indices[i]))));
  const BoxIndex& box = distance.Box();
  // The box reaches a sphere's radius plus the margin plus a voxel beyond the object.
  EXPECT_LE(box.lo.x, object.boundsMin.x - 7);
  for (std::size_t b = 0; b < box.Count(); b += 7)
  {
    const glm::dvec3 p = g.WorldFromIndex(glm::dvec3(box.Index(b)));
    double best = 1e300;
    for (const glm::dvec3& c : centres)
      best = std::min(best, glm::dot(p - c, p - c));
    ASSERT_NEAR(distance.Squared(b), best, 1e-4 * (1.0 + best)) << "box voxel " << b;
  }
}

TEST(MarginQa, DilatedVoxelsAreTheRenderersSpheresAndTheShellsCountThem)
{
  const auto ball = MakeBall(6.0, 6.0, true, true, { 0.9, 0.9, 1.4 });
  const Scene& scene = ball->scene;
  const Grid& g = scene.LabelGrid();
  const double margin = 2.5;
  const std::vector<std::uint32_t> dilated = DilatedObjectVoxels(scene, 0, margin);
  // Brute force: the object's voxels, and voxels in no object within a dilated sphere.
  const BoundaryObject& object = *scene.Boundary().FindObject(1);
  const double r = scene.VoxelSphereRadius() + margin;
  std::vector<std::uint32_t> expected;
  for (std::size_t v = 0; v < g.VoxelCount(); ++v)
  {
    const std::uint16_t l = ball->labels.Voxels()[v];
    bool in = l == 1;
    if (l == 0)
    {
      const glm::dvec3 p = g.WorldFromIndex(glm::dvec3(g.IndexFromLinear(v)));
      for (std::uint32_t i = object.first; i < object.first + object.count && !in; ++i)
      {
        const glm::dvec3 c =
          g.WorldFromIndex(glm::dvec3(g.IndexFromLinear(scene.Boundary().indices[i])));
        in = glm::length(p - c) <= r;
      }
    }
    if (in)
      expected.push_back(static_cast<std::uint32_t>(v));
  }
  EXPECT_EQ(dilated, expected);
  QaOptions options;
  options.marginsMm = { 1.0, margin };
  const QaReport report = MarginQa(scene, options);
  const ObjectQa& o = Find(report, 1);
  EXPECT_EQ(o.inside.voxels + o.shells.back().stats.voxels, dilated.size());
  EXPECT_LT(o.shells.front().stats.voxels, o.shells.back().stats.voxels);
}

TEST(MarginQa, PhantomFlagsTheMissedVesselAndTheHilumAndNotTheTumour)
{
  const auto s = MakePhantomScene();
  const PhantomLayout& l = s->phantom.layout;
  const QaReport report = MarginQa(s->scene);
  ASSERT_EQ(report.objects.size(), 3u);

  // The organ: one flag, the vessel beside its -x side, first seen at its 2 mm gap.
  const ObjectQa& organ = Find(report, 1);
  EXPECT_TRUE(organ.flagged) << organ.reason;
  const auto organFlags = Flagged(organ);
  ASSERT_EQ(organFlags.size(), 1u) << organ.reason;
  const ShellStructure& vessel = *organFlags.front();
  const glm::dvec3 arcMiddle =
    l.organCentre -
    glm::dvec3(l.organSemiAxes.x + l.missedVesselGap + l.missedVesselRadius, 0.0, 0.0);
  EXPECT_LT(glm::distance(vessel.centroidLps, arcMiddle), 3.0) << vessel.reason;
  EXPECT_GE(vessel.firstMarginMm, 1.0);
  EXPECT_LE(vessel.firstMarginMm, 3.0);
  EXPECT_TRUE(vessel.touchesTubes.empty());
  EXPECT_GT(vessel.peak, l.vessel - 4.0 * l.noiseSigma);
  EXPECT_NE(vessel.reason.find("likely miss"), std::string::npos) << vessel.reason;
  // A tube of the tree runs past the organ too: listed, not flagged.
  bool passing = false;
  for (const ShellStructure& st : organ.structures)
    passing = passing || (!st.flagged && st.shareInTubes > 0.5 && st.volumeMm3 > 20.0);
  EXPECT_TRUE(passing);

  // The kidney: one flag, in the hilum's notch, where the renal tube enters.
  const ObjectQa& kidney = Find(report, 2);
  const auto kidneyFlags = Flagged(kidney);
  ASSERT_EQ(kidneyFlags.size(), 1u) << kidney.reason;
  const ShellStructure& hilum = *kidneyFlags.front();
  EXPECT_LT(glm::distance(hilum.centroidLps, l.hilumCentre), l.hilumRadius) << hilum.reason;
  EXPECT_GE(hilum.enclosedSides, 4);
  ASSERT_FALSE(hilum.touchesTubes.empty());
  EXPECT_EQ(hilum.touchesTubes.front(), PhantomTube::Renal);
  EXPECT_NE(hilum.reason.find("notch"), std::string::npos) << hilum.reason;

  // The tumour: nothing, and no edge beyond its label.
  const ObjectQa& tumour = Find(report, 3);
  EXPECT_FALSE(tumour.flagged) << tumour.reason;
  EXPECT_TRUE(Flagged(tumour).empty());
  EXPECT_FALSE(tumour.edgeOutside);
  EXPECT_FALSE(organ.edgeOutside);
  EXPECT_FALSE(kidney.edgeOutside);
  EXPECT_LT(tumour.shells.front().brightShare, 0.001);

  // Shells grow with the margin; statistics inside are the object's.
  for (const ObjectQa& o : report.objects)
    for (std::size_t i = 1; i < o.shells.size(); ++i)
      EXPECT_GT(o.shells[i].stats.voxels, o.shells[i - 1].stats.voxels) << o.name;
  EXPECT_NEAR(tumour.inside.median, l.tumour, 3.0 * l.noiseSigma);
  EXPECT_GT(report.peakWorkingBytes, 0u);
}

TEST(MarginQa, SuggestedViewLooksAtTheStructureFromOutside)
{
  const auto s = MakePhantomScene();
  const QaReport report = MarginQa(s->scene);
  const ObjectQa& organ = Find(report, 1);
  const ShellStructure& vessel = *Flagged(organ).front();
  const Camera camera = SuggestedView(s->scene, organ, vessel, 5.0, 200, 200);
  EXPECT_NO_THROW(camera.Validate());
  // The eye is on the vessel's side (-x) of the organ, and the vessel is in view, in front of
  // the organ's centre.
  EXPECT_LT(camera.position.x, vessel.centroidLps.x);
  const glm::dvec3 p = camera.Project(vessel.centroidLps);
  EXPECT_GT(p.x, 0.0);
  EXPECT_LT(p.x, 200.0);
  EXPECT_GT(p.y, 0.0);
  EXPECT_LT(p.y, 200.0);
  EXPECT_LT(camera.ViewDepth(vessel.centroidLps), camera.ViewDepth(s->phantom.layout.organCentre));
}

TEST(MarginQa, CompleteObjectsAreNotFlagged)
{
  // The ball labelled out to its edge, alone, and with a bright rod beside it that is labelled
  // as an object of its own.
  for (const bool rod : { false, true })
  {
    const auto ball = MakeBall(9.0, 9.5, rod, true);
    const QaReport report = MarginQa(ball->scene);
    const ObjectQa& o = Find(report, 1);
    EXPECT_FALSE(o.flagged) << "rod " << rod << ": " << o.reason;
    EXPECT_FALSE(o.edgeOutside);
    EXPECT_NE(o.reason.find("complete"), std::string::npos) << o.reason;
  }
}

TEST(MarginQa, AnUnlabelledRodIsFlaggedAtItsGap)
{
  const auto ball = MakeBall(9.0, 9.5, true, false);
  const QaReport report = MarginQa(ball->scene);
  const ObjectQa& o = Find(report, 1);
  const auto flags = Flagged(o);
  ASSERT_EQ(flags.size(), 1u) << o.reason;
  // Its nearest voxel centres lie 3 mm from the label's outermost voxel centres, 2.1 mm beyond
  // their spheres: out of the 1 and 2 mm shells, in the 3 mm one.
  EXPECT_GE(flags.front()->firstMarginMm, 2.0);
  EXPECT_LE(flags.front()->firstMarginMm, 3.0);
  EXPECT_NEAR(flags.front()->centroidLps.x, 12.5, 1.0);
  EXPECT_NEAR(flags.front()->centroidLps.y, 0.0, 1.0);
}

TEST(MarginQa, ALabelInsideTheEdgeIsFlaggedAllRound)
{
  const auto ball = MakeBall(10.0, 7.0, false, false);
  const QaReport report = MarginQa(ball->scene);
  const ObjectQa& o = Find(report, 1);
  EXPECT_TRUE(o.edgeOutside) << o.reason;
  EXPECT_TRUE(o.flagged);
  EXPECT_NE(o.reason.find("edge lies outside"), std::string::npos) << o.reason;
}

TEST(MarginQa, DarkObjectsAreNotSearched)
{
  // An object darker than its surroundings (a ventricle in T1): its bright surroundings are no
  // miss.
  auto ball = MakeBall(9.0, 9.5, false, false);
  Grid g = ball->scene.LabelGrid();
  auto grey = std::make_shared<std::vector<float>>(g.VoxelCount());
  for (std::size_t v = 0; v < g.VoxelCount(); ++v)
    (*grey)[v] = 500.0f - ball->scene.Image().Data<float>()[v];
  Scene dark(Volume::FromVector(g, grey));
  dark.SetLabels(ball->labels, ExtractBoundaryVoxels(ball->labels));
  const QaReport report = MarginQa(dark);
  EXPECT_FALSE(report.objects.front().flagged);
  EXPECT_NE(report.objects.front().reason.find("not searched"), std::string::npos);
}

TEST(MarginQa, SameReportOnAnyThreadCount)
{
  const auto s = MakePhantomScene();
  SetThreadCount(1);
  const QaReport one = MarginQa(s->scene);
  SetThreadCount(5);
  const QaReport five = MarginQa(s->scene);
  SetThreadCount(0);
  ASSERT_EQ(one.objects.size(), five.objects.size());
  for (std::size_t o = 0; o < one.objects.size(); ++o)
  {
    ASSERT_EQ(one.objects[o].structures.size(), five.objects[o].structures.size());
    for (std::size_t i = 0; i < one.objects[o].shells.size(); ++i)
    {
      EXPECT_EQ(one.objects[o].shells[i].stats.voxels, five.objects[o].shells[i].stats.voxels);
      EXPECT_EQ(one.objects[o].shells[i].stats.p95, five.objects[o].shells[i].stats.p95);
    }
    for (std::size_t i = 0; i < one.objects[o].structures.size(); ++i)
    {
      EXPECT_EQ(one.objects[o].structures[i].voxels, five.objects[o].structures[i].voxels);
      EXPECT_EQ(one.objects[o].structures[i].reason, five.objects[o].structures[i].reason);
    }
  }
}

TEST(MarginQa, BadMarginsAreRefused)
{
  const auto ball = MakeBall(6.0, 6.0, false, false);
  for (const std::vector<double>& margins : { std::vector<double>{},
                                              { -1.0 },
                                              { 2.0, 1.0 },
                                              { 1.0, 1.0 },
                                              { 5000.0 },
                                              { std::nan("") } })
  {
    QaOptions options;
    options.marginsMm = margins;
    EXPECT_THROW(MarginQa(ball->scene, options), Error);
  }
  EXPECT_THROW(DilatedObjectVoxels(ball->scene, 0, -2.0), Error);
}

TEST(MarginQa, AReportBeyondItsMemoryLimitIsRefusedNotAllocated)
{
  const auto ball = MakeBall(6.0, 6.0, false, false);
  QaOptions options;
  options.marginsMm = { 1.0, 900.0 }; // the whole volume, for every object
  options.maxWorkingBytes = 100000;
  try
  {
    MarginQa(ball->scene, options);
    ADD_FAILURE() << "no error";
  }
  catch (const Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("give smaller margins"), std::string::npos) << e.what();
  }
  options.maxWorkingBytes = std::size_t(1) << 30;
  EXPECT_EQ(MarginQa(ball->scene, options).objects.size(), 1u);
}

TEST(MarginQa, NanVoxelsAreLeftOutOfTheStatistics)
{
  // A float image with NaN-marked voxels inside the object and in its shell.
  auto ball = MakeBall(9.0, 9.5, true, false);
  Grid g = ball->scene.LabelGrid();
  auto grey = std::make_shared<std::vector<float>>(
    ball->scene.Image().Data<float>(), ball->scene.Image().Data<float>() + g.VoxelCount());
  for (std::size_t v = 0; v < g.VoxelCount(); v += 7)
    (*grey)[v] = std::nanf("");
  Scene scene(Volume::FromVector(g, grey));
  scene.SetLabels(ball->labels, ExtractBoundaryVoxels(ball->labels));
  const QaReport report = MarginQa(scene);
  const ObjectQa& o = Find(report, 1);
  EXPECT_TRUE(std::isfinite(o.inside.median) && std::isfinite(o.inside.p95));
  for (const ShellStats& s : o.shells)
    EXPECT_TRUE(std::isfinite(s.stats.median) && std::isfinite(s.stats.max));
  EXPECT_EQ(Flagged(o).size(), 1u) << "the rod is still found: " << o.reason;
}

namespace
{

// The passing scene: a bright blob (radius 8 mm, labelled to 8.5 mm) in noisy background, with
// a missed bump on its surface at +z (a ball of radius 3 mm centred 1 mm outside the label), a
// bright tube (radius 1.5 mm) along z whose wall lies 2 mm from the label at +x and that runs
// the grid's whole length, and a bright sheet (1.5 mm thick) in the plane y = -11.25 mm, 2 mm
// from the label at -y, spanning the grid.
struct PassingLayout
{
  double blob = 8.0;
  double label = 8.5;
  glm::dvec3 bump{ 0.0, 0.0, 9.5 };
  double bumpRadius = 3.0;
  double tubeAxisX = 8.5 + 2.0 + 1.5;
  double tubeRadius = 1.5;
  double sheetY = -(8.5 + 2.0 + 0.75);
  double sheetHalfThickness = 0.75;
};

std::unique_ptr<BallScene> MakePassingScene(const PassingLayout& l)
{
  Grid g;
  g.dims = { 56, 56, 56 };
  g.spacing = glm::dvec3(1.0);
  g.origin = -(glm::dvec3(g.dims) * 0.5);
  auto grey = std::make_shared<std::vector<float>>(g.VoxelCount());
  auto labels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  std::mt19937 random(11);
  std::normal_distribution<float> noise(0.0f, 10.0f);
  for (std::size_t v = 0; v < g.VoxelCount(); ++v)
  {
    const glm::dvec3 p = g.WorldFromIndex(glm::dvec3(g.IndexFromLinear(v)));
    const double cover = std::clamp(l.blob + 0.5 - glm::length(p), 0.0, 1.0);
    float value = static_cast<float>(60.0 + cover * 340.0);
    const bool bump = glm::distance(p, l.bump) < l.bumpRadius;
    const bool tube = std::hypot(p.x - l.tubeAxisX, p.y) < l.tubeRadius;
    const bool sheet = std::abs(p.y - l.sheetY) < l.sheetHalfThickness;
    if (bump || tube || sheet)
      value = 700.0f;
    (*grey)[v] = value + noise(random);
    (*labels)[v] = glm::length(p) <= l.label ? 1 : 0;
  }
  auto s = std::make_unique<BallScene>();
  s->labels = LabelMap::FromVector(g, labels);
  s->labels.DiscoverObjects();
  s->scene = Scene(Volume::FromVector(g, grey));
  s->scene.SetLabels(s->labels, ExtractBoundaryVoxels(s->labels));
  return s;
}

// The unflagged structure nearest `where`, or null.
const ShellStructure* Passing(const ObjectQa& o, const glm::dvec3& where, double within)
{
  for (const ShellStructure& st : o.structures)
    if (!st.flagged && st.passing && glm::distance(st.centroidLps, where) < within)
      return &st;
  return nullptr;
}

} // namespace

TEST(MarginQa, StructuresPassingThroughTheMarginAreListedNotFlagged)
{
  const PassingLayout l;
  const auto s = MakePassingScene(l);
  const QaReport report = MarginQa(s->scene);
  const ObjectQa& o = Find(report, 1);
  // The bump ends within the margin: a miss, and not passing.
  const auto flags = Flagged(o);
  ASSERT_EQ(flags.size(), 1u) << o.reason;
  EXPECT_LT(glm::distance(flags.front()->centroidLps, l.bump), 3.0) << flags.front()->reason;
  EXPECT_FALSE(flags.front()->passing) << flags.front()->reason;
  EXPECT_LT(flags.front()->reachMm, 5.0);
  // The tube and the sheet run on past the 5 mm margin: listed as passing, with their shapes.
  const ShellStructure* tube = Passing(o, { l.tubeAxisX, 0.0, 0.0 }, 3.0);
  ASSERT_NE(tube, nullptr) << o.reason;
  EXPECT_EQ(tube->shape, "tube") << tube->axesMm.x << " " << tube->axesMm.y;
  EXPECT_GE(tube->reachMm, 8.0);
  EXPECT_NE(tube->reason.find("runs on past the 5.0 mm margin"), std::string::npos) << tube->reason;
  const ShellStructure* sheet = Passing(o, { 0.0, l.sheetY, 0.0 }, 3.0);
  ASSERT_NE(sheet, nullptr) << o.reason;
  EXPECT_EQ(sheet->shape, "sheet") << sheet->axesMm.y << " " << sheet->axesMm.z;
  EXPECT_NE(o.reason.find("2 passing through it"), std::string::npos) << o.reason;
}

TEST(MarginQa, AStructureLongerThanTheShellButInsideItIsNotPassing)
{
  // The phantom's missed vessel runs 2 mm outside the organ, along it, within the 5 mm shell:
  // however long, it ends within the margin and stays a miss.
  const auto s = MakePhantomScene();
  const QaReport report = MarginQa(s->scene);
  const auto organFlags = Flagged(Find(report, 1));
  ASSERT_EQ(organFlags.size(), 1u);
  EXPECT_FALSE(organFlags.front()->passing) << organFlags.front()->reason;
  EXPECT_EQ(organFlags.front()->shape, "tube") << organFlags.front()->axesMm.x;
  // The hilum stays flagged by its notch, whether or not its vessel runs on.
  EXPECT_EQ(Flagged(Find(report, 2)).size(), 1u);
}
