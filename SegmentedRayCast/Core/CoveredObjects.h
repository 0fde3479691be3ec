#pragma once
/// @file CoveredObjects.h
/// @brief Which drawn label objects a frame shows (almost) nowhere because other objects lie in
/// front of them: a label inside another (necrosis inside a tumour inside edema) owns no pixel in
/// superficial or deep mode, which is the method, but the user must be told why it is missing.

#include <cstddef>
#include <string>
#include <vector>

#include "Camera.h"
#include "Renderer.h"
#include "Scene.h"
#include "segrc_core_export.h"

namespace segrc
{

/// One visible label object that owns less than `kCoveredShare` of the pixels its boundary
/// voxels project to.
struct CoveredObject
{
  std::size_t object = 0;
  std::size_t ownPixels = 0;       ///< pixels of the frame it owns
  std::size_t footprintPixels = 0; ///< pixels its boundary voxels project to
  int coveredBy = -1;              ///< the object owning most of those pixels (-1: none)
  std::size_t coveredPixels = 0;   ///< how many of them it owns
};

/// An object owning less than this share of its footprint is reported.
constexpr double kCoveredShare = 0.05;

/// The covered label objects of a superficial or deep frame drawn with `camera` (none for the
/// block, which no object owns). One pass over the boundary voxels of the visible label objects.
SEGRC_CORE_EXPORT std::vector<CoveredObject> FindCoveredObjects(const Frame& frame,
                                                                const Scene& scene,
                                                                const Camera& camera);

/// "label 3 (necrosis) owns 6 of 19,228 drawn pixels: it lies inside label 1 (edema); hide label
/// 1 to see it".
SEGRC_CORE_EXPORT std::string DescribeCoveredObject(const CoveredObject& covered,
                                                    const Scene& scene,
                                                    std::size_t drawnPixels);

} // namespace segrc
