// VTK PolyData centrelines (VMTK, TubeTK exports): one tube per polyline, radius from a point
// array. The files are read by the project's own parsers (PolyLines.h), so this needs no VTK.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

#include <glm/geometric.hpp>

#include "Error.h"
#include "FileChecks.h"
#include "PolyLines.h"
#include "TubeTreeIOPrivate.h"

namespace segrc
{

namespace
{
const std::vector<double>& FindRadius(const PolyLines& poly,
                                      const std::string& path,
                                      const std::string& requested)
{
  const std::vector<std::string> names =
    requested.empty() ? std::vector<std::string>{ "Radius", "MaximumInscribedSphereRadius" }
                      : std::vector<std::string>{ requested };
  for (const std::string& name : names)
  {
    const auto it = poly.pointArrays.find(name);
    if (it != poly.pointArrays.end())
    {
      return it->second;
    }
  }
  std::ostringstream available;
  for (const auto& [name, values] : poly.pointArrays)
  {
    available << (available.tellp() > 0 ? ", " : "") << (name.empty() ? "(unnamed)" : name);
  }
  for (const std::string& other : poly.otherArrays)
  {
    available << (available.tellp() > 0 ? ", " : "") << other;
  }
  throw Error(
    path + ": no one-component numeric point array named " +
    (requested.empty() ? std::string("Radius or MaximumInscribedSphereRadius") : requested) +
    " holds the radius (point arrays: " + (available.str().empty() ? "none" : available.str()) +
    "); name the radius array with the radius-array option");
}
} // namespace

namespace
{
// The linking below finds, for each line's first point, the nearest point of another line that
// reaches it (within max(tolerance, radius) of that point). Comparing every start with every
// point took minutes for 100,000 curves, so the points sit in grids: a point's reach decides its
// level (level k holds reaches up to base * 2^k, in cells of that size), and a start looks only
// at the 27 cells around it on each level (cells are sorted keys, found by bisection). Points at
// the same place with the same reach are kept once, with the first two lines that hold them.

// A point of a line: which line, which point.
struct PointRef
{
  std::size_t tube = 0;
  std::size_t point = 0;
};

// Points at one place with one reach.
struct PointGroup
{
  glm::dvec3 position;
  double reach = 0.0;
  PointRef first;                ///< the earliest
  std::optional<PointRef> other; ///< the earliest on another line than `first`'s
};

// A grid cell on a level.
struct CellKey
{
  std::int64_t level, x, y, z;
  bool operator<(const CellKey& o) const
  {
    return std::tie(level, x, y, z) < std::tie(o.level, o.x, o.y, o.z);
  }
};

// A place and reach, by their bits, for keeping each once.
struct PlaceKey
{
  std::uint64_t x, y, z, reach;
  bool operator<(const PlaceKey& o) const
  {
    return std::tie(x, y, z, reach) < std::tie(o.x, o.y, o.z, o.reach);
  }
  bool operator!=(const PlaceKey& o) const { return o < *this || *this < o; }
};

bool Finite(const glm::dvec3& p)
{
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

PlaceKey KeyOf(const glm::dvec3& p, double reach)
{
  PlaceKey key{};
  std::memcpy(&key.x, &p.x, 8);
  std::memcpy(&key.y, &p.y, 8);
  std::memcpy(&key.z, &p.z, 8);
  std::memcpy(&key.reach, &reach, 8);
  return key;
}

class LinkIndex
{
public:
  LinkIndex(const std::vector<Tube>& tubes, double tolerance)
    : tolerance_(tolerance)
  {
    ChooseLevels(tubes);
    GroupPoints(tubes);
    cells_.reserve(groups_.size());
    for (std::size_t g = 0; g < groups_.size(); ++g)
    {
      const int level = LevelOf(groups_[g].reach);
      cells_.emplace_back(Cell(groups_[g].position, level), g);
      used_[static_cast<std::size_t>(level)] = true;
    }
    // Sorted by cell, then by group (the sort is stable): a cell is a range found by bisection.
    std::stable_sort(
      cells_.begin(), cells_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  }

  // The nearest point of a line other than `tube` that reaches `start`; ties go to the earlier
  // line, then the earlier point. `work` counts the points measured.
  std::optional<PointRef> Nearest(const glm::dvec3& start,
                                  std::size_t tube,
                                  std::size_t& work) const
  {
    std::optional<PointRef> best;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (int level = 0; level < static_cast<int>(used_.size()); ++level)
    {
      if (!used_[static_cast<std::size_t>(level)])
      {
        continue;
      }
      const CellKey centre = Cell(start, level);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz)
          {
            const CellKey key{ level, centre.x + dx, centre.y + dy, centre.z + dz };
            auto it = std::lower_bound(cells_.begin(),
                                       cells_.end(),
                                       key,
                                       [](const auto& a, const CellKey& k) { return a.first < k; });
            for (; it != cells_.end() && !(key < it->first); ++it)
            {
              ++work;
              Consider(groups_[it->second], start, tube, best, bestDistance);
            }
          }
    }
    return best;
  }

private:
  static void Consider(const PointGroup& group,
                       const glm::dvec3& start,
                       std::size_t tube,
                       std::optional<PointRef>& best,
                       double& bestDistance)
  {
    const std::optional<PointRef> ref = group.first.tube != tube ? group.first : group.other;
    if (!ref)
    {
      return;
    }
    const double d = glm::distance(start, group.position);
    const bool nearer =
      d < bestDistance ||
      (d == bestDistance && best &&
       (ref->tube < best->tube || (ref->tube == best->tube && ref->point < best->point)));
    if (d <= group.reach && nearer)
    {
      best = ref;
      bestDistance = d;
    }
  }

  // The base cell size and the number of levels: the top level's cells span the whole extent of
  // the points, so a reach beyond it (or infinite) is found from anywhere.
  void ChooseLevels(const std::vector<Tube>& tubes)
  {
    glm::dvec3 lo(std::numeric_limits<double>::max());
    glm::dvec3 hi(-std::numeric_limits<double>::max());
    for (const Tube& tube : tubes)
    {
      for (const TubePoint& p : tube.points)
      {
        if (Finite(p.positionInWorld))
        {
          lo = glm::min(lo, p.positionInWorld);
          hi = glm::max(hi, p.positionInWorld);
        }
      }
    }
    double extent = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      extent = std::max(extent, hi[a] - lo[a]);
    }
    if (!std::isfinite(extent))
    {
      extent = std::numeric_limits<double>::max();
    }
    base_ = tolerance_ > 0.0 ? tolerance_ : 1.0;
    base_ = std::max(base_, std::ldexp(extent, -40));
    int levels = 1;
    while (std::ldexp(base_, levels - 1) < extent)
    {
      ++levels;
    }
    used_.assign(static_cast<std::size_t>(levels), false);
  }

  void GroupPoints(const std::vector<Tube>& tubes)
  {
    std::vector<std::pair<PlaceKey, PointRef>> points;
    for (std::size_t u = 0; u < tubes.size(); ++u)
    {
      for (std::size_t p = 0; p < tubes[u].points.size(); ++p)
      {
        const TubePoint& q = tubes[u].points[p];
        // std::max as the rule states it: a NaN radius leaves the tolerance.
        const double reach = std::max(tolerance_, q.radiusInMm);
        if (Finite(q.positionInWorld) && reach >= 0.0)
        {
          points.emplace_back(KeyOf(q.positionInWorld, reach), PointRef{ u, p });
        }
        // Otherwise it reaches nothing: its distance is never finite and within reach.
      }
    }
    // Stable: within a place the points stay in line and point order, the earliest first.
    std::stable_sort(
      points.begin(), points.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      if (i == 0 || points[i].first != points[i - 1].first)
      {
        const TubePoint& q = tubes[points[i].second.tube].points[points[i].second.point];
        groups_.push_back({ q.positionInWorld,
                            std::max(tolerance_, q.radiusInMm),
                            points[i].second,
                            std::nullopt });
      }
      else if (!groups_.back().other && groups_.back().first.tube != points[i].second.tube)
      {
        groups_.back().other = points[i].second;
      }
    }
  }

  int LevelOf(double reach) const
  {
    int level = 0;
    const int top = static_cast<int>(used_.size()) - 1;
    while (level < top && std::ldexp(base_, level) < reach)
    {
      ++level;
    }
    return level;
  }

  CellKey Cell(const glm::dvec3& p, int level) const
  {
    const double size = std::ldexp(base_, level);
    auto index = [&](double v)
    {
      // Clamped far out: neighbouring places stay in the same or neighbouring cells.
      const double i = std::clamp(std::floor(v / size), -4.0e18, 4.0e18);
      return static_cast<std::int64_t>(i);
    };
    return { level, index(p.x), index(p.y), index(p.z) };
  }

  double tolerance_;
  double base_ = 1.0;
  std::vector<PointGroup> groups_;
  std::vector<std::pair<CellKey, std::size_t>> cells_;
  std::vector<bool> used_;
};

// The trees the links make so far, joined as links are added (union-find): a line that gets a
// parent is still a root when it does (each line gets its parent once, at its own turn), so a
// link closes a cycle exactly when the parent's tree is rooted at the child.
class Forest
{
public:
  explicit Forest(std::size_t n)
    : set_(n)
    , root_(n)
  {
    std::iota(set_.begin(), set_.end(), std::size_t{ 0 });
    std::iota(root_.begin(), root_.end(), std::size_t{ 0 });
  }

  std::size_t RootOf(std::size_t t) { return root_[Find(t)]; }

  // `child`, a root, becomes a child of `parent`.
  void Link(std::size_t child, std::size_t parent)
  {
    const std::size_t treeRoot = RootOf(parent);
    const std::size_t a = Find(child);
    const std::size_t b = Find(parent);
    set_[a] = b;
    root_[b] = treeRoot;
  }

private:
  std::size_t Find(std::size_t t)
  {
    while (set_[t] != t)
    {
      set_[t] = set_[set_[t]]; // halves the path as it walks it
      t = set_[t];
    }
    return t;
  }

  std::vector<std::size_t> set_;
  std::vector<std::size_t> root_;
};
} // namespace

std::size_t LinkCenterlines(std::vector<Tube>& tubes, double toleranceInMm)
{
  const LinkIndex index(tubes, toleranceInMm);
  Forest forest(tubes.size());
  std::size_t work = tubes.size();
  for (std::size_t t = 0; t < tubes.size(); ++t)
  {
    if (tubes[t].points.empty() || !Finite(tubes[t].points.front().positionInWorld))
    {
      continue;
    }
    const std::optional<PointRef> best =
      index.Nearest(tubes[t].points.front().positionInWorld, t, work);
    if (!best)
    {
      continue;
    }
    // Two lines that start together: the earlier one is the parent.
    const bool sameStart = best->point == 0 && best->tube > t;
    if (sameStart || forest.RootOf(best->tube) == t)
    {
      continue;
    }
    tubes[t].parentId = tubes[best->tube].id;
    tubes[t].parentPoint = static_cast<int>(best->point);
    forest.Link(t, best->tube);
  }
  return work;
}

VesselTree ReadCenterlineFile(const std::string& path, const TubeReadOptions& options)
{
  const PolyLines poly =
    files::EndsWith(path, ".vtp") ? ReadVtpPolyLines(path) : ReadLegacyPolyLines(path);
  if (poly.lines.empty())
  {
    throw Error(path + ": the PolyData holds no polylines (centrelines)");
  }
  const std::vector<double>& radius = FindRadius(poly, path, options.radiusArray);
  std::vector<Tube> tubes;
  for (std::size_t cell = 0; cell < poly.lines.size(); ++cell)
  {
    if (poly.lines[cell].empty())
    {
      continue;
    }
    Tube tube;
    tube.id = static_cast<int>(cell) + 1;
    tube.name = "line " + std::to_string(cell);
    for (const std::int64_t id : poly.lines[cell])
    {
      const auto p = static_cast<std::size_t>(id);
      tube.points.push_back({ poly.points[p], radius[p] });
    }
    tubes.push_back(std::move(tube));
  }
  return FinishTree(std::move(tubes), path, options, /*linkCenterlines=*/true);
}

} // namespace segrc
