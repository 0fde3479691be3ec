#pragma once
// A brute-force renderer for small scenes, written from the method's definitions and sharing no
// code with the core's renderer beyond the data model: per pixel, every sphere is tested
// exactly, with no buffers, no bands and no footprints.

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "Renderer.h"

namespace segrc::test
{

struct ReferencePixel
{
  int object = -1;
  std::uint32_t point = 0;
  double depth = 0.0;       // view depth of the owner's front
  double value = 0.0;       // MIP / MinIP over the samples
  double sampleDepth = 0.0; // view depth of the sample that gave the value (the nearest of ties)
  glm::dvec3 sampleWorld{ 0.0 }; // where that sample lies (world mm)
  // Not drawn (object -1) where the owner's span misses the block of voxel centres; a span that
  // holds no step multiple is sampled once at its middle.
  std::size_t samples = 0;
};

/// MIP/MinIP only, stepped or (display.sampling Exact) exact by dense, refined sampling. The
/// reference finds each object's spheres itself: boundary voxels straight
/// from the label map by the paper's definition, tube points from the tree.
std::vector<ReferencePixel> ReferenceRender(const Scene& scene,
                                            const LabelMap& labels,
                                            const RenderSettings& settings);

/// MIP through the whole image block, every pixel whose ray meets it.
std::vector<double> ReferenceBlockMip(const Volume& image, const RenderSettings& settings);

} // namespace segrc::test
