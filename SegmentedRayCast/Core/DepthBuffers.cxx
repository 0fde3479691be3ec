#include "DepthBuffers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "Error.h"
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

// The pixels whose centres may lie in [left, right] x [bottom, top] (pixel i's centre at
// i + 0.5, so each bound is given less 0.5), within `within`. A slack of 1e-6 pixel (plus a
// relative 1e-12 for large coordinates) covers the rounding of the projection, far below a
// pixel. The bounds are clamped to the viewport while still doubles: a far-off or tiny-angle
// projection would overflow an int.
inline PixelRect PixelsBetween(double left,
                               double right,
                               double bottom,
                               double top,
                               const PixelRect& within,
                               int width,
                               int height)
{
  auto slack = [](double v) { return 1e-6 + 1e-12 * std::abs(v); };
  auto clamp = [](double v, int hi)
  { return static_cast<int>(std::min(std::max(v, -1.0), hi + 1.0)); };
  PixelRect rect;
  rect.x0 = std::max(within.x0, clamp(std::ceil(left - slack(left)), width));
  rect.x1 = std::min(within.x1, clamp(std::floor(right + slack(right)), width));
  rect.y0 = std::max(within.y0, clamp(std::ceil(bottom - slack(bottom)), height));
  rect.y1 = std::min(within.y1, clamp(std::floor(top + slack(top)), height));
  return rect;
}

PixelRect Footprint(const ViewFrame& view, const Camera& camera, const Sphere& s)
{
  // The projection written out (ViewFrame::Project's) so that its terms serve the bounds too,
  // with two divisions where there were eight: a tube tree's many small spheres spend much of
  // their cost here. The rectangle only bounds the pixels tested, with a slack far above the
  // rounding either way, so the buffers do not depend on how it is computed.
  const glm::dvec3 e = s.center - view.position;
  const double ex = glm::dot(e, view.right);
  const double ey = glm::dot(e, view.up);
  const double z = glm::dot(e, view.forward);
  const double r = s.radius;
  if (z + r < camera.clipNear || z - r > camera.clipFar)
  {
    return {};
  }
  const double pixelsX = 0.5 * view.width / view.halfWidth; // per unit of x (or x/z)
  const double pixelsY = 0.5 * view.height / view.halfHeight;
  glm::dvec2 p;
  double rx = 0.0;
  double ry = 0.0;
  if (view.parallel)
  {
    p = { 0.5 * view.width + ex * pixelsX, 0.5 * view.height + ey * pixelsY };
    rx = r * pixelsX;
    ry = r * pixelsY;
  }
  else if (z - r > 1e-9 * std::max(1.0, z))
  {
    // Bound on how far a sphere point's projection strays from the centre's: with q on the
    // sphere, |q.x/q.z - c.x/c.z| <= r * |(c.x, c.z)| / ((c.z - r) c.z), and likewise in y.
    const double inverseZ = 1.0 / z;
    const double reach = r * inverseZ / (z - r);
    p = { 0.5 * view.width + ex * inverseZ * pixelsX, 0.5 * view.height + ey * inverseZ * pixelsY };
    rx = reach * std::sqrt(z * z + ex * ex) * pixelsX;
    ry = reach * std::sqrt(z * z + ey * ey) * pixelsY;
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
  // column is ceil(p.x - rx - 0.5) and the last floor(p.x + rx - 0.5); rx and ry are already
  // upper bounds. A tight rectangle matters: a sphere of a few pixels tested over one more pixel
  // on each side costs three times the tests.
  return PixelsBetween(p.x - rx - 0.5,
                       p.x + rx - 0.5,
                       p.y - ry - 0.5,
                       p.y + ry - 0.5,
                       { 0, view.width - 1, 0, view.height - 1 },
                       view.width,
                       view.height);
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

// Where a dilated label sphere can be the nearest. Its entry point q = c + R u (u the unit normal
// there) wins a pixel only if q lies in no other sphere: were q strictly inside sphere c', the ray
// would have entered c' first. For a neighbour c' = c + d of the same object (the same radius R)
// that is |R u - d| >= R, i.e. u . d/|d| <= |d| / (2R). So the sphere wins only on its "cap",
// the normals that satisfy every such constraint: near the surface's own normal, a patch whose
// size is about a voxel whatever the margin. The same holds for the exit point that sets a deep
// back (a point strictly inside a sphere of the owner is left later through that sphere), so
// both passes may skip the rest of the footprint.
//
// The cap is bounded in the camera's right and up directions, each by the largest w . u over the
// unit ball and two of the constraints (a relaxation of the cap: the bound is never too small),
// found in closed form; the cap lies in the box c + R [lo_r, hi_r] right + R [lo_u, hi_u] up +
// R [-1, 1] forward, whose projection bounds the pixels to visit.
struct Neighbourhood
{
  glm::dvec3 unit[26];    // world direction of each neighbour
  double length[26] = {}; // its distance (mm)
};

// The planes of the caps at one radius R: plane k is u . d_k/|d_k| <= g[k] = |d_k| / (2R), and
// every pair's two-plane candidate (below), which does not depend on the direction bounded:
// found once a frame for each label radius instead of for every sphere and direction.
struct CapPlanes
{
  struct Pair
  {
    glm::dvec3 base{ 0.0 }; // the point of both planes nearest the origin
    glm::dvec3 m{ 0.0 };    // the unit direction along both planes
    double root = 0.0;      // how far along m the sphere lies from base
    bool valid = false;     // the planes are not parallel and meet inside the ball
  };
  double radius = 0.0;
  double g[26] = {};
  Pair pair[26][26];
  // About how much of a footprint its caps keep, at most: a cap lies within g[k] of its
  // neighbours' planes, so a sphere much larger than the distances to its neighbours (a
  // dilated one) keeps a thin rim. On the phantom's organ at +6 mm the caps held 5-7% of the
  // footprints; here the largest g, 0.06.
  double keeps = 1.0;
};

CapPlanes MakeCapPlanes(const Neighbourhood& n, double radius)
{
  CapPlanes planes;
  planes.radius = radius;
  planes.keeps = 0.0;
  for (int k = 0; k < 26; ++k)
  {
    planes.g[k] = n.length[k] / (2.0 * radius);
    planes.keeps = std::max(planes.keeps, std::min(1.0, planes.g[k]));
  }
  for (int i = 0; i < 26; ++i)
  {
    for (int j = 0; j < 26; ++j)
    {
      const glm::dvec3& a = n.unit[i];
      const glm::dvec3& b = n.unit[j];
      const double ga = planes.g[i];
      const double gb = planes.g[j];
      // Both planes active: u = alpha a + beta b + gamma m on the sphere.
      const double ab = glm::dot(a, b);
      const double det = 1.0 - ab * ab;
      CapPlanes::Pair& p = planes.pair[i][j];
      if (i == j || !(det > 1e-12))
      {
        continue;
      }
      const double alpha = (ga - ab * gb) / det;
      const double beta = (gb - ab * ga) / det;
      p.base = alpha * a + beta * b;
      const double rest = 1.0 - glm::dot(p.base, p.base);
      if (rest >= 0.0)
      {
        p.m = glm::normalize(glm::cross(a, b));
        p.root = std::sqrt(rest);
        p.valid = true;
      }
    }
  }
  return planes;
}

// The largest w . u over |u| <= 1 with u . a <= ga and u . b <= gb, a, b unit, ga, gb >= 0
// (u = 0 is feasible), and the same with one constraint. The maximum lies where some
// constraints are active: at w itself, on the circle where one plane meets the sphere, or where
// both planes and the sphere meet; it is the largest of these candidates that satisfies every
// constraint. Feasibility is checked with a slack, and a slack is added, which can only enlarge
// the bound. CapBound bounds by many pairs of a few planes, so each plane's circle candidate is
// found once (Circle) and each pair only adds its own two-plane candidate.
constexpr double kCapSlack = 1e-9;

// The circle candidate of plane (a, g): u = g a + sqrt(1 - g^2) t, t the unit part of w across a.
struct CircleCandidate
{
  glm::dvec3 u{ 0.0 };
  double value = 0.0;   // w . u
  bool wInside = false; // w itself satisfies u . a <= g
};

CircleCandidate Circle(const glm::dvec3& w, const glm::dvec3& a, double g)
{
  CircleCandidate c;
  c.wInside = glm::dot(w, a) <= g + kCapSlack;
  const glm::dvec3 across = w - glm::dot(w, a) * a;
  const double len = glm::length(across);
  const glm::dvec3 t = len > 1e-12 ? across / len : glm::dvec3(0.0);
  c.u = g * a + std::sqrt(std::max(0.0, 1.0 - g * g)) * t;
  c.value = glm::dot(w, c.u);
  return c;
}

// The set holds u = 0, so its maximum is at least 0: a smaller value can only come from
// rounding, and nothing feasible found at all means no bound.
double FinishCapBound(double best)
{
  return best < -0.5 ? 1.0 : std::min(1.0, std::max(best, 0.0) + kCapSlack);
}

// The bound with the one plane (a, ga) of candidate ca.
double MaxOverCap(const CircleCandidate& ca, const glm::dvec3& a, double ga)
{
  if (ca.wInside)
  {
    return 1.0;
  }
  return FinishCapBound(glm::dot(ca.u, a) <= ga + kCapSlack ? ca.value : -1.0);
}

// The bound with both planes (a, ga) and (b, gb), of candidates ca and cb and their pair.
double MaxOverCap(const glm::dvec3& w,
                  const CircleCandidate& ca,
                  const glm::dvec3& a,
                  double ga,
                  const CircleCandidate& cb,
                  const glm::dvec3& b,
                  double gb,
                  const CapPlanes::Pair& both)
{
  if (ca.wInside && cb.wInside)
  {
    return 1.0;
  }
  auto feasible = [&](const glm::dvec3& u)
  { return glm::dot(u, a) <= ga + kCapSlack && glm::dot(u, b) <= gb + kCapSlack; };
  double best = -1.0;
  if (feasible(ca.u))
  {
    best = std::max(best, ca.value);
  }
  if (feasible(cb.u))
  {
    best = std::max(best, cb.value);
  }
  if (both.valid)
  {
    best = std::max(best, glm::dot(w, both.base) + std::abs(glm::dot(w, both.m)) * both.root);
  }
  return FinishCapBound(best);
}

// The bound on w . u over the cap: the tightest of a single constraint and every pair among the
// few neighbours that point most along w (any pair gives a bound; these give the tight ones).
// `dots` holds w . d for each neighbour direction d (the caller finds them once per axis, for
// both signs of it and every mask).
double CapBound(const glm::dvec3& w,
                const double (&dots)[26],
                std::uint32_t mask,
                const CapPlanes& planes,
                const Neighbourhood& n)
{
  // The neighbours that point most along w (at most kTop of them, by w . d, largest first).
  constexpr int kTop = 4;
  int top[kTop];
  double along[kTop];
  int count = 0;
  for (std::uint32_t rest = mask & ((1u << 26) - 1); rest != 0; rest &= rest - 1)
  {
    const int k = __builtin_ctz(rest);
    const double s = dots[k];
    if (!(s > 0.0))
    {
      continue; // a neighbour behind w never limits the cap along w
    }
    int slot = std::min(count, kTop - 1);
    if (count == kTop && s <= along[slot])
    {
      continue;
    }
    while (slot > 0 && along[slot - 1] < s)
    {
      top[slot] = top[slot - 1];
      along[slot] = along[slot - 1];
      --slot;
    }
    top[slot] = k;
    along[slot] = s;
    count = std::min(count + 1, kTop);
  }
  if (count == 0)
  {
    return 1.0; // nothing limits the cap along w
  }
  CircleCandidate circle[kTop];
  for (int i = 0; i < count; ++i)
  {
    circle[i] = Circle(w, n.unit[top[i]], planes.g[top[i]]);
  }
  double bound = MaxOverCap(circle[0], n.unit[top[0]], planes.g[top[0]]);
  for (int i = 0; i < count; ++i)
  {
    for (int j = i + 1; j < count; ++j)
    {
      bound = std::min(bound,
                       MaxOverCap(w,
                                  circle[i],
                                  n.unit[top[i]],
                                  planes.g[top[i]],
                                  circle[j],
                                  n.unit[top[j]],
                                  planes.g[top[j]],
                                  planes.pair[top[i]][top[j]]));
    }
  }
  return bound;
}

// A sphere's pixels to visit in one pass: up to two rectangles (the second often empty).
struct SphereRects
{
  PixelRect part[2];
  // The rectangle that holds both.
  PixelRect Bounding() const
  {
    const PixelRect& a = part[0];
    const PixelRect& b = part[1];
    if (b.x1 < b.x0 || b.y1 < b.y0)
    {
      return a;
    }
    if (a.x1 < a.x0 || a.y1 < a.y0)
    {
      return b;
    }
    return {
      std::min(a.x0, b.x0), std::max(a.x1, b.x1), std::min(a.y0, b.y0), std::max(a.y1, b.y1)
    };
  }
  double Area() const
  {
    double area = 0.0;
    for (const PixelRect& r : part)
    {
      if (r.x0 <= r.x1 && r.y0 <= r.y1)
      {
        area += static_cast<double>(r.x1 - r.x0 + 1) * static_cast<double>(r.y1 - r.y0 + 1);
      }
    }
    return area;
  }
};

// The frame a sphere's caps are bounded in (CapRects): two unit directions across e and e
// itself, e the direction from the eye to the centre (the view direction in parallel
// projection), with the sphere and its footprint. Per axis, its dot products with the
// neighbour directions, and the opposite axis's (negated, as exact as computing them anew).
struct CapFrame
{
  glm::dvec3 centre{ 0.0 };
  double radius = 0.0;
  double centreDepth = 0.0;
  PixelRect full; // the sphere's footprint
  glm::dvec3 axis[3];
  double dots[3][26];
  double opposite[3][26];
};

inline CapFrame MakeCapFrame(const ViewFrame& view,
                             const Sphere& s,
                             double centreDepth,
                             const PixelRect& full,
                             const glm::dvec3& e,
                             const Neighbourhood& n)
{
  CapFrame f;
  f.centre = s.center;
  f.radius = s.radius;
  f.centreDepth = centreDepth;
  f.full = full;
  f.axis[0] = glm::normalize(view.right - glm::dot(view.right, e) * e);
  f.axis[1] = glm::cross(e, f.axis[0]);
  f.axis[2] = e;
  for (int a = 0; a < 3; ++a)
  {
    for (int k = 0; k < 26; ++k)
    {
      f.dots[a][k] = glm::dot(f.axis[a], n.unit[k]);
      f.opposite[a][k] = -f.dots[a][k];
    }
  }
  return f;
}

// A box of unit normals u in the cap's frame: lo[a] <= u . axis[a] <= hi[a].
struct CapBox
{
  double lo[3];
  double hi[3];
};

// The box that holds the cap given the neighbours in `mask`. False when it bounds nothing
// across e (each of the two axes across it spans [-1, 1]), so the footprint stays whole.
inline bool BoundCap(const CapFrame& f,
                     std::uint32_t mask,
                     const CapPlanes& planes,
                     const Neighbourhood& n,
                     CapBox& box)
{
  for (int a = 0; a < 3; ++a)
  {
    box.hi[a] = CapBound(f.axis[a], f.dots[a], mask, planes, n);
    box.lo[a] = -CapBound(-f.axis[a], f.opposite[a], mask, planes, n);
  }
  return !(box.hi[0] >= 1.0 && box.lo[0] <= -1.0 && box.hi[1] >= 1.0 && box.lo[1] <= -1.0);
}

// The pixels, within the footprint, of one box c + R [bl0, bh0] axis0 + R [bl1, bh1] axis1 +
// R [bl2, bh2] e: the footprint itself when the box's projected corners do not bound it.
inline PixelRect BoxPixels(const ViewFrame& view,
                           const CapFrame& f,
                           const double (&bl)[3],
                           const double (&bh)[3])
{
  double plo[2] = { 1e300, 1e300 };
  double phi[2] = { -1e300, -1e300 };
  for (int c = 0; c < 8; ++c)
  {
    const glm::dvec3 corner = f.centre + f.radius * ((c & 1 ? bh[0] : bl[0]) * f.axis[0] +
                                                     (c & 2 ? bh[1] : bl[1]) * f.axis[1] +
                                                     (c & 4 ? bh[2] : bl[2]) * f.axis[2]);
    const glm::dvec3 p = view.Project(corner);
    // A box reaches R sqrt(3) from the centre: in perspective it may cross the eye's plane,
    // where projected corners no longer bound it.
    if (!view.parallel && !(p.z > 1e-9 * std::max(1.0, f.centreDepth)))
    {
      return f.full;
    }
    plo[0] = std::min(plo[0], p.x);
    plo[1] = std::min(plo[1], p.y);
    phi[0] = std::max(phi[0], p.x);
    phi[1] = std::max(phi[1], p.y);
  }
  if (!std::isfinite(plo[0] + plo[1] + phi[0] + phi[1]))
  {
    return f.full;
  }
  // A pixel's centre is the projection of its entry (exit) point, so pixel i is in range when
  // lo <= i + 0.5 <= hi.
  const PixelRect r = PixelsBetween(
    plo[0] - 0.5, phi[0] - 0.5, plo[1] - 0.5, phi[1] - 0.5, f.full, view.width, view.height);
  return r.x0 > r.x1 || r.y0 > r.y1 ? PixelRect{} : r;
}

// The normals of a box on the unit sphere, per axis: one interval, or the two ends of it beyond
// +-t, where the other two axes' bounds M_b and M_c force |u_a| >= t = sqrt(1 - M_b^2 - M_c^2).
struct BoxPieces
{
  double from[3][2];
  double to[3][2];
  int count[3];
};

// False when the bounds leave no point of the sphere.
inline bool SplitOnSphere(const double (&l)[3], const double (&h)[3], BoxPieces& p)
{
  double m[3];
  for (int a = 0; a < 3; ++a)
  {
    m[a] = std::max(std::abs(l[a]), std::abs(h[a]));
  }
  for (int a = 0; a < 3; ++a)
  {
    const double mb = m[(a + 1) % 3];
    const double mc = m[(a + 2) % 3];
    const double t = std::sqrt(std::max(0.0, 1.0 - mb * mb - mc * mc)) - 1e-9;
    p.count[a] = 0;
    if (t > 0.0)
    {
      for (const auto& [f, g] :
           { std::pair{ l[a], std::min(h[a], -t) }, std::pair{ std::max(l[a], t), h[a] } })
      {
        if (f <= g)
        {
          p.from[a][p.count[a]] = f;
          p.to[a][p.count[a]] = g;
          ++p.count[a];
        }
      }
    }
    else
    {
      p.from[a][0] = l[a];
      p.to[a][0] = h[a];
      p.count[a] = 1;
    }
    if (p.count[a] == 0)
    {
      return false;
    }
  }
  return true;
}

// One pass's pixels (front: u . e <= sigma; back: u . e >= -sigma, given as [eLo, eHi]) for the
// cap's box: at most two rectangles.
inline SphereRects PassRects(const ViewFrame& view,
                             const CapFrame& f,
                             const CapBox& box,
                             double eLo,
                             double eHi)
{
  const double l[3] = { box.lo[0], box.lo[1], std::max(box.lo[2], eLo) };
  const double h[3] = { box.hi[0], box.hi[1], std::min(box.hi[2], eHi) };
  SphereRects result;
  BoxPieces pieces;
  if (l[2] > h[2] || !SplitOnSphere(l, h, pieces))
  {
    return result; // no normal of the cap faces this way, or none is on the sphere
  }
  int count = 0;
  for (int i = 0; i < pieces.count[0]; ++i)
    for (int j = 0; j < pieces.count[1]; ++j)
      for (int k = 0; k < pieces.count[2]; ++k)
      {
        const double bl[3] = { pieces.from[0][i], pieces.from[1][j], pieces.from[2][k] };
        const double bh[3] = { pieces.to[0][i], pieces.to[1][j], pieces.to[2][k] };
        const PixelRect r = BoxPixels(view, f, bl, bh);
        if (count < 2)
        {
          result.part[count++] = r;
        }
        else
        {
          // More than two boxes: the second rectangle grows to hold the rest.
          result.part[1] = SphereRects{ { result.part[1], r } }.Bounding();
        }
      }
  return result;
}

// The pixels of `full` (the sphere's footprint) where the sphere can own a pixel's front, and
// where it can set a pixel's deep back; each `full` when the cap cannot be bounded (a sphere that
// reaches the near plane, where entries are clipped and tie, or one nothing constrains).
//
// The bounds are taken in a frame of two directions across e and e itself, e the direction from
// the eye to the centre: a point c + t e projects onto c's own pixel, so the cap's extent along e
// costs few pixels. A ray that meets the sphere leaves the eye within asin(R / |c - eye|) of e, so
// an entry point's normal has u . e <= sigma = R / |c - eye| and an exit point's u . e >= -sigma
// (0 in parallel projection): the front cap and the back cap are told apart. On the unit sphere,
// once two components are bounded by M_b and M_c, the third has |u_a| >= sqrt(1 - M_b^2 - M_c^2):
// a cap seen edge-on (two small patches at opposite ends of the footprint) becomes two boxes, not
// one that spans the footprint between them.
void CapRects(const ViewFrame& view,
              const Camera& camera,
              const Sphere& s,
              double centreDepth,
              const Neighbourhood& n,
              const CapPlanes& planes,
              const PixelRect& full,
              SphereRects& front,
              SphereRects& back)
{
  front = { { full, PixelRect{} } };
  back = front;
  if ((s.frontNeighbours | s.neighbours) == 0 || !(centreDepth - s.radius > camera.clipNear) ||
      !(centreDepth - s.radius > 1e-9 * std::max(1.0, centreDepth)))
  {
    return;
  }
  const glm::dvec3 toCentre = s.center - view.position;
  const double distance = glm::length(toCentre);
  const glm::dvec3 e = view.parallel ? view.forward : toCentre / distance;
  const double sigma = view.parallel ? 1e-9 : s.radius / distance + 1e-9;
  const CapFrame frame = MakeCapFrame(view, s, centreDepth, full, e, n);
  // Fronts are bounded by the neighbours of any drawn object of the same radius, backs only by
  // the owner's own (another object's sphere does not carry the owner's back farther).
  // (The front's neighbours hold the back's, so a sphere with no front bound has no back bound.)
  const std::uint32_t frontMask = s.frontNeighbours | s.neighbours;
  CapBox box;
  const bool frontBounded = BoundCap(frame, frontMask, planes, n, box);
  if (frontBounded)
  {
    front = PassRects(view, frame, box, -1.0, sigma);
  }
  if (s.neighbours != 0 &&
      (s.neighbours == frontMask ? frontBounded : BoundCap(frame, s.neighbours, planes, n, box)))
  {
    back = PassRects(view, frame, box, -sigma, 1.0);
  }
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
  std::vector<SphereRects> fronts; // where a sphere may own a front
  std::vector<SphereRects> backs;  // where it may set a deep back (deep mode only)
  bool deep = false;
  std::vector<double> centreDepth;
  std::vector<char> isTube;
  bool capCulling = false;
  Neighbourhood neighbourhood;
  std::vector<CapPlanes> capPlanes; // one per label radius of the frame
  std::vector<int> planesOf;        // per object: its capPlanes entry (-1: none)
  std::vector<double> ax;
  std::vector<double> by;
  std::vector<int> offAxis; // per tile of columns: its column with the largest |ax|
  bool cull = false;
  double footprintArea = 0.0;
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
    , fronts_(in.fronts)
    , backs_(in.deep ? in.backs : in.fronts)
    , isTube_(in.isTube)
    , ax_(in.ax)
    , by_(in.by)
    , offAxis_(in.offAxis)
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
    owners_.assign(tiles, 0);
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

  bool BackCulled(const PixelRect& r,
                  std::uint32_t object,
                  std::optional<double> farthestDepth) const
  {
    for (int t = r.x0 / kTile; t <= r.x1 / kTile; ++t)
    {
      if (!TileHidesBack(t, object, farthestDepth))
      {
        return false;
      }
    }
    return true;
  }

  // Whether any pixel of tile t may be owned by the object (its bit among the tile's owners,
  // objects taken modulo 64: a shared bit only costs a visit).
  bool TileMayOwn(int t, std::uint32_t object) const
  {
    return (owners_[static_cast<std::size_t>(t)] >> (object & 63u)) & 1u;
  }

  // Each tile's owners, once the fronts are done: a sphere's back changes only the pixels its
  // object owns, so in deep mode it skips the tiles where its object owns none (an object
  // behind others, a tube crossing another).
  void FindTileOwners()
  {
    std::fill(owners_.begin(), owners_.end(), 0);
    for (int y = y0_; y <= y1_; ++y)
    {
      for (int x = 0; x < view_.width; ++x)
      {
        const std::int32_t o = buffers_.object[Pixel(x, y)];
        if (o >= 0)
        {
          owners_[static_cast<std::size_t>(x / kTile)] |= std::uint64_t{ 1 }
                                                          << (static_cast<std::uint32_t>(o) & 63u);
        }
      }
    }
  }

  // A tile whose pixels all have a front nearer than the sphere's nearest depth: the sphere
  // can own none of them. frontMax_ only overstates a tile's farthest front (a front replaced
  // by a nearer one leaves it as it was), so the test never drops a pixel the sphere would win.
  bool TileHidesFront(int t, double nearestDepth) const
  {
    const auto i = static_cast<std::size_t>(t);
    return uncovered_[i] == 0 && frontMax_[i] < nearestDepth;
  }

  // A tile where the object owns no pixel, or (given) where every owned pixel's back lies at or
  // beyond the sphere's farthest depth (backMin_ is refreshed now and then, and backs only grow,
  // so it only understates them).
  bool TileHidesBack(int t, std::uint32_t object, std::optional<double> farthestDepth) const
  {
    return !TileMayOwn(t, object) ||
           (farthestDepth && *farthestDepth <= backMin_[static_cast<std::size_t>(t)]);
  }

  // With culling, a large sphere's rectangles are visited only over the tiles it is not hidden
  // in (neighbouring ones as one stretch): a dilated surface's spheres mostly lie behind the
  // fronts their neighbours drew, tile by tile, though rarely over the whole rectangle.
  template<typename Hidden, typename Draw>
  void VisitUnhiddenTiles(const SphereRects& rects, bool cull, Hidden&& hidden, Draw&& draw) const
  {
    for (const PixelRect& rect : rects.part)
    {
      if (rect.x1 < rect.x0 || rect.y1 < rect.y0)
      {
        continue; // the second rectangle is most often empty: its sphere's set-up is not repeated
      }
      if (cull)
      {
        VisitUnhiddenTiles(rect, hidden, draw);
      }
      else
      {
        draw(rect);
      }
    }
  }

  template<typename Hidden, typename Draw>
  void VisitUnhiddenTiles(const PixelRect& rect, Hidden&& hidden, Draw&& draw) const
  {
    if (rect.x1 - rect.x0 < kTile)
    {
      draw(rect);
      return;
    }
    PixelRect run = rect;
    run.x1 = rect.x0 - 1; // empty
    for (int t = rect.x0 / kTile; t <= rect.x1 / kTile; ++t)
    {
      const int a = std::max(rect.x0, t * kTile);
      const int b = std::min(rect.x1, t * kTile + kTile - 1);
      if (hidden(t))
      {
        if (run.x0 <= run.x1)
        {
          draw(run);
        }
        run.x0 = b + 1;
        run.x1 = b;
        continue;
      }
      if (run.x1 < run.x0)
      {
        run.x0 = a;
      }
      run.x1 = b;
    }
    if (run.x0 <= run.x1)
    {
      draw(run);
    }
  }

  // The sphere's fronts over its rectangles; with culling (its nearest view depth given), only
  // over the tiles that nearer fronts do not already hide.
  void Front(std::uint32_t s, std::optional<double> nearestDepth = std::nullopt)
  {
    auto draw = [&](const PixelRect& rect)
    {
      Visit(s,
            rect,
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
    };
    VisitUnhiddenTiles(
      fronts_[s],
      nearestDepth.has_value(),
      [&](int t) { return TileHidesFront(t, *nearestDepth); },
      draw);
  }

  // The owner's backs over the sphere's rectangles; with culling (its farthest view depth given,
  // and the tiles' minima refreshed), only over the tiles whose backs do not already reach it.
  void Back(std::uint32_t s, std::optional<double> farthestDepth = std::nullopt)
  {
    auto draw = [&](const PixelRect& rect)
    {
      backWork_ +=
        static_cast<std::size_t>(std::max(0, std::min(y1_, rect.y1) - std::max(y0_, rect.y0) + 1)) *
        static_cast<std::size_t>(std::max(0, rect.x1 - rect.x0 + 1));
      Visit(s,
            rect,
            [&](std::size_t p, int, const Sphere& sphere, double, double hi, double)
            {
              if (buffers_.object[p] == static_cast<std::int32_t>(sphere.object))
              {
                buffers_.backT[p] = std::max(buffers_.backT[p], hi);
              }
            });
    };
    const std::uint32_t object = spheres_[s].object;
    const SphereRects& rects = backs_[s];
    if (BackCulled(rects.Bounding(), object, farthestDepth))
    {
      return;
    }
    VisitUnhiddenTiles(
      rects, true, [&](int t) { return TileHidesBack(t, object, farthestDepth); }, draw);
  }

  // Whether the backs drawn since the last refresh of the tiles' minima have visited as many
  // pixels as a refresh reads (the band's): refreshing then at most doubles the work, and keeps
  // the minima close enough to cull by when the backs are large.
  bool BackTilesStale() const
  {
    return backWork_ >=
           static_cast<std::size_t>(view_.width) * static_cast<std::size_t>(y1_ - y0_ + 1);
  }

  // In perspective, the Scale of the band's pixels in columns x0..x1 (those its spheres' rectangles
  // reach), once: each pixel a sphere hits reads it, where each hit took the same square root
  // itself, so every depth is as it was.
  void FindScales(int x0, int x1)
  {
    if (view_.parallel || x1 < x0)
    {
      return;
    }
    scalesX0_ = x0;
    scalesWidth_ = static_cast<std::size_t>(x1 - x0 + 1);
    scales_.resize(static_cast<std::size_t>(y1_ - y0_ + 1) * scalesWidth_);
    for (int y = y0_; y <= y1_; ++y)
    {
      double* row = scales_.data() + static_cast<std::size_t>(y - y0_) * scalesWidth_;
      for (int x = x0; x <= x1; ++x)
      {
        row[x - x0] = Scale(x, y);
      }
    }
  }

  // Each tile's least back view depth: per row of it, the least owned back t over the row's
  // largest t per unit of depth (at its column farthest off the axis). Rounding is monotonic,
  // so that never exceeds any pixel's own back depth, and it takes one square root and one
  // division per row of a tile instead of one per pixel.
  void RefreshBackTiles()
  {
    backWork_ = 0;
    std::fill(backMin_.begin(), backMin_.end(), std::numeric_limits<double>::infinity());
    for (int y = y0_; y <= y1_; ++y)
    {
      for (int x0 = 0; x0 < view_.width; x0 += kTile)
      {
        const int x1 = std::min(view_.width, x0 + kTile);
        double leastT = std::numeric_limits<double>::infinity();
        for (int x = x0; x < x1; ++x)
        {
          const std::size_t p = Pixel(x, y);
          if (buffers_.object[p] >= 0)
          {
            leastT = std::min(leastT, buffers_.backT[p]);
          }
        }
        if (leastT < std::numeric_limits<double>::infinity())
        {
          const auto t = static_cast<std::size_t>(x0 / kTile);
          backMin_[t] = std::min(backMin_[t], leastT / Scale(offAxis_[t], y));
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

  // t per unit of view depth along pixel (x, y)'s ray, |D| = sqrt(1 + ax^2 + by^2).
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

  // A sphere as its pixels' rays are tested against it: its centre's offset w from the eye
  // along the view's axes, |w|^2 and its radius.
  struct ViewedSphere
  {
    double wf, wr, wu, ww, radius, r2;
  };

  // Whether the ray at screen offsets (u, v) meets the sphere; if so, the t of the point of the
  // ray nearest the centre, the squared distance of the centre from the ray, and t per unit of
  // view depth (its Scale: in perspective, scales[i], its entry in a row of the band's table).
  static inline __attribute__((always_inline)) bool Meets(const ViewedSphere& s,
                                                          bool parallel,
                                                          double u,
                                                          double v,
                                                          const double* scales,
                                                          int i,
                                                          double& tc,
                                                          double& miss2,
                                                          double& scale)
  {
    if (parallel)
    {
      miss2 = (s.wr - u) * (s.wr - u) + (s.wu - v) * (s.wu - v);
      tc = s.wf;
      scale = 1.0;
      return !(miss2 > s.r2);
    }
    const double dd = 1.0 + u * u + v * v;
    const double wd = s.wf + u * s.wr + v * s.wu;
    // Most pixels of a footprint's rectangle that miss are told apart without a division:
    // miss2 > r^2 is (ww - r^2) dd > wd^2. The margin, far above the rounding of either form,
    // leaves every close call to the exact test below, so nothing changes.
    if ((s.ww - s.r2) * dd - wd * wd > 1e-12 * s.ww * dd)
    {
      return false;
    }
    miss2 = s.ww - wd * wd / dd;
    if (miss2 > s.r2)
    {
      return false;
    }
    scale = scales[i]; // the square root of dd
    tc = wd / scale;
    return true;
  }

  template<typename OnHit>
  void Visit(std::uint32_t s, const PixelRect& rect, OnHit&& onHit)
  {
    const Sphere& sphere = spheres_[s];
    const bool tube = isTube_[sphere.object] != 0;
    const glm::dvec3 w = sphere.center - view_.position;
    const ViewedSphere seen{ glm::dot(w, view_.forward),
                             glm::dot(w, view_.right),
                             glm::dot(w, view_.up),
                             glm::dot(w, w),
                             sphere.radius,
                             sphere.radius * sphere.radius };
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
      const double* scales =
        parallel ? nullptr : scales_.data() + static_cast<std::size_t>(y - y0_) * scalesWidth_;
      for (int x = rect.x0; x <= rect.x1; ++x)
      {
        double tc = 0.0;
        double miss2 = 0.0;
        double scale = 1.0;
        if (!Meets(seen, parallel, ax[x], v, scales, x - scalesX0_, tc, miss2, scale))
        {
          continue;
        }
        const double half = ChordHalfLength(miss2, seen.radius, tube);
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
  const std::vector<SphereRects>& fronts_;
  const std::vector<SphereRects>& backs_;
  const std::vector<char>& isTube_;
  const std::vector<double>& ax_;
  const std::vector<double>& by_;
  // Per tile, its column farthest off the axis (FindScreenOffsets).
  const std::vector<int>& offAxis_;
  int y0_;
  int y1_;
  const float* opaque_;
  DepthBuffers& buffers_;
  std::vector<double> frontMax_;
  std::vector<int> uncovered_;
  std::vector<double> backMin_;
  std::vector<std::uint64_t> owners_; // per tile, FindTileOwners
  std::size_t backWork_ = 0;          // pixels the backs visited since the last refresh
  // The Scale of the band's pixels in columns scalesX0_.. (FindScales), row by row.
  std::vector<double> scales_;
  int scalesX0_ = 0;
  std::size_t scalesWidth_ = 0;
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

// Whether bounding a label sphere's caps costs less than scanning the pixels they leave out.
// Bounding costs about 1.5 us a sphere, some 400 pixel tests (measured on the phantom), so a
// footprint of more than kCapArea pixels pays whatever its caps keep. A smaller one pays when
// its caps leave out kCapSaving pixels or more: a dilated sphere on the coarse grid of a moving
// frame (the frame budget's), where the footprints are a few hundred pixels and the caps a rim
// of them. Before, spheres below kCapArea were scanned whole, and the zoomed organ's z-buffer
// at +6 mm on a 10x coarser grid scanned 22 M pixels instead of 1.2 M.
inline bool CapsPay(const PixelRect& full, const CapPlanes& planes)
{
  constexpr double kCapArea = 500.0;
  constexpr double kCapSaving = 100.0;
  const double area = static_cast<double>(full.x1 - full.x0 + 1) * (full.y1 - full.y0 + 1);
  return area > kCapArea || area * (1.0 - planes.keeps) > kCapSaving;
}

// One sphere's rectangle, centre depth and, where culling pays, its caps' rectangles.
inline void FindFootprint(RasterInputs& in, std::size_t s)
{
  const Sphere& sphere = in.spheres[s];
  const PixelRect full = Footprint(in.view, in.camera, sphere);
  in.fronts[s] = { { full, PixelRect{} } };
  SphereRects back = in.fronts[s];
  in.centreDepth[s] = glm::dot(sphere.center - in.view.position, in.view.forward);
  const int planes = in.capCulling ? in.planesOf[sphere.object] : -1;
  if (planes >= 0 && CapsPay(full, in.capPlanes[static_cast<std::size_t>(planes)]))
  {
    CapRects(in.view,
             in.camera,
             sphere,
             in.centreDepth[s],
             in.neighbourhood,
             in.capPlanes[static_cast<std::size_t>(planes)],
             full,
             in.fronts[s],
             back);
  }
  if (in.deep)
  {
    in.backs[s] = back;
  }
}

// Phase 2: every sphere's pixel rectangle and centre depth; a label sphere's rectangle shrinks
// to its caps' (CapRects) where that pays, which leaves the buffers as they are.
void FindFootprints(RasterInputs& in)
{
  const std::size_t count = in.spheres.size();
  in.fronts.resize(count);
  in.backs.resize(in.deep ? count : 0);
  in.centreDepth.resize(count);
  // Chunks of 512: bounding a sphere's caps takes about a microsecond, and the MR crop's 7,072
  // coarse spheres in chunks of 4096 left one thread a fifth of the work idle.
  constexpr std::size_t kChunk = 512;
  ParallelFor((count + kChunk - 1) / kChunk,
              [&](std::size_t chunk)
              {
                const std::size_t end = std::min(count, (chunk + 1) * kChunk);
                for (std::size_t s = chunk * kChunk; s < end; ++s)
                {
                  FindFootprint(in, s);
                }
              });
}

// How far, in view depth and in units of its radius r, a tube sphere's span can reach from its
// centre. A label sphere's span ends on the sphere, within r. A tube sphere's span is the
// segment of length 2r about the point of the ray nearest the centre: its ends are
// c + m -+ r D, with m across the ray (|m| <= r) and D the ray's unit direction, so their view
// depths differ from the centre's by m . f -+ r (D . f), at most r (sin b + cos b) where b is
// the angle between D and the view direction f (m . f <= |m| sin b). In parallel projection
// b = 0 and m . f = 0: exactly r. In perspective b is at most the angle between f and the
// direction to the centre plus the sphere's angular radius, and sin b + cos b grows up to
// sqrt(2) at 45 degrees. (Bounding by r alone culled tube spheres that own pixels off the
// view's axis: the tube test of TestDepthBuffers found it.)
double TubeSpanReach(const ViewFrame& view, const Sphere& s)
{
  if (view.parallel)
  {
    return 1.0;
  }
  const glm::dvec3 w = s.center - view.position;
  const double distance = glm::length(w);
  constexpr double kQuarter = 0.7853981633974483; // pi / 4
  if (!(distance > s.radius))
  {
    return std::sqrt(2.0) + 1e-9; // the eye inside: any direction
  }
  const double off = std::acos(std::min(1.0, std::max(-1.0, glm::dot(w, view.forward) / distance)));
  const double b = off + std::asin(s.radius / distance);
  return (b >= kQuarter ? std::sqrt(2.0) : std::sin(b) + std::cos(b)) + 1e-9;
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
    // A sphere goes into every band its front rectangles or (deep) its back ones reach.
    const PixelRect front = in.fronts[s].Bounding();
    const PixelRect back = in.deep ? in.backs[s].Bounding() : PixelRect{};
    const double a = in.fronts[s].Area() + (in.deep ? in.backs[s].Area() : 0.0);
    if (a == 0.0)
    {
      continue;
    }
    footprintArea += a;
    ++footprints;
    const PixelRect rows = SphereRects{ { front, back } }.Bounding();
    for (int b = bandOf(rows.y0); b <= bandOf(rows.y1); ++b)
    {
      bands[static_cast<std::size_t>(b)].push_back(static_cast<std::uint32_t>(s));
    }
  }
  in.cull = footprints > 0 && footprintArea / static_cast<double>(footprints) > 64.0;
  in.footprintArea = footprintArea;
  if (in.cull)
  {
    in.nearest.resize(in.spheres.size());
    in.farthest.resize(in.spheres.size());
    for (std::size_t s = 0; s < in.spheres.size(); ++s)
    {
      const double reach =
        in.isTube[in.spheres[s].object] ? TubeSpanReach(in.view, in.spheres[s]) : 1.0;
      in.nearest[s] = in.centreDepth[s] - reach * in.spheres[s].radius;
      in.farthest[s] = in.centreDepth[s] + reach * in.spheres[s].radius;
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
  constexpr int kTile = BandRasterizer::kTile;
  in.offAxis.resize(static_cast<std::size_t>((width + kTile - 1) / kTile));
  for (int x = 0; x < width; ++x)
  {
    int& off = in.offAxis[static_cast<std::size_t>(x / kTile)];
    if (x % kTile == 0 || std::abs(in.ax[static_cast<std::size_t>(x)]) >
                            std::abs(in.ax[static_cast<std::size_t>(off)]))
    {
      off = x;
    }
  }
}

// Without culling: the fronts, then (deep) the owners' backs, in the band's list order.
void DrawBandInOrder(const std::vector<std::uint32_t>& list,
                     bool fronts,
                     bool deep,
                     BandRasterizer& band)
{
  for (const std::uint32_t s : list)
  {
    if (fronts)
    {
      band.Front(s);
    }
  }
  if (deep)
  {
    band.FindTileOwners();
    for (const std::uint32_t s : list)
    {
      band.Back(s);
    }
  }
}

// With culling: fronts front to back so the first spheres hide the rest, then (deep) backs back
// to front with the tiles' minima refreshed now and then.
void DrawBandCulled(const RasterInputs& in,
                    std::vector<std::uint32_t>& list,
                    bool fronts,
                    bool deep,
                    BandRasterizer& band)
{
  const std::vector<double>& nearest = in.nearest;
  const std::vector<double>& farthest = in.farthest;
  std::sort(list.begin(),
            list.end(),
            [&](std::uint32_t i, std::uint32_t j)
            { return nearest[i] < nearest[j] || (nearest[i] == nearest[j] && i < j); });
  for (const std::uint32_t s : list)
  {
    if (fronts && !band.FrontCulled(in.fronts[s].Bounding(), nearest[s]))
    {
      band.Front(s, nearest[s]);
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
  if (!list.empty())
  {
    band.FindTileOwners();
  }
  for (std::size_t k = 0; k < list.size(); ++k)
  {
    // Refreshing the tiles' minima costs a pass over the band's pixels: it is done once the
    // backs have visited that many since the last one. (A fixed count of spheres was either
    // too rare for large backs or, every 128 spheres, a quarter of a far view's z-buffer.)
    if (k == 0 || band.BackTilesStale())
    {
      band.RefreshBackTiles();
    }
    band.Back(list[k], farthest[list[k]]);
  }
}

// Phase 5, per band: the fronts, then (deep) the owners' backs.
void DrawBand(const RasterInputs& in,
              std::vector<std::uint32_t>& list,
              bool fronts,
              bool deep,
              int y0,
              int y1,
              DepthBuffers& buffers)
{
  if (list.empty())
  {
    return;
  }
  BandRasterizer band(in, y0, y1, buffers);
  int x0 = in.view.width;
  int x1 = -1;
  for (const std::uint32_t s : list)
  {
    const PixelRect front = in.fronts[s].Bounding();
    const PixelRect r =
      in.deep ? SphereRects{ { front, in.backs[s].Bounding() } }.Bounding() : front;
    x0 = std::min(x0, std::max(r.x0, 0));
    x1 = std::max(x1, std::min(r.x1, in.view.width - 1));
  }
  band.FindScales(x0, x1);
  if (in.cull)
  {
    DrawBandCulled(in, list, fronts, deep, band);
  }
  else
  {
    DrawBandInOrder(list, fronts, deep, band);
  }
}
} // namespace

namespace
{
// The world direction and distance of each of a voxel's 26 neighbours.
Neighbourhood MakeNeighbourhood(const Grid& grid)
{
  Neighbourhood n;
  for (int k = 0; k < 26; ++k)
  {
    const glm::dvec3 d = grid.direction * (grid.spacing * glm::dvec3(NeighbourOffset(k)));
    n.length[k] = glm::length(d);
    n.unit[k] = d / n.length[k];
  }
  return n;
}

// Each label object's cap planes (its spheres share one radius; objects may share planes).
// Scene::GatherSpheres puts label spheres before tube spheres, so the search stops at the first
// tube sphere; a label sphere after it (spheres in another order) is left without caps, which
// only costs time. Caps are bounded from neighbours of the sphere's own radius, so an object
// whose spheres were given more than one radius (not by GatherSpheres) gets none.
void FindCapPlanes(RasterInputs& in)
{
  constexpr int kMixedRadii = -2;
  for (const Sphere& s : in.spheres)
  {
    if (in.isTube[s.object])
    {
      break;
    }
    int& index = in.planesOf[s.object];
    if (index >= 0 && in.capPlanes[static_cast<std::size_t>(index)].radius != s.radius)
    {
      index = kMixedRadii;
    }
    if (index >= 0 || index == kMixedRadii)
    {
      continue;
    }
    for (std::size_t p = 0; p < in.capPlanes.size() && index < 0; ++p)
    {
      if (in.capPlanes[p].radius == s.radius)
      {
        index = static_cast<int>(p);
      }
    }
    if (index < 0)
    {
      index = static_cast<int>(in.capPlanes.size());
      in.capPlanes.push_back(MakeCapPlanes(in.neighbourhood, s.radius));
    }
  }
}

// Both passes of RasterizeSpheres, or (fronts false) only the deep backs over buffers that
// already hold the fronts.
void Rasterize(const Camera& camera,
               const Scene& scene,
               const std::vector<Sphere>& spheres,
               bool fronts,
               bool deep,
               const float* opaqueDepth,
               DepthBuffers& buffers,
               bool capCulling,
               const Grid& lattice)
{
  if (fronts)
  {
    buffers.Reset(camera.width, camera.height);
  }
  RasterInputs in(camera, spheres, opaqueDepth);
  FindTubeObjects(scene, in);
  in.capCulling = capCulling;
  in.deep = deep;
  in.neighbourhood = MakeNeighbourhood(lattice);
  in.planesOf.assign(scene.Objects().size(), -1);
  if (capCulling)
  {
    FindCapPlanes(in);
  }
  FindFootprints(in);
  // Bands of at least 8 rows: a sphere is sorted, set up and tested for culling once in every
  // band it reaches, so on the coarse grid of a moving frame (91 rows at k = 8.8) bands of one
  // or two rows repeated that for each sphere a dozen times.
  const int height = camera.height;
  const int bandCount = std::max(1, std::min(64, height / 8));
  std::vector<std::vector<std::uint32_t>> bands = ListBands(in, bandCount);
  buffers.footprintPixels = static_cast<std::size_t>(in.footprintArea);
  FindScreenOffsets(in);
  ParallelFor(bands.size(),
              [&](std::size_t b)
              {
                // Rows of this band: all y with y * bandCount / height == b.
                const auto bi = static_cast<long>(b);
                const int y0 = static_cast<int>((bi * height + bandCount - 1) / bandCount);
                const int y1 =
                  static_cast<int>(((bi + 1) * height + bandCount - 1) / bandCount) - 1;
                DrawBand(in, bands[b], fronts, deep, y0, y1, buffers);
              });
}
} // namespace

void RasterizeSpheres(const Camera& camera,
                      const Scene& scene,
                      const std::vector<Sphere>& spheres,
                      bool deep,
                      const float* opaqueDepth,
                      DepthBuffers& buffers,
                      bool capCulling,
                      const Grid* lattice)
{
  Rasterize(camera,
            scene,
            spheres,
            true,
            deep,
            opaqueDepth,
            buffers,
            capCulling,
            lattice ? *lattice : scene.LabelGrid());
}

void ExtendDeepBacks(const Camera& camera,
                     const Scene& scene,
                     const std::vector<Sphere>& spheres,
                     const float* opaqueDepth,
                     DepthBuffers& buffers,
                     bool capCulling)
{
  if (buffers.width != camera.width || buffers.height != camera.height)
  {
    throw Error("deep backs: the buffers do not match the viewport");
  }
  Rasterize(
    camera, scene, spheres, false, true, opaqueDepth, buffers, capCulling, scene.LabelGrid());
}

} // namespace segrc
