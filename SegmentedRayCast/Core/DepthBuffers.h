#pragma once
/// @file DepthBuffers.h
/// @brief The modified z-buffer: which sphere each pixel's ray meets first, and where the owning
/// object ends along the ray.

#include <cstdint>
#include <optional>
#include <vector>

#include "Camera.h"
#include "Scene.h"
#include "segrc_core_export.h"

namespace segrc
{

/// A span of a ray, in its parameter t (mm along the ray).
struct Interval
{
  double lo = 0.0;
  double hi = 0.0;
};

/// Where a ray crosses a point's sphere. Label spheres give the exact chord; tube spheres give the
/// segment of length 2r centred on the skeleton point's depth along the ray (the paper's
/// superficial sampling for tubes). Empty when the ray passes farther than r from the centre.
SEGRC_CORE_EXPORT std::optional<Interval> SphereInterval(const Ray& ray,
                                                         const Sphere& sphere,
                                                         bool tube);

/// @brief Per-pixel buffers, one array each (structure of arrays), row-major with row 0 at the
/// bottom. `object` is -1 where no sphere covers the pixel.
///
/// front: entry t of the nearest sphere (clipped to the clipping range); back: exit t of that
/// sphere (superficial) or the farthest exit among the owning object's spheres (deep); point and
/// radius: the nearest sphere's point id and dilated radius. Memory: 28 bytes per pixel.
struct SEGRC_CORE_EXPORT DepthBuffers
{
  int width = 0;
  int height = 0;
  std::vector<double> front;
  std::vector<double> back;
  std::vector<std::int32_t> object;
  std::vector<std::uint32_t> point;
  std::vector<float> radius;

  void Reset(int w, int h);
  std::size_t MemoryBytes() const;
};

/// Fills the buffers from the spheres, in parallel over fixed bands of rows. A pixel belongs to
/// the sphere with the smallest entry t; ties go to the smaller object index, then point id, so
/// the result does not depend on sphere order or thread count. In deep mode a second pass
/// extends `back` over all spheres of the owning object. `opaqueDepth`, when given, holds per
/// pixel the view depth of opaque geometry: nothing behind it is drawn or sampled.
SEGRC_CORE_EXPORT void RasterizeSpheres(const Camera& camera,
                                        const Scene& scene,
                                        const std::vector<Sphere>& spheres,
                                        bool deep,
                                        const float* opaqueDepth,
                                        DepthBuffers& buffers);

} // namespace segrc
