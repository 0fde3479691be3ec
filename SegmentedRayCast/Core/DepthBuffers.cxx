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
  const double d2 = glm::dot(w, w) - tc * tc;
  const double r2 = sphere.radius * sphere.radius;
  if (d2 > r2)
  {
    return std::nullopt;
  }
  if (tube)
  {
    return Interval{ tc - sphere.radius, tc + sphere.radius };
  }
  const double h = std::sqrt(r2 - d2);
  return Interval{ tc - h, tc + h };
}

void DepthBuffers::Reset(int w, int h)
{
  width = w;
  height = h;
  const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  front.assign(n, std::numeric_limits<double>::infinity());
  back.assign(n, -std::numeric_limits<double>::infinity());
  object.assign(n, -1);
  point.assign(n, 0);
  radius.assign(n, 0.0f);
}

std::size_t DepthBuffers::MemoryBytes() const
{
  return front.capacity() * sizeof(double) + back.capacity() * sizeof(double) +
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
  // Pixel i's centre is at i + 0.5; one pixel of slack on each side covers rounding.
  PixelRect rect;
  rect.x0 = std::max(0, static_cast<int>(std::floor(p.x - rx - 0.5)) - 1);
  rect.x1 = std::min(view.width - 1, static_cast<int>(std::ceil(p.x + rx - 0.5)) + 1);
  rect.y0 = std::max(0, static_cast<int>(std::floor(p.y - ry - 0.5)) - 1);
  rect.y1 = std::min(view.height - 1, static_cast<int>(std::ceil(p.y + ry - 0.5)) + 1);
  if (!std::isfinite(p.x) || !std::isfinite(p.y))
  {
    return {};
  }
  return rect;
}

bool Precedes(double t, std::uint32_t object, std::uint32_t point, double bestT, std::int32_t bestObject,
  std::uint32_t bestPoint)
{
  if (t != bestT)
  {
    return t < bestT;
  }
  if (bestObject < 0 || object != static_cast<std::uint32_t>(bestObject))
  {
    return bestObject < 0 || object < static_cast<std::uint32_t>(bestObject);
  }
  return point < bestPoint;
}
} // namespace

void RasterizeSpheres(const Camera& camera, const Scene& scene, const std::vector<Sphere>& spheres, bool deep,
  DepthBuffers& buffers)
{
  const ViewFrame view(camera);
  const int width = camera.width;
  const int height = camera.height;
  buffers.Reset(width, height);

  std::vector<char> isTube(scene.Objects().size());
  for (std::size_t o = 0; o < isTube.size(); ++o)
  {
    isTube[o] = scene.Objects()[o].kind == ObjectKind::Tube ? 1 : 0;
  }

  // Footprints, then sphere lists per band of rows (fixed bands: the split never depends on
  // the thread count, and the per-pixel rule makes the result independent of order anyway).
  std::vector<PixelRect> rects(spheres.size());
  ParallelFor((spheres.size() + 4095) / 4096,
    [&](std::size_t chunk)
    {
      const std::size_t end = std::min(spheres.size(), (chunk + 1) * 4096);
      for (std::size_t s = chunk * 4096; s < end; ++s)
      {
        rects[s] = Footprint(view, camera, spheres[s]);
      }
    });
  const int bandCount = std::min(height, 64);
  auto bandOf = [&](int y) { return static_cast<int>(static_cast<long>(y) * bandCount / height); };
  std::vector<std::vector<std::uint32_t>> bands(static_cast<std::size_t>(bandCount));
  for (std::size_t s = 0; s < spheres.size(); ++s)
  {
    const PixelRect& r = rects[s];
    if (r.x1 < r.x0 || r.y1 < r.y0)
    {
      continue;
    }
    for (int b = bandOf(r.y0); b <= bandOf(r.y1); ++b)
    {
      bands[static_cast<std::size_t>(b)].push_back(static_cast<std::uint32_t>(s));
    }
  }

  // Pixel (x, y)'s ray, without building it: perspective rays leave the eye along
  // D = forward + ax[x] right + by[y] up (|D|^2 = 1 + ax^2 + by^2, as the axes are orthonormal);
  // parallel rays leave the point ax[x] right + by[y] up of the camera plane along forward.
  // Per sphere, its offsets along the three axes are computed once; per pixel the test is a few
  // multiply-adds, and square roots are taken only on a hit.
  std::vector<double> ax(static_cast<std::size_t>(width));
  std::vector<double> by(static_cast<std::size_t>(height));
  for (int x = 0; x < width; ++x)
  {
    ax[static_cast<std::size_t>(x)] = (2.0 * (x + 0.5) / width - 1.0) * view.halfWidth;
  }
  for (int y = 0; y < height; ++y)
  {
    by[static_cast<std::size_t>(y)] = (2.0 * (y + 0.5) / height - 1.0) * view.halfHeight;
  }

  ParallelFor(bands.size(),
    [&](std::size_t b)
    {
      // Rows of this band: all y with bandOf(y) == b.
      const auto bi = static_cast<long>(b);
      const int y0 = static_cast<int>((bi * height + bandCount - 1) / bandCount);
      const int y1 = static_cast<int>(((bi + 1) * height + bandCount - 1) / bandCount) - 1;
      auto visit = [&](auto&& onHit)
      {
        for (const std::uint32_t s : bands[b])
        {
          const Sphere& sphere = spheres[s];
          const PixelRect& rect = rects[s];
          const bool tube = isTube[sphere.object] != 0;
          const glm::dvec3 w = sphere.center - view.position;
          const double wf = glm::dot(w, view.forward);
          const double wr = glm::dot(w, view.right);
          const double wu = glm::dot(w, view.up);
          const double ww = glm::dot(w, w);
          const double r2 = sphere.radius * sphere.radius;
          for (int y = std::max(y0, rect.y0); y <= std::min(y1, rect.y1); ++y)
          {
            const double v = by[static_cast<std::size_t>(y)];
            for (int x = rect.x0; x <= rect.x1; ++x)
            {
              const double u = ax[static_cast<std::size_t>(x)];
              double tc = 0.0;
              double miss2 = 0.0;
              double scale = 1.0; // t per unit of view depth: 1 / dot(direction, forward)
              if (view.parallel)
              {
                tc = wf;
                miss2 = (wr - u) * (wr - u) + (wu - v) * (wu - v);
              }
              else
              {
                const double dd = 1.0 + u * u + v * v;
                const double wd = wf + u * wr + v * wu;
                miss2 = ww - wd * wd / dd;
                if (miss2 > r2)
                {
                  continue;
                }
                scale = std::sqrt(dd);
                tc = wd / scale;
              }
              if (miss2 > r2)
              {
                continue;
              }
              const double half = tube ? sphere.radius : std::sqrt(r2 - miss2);
              const double lo = std::max(tc - half, camera.clipNear * scale);
              const double hi = std::min(tc + half, camera.clipFar * scale);
              if (lo > hi)
              {
                continue;
              }
              onHit(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x), sphere, lo, hi);
            }
          }
        }
      };
      visit(
        [&](std::size_t p, const Sphere& sphere, double lo, double hi)
        {
          if (Precedes(lo, sphere.object, sphere.point, buffers.front[p], buffers.object[p], buffers.point[p]))
          {
            buffers.front[p] = lo;
            buffers.back[p] = hi;
            buffers.object[p] = static_cast<std::int32_t>(sphere.object);
            buffers.point[p] = sphere.point;
            buffers.radius[p] = static_cast<float>(sphere.radius);
          }
        });
      if (deep)
      {
        visit(
          [&](std::size_t p, const Sphere& sphere, double, double hi)
          {
            if (buffers.object[p] == static_cast<std::int32_t>(sphere.object))
            {
              buffers.back[p] = std::max(buffers.back[p], hi);
            }
          });
      }
    });
}

} // namespace segrc
