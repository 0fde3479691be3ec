#pragma once
/// @file DataWindow.h
/// @brief Window/level from the data: robust percentiles of the intensities inside the drawn
/// objects, so that a first picture of a new scan is neither dim nor washed out.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "DisplayState.h"
#include "LabelMap.h"
#include "Scene.h"
#include "segrc_core_export.h"

namespace segrc
{

/// The grey mapping the data suggests and where it came from.
struct DataWindow
{
  double window = 1.0;
  double level = 0.5;
  double low = 0.0;  ///< the low percentile's intensity (black)
  double high = 1.0; ///< the high percentile's intensity (white)
  std::size_t samples = 0;
  /// True when the samples were the drawn objects' (label voxels and tube points); false when
  /// there were none and the whole image was used.
  bool fromObjects = false;
  /// True when the drawn objects' intensities were too alike to set a window (a one-point
  /// curve, a thousand copies of one point: they span two histogram bins or less), so the window
  /// is the whole image's percentile span, centred on them; `fromObjects` is then false, and
  /// `alikeSamples` and `alikeValue` (the level) say how many intensities there were and about
  /// what they were.
  bool objectsAlike = false;
  std::size_t alikeSamples = 0;
  double alikeValue = 0.0;
  /// True when the samples were the block's rays (ComputeBlockWindow): what a block picture
  /// shows, not the voxels.
  bool fromBlockRays = false;
};

/// The lowPercent..highPercent span of the intensities of the drawn label objects' voxels (all
/// of them, interior too) and the drawn tubes' centreline points (interpolated), or of the whole
/// image when nothing is drawn. One pass over the label map (or the image) and a 4096-bin
/// histogram over the image's range: the percentiles are exact to 1/4096 of that range.
/// `labels` holds the label map's layers (none, one, or a layered segmentation's several). When
/// the objects' intensities span two bins or less, the whole image's span, centred on them, is
/// used instead (a window of one intensity draws the picture black or white). The window is at
/// least DisplayLimits::kMinWindow.
SEGRC_CORE_EXPORT DataWindow ComputeDataWindow(const Scene& scene,
                                               const std::vector<const LabelMap*>& labels,
                                               double lowPercent = 1.0,
                                               double highPercent = 99.0);

/// The window of a block-mode picture, from what it shows: the lowPercent..highPercent span of
/// the values of the rays through the scene's whole image block along its three axes (each row's
/// maximum for MIP and alpha compositing, its minimum for MinIP), objects or not. A MIP shows the
/// brightest sample of each ray, so the voxels' own percentiles (mostly background in a head) would
/// put much of it at white. One pass over the image; the rays' values take 4 bytes each (nx*ny +
/// ny*nz + nx*nz of them). Non-finite voxels are skipped. The window is at least
/// DisplayLimits::kMinWindow.
SEGRC_CORE_EXPORT DataWindow ComputeBlockWindow(const Scene& scene,
                                                Compositing compositing,
                                                double lowPercent = 1.0,
                                                double highPercent = 99.0);

/// The histograms ComputeDataWindow takes its percentiles from, in kDataWindowBins bins over
/// `range`, for a study split into slabs: each rank counts the samples of its owned slices
/// [begin, end) of the scene's image (a tube point in the slice nearest to it) over the whole
/// image's range, and the ranks sum their counts. `objects` true counts the drawn objects'
/// samples, false every voxel of those slices. DataWindowFromCounts on the sums gives what
/// ComputeDataWindow gives one process holding the whole; the image's counts are needed only
/// when DataWindowNeedsImageCounts says so of the objects' sum (no object sample, or
/// intensities too alike), and may be empty otherwise.
constexpr std::size_t kDataWindowBins = 4096;
SEGRC_CORE_EXPORT std::vector<std::uint64_t> CountDataWindowSamples(
  const Scene& scene,
  const std::vector<const LabelMap*>& labels,
  Volume::Range range,
  int begin,
  int end,
  bool objects);
SEGRC_CORE_EXPORT bool DataWindowNeedsImageCounts(const std::vector<std::uint64_t>& objects,
                                                  Volume::Range range,
                                                  double lowPercent = 1.0,
                                                  double highPercent = 99.0);
SEGRC_CORE_EXPORT DataWindow DataWindowFromCounts(const std::vector<std::uint64_t>& objects,
                                                  const std::vector<std::uint64_t>& image,
                                                  Volume::Range range,
                                                  double lowPercent = 1.0,
                                                  double highPercent = 99.0);

/// ComputeBlockWindow for a study split into slabs. A rank's rows along x and y lie in its own
/// slices [begin, end) of the scene's image: CountBlockRows counts their extremes (over `range`,
/// the whole image's) and leaves in `columns` the extremes of its part of each row along z
/// (nx*ny; -inf where there is none for MIP and alpha, +inf for MinIP). The ranks reduce
/// `columns` elementwise (max, or min for MinIP), one rank adds them with CountBlockColumns,
/// the ranks sum their counts, and BlockWindowFromCounts gives what ComputeBlockWindow gives one
/// process holding the whole.
SEGRC_CORE_EXPORT std::vector<std::uint64_t> CountBlockRows(const Scene& scene,
                                                            Compositing compositing,
                                                            Volume::Range range,
                                                            int begin,
                                                            int end,
                                                            std::vector<float>& columns);
SEGRC_CORE_EXPORT void CountBlockColumns(const std::vector<float>& columns,
                                         Volume::Range range,
                                         std::vector<std::uint64_t>& counts);
SEGRC_CORE_EXPORT DataWindow BlockWindowFromCounts(const std::vector<std::uint64_t>& counts,
                                                   Volume::Range range,
                                                   double lowPercent = 1.0,
                                                   double highPercent = 99.0);

} // namespace segrc
