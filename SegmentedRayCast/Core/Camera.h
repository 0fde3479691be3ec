#pragma once
/// @file Camera.h
/// @brief A camera with vtkCamera's conventions, and the rays and projections it defines.

#include <glm/vec3.hpp>

#include "Geometry.h"
#include "segrc_core_export.h"

namespace segrc
{

struct Camera;

/// The camera's derived quantities, computed once per frame so that per-pixel rays and
/// per-point projections cost a few multiply-adds.
struct SEGRC_CORE_EXPORT ViewFrame
{
  explicit ViewFrame(const Camera& camera);
  Ray RayThrough(double px, double py) const;
  /// Pixel coordinates (x, y) and view depth (z), as Camera::Project.
  glm::dvec3 Project(const glm::dvec3& world) const;
  /// The ray parameter t where the ray reaches a view depth.
  double TAtDepth(const Ray& ray, double depth) const;

  glm::dvec3 position, forward, right, up;
  bool parallel;
  double halfWidth;  ///< at unit depth (perspective) or in mm (parallel): tan(angle/2)*aspect or
                     ///< scale*aspect
  double halfHeight; ///< tan(angle/2) or parallelScale
  int width, height;
};

/// What a camera may ask for (docs/UserGuide.md states these). The frame buffers cost 48 bytes a
/// pixel (MIP/MinIP), so the largest viewport needs about 810 MB.
struct CameraLimits
{
  static constexpr int kMaxSide = 8192;             ///< pixels along either axis
  static constexpr long kMaxPixels = 4096L * 4096L; ///< width x height
  static constexpr double kMinViewAngle = 0.01;     ///< degrees
  static constexpr double kMaxViewAngle = 179.0;    ///< degrees
  static constexpr double kMinParallelScale = 1e-4; ///< mm
  static constexpr double kMaxParallelScale = 1e7;  ///< mm
  static constexpr double kMaxCoordinate = 1e8;     ///< |position|, |focal point|, mm
};

/// @brief The camera, as vtkCamera defines it, plus the viewport size in pixels.
///
/// Perspective: rays leave `position`; `viewAngle` (degrees) is the vertical field of view.
/// Parallel: rays run along the direction of projection from the plane through `position`;
/// `parallelScale` is half the viewport height in mm. The clipping range holds the near and far
/// distances from `position` along the direction of projection, as in VTK.
///
/// Pixel (x, y) has x to the right and y upwards from the bottom-left corner (VTK display
/// coordinates); its ray goes through the pixel's centre (x + 0.5, y + 0.5).
struct SEGRC_CORE_EXPORT Camera
{
  glm::dvec3 position{ 0.0, 0.0, 1.0 };
  glm::dvec3 focalPoint{ 0.0, 0.0, 0.0 };
  glm::dvec3 viewUp{ 0.0, 1.0, 0.0 };
  double viewAngle = 30.0;
  bool parallel = false;
  double parallelScale = 1.0;
  double clipNear = 0.01;
  double clipFar = 1000.01;
  int width = 256;
  int height = 256;

  /// Unit direction of projection (from position towards the focal point).
  glm::dvec3 Forward() const;
  /// Unit screen axes in world space: right (+x) and up (+y), orthogonal to Forward().
  glm::dvec3 Right() const;
  glm::dvec3 Up() const;

  /// The ray through a point of the viewport given in pixel coordinates (pixel centres at +0.5).
  Ray RayThrough(double px, double py) const;
  Ray PixelRay(int x, int y) const { return RayThrough(x + 0.5, y + 0.5); }

  /// Depth of a world point along the direction of projection (mm; what the clipping range uses).
  double ViewDepth(const glm::dvec3& world) const;
  /// A world point's position in pixel coordinates (x, y) and its view depth (z). Under
  /// perspective, points at or behind the eye plane have z <= 0 and meaningless x, y.
  glm::dvec3 Project(const glm::dvec3& world) const;
  /// Pixels per mm at a given view depth (constant for parallel projection).
  double PixelsPerMm(double viewDepth) const;

  /// Throws segrc::Error for a degenerate camera (position on the focal point, view-up along the
  /// view direction, zero-size viewport, angle or scale out of range, bad clipping range).
  void Validate() const;
};

} // namespace segrc
