#pragma once
// Private to Logic: what decoding a file's pixels will allocate, on top of the pixel bytes the
// file itself holds (a label map converted to 16 bits, one 16-bit map per layer of a Slicer
// segmentation, a resampled copy on the image grid). Each reader states its own cost, and the
// total is checked against the memory limit before the pixels are read or inflated, so a small
// gzip file cannot ask for gigabytes. The refusal names the file, what it would need and the
// limit.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace segrc::itkbridge
{

/// How a header lays out its pixels.
struct PixelLayout
{
  std::vector<std::int64_t> grid; ///< voxels along each axis of the image (not the layers)
  std::uint64_t components = 1;   ///< values per voxel (the layers of a .seg.nrrd)
  std::uint64_t typeSize = 1;     ///< bytes per value
  bool uint16 = false;            ///< the values are unsigned 16-bit (a label map takes them as is)

  std::uint64_t Voxels() const;
  std::uint64_t FileBytes() const { return Voxels() * components * typeSize; }
};

/// The bytes decoding allocates beyond the file's own pixel bytes; an empty one counts none.
using DecodingCost = std::function<std::uint64_t(const PixelLayout&)>;

/// The label maps' cost: 2 bytes a voxel a layer, nothing for a single 16-bit layer (adopted).
std::uint64_t LabelDecodingBytes(const PixelLayout& layout);

/// "1.5 GiB", "512 MiB", "7 KiB": a size as a message gives it.
std::string ReadableBytes(std::uint64_t bytes);

/// Throws segrc::Error unless the file's pixel bytes plus `extra` fit the memory limit: "P: needs
/// 48 GiB for 3 layers on a 1024x1024x1024 grid; the limit is 16 GiB".
/// `why` says what the extra bytes are for, when not only for decoding.
void CheckDecodingFits(const std::string& path,
                       const PixelLayout& layout,
                       std::uint64_t extra,
                       const std::string& why = "to decode them");

/// Checks the cost of `decoding` (if any) for `layout`.
void CheckDecoding(const std::string& path,
                   const DecodingCost& decoding,
                   const PixelLayout& layout);

} // namespace segrc::itkbridge
