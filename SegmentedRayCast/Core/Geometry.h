#pragma once
/// @file Geometry.h
/// @brief The basic geometric values the method passes around: a ray, a span along it, and a
/// point seen as a sphere. All of them live in world space (Grid.h: ITK's physical space, LPS for
/// medical images), in mm.

#include <cstdint>

#include <glm/vec3.hpp>

namespace segrc
{

/// A ray in world space: origin + t * direction, with direction of unit length (t in mm).
struct Ray
{
  glm::dvec3 origin{ 0.0 };
  glm::dvec3 direction{ 0.0, 0.0, -1.0 };
  glm::dvec3 At(double t) const { return origin + t * direction; }
};

/// A span of a ray, in its parameter t (mm along the ray), from lo to hi. A ray taken into index
/// space keeps its t (raycast::Block::Clip). A few users hold view depths (mm along the direction
/// of projection) in it instead, and say so where they do (Frame::cueRange).
struct Interval
{
  double lo = 0.0;
  double hi = 0.0;
};

/// A point seen as a sphere: world centre, radius (mm), owning object and the point's id there
/// (the voxel's linear index for labels, the point's index in the tube for tubes).
struct Sphere
{
  glm::dvec3 center{ 0.0 };
  double radius = 0.0;
  std::uint32_t object = 0;
  std::uint32_t point = 0;
  /// For a label sphere: which of the 26 neighbouring voxels (bit k for NeighbourOffset(k)) are
  /// boundary voxels of the same object, whose spheres have the same radius. The rasterizer uses
  /// it to bound where this sphere can set its object's deep back (BoundaryNeighbours; both are
  /// in Scene.h). 0 for tubes.
  std::uint32_t neighbours = 0;
  /// `neighbours` plus the neighbouring boundary voxels of other label objects that are drawn
  /// with the same radius (labels that touch): any sphere, of any object, that holds a sphere's
  /// entry point is entered first, so these bound where the sphere can own a front.
  std::uint32_t frontNeighbours = 0;
};

} // namespace segrc
