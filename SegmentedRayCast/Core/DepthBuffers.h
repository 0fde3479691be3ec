#pragma once
/// @file DepthBuffers.h
/// @brief The modified z-buffer: which sphere each pixel's ray meets first, and where the owning
/// object ends along the ray.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "Camera.h"
#include "Geometry.h"
#include "Scene.h"
#include "segrc_core_export.h"

namespace segrc
{

/// Half the span a ray spends in a point's sphere of radius r, given the squared distance
/// `miss2` by which the ray misses its centre (miss2 <= r^2). Label spheres give the exact chord,
/// sqrt(r^2 - miss2); tube spheres give r, the segment of length 2r centred on the skeleton
/// point's depth along the ray (the paper's superficial sampling for tubes). The one place the
/// chord is written: the rasterizer's inner loop and SphereInterval both call it.
inline double ChordHalfLength(double miss2, double radius, bool tube)
{
  return tube ? radius : std::sqrt(std::max(0.0, radius * radius - miss2));
}

/// Where a ray (unit direction) crosses a point's sphere, in ray t: the centre's t plus and minus
/// ChordHalfLength. Empty when the ray passes farther than r from the centre.
SEGRC_CORE_EXPORT std::optional<Interval> SphereInterval(const Ray& ray,
                                                         const Sphere& sphere,
                                                         bool tube);

/// @brief Per-pixel buffers, one array each (structure of arrays), row-major with row 0 at the
/// bottom. `object` is -1 where no sphere covers the pixel; there `point` is 0 and the depths and
/// radius are undefined (Reset clears only the ids).
///
/// frontT: the ray parameter t (mm along the pixel's unit ray, not view depth) where the nearest
/// sphere begins, clipped to the clipping range; backT: the t where that sphere ends
/// (superficial) or the farthest end among the owning object's spheres (deep); point and radius:
/// the nearest sphere's point id and dilated radius. Memory: 28 bytes per pixel.
struct SEGRC_CORE_EXPORT DepthBuffers
{
  int width = 0;
  int height = 0;
  std::vector<double> frontT;
  std::vector<double> backT;
  std::vector<std::int32_t> object;
  std::vector<std::uint32_t> point;
  std::vector<float> radius;
  /// The pixels of every sphere's rectangle in the last RasterizeSpheres (a cap's, where it was
  /// bounded): the tests it could make, a measure of its work.
  std::size_t footprintPixels = 0;

  void Reset(int w, int h);
  std::size_t MemoryBytes() const;
};

/// Fills the buffers from the spheres, in parallel over fixed bands of rows. A pixel belongs to
/// the sphere with the smallest entry t; ties go to the smaller object index, then point id, so
/// the result does not depend on sphere order or thread count. In deep mode a second pass
/// extends `back` over all spheres of the owning object. `opaqueDepth`, when given, holds per
/// pixel the view depth of opaque geometry: nothing behind it is drawn or sampled.
///
/// With `capCulling` (the default) a large label sphere is scanned only over the pixels where it
/// can own a front, given its neighbouring spheres of the same radius (Sphere::frontNeighbours),
/// and set a deep back, given its own object's (Sphere::neighbours): about a voxel's worth of
/// pixels whatever the margin, where its footprint grows with the margin squared. The
/// buffers are the same either way; off is for the tests and the benchmark that show it.
/// `lattice` is the grid the label spheres' neighbour masks are on: the scene's label grid by
/// default, the cells' grid for coarse spheres (CoarseSpheres.h).
SEGRC_CORE_EXPORT void RasterizeSpheres(const Camera& camera,
                                        const Scene& scene,
                                        const std::vector<Sphere>& spheres,
                                        bool deep,
                                        const float* opaqueDepth,
                                        DepthBuffers& buffers,
                                        bool capCulling = true,
                                        const Grid* lattice = nullptr);

/// Block mode's buffers: every pixel whose ray (within the clipping range, and in front of any
/// opaque geometry) crosses the block of the grid's voxel centres is the block's (object
/// kBlockObject), from where the ray enters to where it leaves.
SEGRC_CORE_EXPORT void FillBlockBuffers(const Camera& camera,
                                        const Grid& grid,
                                        const float* opaqueDepth,
                                        DepthBuffers& buffers);

/// RasterizeSpheres' second deep pass alone, over buffers that already hold each pixel's owner
/// (object, front) and a back to start from: extends every owned pixel's back over `spheres` of
/// its owner. What a rank of a split study runs once the owners of all ranks are known
/// (PieceRenderer). Throws segrc::Error when the buffers do not match the camera.
SEGRC_CORE_EXPORT void ExtendDeepBacks(const Camera& camera,
                                       const Scene& scene,
                                       const std::vector<Sphere>& spheres,
                                       const float* opaqueDepth,
                                       DepthBuffers& buffers,
                                       bool capCulling = true);

} // namespace segrc
