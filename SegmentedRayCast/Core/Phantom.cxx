#include "Phantom.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/geometric.hpp>

#include "Error.h"
#include "Parallel.h"

namespace segrc
{

namespace
{
constexpr double kPi = 3.14159265358979323846;

// Image-only vessels: in the picture but in neither the tubes nor the label map.
struct Vessel
{
  std::vector<TubePoint> points;
  double intensity = 0.0;
};

// A polyline with points about every `step` mm and the radius tapering from r0 to r1.
std::vector<TubePoint> Polyline(const std::vector<glm::dvec3>& corners,
                                double r0,
                                double r1,
                                double step = 0.5)
{
  double total = 0.0;
  for (std::size_t c = 1; c < corners.size(); ++c)
  {
    total += glm::distance(corners[c - 1], corners[c]);
  }
  std::vector<TubePoint> points;
  double travelled = 0.0;
  for (std::size_t c = 1; c < corners.size(); ++c)
  {
    const double length = glm::distance(corners[c - 1], corners[c]);
    const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int s = (c == 1 ? 0 : 1); s <= n; ++s)
    {
      const double f = static_cast<double>(s) / n;
      const double along = (travelled + f * length) / total;
      points.push_back(
        { corners[c - 1] + f * (corners[c] - corners[c - 1]), r0 + (r1 - r0) * along });
    }
    travelled += length;
  }
  return points;
}

// A helix of `turns` turns and helix radius `coil` around the axis from a to b.
std::vector<TubePoint> Helix(const glm::dvec3& a,
                             const glm::dvec3& b,
                             double coil,
                             double turns,
                             double radius)
{
  const glm::dvec3 axis = b - a;
  const glm::dvec3 w = glm::normalize(axis);
  const glm::dvec3 u =
    glm::normalize(glm::cross(w, std::abs(w.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0)));
  const glm::dvec3 v = glm::cross(w, u);
  const double pathLength =
    glm::length(axis) * std::sqrt(1.0 + std::pow(2 * kPi * coil * turns / glm::length(axis), 2));
  const int n = static_cast<int>(std::ceil(pathLength / 0.5));
  std::vector<TubePoint> points;
  for (int s = 0; s <= n; ++s)
  {
    const double t = static_cast<double>(s) / n;
    const double phase = 2 * kPi * turns * t;
    // The coil grows from zero so that the helix leaves its parent's end point smoothly.
    const double ramp = std::min(1.0, 4.0 * t);
    points.push_back(
      { a + t * axis + ramp * coil * (std::sin(phase) * u + (1 - std::cos(phase)) * v), radius });
  }
  return points;
}

// Signed distance (mm, negative inside) to an axis-aligned ellipsoid; the usual first-order
// approximation, exact on the axes and good enough to blend one voxel of partial volume.
double EllipsoidDistance(const glm::dvec3& p, const glm::dvec3& centre, const glm::dvec3& semi)
{
  const glm::dvec3 q = p - centre;
  const double k0 = glm::length(q / semi);
  const double k1 = glm::length(q / (semi * semi));
  return k1 > 0.0 ? k0 * (k0 - 1.0) / k1 : -std::min({ semi.x, semi.y, semi.z });
}

double Coverage(double signedDistance, double voxelSize)
{
  return std::clamp(0.5 - signedDistance / voxelSize, 0.0, 1.0);
}

// splitmix64: a counter-based generator, so each voxel's noise depends only on its index.
std::uint64_t Mix(std::uint64_t x)
{
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double GaussianNoise(std::uint64_t seed, std::uint64_t voxel)
{
  const std::uint64_t a = Mix(seed * 0x100000001B3ull ^ (voxel * 2));
  const std::uint64_t b = Mix(seed * 0x100000001B3ull ^ (voxel * 2 + 1));
  const double u1 = (static_cast<double>(a >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  const double u2 = static_cast<double>(b >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * kPi * u2);
}

Tube MakeTube(int id,
              const char* name,
              int parentId,
              int parentPoint,
              std::vector<TubePoint> points)
{
  Tube tube;
  tube.id = id;
  tube.name = name;
  tube.parentId = parentId;
  tube.parentPoint = parentPoint;
  tube.color = { 0.85f, 0.15f, 0.15f, 1.0f };
  tube.points = std::move(points);
  return tube;
}

std::vector<Tube> TreeTubes(const PhantomLayout& l)
{
  const glm::dvec3 fork{ 0, 0, 5 };
  std::vector<Tube> tubes;
  tubes.push_back(
    MakeTube(PhantomTube::Trunk, "trunk", -1, -1, Polyline({ { 0, 0, -48 }, fork }, 3.5, 3.0)));
  const int forkPoint = static_cast<int>(tubes[0].points.size()) - 1;
  const glm::dvec3 leftEnd{ -28, 2, 22 };
  const glm::dvec3 rightEnd{ 28, -4, 18 };
  tubes.push_back(MakeTube(PhantomTube::LeftBranch,
                           "left branch",
                           PhantomTube::Trunk,
                           forkPoint,
                           Polyline({ fork, { -12, 0, 14 }, leftEnd }, 2.6, 2.2)));
  tubes.push_back(MakeTube(PhantomTube::RightBranch,
                           "right branch",
                           PhantomTube::Trunk,
                           forkPoint,
                           Polyline({ fork, { 12, -2, 12 }, rightEnd }, 2.6, 2.2)));
  const auto& right = tubes.back().points;
  const int rightEndPoint = static_cast<int>(right.size()) - 1;
  const int rightMid = rightEndPoint / 2;
  const glm::dvec3 renalStart = right[static_cast<std::size_t>(rightMid)].positionInWorld;
  tubes.push_back(MakeTube(PhantomTube::Tortuous,
                           "tortuous branch",
                           PhantomTube::RightBranch,
                           rightEndPoint,
                           Helix(rightEnd, { 22, -36, 42 }, 4.0, 3.5, 1.5)));
  const int leftEndPoint = static_cast<int>(tubes[1].points.size()) - 1;
  tubes.push_back(MakeTube(PhantomTube::LeftUpper,
                           "left upper",
                           PhantomTube::LeftBranch,
                           leftEndPoint,
                           Polyline({ leftEnd, { -36, -12, 34 }, { -40, -22, 44 } }, 1.9, 1.4)));
  tubes.push_back(MakeTube(PhantomTube::LeftLower,
                           "left lower",
                           PhantomTube::LeftBranch,
                           leftEndPoint,
                           Polyline({ leftEnd, { -20, -20, 30 }, { -10, -32, 38 } }, 1.8, 1.3)));
  // The renal vessel ends inside the hilum, the part the kidney's segmentation leaves out.
  const glm::dvec3 hilumInner = l.hilumCentre + glm::dvec3(5, 0, 0);
  tubes.push_back(MakeTube(
    PhantomTube::Renal,
    "renal",
    PhantomTube::RightBranch,
    rightMid,
    Polyline(
      { renalStart, { 20, 15, 6 }, l.hilumCentre - glm::dvec3(6, 0, 0), hilumInner }, 2.0, 1.8)));
  return tubes;
}

std::vector<Vessel> ImageOnlyVessels(const PhantomLayout& l)
{
  std::vector<Vessel> vessels;
  const glm::dvec3 c = l.organCentre;
  // Brighter vessels inside the organ's parenchyma.
  vessels.push_back(
    { Polyline({ c + glm::dvec3(-20, 0, -10), c + glm::dvec3(20, 5, 10) }, 1.2, 1.0),
      l.organVessel });
  vessels.push_back(
    { Polyline({ c + glm::dvec3(0, -20, -12), c + glm::dvec3(0, 18, 12) }, 1.0, 1.0),
      l.organVessel });
  vessels.push_back(
    { Polyline({ c + glm::dvec3(-25, 10, 8), c + glm::dvec3(12, -10, -5) }, 1.0, 0.8),
      l.organVessel });
  // The missed vessel: an arc around the organ's -x side, a fixed gap from its surface in the
  // y = centre plane (the ellipse there has semi-axes x and z).
  std::vector<glm::dvec3> arc;
  const double d = l.missedVesselGap + l.missedVesselRadius;
  for (int s = -8; s <= 8; ++s)
  {
    const double phi = 0.06 * s;
    const glm::dvec3 onSurface{ -l.organSemiAxes.x * std::cos(phi),
                                0,
                                l.organSemiAxes.z * std::sin(phi) };
    const glm::dvec3 normal = glm::normalize(onSurface / (l.organSemiAxes * l.organSemiAxes));
    arc.push_back(c + onSurface + d * normal);
  }
  vessels.push_back({ Polyline(arc, l.missedVesselRadius, l.missedVesselRadius), l.vessel });
  return vessels;
}

// Max-composites a tube into the slab [kBegin, kEnd) of the image, blending one voxel of
// partial volume at its wall.
void DrawTube(const std::vector<TubePoint>& points,
              double intensity,
              const Grid& grid,
              int kBegin,
              int kEnd,
              std::int16_t* image)
{
  const double h = glm::length(grid.spacing) / std::sqrt(3.0);
  for (std::size_t s = 1; s < points.size(); ++s)
  {
    const TubePoint& a = points[s - 1];
    const TubePoint& b = points[s];
    const double reach = std::max(a.radiusInMm, b.radiusInMm) + h;
    glm::dvec3 lo = glm::min(a.positionInWorld, b.positionInWorld) - reach;
    glm::dvec3 hi = glm::max(a.positionInWorld, b.positionInWorld) + reach;
    const glm::dvec3 i0 = grid.IndexFromWorld(lo);
    const glm::dvec3 i1 = grid.IndexFromWorld(hi);
    const glm::ivec3 from =
      glm::max(glm::ivec3(glm::floor(glm::min(i0, i1))), glm::ivec3(0, 0, kBegin));
    const glm::ivec3 to = glm::min(glm::ivec3(glm::ceil(glm::max(i0, i1))),
                                   glm::ivec3(grid.dims.x - 1, grid.dims.y - 1, kEnd - 1));
    const glm::dvec3 ab = b.positionInWorld - a.positionInWorld;
    const double abLength2 = std::max(glm::dot(ab, ab), 1e-12);
    for (int k = from.z; k <= to.z; ++k)
    {
      for (int j = from.y; j <= to.y; ++j)
      {
        for (int i = from.x; i <= to.x; ++i)
        {
          const glm::dvec3 p = grid.WorldFromIndex({ i, j, k });
          const double t = std::clamp(glm::dot(p - a.positionInWorld, ab) / abLength2, 0.0, 1.0);
          const double r = a.radiusInMm + t * (b.radiusInMm - a.radiusInMm);
          const double sd = glm::distance(p, a.positionInWorld + t * ab) - r;
          const double w = Coverage(sd, h);
          if (w <= 0.0)
          {
            continue;
          }
          std::int16_t& v = image[grid.LinearIndex(i, j, k)];
          const double blended = v + w * (intensity - v);
          v = static_cast<std::int16_t>(std::max<double>(v, std::round(blended)));
        }
      }
    }
  }
}

// The phantom's grid: `dims` voxels over the layout's field of view, centred on the origin.
Grid PhantomGrid(const glm::ivec3& dims, const PhantomLayout& l)
{
  if (dims.x < 16 || dims.y < 16 || dims.z < 16)
  {
    throw Error("phantom: each dimension must be at least 16 voxels");
  }
  Grid grid;
  grid.dims = dims;
  grid.spacing = l.fieldOfView / glm::dvec3(dims);
  grid.origin = -0.5 * (glm::dvec3(dims) - 1.0) * grid.spacing;
  grid.Validate("phantom");
  return grid;
}

// The tumour's tail: it runs along +i from the tumour's surface, on one row of voxels.
struct TumourTail
{
  glm::ivec3 row{ 0 }; // the row's j (y) and k (z)
  int first = 0;       // its first and last i
  int last = 0;

  bool Holds(int i, int j, int k) const
  {
    return j == row.y && k == row.z && i >= first && i <= last;
  }
};

TumourTail FindTumourTail(const Grid& grid, const PhantomLayout& l)
{
  const glm::dvec3 tailStart =
    grid.IndexFromWorld(l.tumourCentre + glm::dvec3(l.tumourRadius - 0.5 * grid.spacing.x, 0, 0));
  const glm::dvec3 tailEnd =
    grid.IndexFromWorld(l.tumourCentre + glm::dvec3(l.tumourRadius + l.tailLength, 0, 0));
  TumourTail tail;
  tail.row = glm::ivec3(
    0, static_cast<int>(std::lround(tailStart.y)), static_cast<int>(std::lround(tailStart.z)));
  tail.first = static_cast<int>(std::lround(tailStart.x));
  tail.last = static_cast<int>(std::lround(tailEnd.x));
  return tail;
}

// One voxel's tissue before vessels and noise: its intensity, blending one voxel (h mm) of
// partial volume at each surface, and its label.
struct Tissue
{
  double value = 0.0;
  std::uint16_t label = 0;
};

Tissue TissueAt(const PhantomLayout& l, const glm::dvec3& p, bool tail, double h)
{
  double value = l.background;
  std::uint16_t label = 0;
  const double organ = EllipsoidDistance(p, l.organCentre, l.organSemiAxes);
  value += Coverage(organ, h) * (l.parenchyma - value);
  label = organ < 0 ? 1 : label;
  const double kidney = EllipsoidDistance(p, l.kidneyCentre, l.kidneySemiAxes);
  const double hilum = glm::distance(p, l.hilumCentre) - l.hilumRadius;
  value += Coverage(kidney, h) * (l.kidneyCortex - value);
  value += Coverage(std::max(kidney, hilum), h) * (l.sinusFat - value);
  label = (kidney < 0 && hilum >= 0) ? 2 : label;
  const double tumour = glm::distance(p, l.tumourCentre) - l.tumourRadius;
  value += (tail ? 1.0 : Coverage(tumour, h)) * (l.tumour - value);
  label = (tumour < 0 || tail) ? 3 : label;
  return { value, label };
}

// The organ, kidney and tumour, in parallel over slices.
void PaintTissues(const Grid& grid,
                  const PhantomLayout& l,
                  std::vector<std::int16_t>& image,
                  std::vector<std::uint16_t>& labels)
{
  const glm::ivec3 dims = grid.dims;
  const double h = glm::length(grid.spacing) / std::sqrt(3.0);
  const TumourTail tail = FindTumourTail(grid, l);
  ParallelFor(
    static_cast<std::size_t>(dims.z),
    [&](std::size_t slice)
    {
      const int k = static_cast<int>(slice);
      for (int j = 0; j < dims.y; ++j)
      {
        for (int i = 0; i < dims.x; ++i)
        {
          const std::size_t v = grid.LinearIndex(i, j, k);
          const Tissue t = TissueAt(l, grid.WorldFromIndex({ i, j, k }), tail.Holds(i, j, k), h);
          image[v] = static_cast<std::int16_t>(std::lround(t.value));
          labels[v] = t.label;
        }
      }
    });
}

// The tree's tubes and the image-only vessels, by slabs of slices; max-compositing makes the
// result independent of the split.
void PaintVessels(const Grid& grid,
                  const std::vector<Tube>& tubes,
                  double tubeIntensity,
                  const std::vector<Vessel>& vessels,
                  std::vector<std::int16_t>& image)
{
  const int slabs = std::min(grid.dims.z, 32);
  ParallelFor(static_cast<std::size_t>(slabs),
              [&](std::size_t s)
              {
                const int kBegin = static_cast<int>(grid.dims.z * static_cast<long>(s) / slabs);
                const int kEnd = static_cast<int>(grid.dims.z * static_cast<long>(s + 1) / slabs);
                for (const Tube& tube : tubes)
                {
                  DrawTube(tube.points, tubeIntensity, grid, kBegin, kEnd, image.data());
                }
                for (const Vessel& vessel : vessels)
                {
                  DrawTube(vessel.points, vessel.intensity, grid, kBegin, kEnd, image.data());
                }
              });
}

// Gaussian noise of `sigma` on every voxel, each voxel's from its index and the seed alone.
void AddNoise(const Grid& grid, unsigned seed, double sigma, std::vector<std::int16_t>& image)
{
  const std::size_t sliceVoxels =
    static_cast<std::size_t>(grid.dims.x) * static_cast<std::size_t>(grid.dims.y);
  ParallelFor(static_cast<std::size_t>(grid.dims.z),
              [&](std::size_t slice)
              {
                const std::size_t first = slice * sliceVoxels;
                for (std::size_t v = first; v < first + sliceVoxels; ++v)
                {
                  const double noisy = image[v] + sigma * GaussianNoise(seed, v);
                  image[v] =
                    static_cast<std::int16_t>(std::clamp<long>(std::lround(noisy), 0, 32767));
                }
              });
}

std::vector<PhantomFeature> PhantomFeatures()
{
  return {
    { "vessel tree (tubes 1-7)",
      "a branching tree bright as in TOF MRA, with parent links; hide a subtree by its root" },
    { "tortuous branch (tube 4)",
      "a helix: gaps between dilated spheres in superficial mode, continuous in deep mode" },
    { "organ (label 1)",
      "parenchyma with brighter vessels inside it: deep MIP shows them, superficial shows the "
      "shell" },
    { "missed vessel (image only)",
      "runs 2 mm outside the organ's -x side, in no label and no tube: dilate the organ by 3 mm to "
      "see it" },
    { "kidney (label 2)",
      "its segmentation leaves out the hilum (sinus fat and the renal vessel, tube 7): dilation "
      "reveals them" },
    { "tumour (label 3)",
      "a sphere with a tail one voxel thick along +x: every tail voxel is a boundary voxel" },
    { "noise", "Gaussian, sigma 15, on a background of 60" },
  };
}
} // namespace

Phantom MakePhantom(const glm::ivec3& dims, unsigned seed, const PhantomLayout& layout)
{
  const Grid grid = PhantomGrid(dims, layout);
  Phantom phantom;
  phantom.layout = layout;
  const std::vector<Tube> tubes = TreeTubes(layout);
  auto image = std::make_shared<std::vector<std::int16_t>>(grid.VoxelCount());
  auto labels = std::make_shared<std::vector<std::uint16_t>>(grid.VoxelCount());
  PaintTissues(grid, layout, *image, *labels);
  PaintVessels(grid, tubes, layout.vessel, ImageOnlyVessels(layout), *image);
  AddNoise(grid, seed, layout.noiseSigma, *image);
  phantom.image = Volume::FromVector(grid, image);
  phantom.labels = LabelMap::FromVector(grid, labels);
  phantom.labels.DiscoverObjects({
    { 1, "organ", { 0.80f, 0.55f, 0.40f, 1.0f } },
    { 2, "kidney", { 0.70f, 0.30f, 0.35f, 1.0f } },
    { 3, "tumour", { 0.55f, 0.75f, 0.30f, 1.0f } },
  });
  phantom.tubes = VesselTree::Build(tubes, "phantom");
  phantom.features = PhantomFeatures();
  return phantom;
}

} // namespace segrc
