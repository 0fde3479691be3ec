#include "StandardViews.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace segrc
{

std::optional<StandardView> ParseStandardView(const std::string& name)
{
  std::string n = name;
  std::transform(n.begin(),
                 n.end(),
                 n.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (n == "anterior" || n == "a")
    return StandardView::Anterior;
  if (n == "posterior" || n == "p")
    return StandardView::Posterior;
  if (n == "left" || n == "l")
    return StandardView::Left;
  if (n == "right" || n == "r")
    return StandardView::Right;
  if (n == "superior" || n == "s")
    return StandardView::Superior;
  if (n == "inferior" || n == "i")
    return StandardView::Inferior;
  return std::nullopt;
}

Camera MakeStandardView(const Grid& grid, StandardView view, int width, int height)
{
  glm::dvec3 lo(1e300);
  glm::dvec3 hi(-1e300);
  for (int c = 0; c < 8; ++c)
  {
    const glm::dvec3 corner = grid.WorldFromIndex({ (c & 1) ? grid.dims.x - 0.5 : -0.5,
                                                    (c & 2) ? grid.dims.y - 0.5 : -0.5,
                                                    (c & 4) ? grid.dims.z - 0.5 : -0.5 });
    lo = glm::min(lo, corner);
    hi = glm::max(hi, corner);
  }
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double radius = 0.5 * glm::length(hi - lo);
  glm::dvec3 from(0.0);
  glm::dvec3 up(0.0, 0.0, 1.0);
  switch (view)
  {
    case StandardView::Anterior:
      from = { 0, -1, 0 };
      break;
    case StandardView::Posterior:
      from = { 0, 1, 0 };
      break;
    case StandardView::Left:
      from = { 1, 0, 0 };
      break;
    case StandardView::Right:
      from = { -1, 0, 0 };
      break;
    case StandardView::Superior:
      from = { 0, 0, 1 };
      up = { 0, -1, 0 };
      break;
    case StandardView::Inferior:
      from = { 0, 0, -1 };
      up = { 0, -1, 0 };
      break;
  }
  Camera camera;
  camera.viewAngle = 30.0;
  camera.width = width;
  camera.height = height;
  // The bounding sphere fits the smaller of the two fields of view.
  const double aspect = static_cast<double>(width) / height;
  const double halfAngle =
    std::atan(std::tan(15.0 * 3.14159265358979323846 / 180.0) * std::min(1.0, aspect));
  const double distance = radius / std::sin(halfAngle);
  camera.focalPoint = centre;
  camera.position = centre + distance * from;
  camera.viewUp = up;
  camera.clipNear = std::max(1e-3, distance - 1.01 * radius);
  camera.clipFar = distance + 1.01 * radius;
  camera.parallelScale = radius;
  return camera;
}

Camera Azimuth(const Camera& camera, double degrees)
{
  const double a = degrees * 3.14159265358979323846 / 180.0;
  const glm::dvec3 k = camera.Up();
  const glm::dvec3 v = camera.position - camera.focalPoint;
  // Rodrigues' rotation of v about the unit axis k.
  const glm::dvec3 rotated =
    v * std::cos(a) + glm::cross(k, v) * std::sin(a) + k * glm::dot(k, v) * (1.0 - std::cos(a));
  Camera turned = camera;
  turned.position = camera.focalPoint + rotated;
  turned.viewUp = k;
  return turned;
}

} // namespace segrc
