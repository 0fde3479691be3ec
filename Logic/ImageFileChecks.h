#pragma once
// Private to Logic: the checks of an image file that run before ITK reads a byte of it. ITK 5.2's
// readers abort, overflow buffers, hang or allocate gigabytes on some damaged headers (a NaN in a
// NIfTI sform, a MetaImage header without ElementDataFile, NDims = 1000000, a NRRD claiming
// 65535 x 65535 voxels over 100 bytes), and they zero-fill short pixel data without an error.
// So the project decides the format from the file's own bytes, parses the header itself, checks
// every field ITK will use, and checks the pixel bytes the header claims against the bytes the
// file holds (for compressed data: against what the stream really decompresses to). Only then is
// the matching ITK reader created.

#include <string>
#include <vector>

#include "DecodingBudget.h"

namespace segrc::itkbridge
{

enum class ImageFormat
{
  MetaImage,
  Nrrd,
  Nifti,
  Gipl,
  VtkLegacy,
  Other ///< none of the above: left to ITK's factory (a single DICOM file, say)
};

/// Decides the format of a file from its magic bytes (its name for MetaImage, which has none),
/// and checks its header and pixel byte count. Throws segrc::Error naming the file, the field
/// and the numbers involved. `decoding` is what the reader will allocate beyond the file's pixel
/// bytes: the sum is checked against the memory limit before the pixel data are looked at.
ImageFormat CheckImageFile(const std::string& path, const DecodingCost& decoding = {});

/// The name ITK's reader for the format has (as GetNameOfClass returns it); "" for Other.
const char* ItkReaderName(ImageFormat format);

} // namespace segrc::itkbridge
