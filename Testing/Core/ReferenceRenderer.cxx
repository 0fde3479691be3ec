#include "ReferenceRenderer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include <glm/geometric.hpp>

namespace segrc::test
{

namespace
{
constexpr double kPi = 3.14159265358979323846;

struct RefRay
{
  glm::dvec3 o, d;
};

// vtkCamera's conventions, from scratch: vertical view angle, parallel scale = half height.
RefRay PixelRay(const Camera& c, int x, int y)
{
  const glm::dvec3 f = glm::normalize(c.focalPoint - c.position);
  const glm::dvec3 r = glm::normalize(glm::cross(f, c.viewUp));
  const glm::dvec3 u = glm::cross(r, f);
  const double aspect = static_cast<double>(c.width) / c.height;
  const double nx = (2.0 * (x + 0.5) / c.width - 1.0) * aspect;
  const double ny = 2.0 * (y + 0.5) / c.height - 1.0;
  if (c.parallel)
    return { c.position + nx * c.parallelScale * r + ny * c.parallelScale * u, f };
  const double t = std::tan(c.viewAngle * kPi / 360.0);
  return { c.position, glm::normalize(f + nx * t * r + ny * t * u) };
}

struct RefSphere
{
  glm::dvec3 c;
  double r;
  int object;
  std::uint32_t point;
  bool tube;
};

std::vector<RefSphere> Spheres(const Scene& scene, const LabelMap& labels, const RenderSettings& s)
{
  std::vector<RefSphere> out;
  const Grid& g = labels.Empty() ? scene.Image().GetGrid() : labels.GetGrid();
  const double voxelRadius = 0.5 * std::sqrt(g.spacing.x * g.spacing.x + g.spacing.y * g.spacing.y +
                                             g.spacing.z * g.spacing.z);
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    const SceneObject& obj = scene.Objects()[o];
    if (!obj.visible)
      continue;
    // Overrides read straight from the map, not through DisplayState's own lookups.
    const auto own = s.display.objects.find(o);
    const std::optional<double> ownValue =
      own == s.display.objects.end()
        ? std::nullopt
        : (obj.kind == ObjectKind::Label ? own->second.labelMarginMm : own->second.tubeFactor);
    const double dilation =
      ownValue ? *ownValue
               : (obj.kind == ObjectKind::Label ? s.display.labelMarginMm : s.display.tubeFactor);
    if (obj.kind == ObjectKind::Label)
    {
      for (int k = 0; k < g.dims.z; ++k)
        for (int j = 0; j < g.dims.y; ++j)
          for (int i = 0; i < g.dims.x; ++i)
          {
            if (labels.At(i, j, k) != obj.label)
              continue;
            const bool face = i == 0 || j == 0 || k == 0 || i == g.dims.x - 1 ||
                              j == g.dims.y - 1 || k == g.dims.z - 1;
            const bool boundary =
              face || labels.At(i - 1, j, k) != obj.label || labels.At(i + 1, j, k) != obj.label ||
              labels.At(i, j - 1, k) != obj.label || labels.At(i, j + 1, k) != obj.label ||
              labels.At(i, j, k - 1) != obj.label || labels.At(i, j, k + 1) != obj.label;
            if (boundary && voxelRadius + dilation > 0)
              out.push_back({ g.WorldFromIndex({ i, j, k }),
                              voxelRadius + dilation,
                              static_cast<int>(o),
                              static_cast<std::uint32_t>(g.LinearIndex(i, j, k)),
                              false });
          }
    }
    else
    {
      if (!scene.Tubes().IsTubeVisible(obj.tubeId))
        continue;
      const Tube& t = *scene.Tubes().FindTube(obj.tubeId);
      for (std::size_t p = 0; p < t.points.size(); ++p)
        if (t.points[p].radiusInMm * dilation > 0)
          out.push_back({ t.points[p].positionInWorld,
                          t.points[p].radiusInMm * dilation,
                          static_cast<int>(o),
                          static_cast<std::uint32_t>(p),
                          true });
    }
  }
  return out;
}

// The ray's span inside the box of voxel centres, from points taken into index space.
bool BlockSpan(const Grid& g, const RefRay& ray, double& lo, double& hi)
{
  const glm::dvec3 a = g.IndexFromWorld(ray.o);
  const glm::dvec3 b = g.IndexFromWorld(ray.o + ray.d); // index per unit t
  const glm::dvec3 d = b - a;
  for (int k = 0; k < 3; ++k)
  {
    if (std::abs(d[k]) < 1e-15)
    {
      if (a[k] < 0 || a[k] > g.dims[k] - 1)
        return false;
      continue;
    }
    const double t0 = (0 - a[k]) / d[k];
    const double t1 = (g.dims[k] - 1 - a[k]) / d[k];
    lo = std::max(lo, std::min(t0, t1));
    hi = std::min(hi, std::max(t0, t1));
  }
  return lo <= hi;
}

// The exact extreme, found without cells or polynomials: samples 1/256 of a voxel apart over
// the span, then twice more around the best of them, each time 64 samples over the two
// intervals next to it. Independent of the renderer's cell walk; converges to the true extreme
// of the trilinear interpolant as the spacing shrinks.
// Gated deep rays: whether a sample at t counts (always, for other rays).
using Accept = std::function<bool(double)>;

void SampleExact(const Volume& image,
                 const RefRay& ray,
                 double lo,
                 double hi,
                 bool maximum,
                 ReferencePixel& px,
                 const Accept& accept = nullptr)
{
  const double fine = image.GetGrid().SmallestSpacing() / 256.0;
  const auto n = static_cast<std::size_t>(std::ceil((hi - lo) / fine)) + 1;
  auto better = [&](double a, double b) { return maximum ? a > b : a < b; };
  double bestT = lo;
  double best = maximum ? -1e300 : 1e300;
  bool any = false;
  double spacing = n > 1 ? (hi - lo) / static_cast<double>(n - 1) : 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double t = lo + spacing * static_cast<double>(i);
    if (accept && !accept(t))
      continue;
    any = true;
    const double v = image.SampleAtWorld(ray.o + t * ray.d);
    if (better(v, best))
    {
      best = v;
      bestT = t;
    }
  }
  for (int round = 0; round < 2; ++round)
  {
    const double a = std::max(lo, bestT - spacing);
    const double b = std::min(hi, bestT + spacing);
    spacing = (b - a) / 64.0;
    for (int i = 0; i <= 64; ++i)
    {
      const double t = a + spacing * i;
      if (accept && !accept(t))
        continue;
      const double v = image.SampleAtWorld(ray.o + t * ray.d);
      if (better(v, best))
      {
        best = v;
        bestT = t;
      }
    }
  }
  px.value = any ? best : image.SampleAtWorld(ray.o + lo * ray.d); // gated, none inside
  px.sampleDepth = any ? bestT : lo; // a ray t here; ReferenceRender makes it a view depth
  px.samples = n;
}

// Samples at t = k * step inside [lo, hi].
void Sample(const Volume& image,
            const RefRay& ray,
            double lo,
            double hi,
            double step,
            bool maximum,
            ReferencePixel& px,
            const Accept& accept = nullptr)
{
  double best = maximum ? -1e300 : 1e300;
  double bestT = lo;
  for (double k = std::ceil(lo / step); k * step <= hi; k += 1.0)
  {
    if (accept && !accept(k * step))
      continue;
    const double v = image.SampleAtWorld(ray.o + k * step * ray.d);
    if (maximum ? v > best : v < best) // ties keep the nearer sample
    {
      best = v;
      bestT = k * step;
    }
    ++px.samples;
  }
  if (px.samples == 0 && accept) // gated, no sample inside the owner: one at the span's start
  {
    best = image.SampleAtWorld(ray.o + lo * ray.d);
    bestT = lo;
    px.samples = 1;
  }
  else if (px.samples == 0) // a span shorter than the step: one sample at its middle
  {
    best = image.SampleAtWorld(ray.o + 0.5 * (lo + hi) * ray.d);
    bestT = 0.5 * (lo + hi);
    px.samples = 1;
  }
  px.value = best;
  px.sampleDepth = bestT;
}
} // namespace

std::vector<ReferencePixel> ReferenceRender(const Scene& scene,
                                            const LabelMap& labels,
                                            const RenderSettings& s)
{
  const Camera& c = s.camera;
  const std::vector<RefSphere> spheres = Spheres(scene, labels, s);
  const double step = s.display.sampleStepMm > 0 ? s.display.sampleStepMm
                                                 : 0.5 * scene.Image().GetGrid().SmallestSpacing();
  const glm::dvec3 f = glm::normalize(c.focalPoint - c.position);
  std::vector<ReferencePixel> out(static_cast<std::size_t>(c.width * c.height));
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x)
    {
      const RefRay ray = PixelRay(c, x, y);
      const double cosine = glm::dot(ray.d, f);
      const double tNear = c.clipNear / cosine;
      const double tFar = c.clipFar / cosine;
      ReferencePixel& px = out[static_cast<std::size_t>(y * c.width + x)];
      double front = std::numeric_limits<double>::infinity();
      double back = 0;
      auto span = [&](const RefSphere& sp, double& lo, double& hi)
      {
        const glm::dvec3 w = sp.c - ray.o;
        const double tc = glm::dot(w, ray.d);
        const double miss2 = glm::dot(w, w) - tc * tc;
        if (miss2 > sp.r * sp.r)
          return false;
        const double half = sp.tube ? sp.r : std::sqrt(sp.r * sp.r - miss2);
        lo = std::max(tc - half, tNear);
        hi = std::min(tc + half, tFar);
        return lo <= hi;
      };
      for (const RefSphere& sp : spheres)
      {
        double lo, hi;
        if (!span(sp, lo, hi))
          continue;
        const bool better =
          lo < front || (lo == front && (sp.object < px.object ||
                                         (sp.object == px.object && sp.point < px.point)));
        if (px.object < 0 || better)
        {
          front = lo;
          back = hi;
          px.object = sp.object;
          px.point = sp.point;
        }
      }
      if (px.object < 0)
        continue;
      if (s.display.mode == RenderMode::Deep)
        for (const RefSphere& sp : spheres)
        {
          double lo, hi;
          if (sp.object == px.object && span(sp, lo, hi))
            back = std::max(back, hi);
        }
      px.depth = front * cosine;
      double lo = front, hi = back;
      // Drawn only where the owner's span meets the block of voxel centres: nothing to show
      // outside it.
      if (!BlockSpan(scene.Image().GetGrid(), ray, lo, hi))
      {
        px = ReferencePixel();
        continue;
      }
      const bool maximum = s.display.compositing != Compositing::MinimumIntensity;
      // Gated: a sample counts when its nearest voxel is the owner's, or has its centre in one
      // of the owner's dilated spheres.
      Accept accept;
      std::vector<RefSphere> owner;
      if (s.display.mode == RenderMode::Deep && s.display.deepRays == DeepRays::Gated)
      {
        for (const RefSphere& sp : spheres)
          if (sp.object == px.object)
            owner.push_back(sp);
        const Grid& g = scene.Image().GetGrid();
        const SceneObject& obj = scene.Objects()[static_cast<std::size_t>(px.object)];
        accept = [&](double t)
        {
          const glm::dvec3 index = g.IndexFromWorld(ray.o + t * ray.d);
          glm::ivec3 cell;
          for (int a = 0; a < 3; ++a)
            cell[a] = std::clamp(static_cast<int>(std::floor(index[a] + 0.5)), 0, g.dims[a] - 1);
          if (obj.kind == ObjectKind::Label && labels.At(cell.x, cell.y, cell.z) == obj.label)
            return true;
          const glm::dvec3 centre = g.WorldFromIndex(glm::dvec3(cell));
          for (const RefSphere& sp : owner)
            if (glm::distance(centre, sp.c) <= sp.r)
              return true;
          return false;
        };
      }
      if (s.display.sampling == Sampling::Exact)
        SampleExact(scene.Image(), ray, lo, hi, maximum, px, accept);
      else
        Sample(scene.Image(), ray, lo, hi, step, maximum, px, accept);
      px.sampleWorld = ray.o + px.sampleDepth * ray.d; // still a ray t here
      px.sampleDepth *= cosine;
    }
  return out;
}

std::vector<double> ReferenceBlockMip(const Volume& image, const RenderSettings& s)
{
  const Camera& c = s.camera;
  const double step =
    s.display.sampleStepMm > 0 ? s.display.sampleStepMm : 0.5 * image.GetGrid().SmallestSpacing();
  std::vector<double> out(static_cast<std::size_t>(c.width * c.height), 0.0);
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x)
    {
      const RefRay ray = PixelRay(c, x, y);
      double lo = 0, hi = 1e300;
      ReferencePixel px;
      if (BlockSpan(image.GetGrid(), ray, lo, hi))
      {
        if (s.display.sampling == Sampling::Exact)
          SampleExact(image, ray, lo, hi, true, px);
        else
          Sample(image, ray, lo, hi, step, true, px);
      }
      out[static_cast<std::size_t>(y * c.width + x)] = px.value;
    }
  return out;
}

} // namespace segrc::test
