#pragma once
// Private to Logic: what the image header checks (ImageFileChecks.h) share: the bounds every
// header is held to, text and binary header reading, and one check per format.

#include <cstdint>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "DecodingBudget.h"
#include "FileChecks.h"

namespace segrc::itkbridge::headers
{

// Sizes along one axis and in all: enough for any real scanner, far below what overflows.
constexpr std::int64_t kMaxAxis = 1 << 20;
constexpr std::size_t kMaxHeaderBytes = 1 << 20;
constexpr std::size_t kMaxLine = 4000; // MetaIO and teem keep fields in fixed buffers

/// A header text as a message quotes it: at most 60 characters, anything unprintable as '?'.
std::string Quote(const std::string& text);

/// The product of the sizes along the axes as a byte count of `typeSize` bytes per element,
/// checked against the memory limit.
std::uint64_t PayloadBytes(const std::string& path,
                           const std::string& field,
                           const std::vector<std::int64_t>& sizes,
                           std::uint64_t typeSize);

/// A data file named by a header, relative to the header's folder.
std::string DataPath(const std::string& header, const std::string& name);

/// Text headers: the lines up to a terminating line, each at most kMaxLine characters.
struct TextHeader
{
  std::vector<std::string> lines;
  std::uint64_t bytes = 0;      ///< where the data starts (after the last header line's newline)
  std::size_t binaryAtLine = 0; ///< the line that held binary bytes, when the header ran into them
};

/// Reads lines until `last(line)` says the header ends (inclusive), or a blank line when
/// `blankEnds`, or binary bytes, or the end of the file.
TextHeader ReadTextHeader(const std::string& path,
                          const std::function<bool(const std::string&)>& last,
                          bool blankEnds);

/// Throws when the header ran into binary bytes.
void CheckNoBinary(const std::string& path, const TextHeader& header);

/// Counts whitespace- or comma-separated values from `offset`, stopping at `enough`.
std::uint64_t CountTextValues(const std::string& path, std::uint64_t offset, std::uint64_t enough);

/// Each word as a size along one axis, in 1..kMaxAxis; `field` names them in a message.
std::vector<std::int64_t> AxisSizes(const std::string& path,
                                    const std::string& field,
                                    const std::vector<std::string>& words);

// The data's extent against the file: each check throws when the file holds less than the
// header claims (files::CheckComplete says how much less).

/// `bytes` of plain pixel data from `offset` of `file`, which holds `fileBytes` bytes.
void CheckRawPixels(const std::string& file,
                    std::uint64_t fileBytes,
                    std::uint64_t offset,
                    std::uint64_t bytes);

/// A compressed stream from `offset` of `file` that must decompress to `bytes` of pixel data.
void CheckCompressedPixels(const std::string& file,
                           std::uint64_t offset,
                           files::Wrapper wrapper,
                           std::uint64_t bytes);

/// `count` text pixel values from `offset` of `file`.
void CheckTextPixels(const std::string& file, std::uint64_t offset, std::uint64_t count);

/// A header and its pixels in one file, gzip-compressed as a whole when `gz`: `bytes` in all,
/// counted from the file's (decompressed) start.
void CheckWholeFile(const std::string& file, bool gz, std::uint64_t bytes);

/// Throws when the start of a binary file is shorter than the `needed` bytes of its format's
/// header (`format` names it: "NIfTI", "GIPL").
void CheckHeadLength(const std::string& path,
                     const std::vector<std::uint8_t>& head,
                     const std::string& format,
                     std::size_t needed);

/// Binary headers, read field by field in either byte order.
struct BinaryHeader
{
  const std::uint8_t* bytes = nullptr;
  bool swap = false; ///< the file's byte order is not this machine's (little-endian assumed)

  std::uint64_t Unsigned(std::size_t offset, std::size_t size) const
  {
    std::uint64_t v = 0;
    for (std::size_t b = 0; b < size; ++b)
    {
      const std::size_t at = swap ? offset + size - 1 - b : offset + b;
      v |= static_cast<std::uint64_t>(bytes[at]) << (8 * b);
    }
    return v;
  }
  std::int64_t Signed16(std::size_t offset) const
  {
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(Unsigned(offset, 2)));
  }
  float Float(std::size_t offset) const
  {
    const auto bits = static_cast<std::uint32_t>(Unsigned(offset, 4));
    float f = 0;
    std::memcpy(&f, &bits, 4);
    return f;
  }
  double Double(std::size_t offset) const
  {
    const std::uint64_t bits = Unsigned(offset, 8);
    double d = 0;
    std::memcpy(&d, &bits, 8);
    return d;
  }
};

void CheckFinite(const std::string& path, const std::string& field, double value);

/// The start of a file, decompressed when it is gzip-compressed.
std::vector<std::uint8_t> Head(const std::string& path, std::size_t bytes);

// One check per format: the header's fields, what decoding the pixels will cost, and the pixel
// bytes it claims.
void CheckMetaImage(const std::string& path, const DecodingCost& decoding);
void CheckNrrd(const std::string& path, const DecodingCost& decoding);
void CheckVtkImage(const std::string& path, const DecodingCost& decoding);
void CheckNifti(const std::string& path, const DecodingCost& decoding);
void CheckGipl(const std::string& path, const DecodingCost& decoding);

/// Where a raw NRRD's pixels lie (one data file, attached or detached, after its line and byte
/// skips), so that some slices can be read alone: ITK's NRRD reader reads every slice. Empty
/// for another encoding, several data files or other than three axes. The file must have
/// passed CheckNrrd.
struct RawNrrdData
{
  std::string file;
  std::uint64_t offset = 0;   ///< of the first pixel in `file`
  std::uint64_t bytes = 0;    ///< of all the pixels
  std::uint64_t typeSize = 0; ///< bytes a value
  bool bigEndian = false;
};
std::optional<RawNrrdData> FindRawNrrdData(const std::string& path);

} // namespace segrc::itkbridge::headers
