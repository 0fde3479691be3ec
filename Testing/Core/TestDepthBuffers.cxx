// The z-buffers against every sphere at every pixel: for each pixel's ray, the owner is the
// sphere with the smallest entry (ties to the smaller object, then point), its front is that
// entry and its back the owner's sphere exit (superficial) or the farthest exit among the
// owner's spheres (deep), within the clipping range; label spheres span their chord, tube
// spheres the segment of length 2r about their point. At large margins the rasterizer sorts
// spheres and leaves out rectangles and tiles that nearer fronts or farther backs already hide
// (and caps); every such shortcut must leave these buffers as the brute force finds them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "BoundaryVoxels.h"
#include "DepthBuffers.h"
#include "Phantom.h"
#include "Renderer.h"
#include "StandardViews.h"

using namespace segrc;

namespace
{
struct Owner
{
  double front = std::numeric_limits<double>::infinity();
  double back = -std::numeric_limits<double>::infinity();
  std::int32_t object = -1;
  std::uint32_t point = 0;
};

// Every sphere through one pixel's ray, as the definitions say.
Owner BruteForce(const ViewFrame& view,
                 const Camera& camera,
                 const std::vector<Sphere>& spheres,
                 int x,
                 int y,
                 bool deep,
                 const std::vector<char>& isTube)
{
  const Ray ray = view.RayThrough(x + 0.5, y + 0.5);
  const double scale = 1.0 / glm::dot(ray.direction, view.forward); // t per unit view depth
  Owner best;
  auto clipped = [&](const Sphere& s) -> std::optional<Interval>
  {
    const std::optional<Interval> i = SphereInterval(ray, s, isTube[s.object] != 0);
    if (!i)
      return std::nullopt;
    const Interval c{ std::max(i->lo, camera.clipNear * scale),
                      std::min(i->hi, camera.clipFar * scale) };
    if (c.lo > c.hi)
      return std::nullopt;
    return c;
  };
  for (const Sphere& s : spheres)
  {
    const std::optional<Interval> c = clipped(s);
    if (!c)
      continue;
    const auto o = static_cast<std::int32_t>(s.object);
    if (c->lo < best.front ||
        (c->lo == best.front && (o < best.object || (o == best.object && s.point < best.point))))
    {
      best = { c->lo, c->hi, o, s.point };
    }
  }
  if (deep && best.object >= 0)
  {
    for (const Sphere& s : spheres)
    {
      if (static_cast<std::int32_t>(s.object) != best.object)
        continue;
      if (const std::optional<Interval> c = clipped(s))
        best.back = std::max(best.back, c->hi);
    }
  }
  return best;
}

// Counts of one comparison of the buffers with the brute force.
struct Agreement
{
  std::size_t compared = 0;
  std::size_t owned = 0;
  std::size_t differ = 0; // owners told apart by a rounding error on an exact tie
};

// The rasterizer sorts and culls once its spheres' rectangles (fronts and, deep, backs) average
// over 64 pixels; each test says which side of that it means to be on, and checks it.
constexpr double kCullingArea = 64.0;

void ExpectBuffersAsBruteForce(const Scene& scene,
                               const Camera& camera,
                               const std::vector<Sphere>& spheres,
                               bool deep,
                               const std::string& what,
                               Agreement& agreement,
                               std::optional<bool> culled = std::nullopt,
                               bool capCulling = true)
{
  const ViewFrame view(camera);
  std::vector<char> isTube;
  for (const SceneObject& o : scene.Objects())
    isTube.push_back(o.kind == ObjectKind::Tube ? 1 : 0);
  DepthBuffers buffers;
  RasterizeSpheres(camera, scene, spheres, deep, nullptr, buffers, capCulling);
  EXPECT_GT(buffers.footprintPixels, 0u) << what;
  if (culled)
  {
    // (The rasterizer averages over the spheres on screen, all of them here.)
    const double average =
      static_cast<double>(buffers.footprintPixels) / static_cast<double>(spheres.size());
    EXPECT_EQ(average > kCullingArea, *culled) << what << ": " << average << " pixels a sphere";
  }
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x)
    {
      const std::size_t p = static_cast<std::size_t>(y) * camera.width + x;
      const Owner want = BruteForce(view, camera, spheres, x, y, deep, isTube);
      ++agreement.compared;
      ASSERT_EQ(buffers.object[p] >= 0, want.object >= 0) << what << " at " << x << "," << y;
      if (want.object < 0)
        continue;
      ++agreement.owned;
      // The two compute a ray's entry a rounding error apart, so an exact tie of two spheres'
      // entries may fall either way; such pixels are counted, and must be rare.
      if (buffers.object[p] != want.object || buffers.point[p] != want.point)
      {
        ++agreement.differ;
        continue;
      }
      EXPECT_NEAR(buffers.frontT[p], want.front, 1e-9 * std::abs(want.front) + 1e-9)
        << what << " at " << x << "," << y;
      EXPECT_NEAR(buffers.backT[p], want.back, 1e-9 * std::abs(want.back) + 1e-9)
        << what << " at " << x << "," << y;
    }
}

// The phantom seen close in, the near plane `nearReach` mm in front of the focal point.
Camera CloseView(const Scene& scene, double nearReach = 60.0)
{
  Camera camera = MakeStandardView(scene.Image().GetGrid(), StandardView::Anterior, 96, 80);
  camera = Azimuth(camera, 25.0);
  // Close in, so that dilated spheres cover many tiles of 8 columns.
  camera.position = camera.focalPoint + 0.45 * (camera.position - camera.focalPoint);
  const double distance = glm::length(camera.position - camera.focalPoint);
  camera.clipNear = std::max(1.0, distance - nearReach); // through the objects' near side
  camera.clipFar = distance + 300.0;
  return camera;
}

Scene PhantomLabels()
{
  const Phantom phantom = MakePhantom({ 64, 64, 26 });
  Scene scene(phantom.image);
  scene.SetLabels(phantom.labels, ExtractBoundaryVoxels(phantom.labels));
  return scene;
}
} // namespace

// Large margins: the rasterizer sorts the spheres and leaves out what is hidden. With cap
// culling the dilated spheres' rectangles shrink to their caps, below the area where it sorts;
// without, they are large enough that it does.
TEST(DepthBuffers, EveryPixelAgreesWithEverySphereAtLargeMargins)
{
  const Scene scene = PhantomLabels();
  const Camera camera = CloseView(scene);
  Agreement agreement;
  for (const bool caps : { true, false })
    for (const bool deep : { false, true })
      for (const double margin : { 0.0, 4.0, 8.0, 12.0 })
      {
        DisplayState display;
        display.mode = deep ? RenderMode::Deep : RenderMode::Superficial;
        display.labelMarginMm = margin;
        std::vector<Sphere> spheres;
        scene.GatherSpheres(display, spheres);
        ExpectBuffersAsBruteForce(scene,
                                  camera,
                                  spheres,
                                  deep,
                                  std::string(deep ? "deep" : "superficial") + " margin " +
                                    std::to_string(margin) + (caps ? ", caps" : ""),
                                  agreement,
                                  margin >= 8.0 && !caps ? std::optional<bool>(true) : std::nullopt,
                                  caps);
      }
  EXPECT_GT(agreement.owned, agreement.compared / 5);
  EXPECT_LE(agreement.differ, agreement.owned / 1000);
}

// Small spheres with a few large ones among them: the rasterizer neither sorts nor culls, and
// the large ones' rectangles, many tiles wide, must still be drawn whole.
TEST(DepthBuffers, AFewLargeSpheresAmongSmallOnes)
{
  const Scene scene = PhantomLabels();
  const Camera camera = CloseView(scene);
  Agreement agreement;
  for (const bool deep : { false, true })
  {
    DisplayState display;
    display.mode = deep ? RenderMode::Deep : RenderMode::Superficial;
    std::vector<Sphere> spheres;
    scene.GatherSpheres(display, spheres);
    for (std::size_t s = 0; s < spheres.size(); s += 150)
      spheres[s].radius *= 5.0;
    ExpectBuffersAsBruteForce(
      scene, camera, spheres, deep, deep ? "deep" : "superficial", agreement, false);
  }
  EXPECT_GT(agreement.owned, agreement.compared / 5);
  EXPECT_LE(agreement.differ, agreement.owned / 1000);
}

// Tubes grown by a factor, seen close in: a tube sphere's span is the segment of length 2r about
// its point's depth along the ray, which reaches nearer and farther (in view depth) than the
// sphere itself off the view's axis; culling must allow for that.
TEST(DepthBuffers, EveryPixelAgreesWithEveryTubeSphereAtLargeFactors)
{
  const Phantom phantom = MakePhantom({ 64, 64, 26 });
  Scene scene(phantom.image);
  scene.SetTubes(phantom.tubes);
  Camera camera = CloseView(scene, 80.0);
  const double distance = glm::length(camera.position - camera.focalPoint);
  Agreement agreement;
  for (const bool parallel : { false, true })
    for (const bool deep : { false, true })
      for (const double factor : { 1.0, 4.0, 8.0 })
      {
        camera.parallel = parallel;
        camera.parallelScale = 0.5 * 0.45 * distance; // about the perspective view's field
        DisplayState display;
        display.mode = deep ? RenderMode::Deep : RenderMode::Superficial;
        display.tubeFactor = factor;
        std::vector<Sphere> spheres;
        scene.GatherSpheres(display, spheres);
        ExpectBuffersAsBruteForce(scene,
                                  camera,
                                  spheres,
                                  deep,
                                  std::string(parallel ? "parallel, " : "perspective, ") +
                                    (deep ? "deep" : "superficial") + " tubes x" +
                                    std::to_string(factor),
                                  agreement,
                                  factor >= 4.0 ? std::optional<bool>(true) : std::nullopt);
      }
  EXPECT_GT(agreement.owned, agreement.compared / 10);
  EXPECT_LE(agreement.differ, agreement.owned / 1000);
}

namespace
{
// Three labels that touch: the two halves of a ball and a box against both.
struct TouchingLabels
{
  LabelMap labels;
  Scene scene;
};

std::unique_ptr<TouchingLabels> MakeTouchingLabels()
{
  Grid g;
  g.dims = { 40, 36, 28 };
  g.spacing = { 1.0, 0.9, 1.2 };
  g.origin = -(g.spacing * (glm::dvec3(g.dims) * 0.5));
  auto grey = std::make_shared<std::vector<std::int16_t>>(g.VoxelCount(), 100);
  auto labels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
      {
        const glm::dvec3 p = glm::dvec3(i - 16.0, j - 18.0, k - 14.0) * g.spacing;
        std::uint16_t& l = (*labels)[g.LinearIndex(i, j, k)];
        if (glm::length(p) < 11.0)
          l = p.x < 0.0 ? 1 : 2;
        else if (i >= 26 && i < 36 && j >= 6 && j < 30 && k >= 4 && k < 24)
          l = 3;
      }
  auto t = std::make_unique<TouchingLabels>();
  t->labels = LabelMap::FromVector(g, labels);
  t->labels.DiscoverObjects();
  t->scene = Scene(Volume::FromVector(g, grey));
  t->scene.SetLabels(t->labels, ExtractBoundaryVoxels(t->labels));
  return t;
}
} // namespace

// Labels that touch bound one another's fronts (a sphere that holds another's entry point is
// entered first, whatever its object), when drawn with the same radius; backs stay bounded by
// the owner's own spheres. With a margin of its own, or with a neighbour hidden, an object falls
// back to its own neighbours. Every case must match the brute force, and the touching objects'
// neighbours must leave the z-buffer less to scan.
TEST(DepthBuffers, TouchingLabelsBoundEachOthersFronts)
{
  const auto t = MakeTouchingLabels();
  const Scene& scene = t->scene;
  Camera camera = MakeStandardView(scene.Image().GetGrid(), StandardView::Anterior, 120, 108);
  camera = Azimuth(camera, 30.0);
  camera.position = camera.focalPoint + 0.6 * (camera.position - camera.focalPoint);
  const double distance = glm::length(camera.position - camera.focalPoint);
  camera.clipNear = std::max(1.0, distance - 60.0);
  camera.clipFar = distance + 200.0;
  Agreement agreement;
  for (const int variant : { 0, 1, 2 })
    for (const bool deep : { false, true })
      for (const double margin : { 0.0, 8.0 })
      {
        Scene shown = scene;
        DisplayState display;
        display.mode = deep ? RenderMode::Deep : RenderMode::Superficial;
        display.labelMarginMm = margin;
        if (variant == 1)
        {
          display.objects[0].labelMarginMm = 8.0 - margin; // a margin of its own
        }
        if (variant == 2)
        {
          shown.Object(0).visible = false; // a neighbour hidden
        }
        std::vector<Sphere> spheres;
        shown.GatherSpheres(display, spheres);
        // Spheres bounded by another object's neighbours: of every object, and of the two
        // halves of the ball (objects 0 and 1, which touch each other; the box touches only
        // object 1).
        std::size_t bounded = 0;
        std::size_t halvesBounded = 0;
        for (const Sphere& s : spheres)
        {
          const bool other = s.frontNeighbours != s.neighbours;
          bounded += other ? 1 : 0;
          halvesBounded += other && s.object < 2 ? 1 : 0;
        }
        const std::string what = "variant " + std::to_string(variant) + (deep ? " deep" : "") +
                                 " margin " + std::to_string(margin);
        if (variant == 0)
        {
          EXPECT_GT(halvesBounded, 300u) << what << ": the labels should touch";
        }
        else
        {
          EXPECT_EQ(halvesBounded, 0u) << what << ": object 0 differs or object 1 is hidden";
          EXPECT_GT(bounded, 0u) << what << ": the box and object 1 still bound each other";
        }
        ExpectBuffersAsBruteForce(shown,
                                  camera,
                                  spheres,
                                  deep,
                                  what,
                                  agreement,
                                  margin >= 8.0 ? std::optional<bool>(true) : std::nullopt);
        if (variant == 0 && margin == 8.0)
        {
          // Only the objects' own neighbours: more to scan.
          std::vector<Sphere> own = spheres;
          for (Sphere& s : own)
            s.frontNeighbours = s.neighbours;
          DepthBuffers a;
          DepthBuffers b;
          RasterizeSpheres(camera, shown, spheres, deep, nullptr, a);
          RasterizeSpheres(camera, shown, own, deep, nullptr, b);
          EXPECT_LT(static_cast<double>(a.footprintPixels),
                    0.95 * static_cast<double>(b.footprintPixels))
            << what;
        }
      }
  EXPECT_GT(agreement.owned, agreement.compared / 5);
  EXPECT_LE(agreement.differ, agreement.owned / 1000);
}
