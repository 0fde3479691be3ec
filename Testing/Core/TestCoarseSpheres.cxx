// Coarse spheres (CoarseSpheres.h, FrameRenderer::SetCoarseSpheres), what moving deep frames
// draw label objects from: each object's 2x2x2 (4x4x4) cells must hold exactly its boundary
// voxels with the right neighbour masks, 4x4x4 only at large margins; every cell sphere must
// hold its voxels' spheres, and every tube point's sphere must lie in a sphere of its tube's
// runs, fewer than half as many, each reaching little beyond its points; a coarse frame
// must draw every pixel the voxels' frame draws, its fronts no farther and its values no smaller
// where the owner is the same; cap culling and the thread count must leave it bit-identical; and
// superficial frames must not change.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "BoundaryVoxels.h"
#include "CoarseSpheres.h"
#include "Error.h"
#include "FrameCompare.h"
#include "Parallel.h"
#include "Phantom.h"
#include "Renderer.h"
#include "StandardViews.h"
#include "TestScenes.h"

using namespace segrc;

namespace
{
using test::SameFrame;

using test::Shapes;

// The phantom with its tubes.
const test::PhantomScene& SharedPhantom()
{
  return test::SharedPhantom(true);
}

// Shapes on a grid of odd dimensions, the box reaching its far faces, whose cells hold a single
// layer of voxels.
std::unique_ptr<test::ShapeScene> OddShapes(const glm::dvec3& spacing, const glm::dmat3& direction)
{
  return Shapes(spacing, direction, { 47, 43, 29 }, { 46, 42, 28 });
}

glm::dmat3 Rotated()
{
  return glm::dmat3(glm::rotate(glm::dmat4(1.0), 0.6, glm::normalize(glm::dvec3(1.0, 2.0, 0.5))));
}

// The cell of a label-grid voxel, as a linear index of the cells' grid.
std::uint32_t CellOf(const Grid& labels, const CoarseBoundary& coarse, std::uint32_t voxel)
{
  const glm::ivec3 v = labels.IndexFromLinear(voxel) / coarse.cellSize;
  return static_cast<std::uint32_t>(coarse.cells.LinearIndex(v.x, v.y, v.z));
}

// Checks one object's cells against its boundary voxels by brute force.
void ExpectCellsOfObject(const Scene& scene, const CoarseBoundary& coarse, std::size_t o)
{
  const Grid& labels = scene.LabelGrid();
  const BoundaryObject& b = scene.Boundary().objects[o];
  std::set<std::uint32_t> expected;
  std::set<std::uint32_t> voxels;
  for (std::uint32_t k = b.first; k < b.first + b.count; ++k)
  {
    expected.insert(CellOf(labels, coarse, scene.Boundary().indices[k]));
    voxels.insert(scene.Boundary().indices[k]);
  }
  const std::set<std::uint32_t> cells(coarse.index.begin() + coarse.first[o],
                                      coarse.index.begin() + coarse.first[o + 1]);
  ASSERT_EQ(cells, expected) << "object " << o;
  ASSERT_EQ(coarse.first[o + 1] - coarse.first[o], cells.size()) << "object " << o;
  for (std::uint32_t c = coarse.first[o]; c < coarse.first[o + 1]; ++c)
  {
    EXPECT_TRUE(voxels.count(coarse.point[c])) << "cell " << c << ": its point is no voxel";
    EXPECT_EQ(CellOf(labels, coarse, coarse.point[c]), coarse.index[c]) << "cell " << c;
    const glm::ivec3 v = coarse.cells.IndexFromLinear(coarse.index[c]);
    std::uint32_t mask = 0;
    for (int n = 0; n < 26; ++n)
    {
      const glm::ivec3 w = v + NeighbourOffset(n);
      const bool inside = glm::all(glm::greaterThanEqual(w, glm::ivec3(0))) &&
                          glm::all(glm::lessThan(w, coarse.cells.dims));
      if (inside &&
          cells.count(static_cast<std::uint32_t>(coarse.cells.LinearIndex(w.x, w.y, w.z))))
        mask |= 1u << n;
    }
    EXPECT_EQ(coarse.neighbours[c], mask) << "cell " << c;
  }
}

// Each run's points lie within its reach of the middle point, so its sphere reaches beyond
// its largest point sphere by no more than max(half a voxel diagonal, kCoarseReach x the
// smallest dilated radius of its points).
void ExpectRunsReachLittleBeyondTheirPoints(const Scene& scene,
                                            const CoarseRuns& runs,
                                            const DisplayState& display)
{
  const double halfDiagonal = scene.LabelGrid().HalfVoxelDiagonal();
  for (std::size_t o = 0; o + 1 < runs.runStart.size(); ++o)
  {
    if (scene.Object(o).kind != ObjectKind::Tube)
      continue;
    const Tube& tube = *scene.Tubes().FindTube(scene.Object(o).tubeId);
    const double factor = display.TubeFactorOf(o);
    for (std::uint32_t r = runs.runStart[o]; r < runs.runStart[o + 1]; ++r)
    {
      const PointRun& run = runs.runs[r];
      double least = 1e300;
      for (std::uint32_t p = run.first; p < run.end; ++p)
        if (tube.points[p].radiusInMm > 0.0)
          least = std::min(least, factor * tube.points[p].radiusInMm);
      const double reach = std::max(halfDiagonal, kCoarseReach * least);
      for (std::uint32_t p = run.first; p < run.end; ++p)
        ASSERT_LE(
          glm::length(tube.points[p].positionInWorld - tube.points[run.middle].positionInWorld),
          reach * (1.0 + 1e-12))
          << "tube " << tube.id << " point " << p;
    }
  }
}

// Every voxel sphere lies inside the sphere of its cell, at a margin, reaching at most the
// cells' reach beyond it; every tube point's sphere inside a sphere of its runs, which reaches
// beyond the run's largest point sphere by at most max(half a voxel diagonal, a quarter of its
// smallest).
void ExpectCellSpheresHoldVoxelSpheres(const Scene& scene, double margin, int cellSize)
{
  const CoarseBoundary coarse = MakeCoarseBoundary(scene, cellSize);
  DisplayState display;
  display.labelMarginMm = margin;
  display.tubeFactor = 1.0 + margin;
  std::vector<Sphere> fine;
  std::vector<Sphere> cells;
  scene.GatherSpheres(display, fine);
  const CoarseRuns runs = MakeCoarseRuns(scene, display);
  ASSERT_TRUE(runs.Fit(scene, display));
  GatherCoarseSpheres(scene, coarse, runs, display, cells);
  EXPECT_NEAR(coarse.Reach(), (cellSize - 1) * scene.LabelGrid().HalfVoxelDiagonal(), 1e-12);
  ExpectRunsReachLittleBeyondTheirPoints(scene, runs, display);
  ASSERT_LT(cells.size(), fine.size());
  auto isTube = [&](const Sphere& s) { return scene.Object(s.object).kind == ObjectKind::Tube; };
  std::map<std::pair<std::uint32_t, std::uint32_t>, const Sphere*> cellOf;
  std::map<std::uint32_t, std::vector<const Sphere*>> runsOf; // a tube's spheres
  for (const Sphere& s : cells)
    if (isTube(s))
      runsOf[s.object].push_back(&s);
    else
      cellOf[{ s.object, CellOf(scene.LabelGrid(), coarse, s.point) }] = &s;
  std::size_t tubePoints = 0;
  for (const Sphere& s : fine)
  {
    if (isTube(s))
    {
      // Some sphere of its tube holds it.
      ++tubePoints;
      bool held = false;
      for (const Sphere* r : runsOf[s.object])
        held = held || glm::length(r->center - s.center) + s.radius <= r->radius * (1.0 + 1e-12);
      EXPECT_TRUE(held) << "tube point " << s.point << " of object " << s.object;
      continue;
    }
    const auto at = cellOf.find({ s.object, CellOf(scene.LabelGrid(), coarse, s.point) });
    ASSERT_NE(at, cellOf.end()) << "voxel " << s.point << " has no cell sphere";
    const Sphere& c = *at->second;
    EXPECT_LE(glm::length(c.center - s.center) + s.radius, c.radius * (1.0 + 1e-12))
      << "voxel " << s.point << " at margin " << margin;
    EXPECT_NEAR(c.radius, s.radius + coarse.Reach(), 1e-9) << "voxel " << s.point;
  }
  if (!scene.Tubes().Tubes().empty())
  {
    EXPECT_GT(tubePoints, 100u);
    std::size_t merged = 0;
    for (const auto& [object, list] : runsOf)
      merged += list.size();
    EXPECT_LT(2 * merged, tubePoints) << "tubes' points are not merged";
  }
}

// The coarse frame against the voxels' frame: every drawn pixel drawn, fronts no farther, and
// (exact MIP, the same owner: a span that holds the voxels' span) values no smaller.
void ExpectCovers(const Frame& coarse, const Frame& fine, const std::string& what)
{
  ASSERT_EQ(coarse.object.size(), fine.object.size()) << what;
  std::size_t drawn = 0;
  std::size_t sameOwner = 0;
  for (std::size_t p = 0; p < fine.object.size(); ++p)
  {
    if (fine.object[p] < 0)
      continue;
    ++drawn;
    ASSERT_GE(coarse.object[p], 0) << what << ": pixel " << p << " not drawn";
    ASSERT_LE(coarse.viewDepth[p], fine.viewDepth[p] + 1e-4f) << what << ": pixel " << p;
    if (coarse.object[p] == fine.object[p])
    {
      ++sameOwner;
      ASSERT_GE(coarse.value[p], fine.value[p] - 1e-4f * std::abs(fine.value[p]))
        << what << ": pixel " << p;
    }
  }
  EXPECT_GT(drawn, 200u) << what;
  EXPECT_GT(sameOwner, drawn / 2) << what;
}

Frame RenderCoarse(const Scene& scene,
                   const Camera& camera,
                   const DisplayState& display,
                   bool capCulling = true)
{
  FrameRenderer renderer;
  renderer.SetCoarseSpheres(true);
  renderer.SetCapCulling(capCulling);
  return renderer.Render(scene, camera, display);
}

// A perspective and a parallel view, from above the anterior one, zoomed (as vtkCamera::Zoom).
std::vector<Camera> Views(const Grid& grid, int size, double zoom = 1.0)
{
  Camera camera = Azimuth(MakeStandardView(grid, StandardView::Anterior, size, size), 23.0);
  camera.position += 0.3 * glm::length(camera.position - camera.focalPoint) * camera.viewUp;
  camera.viewAngle /= zoom;
  camera.parallelScale /= zoom;
  Camera parallel = camera;
  parallel.parallel = true;
  return { camera, parallel };
}
} // namespace

TEST(CoarseSpheres, CellsAreTheBoundaryVoxelsCells)
{
  const Scene& phantom = SharedPhantom().scene;
  const CoarseBoundary coarse = MakeCoarseBoundary(phantom);
  ASSERT_EQ(coarse.first.size(), phantom.Boundary().objects.size() + 1);
  for (std::size_t o = 0; o < phantom.Boundary().objects.size(); ++o)
    ExpectCellsOfObject(phantom, coarse, o);
  const auto shapes = OddShapes(glm::dvec3(0.7, 0.9, 1.6), Rotated());
  const CoarseBoundary odd = MakeCoarseBoundary(shapes->scene);
  EXPECT_EQ(odd.cells.dims, glm::ivec3(24, 22, 15));
  for (std::size_t o = 0; o < shapes->scene.Boundary().objects.size(); ++o)
    ExpectCellsOfObject(shapes->scene, odd, o);
  // A quarter as many, about, on a smooth surface.
  EXPECT_LT(coarse.index.size(), phantom.Boundary().indices.size() / 2);
  EXPECT_GE(coarse.MemoryBytes(), 12 * coarse.index.size());
  // 4x4x4 cells: a sixteenth, about.
  const CoarseBoundary large = MakeCoarseBoundary(phantom, 4);
  EXPECT_EQ(large.cellSize, 4);
  for (std::size_t o = 0; o < phantom.Boundary().objects.size(); ++o)
    ExpectCellsOfObject(phantom, large, o);
  EXPECT_LT(large.index.size(), coarse.index.size() / 3);
  const CoarseBoundary oddLarge = MakeCoarseBoundary(shapes->scene, 4);
  EXPECT_EQ(oddLarge.cells.dims, glm::ivec3(12, 11, 8));
  for (std::size_t o = 0; o < shapes->scene.Boundary().objects.size(); ++o)
    ExpectCellsOfObject(shapes->scene, oddLarge, o);
  EXPECT_THROW(MakeCoarseBoundary(phantom, 3), Error);
}

// The cell size follows the drawn label objects' dilated radius: 4x4x4 cells only when their
// reach (three half voxel diagonals) is at most a quarter of it, for every drawn object.
TEST(CoarseSpheres, LargeCellsOnlyAtLargeMargins)
{
  const Scene& phantom = SharedPhantom().scene;
  const double h = phantom.LabelGrid().HalfVoxelDiagonal();
  // 3 h <= (h + margin) / 4 from margin 11 h.
  DisplayState display;
  display.labelMarginMm = 11.0 * h - 1e-6;
  EXPECT_EQ(CoarseCellSize(phantom, display), 2);
  display.labelMarginMm = 11.0 * h + 1e-6;
  EXPECT_EQ(CoarseCellSize(phantom, display), 4);
  // One drawn object at a small margin of its own keeps every object on 2x2x2 cells; hidden,
  // it does not count.
  const std::size_t organ = 0;
  display.objects[organ].labelMarginMm = 0.5;
  EXPECT_EQ(CoarseCellSize(phantom, display), 2);
  auto shapes = OddShapes(glm::dvec3(0.7, 0.9, 1.6), Rotated());
  Scene& scene = shapes->scene;
  DisplayState far;
  far.labelMarginMm = 30.0;
  EXPECT_EQ(CoarseCellSize(scene, far), 4);
  far.objects[1].labelMarginMm = 0.0;
  EXPECT_EQ(CoarseCellSize(scene, far), 2);
  scene.Object(1).visible = false;
  EXPECT_EQ(CoarseCellSize(scene, far), 4);
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
    scene.Object(o).visible = false;
  EXPECT_EQ(CoarseCellSize(scene, far), 2); // nothing drawn
}

// Runs are found at each tube's factor: shown thicker, a tree's thick vessels merge more points
// per sphere; the runs are found again when a factor changes, and only then.
TEST(CoarseSpheres, TubeRunsFollowTheFactor)
{
  const Scene& phantom = SharedPhantom().scene;
  DisplayState thin;
  DisplayState thick;
  thick.tubeFactor = 4.0;
  const CoarseRuns atOne = MakeCoarseRuns(phantom, thin);
  const CoarseRuns atFour = MakeCoarseRuns(phantom, thick);
  EXPECT_TRUE(atOne.Fit(phantom, thin));
  EXPECT_FALSE(atOne.Fit(phantom, thick));
  EXPECT_TRUE(atFour.Fit(phantom, thick));
  EXPECT_LT(atFour.runs.size(), atOne.runs.size());
  ExpectRunsReachLittleBeyondTheirPoints(phantom, atFour, thick);
  DisplayState labelsOnly = thick;
  labelsOnly.labelMarginMm = 3.0; // a label margin is not a tube factor
  EXPECT_TRUE(atFour.Fit(phantom, labelsOnly));
  std::size_t tube = 0;
  while (phantom.Object(tube).kind != ObjectKind::Tube)
    ++tube;
  thick.objects[tube].tubeFactor = 2.0;
  EXPECT_FALSE(atFour.Fit(phantom, thick));
}

TEST(CoarseSpheres, CellSpheresHoldTheVoxelSpheres)
{
  for (const double margin : { 0.0, 2.5 })
  {
    for (const int size : { 2, 4 })
    {
      ExpectCellSpheresHoldVoxelSpheres(SharedPhantom().scene, margin, size);
      ExpectCellSpheresHoldVoxelSpheres(
        OddShapes(glm::dvec3(0.7, 0.9, 1.6), Rotated())->scene, margin, size);
    }
  }
}

void ExpectCoarseFrameCovers(const Scene& scene,
                             const Camera& camera,
                             double margin,
                             const std::string& what)
{
  DisplayState display;
  display.mode = RenderMode::Deep;
  display.labelMarginMm = margin;
  display.tubeFactor = margin > 0.0 ? 1.0 + margin / 2.0 : 1.0;
  const Frame fine = FrameRenderer().Render(scene, camera, display);
  const Frame coarse = RenderCoarse(scene, camera, display);
  ExpectCovers(coarse, fine, what);
  EXPECT_LT(coarse.stats.spheres, fine.stats.spheres / 2) << what;
  EXPECT_GT(coarse.stats.coarseBytes, 0u) << what;
}

TEST(CoarseSpheres, DeepFramesDrawEveryPixelTheVoxelsDraw)
{
  const auto shapes = OddShapes(glm::dvec3(0.7, 0.9, 1.6), Rotated());
  std::vector<Scene*> scenes{ &shapes->scene };
  auto phantom = std::make_unique<Scene>(SharedPhantom().scene);
  scenes.push_back(phantom.get());
  for (Scene* scene : scenes)
    for (const Camera& camera : Views(scene->Image().GetGrid(), 120))
    {
      const std::string view = camera.parallel ? "parallel" : "perspective";
      for (const double margin : { 0.0, 3.0 })
        ExpectCoarseFrameCovers(
          *scene, camera, margin, view + ", margin " + std::to_string(margin));
      // A margin of 4x4x4 cells. It takes the objects out of the image: there a nearer coarse
      // sphere of another object, whose span the image does not hold, can take a pixel the
      // voxels' frame draws, so each object is shown alone.
      const double large = 12.0 * scene->LabelGrid().HalfVoxelDiagonal();
      DisplayState display;
      display.labelMarginMm = large;
      EXPECT_EQ(CoarseCellSize(*scene, display), 4);
      display.labelMarginMm = 3.0;
      EXPECT_EQ(CoarseCellSize(*scene, display), 2);
      for (std::size_t shown = 0; shown < scene->Objects().size(); ++shown)
      {
        for (std::size_t o = 0; o < scene->Objects().size(); ++o)
          scene->Object(o).visible = o == shown;
        ExpectCoarseFrameCovers(
          *scene, camera, large, view + ", large margin, object " + std::to_string(shown));
      }
      for (std::size_t o = 0; o < scene->Objects().size(); ++o)
        scene->Object(o).visible = true;
    }
}

TEST(CoarseSpheres, CapCullingAndThreadsLeaveTheFrameBitIdentical)
{
  const auto shapes = OddShapes(glm::dvec3(0.7, 0.9, 1.6), Rotated());
  const unsigned threads = GetThreadCount();
  const std::vector<const Scene*> scenes{ &SharedPhantom().scene, &shapes->scene };
  for (const Scene* scene : scenes)
    for (const Camera& camera : Views(scene->Image().GetGrid(), 100, 3.0))
      for (const double margin : { 0.0, 3.0, 8.0 })
      {
        DisplayState display;
        display.mode = RenderMode::Deep;
        display.sampling = Sampling::Step;
        display.labelMarginMm = margin;
        const std::string what = std::string(camera.parallel ? "parallel" : "perspective") +
                                 ", margin " + std::to_string(margin);
        SetThreadCount(2);
        const Frame culled = RenderCoarse(*scene, camera, display);
        const Frame whole = RenderCoarse(*scene, camera, display, false);
        EXPECT_TRUE(SameFrame(culled, whole)) << what;
        if (margin == 8.0)
        {
          EXPECT_LT(culled.stats.footprintPixels, whole.stats.footprintPixels / 2) << what;
        }
        for (const unsigned count : { 1u, 5u })
        {
          SetThreadCount(count);
          EXPECT_TRUE(SameFrame(culled, RenderCoarse(*scene, camera, display)))
            << what << ", " << count << " threads";
        }
      }
  SetThreadCount(threads);
}

TEST(CoarseSpheres, SuperficialFramesAreTheVoxels)
{
  const Scene& scene = SharedPhantom().scene;
  for (const Camera& camera : Views(scene.Image().GetGrid(), 100))
  {
    DisplayState display;
    display.mode = RenderMode::Superficial;
    display.labelMarginMm = 2.0;
    const Frame coarse = RenderCoarse(scene, camera, display);
    EXPECT_TRUE(SameFrame(coarse, FrameRenderer().Render(scene, camera, display)));
  }
}

// A tube whose file repeats one point many times: its runs stop at 64 points, so each sphere
// still holds its points' spheres and a frame costs a bounded check per point.
TEST(CoarseSpheres, ARepeatedTubePointMakesBoundedRuns)
{
  Tube tube;
  tube.id = 1;
  for (int p = 0; p < 200; ++p)
    tube.points.push_back({ glm::dvec3(0.5, 0.25, 0.0), 2.0 });
  tube.points.push_back({ glm::dvec3(6.0, 0.25, 0.0), 1.0 });
  Scene scene(SharedPhantom().phantom.image);
  scene.SetTubes(VesselTree::Build({ tube }, "repeated points"));
  const CoarseBoundary coarse = MakeCoarseBoundary(scene);
  DisplayState display;
  display.tubeFactor = 1.5;
  std::vector<Sphere> spheres;
  GatherCoarseSpheres(scene, coarse, MakeCoarseRuns(scene, display), display, spheres);
  // 64 + 64 + 64 + 8 repeated points, then the last one alone.
  ASSERT_EQ(spheres.size(), 5u);
  for (std::size_t s = 0; s < 4; ++s)
  {
    EXPECT_DOUBLE_EQ(spheres[s].radius, 3.0) << s;
    EXPECT_EQ(spheres[s].center, glm::dvec3(0.5, 0.25, 0.0)) << s;
  }
  EXPECT_EQ(spheres[4].point, 200u);
  EXPECT_DOUBLE_EQ(spheres[4].radius, 1.5);
}
