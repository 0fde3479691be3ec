#include "ImageHeaderSupport.h"

#include <zlib.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "Error.h"
#include "FileChecks.h"

namespace segrc::itkbridge::headers
{

namespace fs = std::filesystem;

// A header text as a message quotes it: at most 60 characters, anything unprintable as '?'.
std::string Quote(const std::string& text)
{
  std::string shown = text.substr(0, 60);
  for (char& c : shown)
  {
    c = std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  }
  return "\"" + shown + (text.size() > 60 ? "..." : "") + "\"";
}

// The product of the sizes along the axes, each in 1..kMaxAxis, as a byte count of `typeSize`
// bytes per element; checked against the memory limit.
std::uint64_t PayloadBytes(const std::string& path,
                           const std::string& field,
                           const std::vector<std::int64_t>& sizes,
                           std::uint64_t typeSize)
{
  std::uint64_t bytes = typeSize;
  for (const std::int64_t n : sizes)
  {
    bytes = files::Multiply(path, field, bytes, static_cast<std::uint64_t>(n));
  }
  files::CheckPayloadSize(path, field, bytes);
  return bytes;
}

// A data file named by a header, relative to the header's folder.
std::string DataPath(const std::string& header, const std::string& name)
{
  const fs::path p(name);
  return p.is_absolute() ? name : (fs::path(header).parent_path() / p).string();
}

void CheckNoBinary(const std::string& path, const TextHeader& header)
{
  if (header.binaryAtLine > 0)
  {
    throw Error(path + ": header line " + std::to_string(header.binaryAtLine) +
                " holds a control character (binary data where the header should be: a "
                "damaged header?)");
  }
}

TextHeader ReadTextHeader(const std::string& path,
                          const std::function<bool(const std::string&)>& last,
                          bool blankEnds)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw Error(path + ": the file cannot be opened for reading (permissions?)");
  }
  TextHeader header;
  std::string line;
  while (std::getline(in, line))
  {
    header.bytes += line.size() + (in.eof() ? 0 : 1);
    if (header.bytes > kMaxHeaderBytes)
    {
      throw Error(path + ": the header is longer than " + std::to_string(kMaxHeaderBytes) +
                  " bytes without ending (not an image header, or a damaged one)");
    }
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    // A control character: binary data where a header line should be. The header stops here;
    // each format says what that means (a MetaImage header that lost its last line, say).
    for (const char c : line)
    {
      if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f)
      {
        header.binaryAtLine = header.lines.size() + 1;
        return header;
      }
    }
    if (line.size() > kMaxLine)
    {
      throw Error(path + ": header line " + std::to_string(header.lines.size() + 1) + " is " +
                  std::to_string(line.size()) + " characters long (at most " +
                  std::to_string(kMaxLine) + ")");
    }
    if (blankEnds && line.empty())
    {
      return header;
    }
    header.lines.push_back(line);
    if (last(line))
    {
      return header;
    }
  }
  return header;
}

// Counts whitespace-separated numbers in a text payload (encoding ascii/text).
std::uint64_t CountTextValues(const std::string& path, std::uint64_t offset, std::uint64_t enough)
{
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  std::uint64_t count = 0;
  bool inWord = false;
  char c = 0;
  while (count < enough && in.get(c))
  {
    const bool space = std::isspace(static_cast<unsigned char>(c)) || c == ',';
    if (!space && !inWord)
    {
      ++count;
    }
    inWord = !space;
  }
  return count;
}

std::vector<std::int64_t> AxisSizes(const std::string& path,
                                    const std::string& field,
                                    const std::vector<std::string>& words)
{
  std::vector<std::int64_t> sizes;
  for (const std::string& w : words)
  {
    sizes.push_back(files::Integer(path, field, w, 1, kMaxAxis));
  }
  return sizes;
}

void CheckRawPixels(const std::string& file,
                    std::uint64_t fileBytes,
                    std::uint64_t offset,
                    std::uint64_t bytes)
{
  files::CheckComplete(file, "pixel data", bytes, fileBytes > offset ? fileBytes - offset : 0);
}

void CheckCompressedPixels(const std::string& file,
                           std::uint64_t offset,
                           files::Wrapper wrapper,
                           std::uint64_t bytes)
{
  const std::uint64_t inflated = files::InflatedSize(file, offset, wrapper, bytes);
  files::CheckComplete(file, "compressed pixel data", bytes, inflated);
}

void CheckTextPixels(const std::string& file, std::uint64_t offset, std::uint64_t count)
{
  files::CheckComplete(file, "text pixel values", count, CountTextValues(file, offset, count));
}

void CheckWholeFile(const std::string& file, bool gz, std::uint64_t bytes)
{
  const std::uint64_t available =
    gz ? files::InflatedSize(file, 0, files::Wrapper::Gzip, bytes) : files::FileSize(file);
  files::CheckComplete(file, "pixel data", bytes, available);
}

void CheckHeadLength(const std::string& path,
                     const std::vector<std::uint8_t>& head,
                     const std::string& format,
                     std::size_t needed)
{
  if (head.size() < needed)
  {
    throw Error(path + ": the file is too short to hold a " + format + " header (" +
                std::to_string(head.size()) + " of " + std::to_string(needed) + " bytes)");
  }
}

void CheckFinite(const std::string& path, const std::string& field, double value)
{
  if (!std::isfinite(value))
  {
    throw Error(path + ": " + field + " holds " + std::to_string(value) +
                ", which is not a finite number");
  }
}

// The start of a file, decompressed when it is gzip-compressed.
std::vector<std::uint8_t> Head(const std::string& path, std::size_t bytes)
{
  std::vector<std::uint8_t> head(bytes, 0);
  int got = -1;
  if (gzFile in = gzopen(path.c_str(), "rb"))
  {
    // gzopen reads plain files transparently, so one call serves both.
    got = gzread(in, head.data(), static_cast<unsigned>(bytes));
    gzclose(in);
  }
  head.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
  return head;
}

} // namespace segrc::itkbridge::headers
