#include "CoveredObjects.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace segrc
{

namespace
{
// The frame's pixel of every boundary voxel of one object, each pixel once.
std::set<std::size_t> Footprint(const Frame& frame,
                                const Scene& scene,
                                const Camera& camera,
                                const BoundaryObject& boundary)
{
  std::set<std::size_t> pixels;
  const Grid& grid = scene.LabelGrid();
  const std::vector<std::uint32_t>& indices = scene.Boundary().indices;
  for (std::uint32_t i = boundary.first; i < boundary.first + boundary.count; ++i)
  {
    const glm::dvec3 p =
      camera.Project(grid.WorldFromIndex(glm::dvec3(grid.IndexFromLinear(indices[i]))));
    const double x = std::floor(p.x), y = std::floor(p.y);
    if (p.z > 0.0 && x >= 0.0 && y >= 0.0 && x < frame.width && y < frame.height)
    {
      pixels.insert(frame.Index(static_cast<int>(x), static_cast<int>(y)));
    }
  }
  return pixels;
}

// The object's own pixels in its footprint and the other object owning most of the rest.
CoveredObject Tally(const Frame& frame, std::size_t object, const std::set<std::size_t>& pixels)
{
  CoveredObject c;
  c.object = object;
  c.footprintPixels = pixels.size();
  std::map<int, std::size_t> owners;
  for (const std::size_t p : pixels)
  {
    const int owner = frame.object[p];
    if (owner >= 0 && static_cast<std::size_t>(owner) != object)
    {
      ++owners[owner];
    }
  }
  c.ownPixels = static_cast<std::size_t>(
    std::count(frame.object.begin(), frame.object.end(), static_cast<int>(object)));
  for (const auto& [owner, count] : owners)
  {
    if (count > c.coveredPixels)
    {
      c.coveredBy = owner;
      c.coveredPixels = count;
    }
  }
  return c;
}

std::string Named(const Scene& scene, int object)
{
  const SceneObject& o = scene.Object(static_cast<std::size_t>(object));
  std::string s = o.kind == ObjectKind::Label ? "label " + std::to_string(o.label)
                                              : "tube " + std::to_string(o.tubeId);
  // A default name ("Label 3") says nothing more than the value.
  const bool unnamed = o.name.empty() || o.name == "Label " + std::to_string(o.label);
  return unnamed ? s : s + " (" + o.name + ")";
}

// 19228 -> "19,228": counts a user reads.
std::string Thousands(std::size_t n)
{
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3)
  {
    s.insert(static_cast<std::size_t>(i), ",");
  }
  return s;
}
} // namespace

std::vector<CoveredObject> FindCoveredObjects(const Frame& frame,
                                              const Scene& scene,
                                              const Camera& camera)
{
  std::vector<CoveredObject> covered;
  if (frame.object.empty())
  {
    return covered;
  }
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    const SceneObject& object = scene.Object(o);
    const BoundaryObject* boundary =
      object.kind == ObjectKind::Label ? scene.Boundary().FindObject(object.label) : nullptr;
    if (!object.visible || boundary == nullptr || boundary->count == 0)
    {
      continue;
    }
    const CoveredObject c = Tally(frame, o, Footprint(frame, scene, camera, *boundary));
    if (c.footprintPixels > 0 &&
        static_cast<double>(c.ownPixels) < kCoveredShare * static_cast<double>(c.footprintPixels))
    {
      covered.push_back(c);
    }
  }
  return covered;
}

std::string DescribeCoveredObject(const CoveredObject& covered,
                                  const Scene& scene,
                                  std::size_t drawnPixels)
{
  std::string s = Named(scene, static_cast<int>(covered.object)) + " owns " +
                  Thousands(covered.ownPixels) + " of " + Thousands(drawnPixels) + " drawn pixels";
  if (covered.coveredBy < 0)
  {
    return s;
  }
  const std::string by = Named(scene, covered.coveredBy);
  const SceneObject& front = scene.Object(static_cast<std::size_t>(covered.coveredBy));
  const std::string hide = front.kind == ObjectKind::Label ? "label " + std::to_string(front.label)
                                                           : "tube " + std::to_string(front.tubeId);
  return s + ": it lies inside or behind " + by + "; hide " + hide + " to see it";
}

} // namespace segrc
