#include "MarginPixels.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "Parallel.h"

namespace segrc
{

namespace
{
// A tube's own radius at the point of its polyline nearest `p`, against the distance to it.
bool InsideTube(const Tube& tube, const glm::dvec3& p)
{
  const std::vector<TubePoint>& points = tube.points;
  if (points.size() == 1)
  {
    return glm::distance(p, points[0].positionInWorld) <= points[0].radiusInMm;
  }
  double nearest2 = std::numeric_limits<double>::infinity();
  double radius = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
  {
    const glm::dvec3 a = points[i].positionInWorld;
    const glm::dvec3 ab = points[i + 1].positionInWorld - a;
    const double length2 = glm::dot(ab, ab);
    const double s = length2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
    const glm::dvec3 d = p - (a + s * ab);
    const double distance2 = glm::dot(d, d);
    if (distance2 < nearest2)
    {
      nearest2 = distance2;
      radius = points[i].radiusInMm + s * (points[i + 1].radiusInMm - points[i].radiusInMm);
    }
  }
  return nearest2 <= radius * radius;
}
} // namespace

bool DrawnDilated(const Scene& scene, const DisplayState& display, std::size_t object)
{
  return scene.Object(object).kind == ObjectKind::Label ? display.LabelMarginOf(object) > 0.0
                                                        : display.TubeFactorOf(object) > 1.0;
}

OwnRegion::OwnRegion(const Scene& scene)
  : scene_(scene)
  , voxels_(scene)
{
}

bool OwnRegion::Contains(std::size_t object, const glm::dvec3& world) const
{
  const SceneObject& o = scene_.Object(object);
  if (o.kind == ObjectKind::Tube)
  {
    const Tube* tube = scene_.Tubes().FindTube(o.tubeId);
    return tube && !tube->points.empty() && InsideTube(*tube, world);
  }
  // The nearest voxel: samples lie inside the block of voxel centres, the clamp only guards
  // against rounding at its faces.
  const Grid& grid = scene_.LabelGrid();
  const glm::dvec3 index = grid.IndexFromWorld(world);
  int cell[3];
  for (int a = 0; a < 3; ++a)
  {
    cell[a] = std::clamp(static_cast<int>(std::floor(index[a] + 0.5)), 0, grid.dims[a] - 1);
  }
  return voxels_.Has(grid.LinearIndex(cell[0], cell[1], cell[2]), o.label);
}

void FindMarginPixels(const Scene& scene,
                      const Camera& camera,
                      const DisplayState& display,
                      Frame& frame)
{
  frame.margin.clear();
  if (!display.showMargin || display.compositing == Compositing::Alpha ||
      display.mode == RenderMode::Block || frame.sampleDepth.empty())
  {
    return;
  }
  frame.margin.assign(frame.object.size(), 0);
  std::vector<char> dilated(scene.Objects().size());
  for (std::size_t o = 0; o < dilated.size(); ++o)
  {
    dilated[o] = DrawnDilated(scene, display, o) ? 1 : 0;
  }
  const OwnRegion own(scene);
  const ViewFrame view(camera);
  const auto width = static_cast<std::size_t>(frame.width);
  const std::size_t bands = std::min<std::size_t>(64, static_cast<std::size_t>(frame.height));
  // Each band writes only its own rows, so the flags do not depend on the thread count.
  ParallelFor(bands,
              [&](std::size_t b)
              {
                const std::size_t y0 = b * static_cast<std::size_t>(frame.height) / bands;
                const std::size_t y1 = (b + 1) * static_cast<std::size_t>(frame.height) / bands;
                for (std::size_t p = y0 * width; p < y1 * width; ++p)
                {
                  const std::int32_t o = frame.object[p];
                  if (o < 0 || !dilated[static_cast<std::size_t>(o)] ||
                      !std::isfinite(frame.sampleDepth[p]))
                  {
                    continue;
                  }
                  const Ray ray = view.RayThrough(static_cast<double>(p % width) + 0.5,
                                                  static_cast<double>(p / width) + 0.5);
                  const glm::dvec3 sample = ray.At(view.TAtDepth(ray, frame.sampleDepth[p]));
                  frame.margin[p] = own.Contains(static_cast<std::size_t>(o), sample) ? 0 : 1;
                }
              });
}

} // namespace segrc
