#pragma once
/// @file Study.h
/// @brief A study as the user names it: image, optional label map and vessel tree, loaded together.

#include <optional>
#include <string>
#include <vector>

#include "LabelMap.h"
#include "Phantom.h"
#include "Scene.h"
#include "Threshold.h"
#include "TubeTreeIO.h"
#include "VesselTree.h"
#include "Volume.h"
#include "segrc_logic_export.h"

namespace segrc
{

struct StudyFiles
{
  std::string image;
  std::string labels;            ///< optional
  std::string labelDescriptions; ///< optional ITK-SNAP label description file
  std::string tubes;             ///< optional .tre / .vtp / .vtk
  TubeReadOptions tubeOptions;   ///< voxelSizeInMm 0 means the image's smallest spacing
  /// Instead of a label map: one label object made from the image's intensities.
  std::optional<ThresholdSpec> threshold;
  /// Optional: the image the threshold reads (a level set, a probability map) instead of
  /// `image`; it must lie on the image's grid.
  std::string thresholdImage;
};

struct Study
{
  StudyFiles files;
  Volume image;
  LabelMap labels; ///< on the image grid (resampled if it was not); a layered file's first layer
  /// A layered segmentation's other layers (its segments may overlap those of `labels`).
  std::vector<LabelMap> moreLayers;
  VesselTree tubes;
  std::vector<std::string> warnings;
};

/// Loads every file named in `files`; throws segrc::Error naming the first bad file.
SEGRC_LOGIC_EXPORT Study LoadStudy(const StudyFiles& files);

/// LoadStudy for one rank of a split study: the image and label maps hold only slices
/// [begin, end) of the image's third axis (ReadVolumeSlices: an uncompressed MetaImage, a NIfTI or
/// a raw NRRD is read for them alone), their objects are those in the slices, and the tubes are all
/// there. A threshold, or a DICOM folder, needs the whole image: the study is loaded whole and cut.
/// `grid` gets the image file's whole grid. Throws as LoadStudy, and for slices the image does
/// not have.
SEGRC_LOGIC_EXPORT Study LoadStudySlices(const StudyFiles& files, int begin, int end, Grid& grid);

/// Every label layer of a study: none, `labels`, or `labels` and `moreLayers`.
SEGRC_LOGIC_EXPORT std::vector<const LabelMap*> LabelLayers(const Study& study);

/// The renderer's scene for a study: the image, the label map's objects with their boundary
/// voxels (extracted here), and one object per tube.
SEGRC_LOGIC_EXPORT Scene MakeScene(const Study& study);

/// Paths of the phantom's files in a folder, as WritePhantom writes them.
SEGRC_LOGIC_EXPORT StudyFiles PhantomFiles(const std::string& folder);

/// Writes the phantom as standard files (MetaImage image, NRRD label map, ITK-SNAP label
/// descriptions, .tre tubes) plus a text file describing each structure; returns their paths.
SEGRC_LOGIC_EXPORT StudyFiles WritePhantom(const Phantom& phantom, const std::string& folder);

} // namespace segrc
