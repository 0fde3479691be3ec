#include "DecodingBudget.h"

#include <limits>
#include <sstream>

#include "Error.h"
#include "FileChecks.h"

namespace segrc::itkbridge
{

namespace
{
// a + b, saturated: a sum past 64 bits is refused by the limit all the same.
std::uint64_t Add(std::uint64_t a, std::uint64_t b)
{
  return a > std::numeric_limits<std::uint64_t>::max() - b
           ? std::numeric_limits<std::uint64_t>::max()
           : a + b;
}

std::uint64_t Times(std::uint64_t a, std::uint64_t b)
{
  return b != 0 && a > std::numeric_limits<std::uint64_t>::max() / b
           ? std::numeric_limits<std::uint64_t>::max()
           : a * b;
}

std::string GridText(const std::vector<std::int64_t>& grid)
{
  std::string text;
  for (const std::int64_t n : grid)
  {
    text += (text.empty() ? "" : "x") + std::to_string(n);
  }
  return text;
}
} // namespace

std::uint64_t PixelLayout::Voxels() const
{
  std::uint64_t n = 1;
  for (const std::int64_t s : grid)
  {
    n = Times(n, static_cast<std::uint64_t>(s));
  }
  return n;
}

std::uint64_t LabelDecodingBytes(const PixelLayout& layout)
{
  if (layout.components == 1 && layout.uint16)
  {
    return 0;
  }
  return Times(Times(layout.Voxels(), layout.components), 2);
}

std::string ReadableBytes(std::uint64_t bytes)
{
  const char* units[] = { "bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB" };
  double value = static_cast<double>(bytes);
  int unit = 0;
  for (; value >= 1024.0 && unit < 6; ++unit)
  {
    value /= 1024.0;
  }
  std::ostringstream s;
  s.precision(value < 10.0 && unit > 0 ? 2 : 3);
  s << value << " " << units[unit];
  return s.str();
}

void CheckDecodingFits(const std::string& path,
                       const PixelLayout& layout,
                       std::uint64_t extra,
                       const std::string& why)
{
  const std::uint64_t needed =
    Add(Times(Times(layout.Voxels(), layout.components), layout.typeSize), extra);
  const std::uint64_t limit = files::MaxPayloadBytes();
  if (needed > limit)
  {
    const std::string layers =
      layout.components == 1 ? "one layer" : std::to_string(layout.components) + " layers";
    throw Error(path + ": needs " + ReadableBytes(needed) + " for " + layers + " on a " +
                GridText(layout.grid) + " grid (the file's " +
                ReadableBytes(Times(Times(layout.Voxels(), layout.components), layout.typeSize)) +
                " of voxels and " + ReadableBytes(extra) + " " + why + "); the limit is " +
                ReadableBytes(limit));
  }
}

void CheckDecoding(const std::string& path, const DecodingCost& decoding, const PixelLayout& layout)
{
  if (decoding)
  {
    CheckDecodingFits(path, layout, decoding(layout));
  }
}

} // namespace segrc::itkbridge
