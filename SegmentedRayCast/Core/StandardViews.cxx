#include "StandardViews.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "Error.h"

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

StandardView StandardViewNamed(const std::string& name)
{
  const std::optional<StandardView> view = ParseStandardView(name);
  if (!view)
  {
    throw Error("unknown view \"" + name +
                "\" (anterior, posterior, left, right, superior, inferior)");
  }
  return *view;
}

const char* StandardViewName(StandardView view)
{
  switch (view)
  {
    case StandardView::Anterior:
      return "anterior";
    case StandardView::Posterior:
      return "posterior";
    case StandardView::Left:
      return "left";
    case StandardView::Right:
      return "right";
    case StandardView::Superior:
      return "superior";
    case StandardView::Inferior:
      return "inferior";
  }
  return "anterior";
}

Bounds GridBounds(const Grid& grid)
{
  Bounds b;
  for (int c = 0; c < 8; ++c)
  {
    b.Add(grid.WorldFromIndex({ (c & 1) ? grid.dims.x - 0.5 : -0.5,
                                (c & 2) ? grid.dims.y - 0.5 : -0.5,
                                (c & 4) ? grid.dims.z - 0.5 : -0.5 }));
  }
  return b;
}

namespace
{
// Where a named view looks from (unit vector from the focal point to the eye) and its view-up.
void ViewAxes(StandardView view, glm::dvec3& from, glm::dvec3& up)
{
  from = glm::dvec3(0.0);
  up = glm::dvec3(0.0, 0.0, 1.0);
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
}
// A named view's camera before framing: its axes, a 30 degree view angle, the viewport.
Camera NamedViewCamera(StandardView view, int width, int height, glm::dvec3& from)
{
  glm::dvec3 up;
  ViewAxes(view, from, up);
  Camera camera;
  camera.viewAngle = 30.0;
  camera.width = width;
  camera.height = height;
  camera.viewUp = up;
  return camera;
}

// The clipping range around a box's bounding sphere (radius) seen from `distance`, so that a
// turntable about the focal point never clips it.
void ClipAroundSphere(Camera& camera, double distance, double radius)
{
  camera.clipNear = std::max(1e-3 * distance, distance - 1.01 * radius - 1e-3);
  camera.clipFar = distance + 1.01 * radius + 1e-3;
}
} // namespace

Camera MakeStandardView(const Grid& grid, StandardView view, int width, int height)
{
  const Bounds box = GridBounds(grid);
  const glm::dvec3 lo = box.lo;
  const glm::dvec3 hi = box.hi;
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double radius = 0.5 * glm::length(hi - lo);
  glm::dvec3 from;
  Camera camera = NamedViewCamera(view, width, height, from);
  // The bounding sphere fits the smaller of the two fields of view.
  const double aspect = static_cast<double>(width) / height;
  const double halfAngle =
    std::atan(std::tan(15.0 * 3.14159265358979323846 / 180.0) * std::min(1.0, aspect));
  const double distance = radius / std::sin(halfAngle);
  camera.focalPoint = centre;
  camera.position = centre + distance * from;
  camera.clipNear = std::max(1e-3, distance - 1.01 * radius);
  camera.clipFar = distance + 1.01 * radius;
  camera.parallelScale = radius;
  return camera;
}

Camera FrameBounds(const Camera& camera, const Bounds& bounds, double border)
{
  if (bounds.Empty())
  {
    return camera;
  }
  Camera framed = camera;
  const glm::dvec3 forward = camera.Forward();
  const glm::dvec3 right = camera.Right();
  const glm::dvec3 up = camera.Up();
  const glm::dvec3 centre = bounds.Centre();
  const double aspect = static_cast<double>(camera.width) / camera.height;
  const double fill = 1.0 / (1.0 + 2.0 * std::clamp(border, 0.0, 0.45));
  // The box's corners in the camera's axes, relative to the centre.
  double zLo = 1e300;
  double zHi = -1e300;
  double halfHeightNeeded = 0.0; // parallel: the scale the corners need
  double distance = 0.0;         // perspective: how far back the corners need the eye
  const double tanV = std::tan(0.5 * camera.viewAngle * 3.14159265358979323846 / 180.0) * fill;
  const double tanH = tanV * aspect;
  for (int c = 0; c < 8; ++c)
  {
    const glm::dvec3 corner((c & 1) ? bounds.hi.x : bounds.lo.x,
                            (c & 2) ? bounds.hi.y : bounds.lo.y,
                            (c & 4) ? bounds.hi.z : bounds.lo.z);
    const glm::dvec3 q = corner - centre;
    const double a = std::abs(glm::dot(q, right));
    const double b = std::abs(glm::dot(q, up));
    const double z = glm::dot(q, forward);
    zLo = std::min(zLo, z);
    zHi = std::max(zHi, z);
    halfHeightNeeded = std::max({ halfHeightNeeded, b / fill, a / (aspect * fill) });
    // The corner at depth distance + z must lie inside the frustum.
    distance = std::max({ distance, a / tanH - z, b / tanV - z });
  }
  const double depth = std::max(zHi - zLo, 1e-6);
  if (camera.parallel)
  {
    distance = std::max(distance, -zLo + depth); // the eye plane stays in front of the box
    framed.parallelScale = std::max(halfHeightNeeded, CameraLimits::kMinParallelScale);
  }
  distance = std::max(distance, -zLo + 0.05 * depth);
  framed.focalPoint = centre;
  framed.position = centre - distance * forward;
  framed.viewUp = up;
  ClipAroundSphere(framed, distance, 0.5 * glm::length(bounds.hi - bounds.lo));
  return framed;
}

Camera FrameTurntable(const Camera& camera, const Bounds& bounds, int frames)
{
  Camera widest = FrameBounds(camera, bounds);
  if (bounds.Empty())
  {
    return widest;
  }
  const int n = std::clamp(frames, 1, 360);
  double distance = glm::length(widest.position - widest.focalPoint);
  for (int f = 1; f < n; ++f)
  {
    const Camera turned = FrameBounds(Azimuth(widest, 360.0 * f / n), bounds);
    distance = std::max(distance, glm::length(turned.position - turned.focalPoint));
    widest.parallelScale = std::max(widest.parallelScale, turned.parallelScale);
  }
  widest.position = widest.focalPoint - distance * widest.Forward();
  ClipAroundSphere(widest, distance, 0.5 * glm::length(bounds.hi - bounds.lo));
  return widest;
}

Camera MakeStandardView(const Bounds& bounds,
                        StandardView view,
                        int width,
                        int height,
                        bool parallel)
{
  glm::dvec3 from;
  Camera camera = NamedViewCamera(view, width, height, from);
  camera.parallel = parallel;
  camera.focalPoint = bounds.Empty() ? glm::dvec3(0.0) : bounds.Centre();
  camera.position = camera.focalPoint + from;
  return FrameBounds(camera, bounds);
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
