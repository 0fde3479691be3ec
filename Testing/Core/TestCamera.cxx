#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "Camera.h"
#include "Error.h"

using segrc::Camera;

namespace
{
Camera Oblique(bool parallel)
{
  Camera c;
  c.position = { 30, -40, 25 };
  c.focalPoint = { 1, 2, 3 };
  c.viewUp = { 0, 0, 1 };
  c.viewAngle = 40;
  c.parallel = parallel;
  c.parallelScale = 12;
  c.width = 200;
  c.height = 120;
  return c;
}
} // namespace

TEST(Camera, FocalPointProjectsToTheViewportCentre)
{
  for (const bool parallel : { false, true })
  {
    const Camera c = Oblique(parallel);
    const glm::dvec3 p = c.Project(c.focalPoint);
    EXPECT_NEAR(p.x, 100.0, 1e-9);
    EXPECT_NEAR(p.y, 60.0, 1e-9);
    EXPECT_NEAR(p.z, glm::distance(c.position, c.focalPoint), 1e-9);
  }
}

TEST(Camera, ViewAngleIsVerticalAndParallelScaleIsHalfHeight)
{
  Camera c = Oblique(false);
  const double d = glm::distance(c.position, c.focalPoint);
  // A point at the top edge of the view through the focal plane: tan(20 deg) * d above it.
  const glm::dvec3 top = c.focalPoint + std::tan(20.0 * M_PI / 180.0) * d * c.Up();
  EXPECT_NEAR(c.Project(top).y, 120.0, 1e-9);
  c.parallel = true;
  EXPECT_NEAR(c.Project(c.focalPoint + 12.0 * c.Up()).y, 120.0, 1e-9);
  EXPECT_NEAR(c.Project(c.focalPoint + 12.0 * (200.0 / 120.0) * c.Right()).x, 200.0, 1e-9);
  EXPECT_NEAR(c.PixelsPerMm(5.0), 60.0 / 12.0, 1e-12);
}

TEST(Camera, PixelRaysGoThroughTheirProjections)
{
  for (const bool parallel : { false, true })
  {
    const Camera c = Oblique(parallel);
    for (const glm::dvec3 w : { glm::dvec3(0, 0, 0), glm::dvec3(5, -3, 8), glm::dvec3(-4, 6, 1) })
    {
      const glm::dvec3 p = c.Project(w);
      const segrc::Ray ray = c.RayThrough(p.x, p.y);
      const double t = glm::dot(w - ray.origin, ray.direction);
      EXPECT_LT(glm::distance(ray.At(t), w), 1e-9);
      EXPECT_NEAR(glm::length(ray.direction), 1.0, 1e-12);
      EXPECT_NEAR(c.ViewDepth(w), p.z, 1e-9);
    }
  }
}

TEST(Camera, PixelCentresAndBottomLeftOrigin)
{
  Camera c = Oblique(true);
  const segrc::Ray r = c.PixelRay(0, 0);
  const glm::dvec3 p = c.Project(r.origin + 10.0 * r.direction);
  EXPECT_NEAR(p.x, 0.5, 1e-9);
  EXPECT_NEAR(p.y, 0.5, 1e-9);
  // Up in the image is the view-up side of the world.
  EXPECT_GT(glm::dot(c.PixelRay(100, 119).origin - c.PixelRay(100, 0).origin, c.viewUp), 0.0);
}

TEST(Camera, ValidateRejectsDegenerateCameras)
{
  Camera c = Oblique(false);
  EXPECT_NO_THROW(c.Validate());
  Camera same = c;
  same.position = same.focalPoint;
  EXPECT_THROW(same.Validate(), segrc::Error);
  Camera up = c;
  up.viewUp = c.focalPoint - c.position;
  EXPECT_THROW(up.Validate(), segrc::Error);
  Camera angle = c;
  angle.viewAngle = 180;
  EXPECT_THROW(angle.Validate(), segrc::Error);
  Camera clip = c;
  clip.clipFar = clip.clipNear;
  EXPECT_THROW(clip.Validate(), segrc::Error);
}
