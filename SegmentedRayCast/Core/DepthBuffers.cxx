#include "DepthBuffers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "Parallel.h"

namespace segrc
{

std::optional<Interval> SphereInterval(const Ray& ray, const Sphere& sphere, bool tube)
{
  const glm::dvec3 w = sphere.center - ray.origin;
  const double tc = glm::dot(w, ray.direction);
  const double miss2 = glm::dot(w, w) - tc * tc;
  if (miss2 > sphere.radius * sphere.radius)
  {
    return std::nullopt;
  }
  const double half = ChordHalfLength(miss2, sphere.radius, tube);
  return Interval{ tc - half, tc + half };
}

void DepthBuffers::Reset(int w, int h)
{
  width = w;
  height = h;
  const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  // Only the ids are cleared: depths and radii are written with the owner and read only where
  // there is one, so clearing them would be 20 of the 28 bytes per pixel a frame writes for
  // nothing.
  frontT.resize(n);
  backT.resize(n);
  radius.resize(n);
  object.assign(n, -1);
  point.assign(n, 0);
}

std::size_t DepthBuffers::MemoryBytes() const
{
  return frontT.capacity() * sizeof(double) + backT.capacity() * sizeof(double) +
         object.capacity() * sizeof(std::int32_t) + point.capacity() * sizeof(std::uint32_t) +
         radius.capacity() * sizeof(float);
}

namespace
{
// The pixel rectangle a sphere can cover (inclusive), or an empty one.
struct PixelRect
{
  int x0 = 0, x1 = -1, y0 = 0, y1 = -1;
};

PixelRect Footprint(const ViewFrame& view, const Camera& camera, const Sphere& s)
{
  const glm::dvec3 p = view.Project(s.center);
  const double z = p.z;
  const double r = s.radius;
  if (z + r < camera.clipNear || z - r > camera.clipFar)
  {
    return {};
  }
  double rx = 0.0;
  double ry = 0.0;
  if (view.parallel)
  {
    rx = r / view.halfWidth * 0.5 * view.width;
    ry = r / view.halfHeight * 0.5 * view.height;
  }
  else if (z - r > 1e-9 * std::max(1.0, z))
  {
    // Bound on how far a sphere point's projection strays from the centre's: with q on the
    // sphere, |q.x/q.z - c.x/c.z| <= r * |(c.x, c.z)| / ((c.z - r) c.z), and likewise in y.
    const glm::dvec3 e = s.center - view.position;
    const double ex = glm::dot(e, view.right);
    const double ey = glm::dot(e, view.up);
    rx = r * std::sqrt(z * z + ex * ex) / ((z - r) * z) / view.halfWidth * 0.5 * view.width;
    ry = r * std::sqrt(z * z + ey * ey) / ((z - r) * z) / view.halfHeight * 0.5 * view.height;
  }
  else
  {
    // The sphere reaches the eye plane: it may cover anything.
    return { 0, view.width - 1, 0, view.height - 1 };
  }
  if (!std::isfinite(p.x + rx) || !std::isfinite(p.y + ry))
  {
    return {};
  }
  // Pixel i's centre is at i + 0.5 and may be covered when |i + 0.5 - p.x| <= rx, so the first
  // column is ceil(p.x - rx - 0.5) and the last floor(p.x + rx - 0.5). rx and ry are already
  // upper bounds; a slack of 1e-6 pixel (plus a relative 1e-12 for large coordinates) covers
  // the rounding of the projection, far below a pixel. A tight rectangle matters: a sphere of a
  // few pixels tested over one more pixel on each side costs three times the tests. The bounds
  // are clamped to the viewport while still doubles: a far-off or tiny-angle projection would
  // overflow an int.
  auto slack = [](double v) { return 1e-6 + 1e-12 * std::abs(v); };
  auto clamp = [](double v, int hi)
  { return static_cast<int>(std::min(std::max(v, -1.0), hi + 1.0)); };
  const double left = p.x - rx - 0.5;
  const double right = p.x + rx - 0.5;
  const double bottom = p.y - ry - 0.5;
  const double top = p.y + ry - 0.5;
  PixelRect rect;
  rect.x0 = std::max(0, clamp(std::ceil(left - slack(left)), view.width));
  rect.x1 = std::min(view.width - 1, clamp(std::floor(right + slack(right)), view.width));
  rect.y0 = std::max(0, clamp(std::ceil(bottom - slack(bottom)), view.height));
  rect.y1 = std::min(view.height - 1, clamp(std::floor(top + slack(top)), view.height));
  return rect;
}

bool Precedes(double t,
              std::uint32_t object,
              std::uint32_t point,
              double bestT,
              std::int32_t bestObject,
              std::uint32_t bestPoint)
{
  if (bestObject < 0)
  {
    return true; // an unowned pixel's depth is not cleared (DepthBuffers::Reset)
  }
  if (t != bestT)
  {
    return t < bestT;
  }
  if (object != static_cast<std::uint32_t>(bestObject))
  {
    return object < static_cast<std::uint32_t>(bestObject);
  }
  return point < bestPoint;
}
} // namespace

namespace
{
// What every band of a frame reads: the view, the spheres with their footprints and kinds, the
// screen offsets of each column and row (at unit depth in perspective, in mm in parallel), the
// opaque depth (or nullptr), and, when culling, each sphere's nearest and farthest view depth.
struct RasterInputs
{
  RasterInputs(const Camera& c, const std::vector<Sphere>& s, const float* opaqueDepth)
    : view(c)
    , camera(c)
    , spheres(s)
    , opaque(opaqueDepth)
  {
  }
  ViewFrame view;
  const Camera& camera;
  const std::vector<Sphere>& spheres;
  const float* opaque;
  std::vector<PixelRect> rects;
  std::vector<double> centreDepth;
  std::vector<char> isTube;
  std::vector<double> ax;
  std::vector<double> by;
  bool cull = false;
  std::vector<double> nearest;
  std::vector<double> farthest;
};

// One band of rows. Pixel (x, y)'s ray is never built: perspective rays leave the eye along
// D = forward + ax[x] right + by[y] up (|D|^2 = 1 + ax^2 + by^2, the axes being orthonormal);
// parallel rays leave the point ax[x] right + by[y] up of the camera plane along forward. Per
// sphere, its offsets along the three axes are found once; per pixel the test is a few
// multiply-adds, and square roots are taken only on a hit.
//
// Columns of 8 pixels (the band's height tall) are tiles with a conservative bound: the largest
// front view depth once every pixel is covered (a sphere starting behind it cannot win a pixel),
// and the smallest back view depth of the owned pixels (a sphere ending before it cannot extend
// any). Culling only skips work that would change nothing, so the buffers are the same with it.
class BandRasterizer
{
public:
  static constexpr int kTile = 8;

  BandRasterizer(const RasterInputs& in, int y0, int y1, DepthBuffers& buffers)
    : view_(in.view)
    , camera_(in.camera)
    , spheres_(in.spheres)
    , rects_(in.rects)
    , isTube_(in.isTube)
    , ax_(in.ax)
    , by_(in.by)
    , y0_(y0)
    , y1_(y1)
    , opaque_(in.opaque)
    , buffers_(buffers)
  {
    const auto tiles = static_cast<std::size_t>((view_.width + kTile - 1) / kTile);
    frontMax_.assign(tiles, -std::numeric_limits<double>::infinity());
    uncovered_.assign(tiles, 0);
    for (std::size_t t = 0; t < tiles; ++t)
    {
      const int columns = std::min(kTile, view_.width - static_cast<int>(t) * kTile);
      uncovered_[t] = columns * (y1 - y0 + 1);
    }
    backMin_.assign(tiles, std::numeric_limits<double>::infinity());
  }

  bool FrontCulled(const PixelRect& r, double nearestDepth) const
  {
    for (int t = r.x0 / kTile; t <= r.x1 / kTile; ++t)
    {
      if (uncovered_[static_cast<std::size_t>(t)] > 0 ||
          !(frontMax_[static_cast<std::size_t>(t)] < nearestDepth))
      {
        return false;
      }
    }
    return r.x0 <= r.x1;
  }

  bool BackCulled(const PixelRect& r, double farthestDepth) const
  {
    for (int t = r.x0 / kTile; t <= r.x1 / kTile; ++t)
    {
      if (!(farthestDepth <= backMin_[static_cast<std::size_t>(t)]))
      {
        return false;
      }
    }
    return true;
  }

  void Front(std::uint32_t s)
  {
    Visit(s,
          [&](std::size_t p, int x, const Sphere& sphere, double lo, double hi, double scale)
          {
            if (Precedes(lo,
                         sphere.object,
                         sphere.point,
                         buffers_.frontT[p],
                         buffers_.object[p],
                         buffers_.point[p]))
            {
              const auto t = static_cast<std::size_t>(x / kTile);
              if (buffers_.object[p] < 0)
              {
                --uncovered_[t];
                frontMax_[t] = std::max(frontMax_[t], lo / scale);
              }
              buffers_.frontT[p] = lo;
              buffers_.backT[p] = hi;
              buffers_.object[p] = static_cast<std::int32_t>(sphere.object);
              buffers_.point[p] = sphere.point;
              buffers_.radius[p] = static_cast<float>(sphere.radius);
            }
          });
  }

  void Back(std::uint32_t s)
  {
    Visit(s,
          [&](std::size_t p, int, const Sphere& sphere, double, double hi, double)
          {
            if (buffers_.object[p] == static_cast<std::int32_t>(sphere.object))
            {
              buffers_.backT[p] = std::max(buffers_.backT[p], hi);
            }
          });
  }

  void RefreshBackTiles()
  {
    std::fill(backMin_.begin(), backMin_.end(), std::numeric_limits<double>::infinity());
    for (int y = y0_; y <= y1_; ++y)
    {
      for (int x = 0; x < view_.width; ++x)
      {
        const std::size_t p = Pixel(x, y);
        if (buffers_.object[p] >= 0)
        {
          double& m = backMin_[static_cast<std::size_t>(x / kTile)];
          m = std::min(m, buffers_.backT[p] / Scale(x, y));
        }
      }
    }
  }

private:
  std::size_t Pixel(int x, int y) const
  {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(view_.width) +
           static_cast<std::size_t>(x);
  }

  // t per unit of view depth along pixel (x, y)'s ray.
  double Scale(int x, int y) const
  {
    if (view_.parallel)
    {
      return 1.0;
    }
    const double u = ax_[static_cast<std::size_t>(x)];
    const double v = by_[static_cast<std::size_t>(y)];
    return std::sqrt(1.0 + u * u + v * v);
  }

  template<typename OnHit>
  void Visit(std::uint32_t s, OnHit&& onHit)
  {
    const Sphere& sphere = spheres_[s];
    const PixelRect& rect = rects_[s];
    const bool tube = isTube_[sphere.object] != 0;
    const glm::dvec3 w = sphere.center - view_.position;
    const double wf = glm::dot(w, view_.forward);
    const double wr = glm::dot(w, view_.right);
    const double wu = glm::dot(w, view_.up);
    const double ww = glm::dot(w, w);
    const double radius = sphere.radius;
    const double r2 = radius * radius;
    // Locals, not members: the buffer writes in onHit could otherwise alias them (all double)
    // and force a reload on every pixel.
    const double* ax = ax_.data();
    const double* by = by_.data();
    const double clipNear = camera_.clipNear;
    const double clipFar = camera_.clipFar;
    const float* opaque = opaque_;
    const bool parallel = view_.parallel;
    const std::size_t width = static_cast<std::size_t>(view_.width);
    const int yEnd = std::min(y1_, rect.y1);
    for (int y = std::max(y0_, rect.y0); y <= yEnd; ++y)
    {
      const double v = by[y];
      const std::size_t row = static_cast<std::size_t>(y) * width;
      for (int x = rect.x0; x <= rect.x1; ++x)
      {
        const double u = ax[x];
        double tc = wf;
        double miss2 = 0.0;
        double scale = 1.0;
        if (parallel)
        {
          miss2 = (wr - u) * (wr - u) + (wu - v) * (wu - v);
          if (miss2 > r2)
          {
            continue;
          }
        }
        else
        {
          const double dd = 1.0 + u * u + v * v;
          const double wd = wf + u * wr + v * wu;
          // Most pixels of a footprint's rectangle that miss are told apart without a division:
          // miss2 > r^2 is (ww - r^2) dd > wd^2. The margin, far above the rounding of either
          // form, leaves every close call to the exact test below, so nothing changes.
          if ((ww - r2) * dd - wd * wd > 1e-12 * ww * dd)
          {
            continue;
          }
          miss2 = ww - wd * wd / dd;
          if (miss2 > r2)
          {
            continue;
          }
          scale = std::sqrt(dd);
          tc = wd / scale;
        }
        const double half = ChordHalfLength(miss2, radius, tube);
        const std::size_t pixel = row + static_cast<std::size_t>(x);
        const double farDepth =
          opaque ? std::min(clipFar, static_cast<double>(opaque[pixel])) : clipFar;
        const double lo = std::max(tc - half, clipNear * scale);
        const double hi = std::min(tc + half, farDepth * scale);
        if (lo > hi)
        {
          continue;
        }
        onHit(pixel, x, sphere, lo, hi, scale);
      }
    }
  }

  const ViewFrame& view_;
  const Camera& camera_;
  const std::vector<Sphere>& spheres_;
  const std::vector<PixelRect>& rects_;
  const std::vector<char>& isTube_;
  const std::vector<double>& ax_;
  const std::vector<double>& by_;
  int y0_;
  int y1_;
  const float* opaque_;
  DepthBuffers& buffers_;
  std::vector<double> frontMax_;
  std::vector<int> uncovered_;
  std::vector<double> backMin_;
};
} // namespace

namespace
{
// Phase 1: each object's kind, so the inner loop reads one byte per sphere.
void FindTubeObjects(const Scene& scene, RasterInputs& in)
{
  in.isTube.resize(scene.Objects().size());
  for (std::size_t o = 0; o < in.isTube.size(); ++o)
  {
    in.isTube[o] = scene.Objects()[o].kind == ObjectKind::Tube ? 1 : 0;
  }
}

// Phase 2: every sphere's pixel rectangle and centre depth.
void FindFootprints(RasterInputs& in)
{
  const std::vector<Sphere>& spheres = in.spheres;
  in.rects.resize(spheres.size());
  in.centreDepth.resize(spheres.size());
  ParallelFor((spheres.size() + 4095) / 4096,
              [&](std::size_t chunk)
              {
                const std::size_t end = std::min(spheres.size(), (chunk + 1) * 4096);
                for (std::size_t s = chunk * 4096; s < end; ++s)
                {
                  in.rects[s] = Footprint(in.view, in.camera, spheres[s]);
                  in.centreDepth[s] =
                    glm::dot(spheres[s].center - in.view.position, in.view.forward);
                }
              });
}

// Phase 3: the spheres of each band of rows (fixed bands: the split never depends on the thread
// count, and the per-pixel rule makes the result independent of order anyway). Also decides
// whether to sort and cull: that pays only when spheres are large on screen (a margin, a close
// view); small ones are cheaper to draw than to sort. The buffers are the same either way.
std::vector<std::vector<std::uint32_t>> ListBands(RasterInputs& in, int bandCount)
{
  const int height = in.view.height;
  auto bandOf = [&](int y) { return static_cast<int>(static_cast<long>(y) * bandCount / height); };
  std::vector<std::vector<std::uint32_t>> bands(static_cast<std::size_t>(bandCount));
  double footprintArea = 0.0;
  std::size_t footprints = 0;
  for (std::size_t s = 0; s < in.spheres.size(); ++s)
  {
    const PixelRect& r = in.rects[s];
    if (r.x1 < r.x0 || r.y1 < r.y0)
    {
      continue;
    }
    footprintArea += static_cast<double>(r.x1 - r.x0 + 1) * static_cast<double>(r.y1 - r.y0 + 1);
    ++footprints;
    for (int b = bandOf(r.y0); b <= bandOf(r.y1); ++b)
    {
      bands[static_cast<std::size_t>(b)].push_back(static_cast<std::uint32_t>(s));
    }
  }
  in.cull = footprints > 0 && footprintArea / static_cast<double>(footprints) > 64.0;
  if (in.cull)
  {
    in.nearest.resize(in.spheres.size());
    in.farthest.resize(in.spheres.size());
    for (std::size_t s = 0; s < in.spheres.size(); ++s)
    {
      in.nearest[s] = in.centreDepth[s] - in.spheres[s].radius;
      in.farthest[s] = in.centreDepth[s] + in.spheres[s].radius;
    }
  }
  return bands;
}

// Phase 4: screen offsets of each column and row.
void FindScreenOffsets(RasterInputs& in)
{
  const int width = in.view.width;
  const int height = in.view.height;
  in.ax.resize(static_cast<std::size_t>(width));
  in.by.resize(static_cast<std::size_t>(height));
  for (int x = 0; x < width; ++x)
  {
    in.ax[static_cast<std::size_t>(x)] = (2.0 * (x + 0.5) / width - 1.0) * in.view.halfWidth;
  }
  for (int y = 0; y < height; ++y)
  {
    in.by[static_cast<std::size_t>(y)] = (2.0 * (y + 0.5) / height - 1.0) * in.view.halfHeight;
  }
}

// Phase 5, per band: the fronts, then (deep) the owners' backs. With culling, fronts go front
// to back so the first spheres hide the rest, and backs back to front with the tiles' minima
// refreshed now and then.
void DrawBand(const RasterInputs& in,
              std::vector<std::uint32_t>& list,
              bool deep,
              int y0,
              int y1,
              DepthBuffers& buffers)
{
  BandRasterizer band(in, y0, y1, buffers);
  if (!in.cull)
  {
    for (const std::uint32_t s : list)
    {
      band.Front(s);
    }
    if (deep)
    {
      for (const std::uint32_t s : list)
      {
        band.Back(s);
      }
    }
    return;
  }
  const std::vector<double>& nearest = in.nearest;
  const std::vector<double>& farthest = in.farthest;
  std::sort(list.begin(),
            list.end(),
            [&](std::uint32_t i, std::uint32_t j)
            { return nearest[i] < nearest[j] || (nearest[i] == nearest[j] && i < j); });
  for (const std::uint32_t s : list)
  {
    if (!band.FrontCulled(in.rects[s], nearest[s]))
    {
      band.Front(s);
    }
  }
  if (!deep)
  {
    return;
  }
  std::sort(list.begin(),
            list.end(),
            [&](std::uint32_t i, std::uint32_t j)
            { return farthest[i] > farthest[j] || (farthest[i] == farthest[j] && i < j); });
  for (std::size_t k = 0; k < list.size(); ++k)
  {
    if (k % 1024 == 0)
    {
      band.RefreshBackTiles();
    }
    const std::uint32_t s = list[k];
    if (!band.BackCulled(in.rects[s], farthest[s]))
    {
      band.Back(s);
    }
  }
}
} // namespace

void RasterizeSpheres(const Camera& camera,
                      const Scene& scene,
                      const std::vector<Sphere>& spheres,
                      bool deep,
                      const float* opaqueDepth,
                      DepthBuffers& buffers)
{
  buffers.Reset(camera.width, camera.height);
  RasterInputs in(camera, spheres, opaqueDepth);
  FindTubeObjects(scene, in);
  FindFootprints(in);
  const int height = camera.height;
  const int bandCount = std::min(height, 64);
  std::vector<std::vector<std::uint32_t>> bands = ListBands(in, bandCount);
  FindScreenOffsets(in);
  ParallelFor(bands.size(),
              [&](std::size_t b)
              {
                // Rows of this band: all y with y * bandCount / height == b.
                const auto bi = static_cast<long>(b);
                const int y0 = static_cast<int>((bi * height + bandCount - 1) / bandCount);
                const int y1 =
                  static_cast<int>(((bi + 1) * height + bandCount - 1) / bandCount) - 1;
                DrawBand(in, bands[b], deep, y0, y1, buffers);
              });
}

} // namespace segrc
