#include "VesselTree.h"

#include <cmath>
#include <vector>

#include "Error.h"

namespace segrc
{

namespace
{
std::string TubeLabel(const Tube& tube)
{
  std::string label = "tube " + std::to_string(tube.id);
  if (!tube.name.empty())
  {
    label += " (\"" + tube.name + "\")";
  }
  return label;
}
} // namespace

VesselTree VesselTree::Build(std::vector<Tube> tubes,
                             const std::string& source,
                             const TreeValidation& validation)
{
  VesselTree tree;
  tree.tubes_ = std::move(tubes);
  const std::size_t n = tree.tubes_.size();
  for (std::size_t t = 0; t < n; ++t)
  {
    const Tube& tube = tree.tubes_[t];
    if (!tree.indexOfId_.emplace(tube.id, t).second)
    {
      throw Error(source + ": two tubes have the id " + std::to_string(tube.id));
    }
    for (std::size_t p = 0; p < tube.points.size(); ++p)
    {
      const TubePoint& point = tube.points[p];
      const glm::dvec3& x = point.positionInWorld;
      // 1e6 mm (a kilometre) is far beyond any scan and keeps projections inside int range.
      if (!(std::abs(x.x) <= kMaxTubeCoordinateMm && std::abs(x.y) <= kMaxTubeCoordinateMm &&
            std::abs(x.z) <= kMaxTubeCoordinateMm))
      {
        throw Error(source + ": " + TubeLabel(tube) + " point " + std::to_string(p) + " lies at (" +
                    FormatNumber(x.x) + ", " + FormatNumber(x.y) + ", " + FormatNumber(x.z) +
                    "); positions must be finite and within 1e6 mm");
      }
      const double r = point.radiusInMm;
      if (!(std::abs(r) <= kMaxTubeCoordinateMm) || (validation.requirePositiveRadii && !(r > 0.0)))
      {
        throw Error(source + ": " + TubeLabel(tube) + " point " + std::to_string(p) +
                    " has radius " + FormatNumber(r) +
                    "; radii must be positive finite numbers up to 1e6 mm");
      }
    }
  }
  tree.children_.assign(n, {});
  for (std::size_t t = 0; t < n; ++t)
  {
    const Tube& tube = tree.tubes_[t];
    if (tube.parentId == -1)
    {
      continue;
    }
    const auto parent = tree.indexOfId_.find(tube.parentId);
    if (parent == tree.indexOfId_.end())
    {
      throw Error(source + ": " + TubeLabel(tube) + " names parent " +
                  std::to_string(tube.parentId) + ", but no tube has that id");
    }
    const Tube& parentTube = tree.tubes_[parent->second];
    const bool pointsElsewhere = validation.partial && parentTube.points.empty();
    if (!pointsElsewhere && tube.parentPoint >= static_cast<int>(parentTube.points.size()))
    {
      throw Error(source + ": " + TubeLabel(tube) + " attaches at point " +
                  std::to_string(tube.parentPoint) + " of its parent, which has only " +
                  std::to_string(parentTube.points.size()) + " points");
    }
    tree.children_[parent->second].push_back(tube.id);
  }
  // A cycle shows up as a walk up the parent links that comes back to a tube of the same walk.
  // Each tube is walked over once (a tube already known to reach a root ends the walk), so a
  // chain of 100,000 tubes costs 100,000 steps, not 5 billion.
  enum : char
  {
    kUnseen,
    kOnThisWalk,
    kReachesARoot
  };
  std::vector<char> state(n, kUnseen);
  std::vector<std::size_t> walk;
  for (std::size_t t = 0; t < n; ++t)
  {
    walk.clear();
    std::size_t at = t;
    while (state[at] == kUnseen)
    {
      state[at] = kOnThisWalk;
      walk.push_back(at);
      const int parentId = tree.tubes_[at].parentId;
      if (parentId == -1)
      {
        break;
      }
      at = tree.IndexOf(parentId);
    }
    if (state[at] == kOnThisWalk && tree.tubes_[at].parentId != -1)
    {
      throw Error(source + ": the parent links of " + TubeLabel(tree.tubes_[t]) +
                  " form a cycle, so the tubes are not a tree");
    }
    for (const std::size_t w : walk)
    {
      state[w] = kReachesARoot;
    }
  }
  tree.visible_.assign(n, 1);
  return tree;
}

void VesselTree::SetTubeColor(int id, const glm::vec4& color)
{
  tubes_[IndexOf(id)].color = color;
}

glm::vec4 DistinctColor(std::size_t i)
{
  // HSV with the hue stepping by the golden ratio of a turn; full value, moderate saturation.
  const double hue = std::fmod(0.02 + 0.6180339887498949 * static_cast<double>(i), 1.0) * 6.0;
  const double s = 0.5; // light enough to read on a dark panel, blues included
  const int sector = static_cast<int>(hue) % 6;
  const double f = hue - std::floor(hue);
  const float p = static_cast<float>(1.0 - s);
  const float q = static_cast<float>(1.0 - s * f);
  const float t = static_cast<float>(1.0 - s * (1.0 - f));
  switch (sector)
  {
    case 0:
      return { 1.0f, t, p, 1.0f };
    case 1:
      return { q, 1.0f, p, 1.0f };
    case 2:
      return { p, 1.0f, t, 1.0f };
    case 3:
      return { p, q, 1.0f, 1.0f };
    case 4:
      return { t, p, 1.0f, 1.0f };
    default:
      return { 1.0f, p, q, 1.0f };
  }
}

bool ColorTreesDistinctly(VesselTree& tree)
{
  const std::vector<Tube>& tubes = tree.Tubes();
  if (tubes.size() < 2)
  {
    return false;
  }
  for (const Tube& t : tubes)
  {
    if (t.color != tubes.front().color)
    {
      return false;
    }
  }
  const std::vector<int> roots = tree.Roots();
  if (roots.size() < 2)
  {
    return false;
  }
  for (std::size_t r = 0; r < roots.size(); ++r)
  {
    for (const int id : tree.Subtree(roots[r]))
    {
      tree.SetTubeColor(id, DistinctColor(r));
    }
  }
  return true;
}

std::size_t VesselTree::IndexOf(int id) const
{
  const auto it = indexOfId_.find(id);
  if (it == indexOfId_.end())
  {
    throw Error("vessel tree: no tube has the id " + std::to_string(id));
  }
  return it->second;
}

const Tube* VesselTree::FindTube(int id) const
{
  const auto it = indexOfId_.find(id);
  return it == indexOfId_.end() ? nullptr : &tubes_[it->second];
}

std::size_t VesselTree::PointCount() const
{
  std::size_t count = 0;
  for (const Tube& tube : tubes_)
  {
    count += tube.points.size();
  }
  return count;
}

std::vector<int> VesselTree::Roots() const
{
  std::vector<int> roots;
  for (const Tube& tube : tubes_)
  {
    if (tube.parentId == -1)
    {
      roots.push_back(tube.id);
    }
  }
  return roots;
}

const std::vector<int>& VesselTree::Children(int id) const
{
  return children_[IndexOf(id)];
}

std::vector<int> VesselTree::Subtree(int id) const
{
  std::vector<int> subtree{ id };
  IndexOf(id); // throws for an unknown id
  for (std::size_t next = 0; next < subtree.size(); ++next)
  {
    for (const int child : children_[IndexOf(subtree[next])])
    {
      subtree.push_back(child);
    }
  }
  return subtree;
}

int VesselTree::RootOf(int id) const
{
  while (tubes_[IndexOf(id)].parentId != -1)
  {
    id = tubes_[IndexOf(id)].parentId;
  }
  return id;
}

void VesselTree::SetTubeVisible(int id, bool visible)
{
  visible_[IndexOf(id)] = visible ? 1 : 0;
}

bool VesselTree::IsTubeVisible(int id) const
{
  return visible_[IndexOf(id)] != 0;
}

void VesselTree::SetSubtreeVisible(int id, bool visible)
{
  for (const int member : Subtree(id))
  {
    SetTubeVisible(member, visible);
  }
}

bool VesselTree::IsSubtreeVisible(int id) const
{
  for (const int member : Subtree(id))
  {
    if (!IsTubeVisible(member))
    {
      return false;
    }
  }
  return true;
}

void VesselTree::ShowAll()
{
  visible_.assign(tubes_.size(), 1);
}

} // namespace segrc
