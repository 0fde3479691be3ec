#pragma once
/// @file ImageIO.h
/// @brief Reading and writing image volumes and label maps with ITK (kept out of this header).
///
/// Formats: MetaImage (.mha/.mhd), NRRD (.nrrd/.nhdr), NIfTI (.nii/.nii.gz, qform/sform and
/// scl_slope/scl_inter honoured), GIPL (.gipl/.gipl.gz), VTK legacy structured points (.vtk), and
/// DICOM series (pass the folder). Any scalar pixel type.

#include <string>
#include <vector>

#include "LabelMap.h"
#include "Volume.h"
#include "segrc_logic_export.h"

namespace segrc
{

/// Reads a scalar volume. uint8, int16, uint16 and float32 pixels are kept as they are, without a
/// second copy of the buffer ITK decoded into; other types become float32. Throws segrc::Error,
/// naming the file, for a missing or unreadable file, an unknown format, a vector/RGB image or a
/// 4-D image with more than one volume.
/// Warnings (a header read in a repaired form, say) are appended to `warnings` when given.
SEGRC_LOGIC_EXPORT Volume ReadVolume(const std::string& path,
                                     std::vector<std::string>* warnings = nullptr);

/// Slices [begin, end) of a volume's third axis, for ReadVolumeSlices and ReadLabelLayers: what
/// one rank of a split study holds. begin == end == 0 means all of them.
struct SliceRange
{
  int begin = 0;
  int end = 0;
  bool All() const { return begin == 0 && end == 0; }
};

/// ReadVolume for some slices only: the volume's grid is those slices' part of the file's.
/// Uncompressed MetaImage (.mha/.mhd), NIfTI and raw NRRD files are read for those slices alone;
/// other formats are read whole and cut (the whole file's pixels are held while that lasts). Throws
/// as ReadVolume, and for slices the file does not have.
SEGRC_LOGIC_EXPORT Volume ReadVolumeSlices(const std::string& path,
                                           SliceRange slices,
                                           std::vector<std::string>* warnings = nullptr);

/// The grid an image file's header gives (validated), without reading its pixels; for a DICOM
/// folder, the series' (read whole).
SEGRC_LOGIC_EXPORT Grid ReadImageGrid(const std::string& path);

/// Where ReadLabelMap puts the label map.
struct LabelMapReadOptions
{
  /// The image grid to put the labels on. When the file's grid differs, the labels are resampled
  /// onto it (nearest neighbour, in physical space) with a warning; no overlap is an error.
  const Grid* imageGrid = nullptr;
  /// An ITK-SNAP label description file with names and colours; empty for the default palette.
  std::string descriptionPath;
  /// Only these slices of the image grid (which must then be given): the maps hold that part of
  /// it. A single-layer map on the image grid itself is read for those slices alone as
  /// ReadVolumeSlices reads; one on another grid, or a layered one, is read whole, placed and
  /// cut. The objects are those in the slices.
  SliceRange slices;
};

/// Reads a label map: integer pixels of any type in 0..65535, or floating-point pixels that are
/// all whole numbers in that range. Warnings (resampling, an empty map) are appended to `warnings`.
SEGRC_LOGIC_EXPORT LabelMap ReadLabelMap(const std::string& path,
                                         const LabelMapReadOptions& options,
                                         std::vector<std::string>& warnings);

/// Reads a label map as ReadLabelMap does, or a 3D Slicer segmentation (.seg.nrrd): its segment
/// table (Segment<N>_Name, _Color, _LabelValue, _Layer) names and colours the objects. A
/// single-layer file keeps its label values; a layered one (several components, segments that
/// may overlap) gives one map per layer, with each segment's label its position in the table
/// plus one, unique across layers. Memory: 2 bytes a voxel per map; layers that do not overlap
/// share one map. What decoding needs is checked against the memory limit before reading.
SEGRC_LOGIC_EXPORT std::vector<LabelMap> ReadLabelLayers(const std::string& path,
                                                         const LabelMapReadOptions& options,
                                                         std::vector<std::string>& warnings);

/// Registers ITK's image formats with ITK's global factory list. Every reader and writer here
/// does it first; a host that also calls ITK's own readers or writers may call it up front.
SEGRC_LOGIC_EXPORT void RegisterImageFormats();

/// Writes a volume or a label map in the format the file name's extension names.
SEGRC_LOGIC_EXPORT void WriteVolume(const Volume& volume, const std::string& path);
SEGRC_LOGIC_EXPORT void WriteLabelMap(const LabelMap& labels, const std::string& path);

} // namespace segrc
