#pragma once
/// @file Threshold.h
/// @brief A label object made from the image itself: the voxels whose intensity lies in a range,
/// so that the method can be tried on any scan that has no segmentation yet.

#include <cstdint>
#include <string>

#include "LabelMap.h"
#include "Volume.h"
#include "segrc_core_export.h"

namespace segrc
{

struct ThresholdSpec
{
  double low = 0.0;
  double high = 0.0; ///< inclusive; +infinity for "LO and above"
  /// Keep only the largest 6-connected component (a vessel tree rather than every speck of
  /// bright noise).
  bool largestComponent = false;
};

/// Parses "LO" (LO and above) or "LO:HI"; throws segrc::Error naming `what` otherwise.
SEGRC_CORE_EXPORT ThresholdSpec ParseThreshold(const std::string& text, const std::string& what);

/// A label map on the image's grid with label 1 ("threshold LO..HI") where low <= value <= high;
/// non-finite voxels are never inside. Memory: 2 bytes a voxel, plus (largest component only) a
/// queue of 4 bytes per voxel of the largest component being filled. Throws segrc::Error when no
/// voxel is inside, naming the image's range.
SEGRC_CORE_EXPORT LabelMap ThresholdImage(const Volume& image, const ThresholdSpec& spec);

} // namespace segrc
