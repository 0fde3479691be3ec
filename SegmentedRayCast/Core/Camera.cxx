#include "Camera.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "Error.h"

namespace segrc
{

namespace
{
constexpr double kPi = 3.14159265358979323846;

double TanHalfAngle(double degrees)
{
  return std::tan(0.5 * degrees * kPi / 180.0);
}
} // namespace

glm::dvec3 Camera::Forward() const
{
  return glm::normalize(focalPoint - position);
}

glm::dvec3 Camera::Right() const
{
  return glm::normalize(glm::cross(Forward(), viewUp));
}

glm::dvec3 Camera::Up() const
{
  return glm::cross(Right(), Forward());
}

ViewFrame::ViewFrame(const Camera& camera)
  : position(camera.position)
  , forward(camera.Forward())
  , right(camera.Right())
  , up(camera.Up())
  , parallel(camera.parallel)
  , width(camera.width)
  , height(camera.height)
{
  const double aspect = static_cast<double>(camera.width) / camera.height;
  halfHeight = camera.parallel ? camera.parallelScale : TanHalfAngle(camera.viewAngle);
  halfWidth = halfHeight * aspect;
}

Ray ViewFrame::RayThrough(double px, double py) const
{
  const double nx = 2.0 * px / width - 1.0;
  const double ny = 2.0 * py / height - 1.0;
  Ray ray;
  if (parallel)
  {
    ray.origin = position + (nx * halfWidth) * right + (ny * halfHeight) * up;
    ray.direction = forward;
  }
  else
  {
    ray.origin = position;
    ray.direction = glm::normalize(forward + (nx * halfWidth) * right + (ny * halfHeight) * up);
  }
  return ray;
}

glm::dvec3 ViewFrame::Project(const glm::dvec3& world) const
{
  const glm::dvec3 e = world - position;
  const double x = glm::dot(e, right);
  const double y = glm::dot(e, up);
  const double z = glm::dot(e, forward);
  double nx = 0.0;
  double ny = 0.0;
  if (parallel)
  {
    nx = x / halfWidth;
    ny = y / halfHeight;
  }
  else if (z > 0.0)
  {
    nx = x / (z * halfWidth);
    ny = y / (z * halfHeight);
  }
  return { (nx + 1.0) * 0.5 * width, (ny + 1.0) * 0.5 * height, z };
}

double ViewFrame::TAtDepth(const Ray& ray, double depth) const
{
  // Depth grows along the ray by dot(direction, forward) per unit of t; the origin sits at
  // depth 0 in both projections.
  return depth / glm::dot(ray.direction, forward);
}

Ray Camera::RayThrough(double px, double py) const
{
  return ViewFrame(*this).RayThrough(px, py);
}

double Camera::ViewDepth(const glm::dvec3& world) const
{
  return glm::dot(world - position, Forward());
}

glm::dvec3 Camera::Project(const glm::dvec3& world) const
{
  return ViewFrame(*this).Project(world);
}

double Camera::PixelsPerMm(double viewDepth) const
{
  if (parallel)
  {
    return 0.5 * height / parallelScale;
  }
  return 0.5 * height / (viewDepth * TanHalfAngle(viewAngle));
}

void Camera::Validate() const
{
  using L = CameraLimits;
  if (width <= 0 || height <= 0 || width > L::kMaxSide || height > L::kMaxSide ||
      static_cast<long>(width) * height > L::kMaxPixels)
  {
    throw Error("camera: the viewport is " + std::to_string(width) + "x" + std::to_string(height) +
                " pixels; it must be 1 to " + std::to_string(L::kMaxSide) +
                " pixels each way and at most " + std::to_string(L::kMaxPixels) +
                " pixels in all (4096x4096)");
  }
  for (const glm::dvec3& v : { position, focalPoint, viewUp })
  {
    if (!(std::abs(v.x) <= L::kMaxCoordinate && std::abs(v.y) <= L::kMaxCoordinate &&
          std::abs(v.z) <= L::kMaxCoordinate))
    {
      throw Error("camera: the position, focal point and view-up must be finite and within 1e8 mm");
    }
  }
  const glm::dvec3 d = focalPoint - position;
  if (!(glm::length(d) > 1e-9))
  {
    throw Error("camera: the position and the focal point must differ");
  }
  if (!(glm::length(glm::cross(glm::normalize(d), viewUp)) > 1e-9 * glm::length(viewUp)))
  {
    throw Error("camera: the view-up vector must not be parallel to the view direction");
  }
  if (parallel && !(parallelScale >= L::kMinParallelScale && parallelScale <= L::kMaxParallelScale))
  {
    throw Error("camera: the parallel scale must be 1e-4 to 1e7 mm (half the view's height)");
  }
  if (!parallel && !(viewAngle >= L::kMinViewAngle && viewAngle <= L::kMaxViewAngle))
  {
    throw Error("camera: the view angle must be 0.01 to 179 degrees");
  }
  if (!(clipNear >= 0.0 && clipFar > clipNear && std::isfinite(clipFar)))
  {
    throw Error("camera: the clipping range must satisfy 0 <= near < far");
  }
}

} // namespace segrc
