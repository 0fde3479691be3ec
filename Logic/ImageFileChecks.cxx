#include "ImageFileChecks.h"

#include <zlib.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "Error.h"
#include "FileChecks.h"

namespace segrc::itkbridge
{

namespace
{
namespace fs = std::filesystem;
using files::Integer;
using files::Number;
using files::Words;

// Sizes along one axis and in all: enough for any real scanner, far below what overflows.
constexpr std::int64_t kMaxAxis = 1 << 20;
constexpr std::size_t kMaxHeaderBytes = 1 << 20;
constexpr std::size_t kMaxLine = 4000; // MetaIO and teem keep fields in fixed buffers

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

// ---------------------------------------------------------------------------------------------
// Text headers: the lines up to a terminating line, each at most kMaxLine characters.
struct TextHeader
{
  std::vector<std::string> lines;
  std::uint64_t bytes = 0;      // where the data starts (after the last header line's newline)
  std::size_t binaryAtLine = 0; // the line that held binary bytes, when the header ran into them
};

void CheckNoBinary(const std::string& path, const TextHeader& header)
{
  if (header.binaryAtLine > 0)
  {
    throw Error(path + ": header line " + std::to_string(header.binaryAtLine) +
                " holds a control character (binary data where the header should be: a "
                "damaged header?)");
  }
}

// Reads lines until `last(line)` says the header ends (inclusive), or a blank line when
// `blankEnds`, or the end of the file.
template<typename Last>
TextHeader ReadTextHeader(const std::string& path, Last last, bool blankEnds)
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

std::string Trim(const std::string& s)
{
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos)
  {
    return "";
  }
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

// ---------------------------------------------------------------------------------------------
// MetaImage (.mha/.mhd): "Key = Value" lines ending with ElementDataFile.
std::uint64_t MetaTypeSize(const std::string& path, const std::string& type)
{
  static const std::map<std::string, std::uint64_t> sizes = {
    { "MET_UCHAR", 1 },      { "MET_CHAR", 1 },      { "MET_USHORT", 2 }, { "MET_SHORT", 2 },
    { "MET_UINT", 4 },       { "MET_INT", 4 },       { "MET_ULONG", 4 },  { "MET_LONG", 4 },
    { "MET_ULONG_LONG", 8 }, { "MET_LONG_LONG", 8 }, { "MET_FLOAT", 4 },  { "MET_DOUBLE", 8 }
  };
  const auto it = sizes.find(type);
  if (it == sizes.end())
  {
    throw Error(path + ": ElementType " + Quote(type) +
                " is not a scalar MetaImage type (MET_UCHAR ... MET_DOUBLE)");
  }
  return it->second;
}

std::vector<double> Numbers(const std::string& path,
                            const std::string& field,
                            const std::string& value,
                            std::size_t count)
{
  const std::vector<std::string> words = Words(value);
  if (words.size() != count)
  {
    throw Error(path + ": " + field + " holds " + std::to_string(words.size()) + " values; " +
                std::to_string(count) + " are needed");
  }
  std::vector<double> numbers;
  for (const std::string& w : words)
  {
    numbers.push_back(Number(path, field, w));
  }
  return numbers;
}

bool IsTrue(const std::string& value)
{
  const std::string v = files::Lower(Trim(value));
  return v == "true" || v == "1" || v == "t";
}

void CheckMetaImage(const std::string& path)
{
  const TextHeader header = ReadTextHeader(
    path,
    [](const std::string& line) { return Trim(line).rfind("ElementDataFile", 0) == 0; },
    false);
  std::map<std::string, std::string> fields;
  for (std::size_t n = 0; n < header.lines.size(); ++n)
  {
    const std::string& line = header.lines[n];
    const auto eq = line.find('=');
    if (Trim(line).empty())
    {
      continue;
    }
    if (eq == std::string::npos)
    {
      // Binary bytes where a header line belongs: the ElementDataFile line (always the last)
      // was lost, and MetaIO would read the pixels as header text.
      throw Error(path +
                  ": the MetaImage header has no ElementDataFile line, so it is not known "
                  "where the pixels are (line " +
                  std::to_string(n + 1) + ", " + Quote(line) +
                  ", is not \"Key = Value\"; damaged header?)");
    }
    const std::string key = Trim(line.substr(0, eq));
    if (!fields.emplace(key, Trim(line.substr(eq + 1))).second)
    {
      throw Error(path + ": the header gives " + key + " twice");
    }
  }
  auto field = [&](const std::string& key) -> const std::string*
  {
    const auto it = fields.find(key);
    return it == fields.end() ? nullptr : &it->second;
  };
  if (!field("ElementDataFile"))
  {
    throw Error(path + ": the MetaImage header has no ElementDataFile line, so it is not known "
                       "where the pixels are (damaged header?)");
  }
  if (!field("NDims") || !field("DimSize") || !field("ElementType"))
  {
    throw Error(path + ": the MetaImage header lacks NDims, DimSize or ElementType");
  }
  const auto dims = static_cast<std::size_t>(Integer(path, "NDims", *field("NDims"), 1, 4));
  if (dims < 2)
  {
    throw Error(path + ": NDims = " + std::to_string(dims) + "; a 2-D or 3-D image is needed");
  }
  std::vector<std::int64_t> sizes;
  const std::vector<std::string> dimWords = Words(*field("DimSize"));
  if (dimWords.size() != dims)
  {
    throw Error(path + ": DimSize holds " + std::to_string(dimWords.size()) +
                " sizes but NDims = " + std::to_string(dims));
  }
  for (const std::string& w : dimWords)
  {
    sizes.push_back(Integer(path, "DimSize", w, 1, kMaxAxis));
  }
  std::uint64_t channels = 1;
  if (const std::string* c = field("ElementNumberOfChannels"))
  {
    channels = static_cast<std::uint64_t>(Integer(path, "ElementNumberOfChannels", *c, 1, 64));
  }
  for (const char* key : { "ElementSpacing", "ElementSize" })
  {
    if (const std::string* v = field(key))
    {
      for (const double s : Numbers(path, key, *v, dims))
      {
        if (!(s > 0.0))
        {
          throw Error(path + ": " + key + " holds " + std::to_string(s) +
                      "; spacings must be positive");
        }
      }
    }
  }
  for (const char* key : { "Offset", "Origin", "Position", "CenterOfRotation" })
  {
    if (const std::string* v = field(key))
    {
      Numbers(path, key, *v, dims);
    }
  }
  for (const char* key : { "TransformMatrix", "Rotation", "Orientation" })
  {
    if (const std::string* v = field(key))
    {
      Numbers(path, key, *v, dims * dims);
    }
  }
  if (const std::string* binary = field("BinaryData"); binary && !IsTrue(*binary))
  {
    throw Error(path + ": BinaryData = False (pixels as text) is not supported; save the "
                       "image with binary pixel data");
  }
  const std::uint64_t bytes =
    PayloadBytes(path, "DimSize", sizes, MetaTypeSize(path, *field("ElementType")) * channels);
  const bool compressed = field("CompressedData") && IsTrue(*field("CompressedData"));
  std::int64_t headerSize = 0;
  if (const std::string* h = field("HeaderSize"))
  {
    headerSize = Integer(path, "HeaderSize", *h, -1, std::numeric_limits<std::int32_t>::max());
  }
  if (const std::string* c = field("CompressedDataSize"))
  {
    Integer(path, "CompressedDataSize", *c, 0, std::numeric_limits<std::int64_t>::max());
  }

  const std::vector<std::string> source = Words(*field("ElementDataFile"));
  if (source.empty())
  {
    throw Error(path + ": ElementDataFile is empty");
  }
  std::vector<std::string> dataFiles;
  std::uint64_t dataOffset = 0;
  if (source.size() == 1 && source[0] == "LOCAL")
  {
    dataFiles.push_back(path);
    dataOffset = header.bytes;
  }
  else if (source[0] == "LIST" || source.size() > 1 || source[0].find('%') != std::string::npos)
  {
    throw Error(path + ": ElementDataFile = " + Quote(*field("ElementDataFile")) +
                " (a list or pattern of slice files) is not supported; save the image as one "
                "file");
  }
  else
  {
    dataFiles.push_back(DataPath(path, source[0]));
    dataOffset = headerSize > 0 ? static_cast<std::uint64_t>(headerSize) : 0;
  }
  const std::string& data = dataFiles.front();
  const std::uint64_t fileBytes = files::FileSize(data);
  if (compressed)
  {
    if (headerSize < 0 || dataOffset > fileBytes)
    {
      throw Error(path + ": HeaderSize does not fit compressed pixel data");
    }
    const std::uint64_t inflated =
      files::InflatedSize(data, dataOffset, files::Wrapper::Zlib, bytes);
    files::CheckComplete(data, "compressed pixel data", bytes, inflated);
    return;
  }
  // HeaderSize = -1: the pixels are the last bytes of the file.
  const std::uint64_t available =
    headerSize < 0 ? fileBytes : (fileBytes > dataOffset ? fileBytes - dataOffset : 0);
  files::CheckComplete(data, "pixel data", bytes, available);
}

// ---------------------------------------------------------------------------------------------
// NRRD (.nrrd/.nhdr): "NRRD000N", then "field: value" lines up to a blank line (attached data)
// or the end of the file (a detached header).
std::uint64_t NrrdTypeSize(const std::string& path, const std::string& type)
{
  static const std::map<std::string, std::uint64_t> sizes = {
    { "signed char", 1 },
    { "int8", 1 },
    { "int8_t", 1 },
    { "uchar", 1 },
    { "unsigned char", 1 },
    { "uint8", 1 },
    { "uint8_t", 1 },
    { "short", 2 },
    { "short int", 2 },
    { "signed short", 2 },
    { "signed short int", 2 },
    { "int16", 2 },
    { "int16_t", 2 },
    { "ushort", 2 },
    { "unsigned short", 2 },
    { "unsigned short int", 2 },
    { "uint16", 2 },
    { "uint16_t", 2 },
    { "int", 4 },
    { "signed int", 4 },
    { "int32", 4 },
    { "int32_t", 4 },
    { "uint", 4 },
    { "unsigned int", 4 },
    { "uint32", 4 },
    { "uint32_t", 4 },
    { "longlong", 8 },
    { "long long", 8 },
    { "long long int", 8 },
    { "signed long long", 8 },
    { "signed long long int", 8 },
    { "int64", 8 },
    { "int64_t", 8 },
    { "ulonglong", 8 },
    { "unsigned long long", 8 },
    { "unsigned long long int", 8 },
    { "uint64", 8 },
    { "uint64_t", 8 },
    { "float", 4 },
    { "double", 8 },
  };
  const auto it = sizes.find(type);
  if (it == sizes.end())
  {
    throw Error(path + ": NRRD type " + Quote(type) + " is not a supported scalar type");
  }
  return it->second;
}

// "(a,b,c)" vectors of a "space directions" or "space origin" field: every number finite.
void CheckNrrdVectors(const std::string& path, const std::string& field, const std::string& value)
{
  std::string numbers;
  for (const char c : value)
  {
    numbers += (c == '(' || c == ')' || c == ',') ? ' ' : c;
  }
  for (const std::string& w : Words(numbers))
  {
    if (w != "none")
    {
      Number(path, field, w);
    }
  }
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

// The data files a detached header names: one file, "LIST" (names on the following lines), or
// a pattern "fmt min max step [subdim]".
std::vector<std::string> NrrdDataFiles(const std::string& path,
                                       const std::string& value,
                                       const std::vector<std::string>& following)
{
  const std::vector<std::string> words = Words(value);
  if (words.empty())
  {
    throw Error(path + ": the \"data file\" field is empty");
  }
  std::vector<std::string> result;
  if (words[0] == "LIST")
  {
    for (const std::string& name : following)
    {
      if (!Trim(name).empty())
      {
        result.push_back(DataPath(path, Trim(name)));
      }
    }
    return result;
  }
  if (words.size() == 1)
  {
    return { DataPath(path, words[0]) };
  }
  if (words.size() < 4 || words.size() > 5 || words[0].find('%') == std::string::npos)
  {
    throw Error(path + ": the \"data file\" field " + Quote(value) +
                " is neither a file name, LIST nor \"format min max step\"");
  }
  const std::int64_t lo = Integer(path, "data file", words[1], -kMaxAxis, kMaxAxis);
  const std::int64_t hi = Integer(path, "data file", words[2], -kMaxAxis, kMaxAxis);
  const std::int64_t step = Integer(path, "data file", words[3], -kMaxAxis, kMaxAxis);
  if (step == 0 || (hi - lo) / step < 0)
  {
    throw Error(path + ": the \"data file\" pattern " + Quote(value) + " names no file");
  }
  // One %d (with optional flags and width) and nothing else that printf would interpret.
  const std::string& format = words[0];
  const auto percent = format.find('%');
  const auto d = format.find_first_not_of("0123456789", percent + 1);
  if (d == std::string::npos || format[d] != 'd' || format.find('%', d) != std::string::npos)
  {
    throw Error(path + ": the \"data file\" pattern " + Quote(format) + " must hold one %d");
  }
  for (std::int64_t i = lo; step > 0 ? i <= hi : i >= hi; i += step)
  {
    char name[kMaxLine + 32];
    std::snprintf(name, sizeof(name), format.c_str(), static_cast<int>(i));
    result.push_back(DataPath(path, name));
  }
  return result;
}

void CheckNrrd(const std::string& path)
{
  const TextHeader header = ReadTextHeader(
    path, [](const std::string&) { return false; }, true);
  CheckNoBinary(path, header);
  if (header.lines.empty() || header.lines[0].rfind("NRRD000", 0) != 0)
  {
    throw Error(path + ": not a NRRD file (it should start with NRRD0001 ... NRRD0005)");
  }
  std::map<std::string, std::string> fields;
  std::vector<std::string> following; // lines after "data file: LIST"
  for (std::size_t n = 1; n < header.lines.size(); ++n)
  {
    const std::string& line = header.lines[n];
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    const std::vector<std::string> source =
      fields.count("data file") ? Words(fields["data file"]) : std::vector<std::string>{};
    if (!source.empty() && source[0] == "LIST")
    {
      following.push_back(line);
      continue;
    }
    const auto colon = line.find(':');
    if (colon == std::string::npos)
    {
      throw Error(path + ": header line " + std::to_string(n + 1) + " (" + Quote(line) +
                  ") is not \"field: value\"; the NRRD header is damaged");
    }
    if (colon + 1 < line.size() && line[colon + 1] == '=')
    {
      continue; // a key/value pair: free text
    }
    std::string key = line.substr(0, colon);
    key = key == "datafile"   ? "data file"
          : key == "lineskip" ? "line skip"
          : key == "byteskip" ? "byte skip"
                              : key;
    if (!fields.emplace(key, Trim(line.substr(colon + 1))).second)
    {
      throw Error(path + ": the header gives \"" + key + "\" twice");
    }
  }
  for (const char* required : { "dimension", "type", "sizes", "encoding" })
  {
    if (!fields.count(required))
    {
      throw Error(path + ": the NRRD header lacks the \"" + std::string(required) + "\" field");
    }
  }
  const auto dims =
    static_cast<std::size_t>(Integer(path, "dimension", fields["dimension"], 1, 16));
  const std::vector<std::string> sizeWords = Words(fields["sizes"]);
  if (sizeWords.size() != dims)
  {
    throw Error(path + ": \"sizes\" holds " + std::to_string(sizeWords.size()) +
                " sizes but the dimension is " + std::to_string(dims));
  }
  std::vector<std::int64_t> sizes;
  for (const std::string& w : sizeWords)
  {
    sizes.push_back(Integer(path, "sizes", w, 1, kMaxAxis));
  }
  for (const char* key : { "spacings", "thicknesses", "axis mins", "axis maxs" })
  {
    if (fields.count(key))
    {
      for (const std::string& w : Words(fields[key]))
      {
        if (w != "nan" && w != "NaN")
        {
          Number(path, key, w);
        }
      }
    }
  }
  for (const char* key : { "space directions", "space origin", "measurement frame" })
  {
    if (fields.count(key))
    {
      CheckNrrdVectors(path, key, fields[key]);
    }
  }
  const std::uint64_t typeSize = NrrdTypeSize(path, fields["type"]);
  const std::uint64_t bytes = PayloadBytes(path, "sizes", sizes, typeSize);
  if (typeSize > 1 && !fields.count("endian") &&
      (fields["encoding"] == "raw" || fields["encoding"].find("gz") == 0))
  {
    throw Error(path + ": the NRRD header lacks \"endian\", which a " + fields["type"] +
                " image needs");
  }
  std::int64_t lineSkip = 0;
  std::int64_t byteSkip = 0;
  if (fields.count("line skip"))
  {
    lineSkip = Integer(path, "line skip", fields["line skip"], 0, 1 << 20);
  }
  if (fields.count("byte skip"))
  {
    byteSkip =
      Integer(path, "byte skip", fields["byte skip"], -1, std::numeric_limits<std::int32_t>::max());
  }

  std::vector<std::string> data;
  std::uint64_t start = 0;
  if (fields.count("data file"))
  {
    data = NrrdDataFiles(path, fields["data file"], following);
    if (data.empty())
    {
      throw Error(path + ": the \"data file\" list names no file");
    }
  }
  else
  {
    data.push_back(path);
    start = header.bytes;
  }
  const std::string encoding = fields["encoding"];
  if (data.size() > 1 && bytes % data.size() != 0)
  {
    throw Error(path + ": " + std::to_string(data.size()) +
                " data files cannot hold equal parts of " + std::to_string(bytes) + " bytes");
  }
  const std::uint64_t perFile = bytes / data.size();
  for (const std::string& file : data)
  {
    const std::uint64_t size = files::FileSize(file);
    std::uint64_t offset = file == path ? start : 0;
    // Line skip: whole lines before the data (counted here as the bytes up to that newline).
    if (lineSkip > 0)
    {
      std::ifstream in(file, std::ios::binary);
      in.seekg(static_cast<std::streamoff>(offset));
      std::string skipped;
      for (std::int64_t l = 0; l < lineSkip && std::getline(in, skipped); ++l)
      {
        offset += skipped.size() + 1;
      }
    }
    if (encoding == "raw")
    {
      const std::uint64_t available = byteSkip < 0
                                        ? size
                                        : (size > offset + static_cast<std::uint64_t>(byteSkip)
                                             ? size - offset - static_cast<std::uint64_t>(byteSkip)
                                             : 0);
      files::CheckComplete(file, "pixel data", perFile, available);
    }
    else if (encoding == "gz" || encoding == "gzip")
    {
      if (byteSkip < 0)
      {
        throw Error(path + ": \"byte skip: -1\" cannot be used with gzip encoding");
      }
      const std::uint64_t inflated = files::InflatedSize(
        file, offset, files::Wrapper::Gzip, perFile + static_cast<std::uint64_t>(byteSkip));
      files::CheckComplete(
        file, "compressed pixel data", perFile + static_cast<std::uint64_t>(byteSkip), inflated);
    }
    else if (encoding == "ascii" || encoding == "text" || encoding == "txt")
    {
      const std::uint64_t values = CountTextValues(file, offset, perFile / typeSize);
      files::CheckComplete(file, "text pixel values", perFile / typeSize, values);
    }
    else if (encoding == "hex")
    {
      // Two digits a byte; white space between them only makes the file longer.
      files::CheckComplete(file, "hex pixel data", 2 * perFile, size > offset ? size - offset : 0);
    }
    else
    {
      throw Error(path + ": NRRD encoding " + Quote(encoding) +
                  " is not supported (raw, gzip, ascii or hex)");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Binary headers, read field by field in either byte order.
struct BinaryHeader
{
  const std::uint8_t* bytes = nullptr;
  bool swap = false; // the file's byte order is not this machine's (little-endian assumed)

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

// NIfTI-1 and NIfTI-2 (.nii, .nii.gz, .hdr/.img): every header field ITK's reader uses.
std::uint64_t NiftiTypeSize(const std::string& path, std::int64_t datatype, std::int64_t bitpix)
{
  static const std::map<std::int64_t, std::uint64_t> bits = {
    { 2, 8 },   { 4, 16 },   { 8, 32 },   { 16, 32 },   { 64, 64 },
    { 256, 8 }, { 512, 16 }, { 768, 32 }, { 1024, 64 }, { 1280, 64 }
  };
  const auto it = bits.find(datatype);
  if (it == bits.end())
  {
    throw Error(path + ": NIfTI datatype " + std::to_string(datatype) +
                " is not a scalar type this reader takes (complex, RGB and vector images are not "
                "scalar volumes)");
  }
  if (static_cast<std::uint64_t>(bitpix) != it->second)
  {
    throw Error(path + ": NIfTI bitpix " + std::to_string(bitpix) + " does not match datatype " +
                std::to_string(datatype) + " (" + std::to_string(it->second) + " bits)");
  }
  return it->second / 8;
}

double TypeMaximum(std::int64_t datatype)
{
  switch (datatype)
  {
    case 2:
      return 255.0;
    case 256:
      return 128.0;
    case 4:
      return 32768.0;
    case 512:
      return 65535.0;
    case 8:
    case 768:
      return 4294967295.0;
    case 1024:
    case 1280:
      return 1.8446744073709552e19;
    default:
      return 1.0; // float types: the values themselves are checked after reading
  }
}

void CheckNifti(const std::string& path)
{
  const bool gz = files::EndsWith(path, ".gz");
  const std::vector<std::uint8_t> head = Head(path, 544);
  if (head.size() < 348)
  {
    throw Error(path + ": the file is too short to hold a NIfTI header (" +
                std::to_string(head.size()) + " of 348 bytes)");
  }
  BinaryHeader h{ head.data(), false };
  const std::uint64_t sizeofHdr = h.Unsigned(0, 4);
  h.swap = sizeofHdr != 348 && sizeofHdr != 540;
  const bool nifti2 = h.Unsigned(0, 4) == 540;
  if (h.Unsigned(0, 4) != 348 && !nifti2)
  {
    throw Error(path + ": sizeof_hdr is neither 348 (NIfTI-1) nor 540 (NIfTI-2)");
  }
  if (nifti2 && head.size() < 540)
  {
    throw Error(path + ": the file is too short to hold a NIfTI-2 header");
  }
  const std::size_t dimAt = nifti2 ? 16 : 40;
  const std::size_t dimSize = nifti2 ? 8 : 2;
  auto dimension = [&](std::size_t i)
  {
    const std::uint64_t raw = h.Unsigned(dimAt + dimSize * i, dimSize);
    return nifti2 ? static_cast<std::int64_t>(raw) : h.Signed16(dimAt + dimSize * i);
  };
  const std::int64_t ndim = dimension(0);
  if (ndim < 1 || ndim > 7)
  {
    throw Error(path + ": NIfTI dim[0] = " + std::to_string(ndim) + "; it must be 1 to 7");
  }
  std::vector<std::int64_t> sizes;
  for (std::int64_t d = 1; d <= ndim; ++d)
  {
    const std::int64_t n = dimension(static_cast<std::size_t>(d));
    if (n < 1 || n > kMaxAxis)
    {
      throw Error(path + ": NIfTI dim[" + std::to_string(d) + "] = " + std::to_string(n) +
                  "; sizes must be 1 to " + std::to_string(kMaxAxis));
    }
    sizes.push_back(n);
  }
  const std::int64_t datatype = static_cast<std::int64_t>(h.Unsigned(nifti2 ? 12 : 70, 2));
  const std::int64_t bitpix = static_cast<std::int64_t>(h.Unsigned(nifti2 ? 14 : 72, 2));
  const std::uint64_t bytes =
    PayloadBytes(path, "the NIfTI dim field", sizes, NiftiTypeSize(path, datatype, bitpix));

  // pixdim[1..ndim], vox_offset, scl_slope/inter, the quaternion and the sform rows.
  auto real = [&](std::size_t n1, std::size_t n2)
  { return nifti2 ? h.Double(n2) : static_cast<double>(h.Float(n1)); };
  const double voxOffset = nifti2
                             ? static_cast<double>(static_cast<std::int64_t>(h.Unsigned(168, 8)))
                             : static_cast<double>(h.Float(108));
  CheckFinite(path, "vox_offset", voxOffset);
  const double slope = real(112, 176);
  const double inter = real(116, 184);
  CheckFinite(path, "scl_slope", slope);
  CheckFinite(path, "scl_inter", inter);
  if (slope != 0.0 && std::abs(slope) * TypeMaximum(datatype) + std::abs(inter) >
                        static_cast<double>(std::numeric_limits<float>::max()))
  {
    throw Error(path + ": scl_slope " + std::to_string(slope) + " and scl_inter " +
                std::to_string(inter) + " scale this data type beyond the float range");
  }
  // The orientation: ITK takes an SVD of the sform or the qform matrix in float, which never
  // ends for entries whose squares overflow. Real transforms are rotations (|b|, |c|, |d| <= 1)
  // times spacings and offsets within the bounds every grid has (1e6 mm, 1e8 mm).
  auto bounded = [&](const std::string& field, double value, double bound)
  {
    CheckFinite(path, field, value);
    if (!(std::abs(value) <= bound))
    {
      throw Error(path + ": " + field + " holds " + FormatNumber(value) + "; at most " +
                  FormatNumber(bound) + " in magnitude is meaningful");
    }
    return value;
  };
  for (std::size_t q = 0; q < 6; ++q)
  {
    bounded(
      q < 3 ? "quatern_b/c/d" : "qoffset_x/y/z", real(256 + 4 * q, 352 + 8 * q), q < 3 ? 2.0 : 1e8);
  }
  for (std::int64_t d = 1; d <= std::min<std::int64_t>(ndim, 3); ++d)
  {
    bounded("pixdim[" + std::to_string(d) + "]",
            real(76 + 4 * static_cast<std::size_t>(d), 104 + 8 * static_cast<std::size_t>(d)),
            1e6);
  }
  const auto code = [&](std::size_t at1, std::size_t at2, const char* field)
  {
    const auto v = nifti2 ? static_cast<std::int64_t>(static_cast<std::int32_t>(h.Unsigned(at2, 4)))
                          : h.Signed16(at1);
    if (v < 0 || v > 5)
    {
      throw Error(path + ": " + field + " is " + std::to_string(v) + "; NIfTI defines 0 to 5");
    }
    return v;
  };
  code(252, 344, "qform_code");
  const std::int64_t sformCode = code(254, 348, "sform_code");
  std::array<std::array<double, 4>, 3> srow{};
  for (std::size_t r = 0; r < 3; ++r)
  {
    for (std::size_t c = 0; c < 4; ++c)
    {
      srow[r][c] = bounded("the sform (srow_x..srow_z)",
                           real(280 + 16 * r + 4 * c, 400 + 32 * r + 8 * c),
                           c < 3 ? 1e6 : 1e8);
    }
  }
  if (sformCode > 0)
  {
    for (std::size_t c = 0; c < 3; ++c)
    {
      const double norm = std::hypot(srow[0][c], srow[1][c], srow[2][c]);
      if (!(norm > 1e-6))
      {
        throw Error(path + ": the sform's column " + std::to_string(c + 1) +
                    " is (nearly) zero, so the voxel axes are undefined");
      }
    }
  }

  // Where the pixels are: after vox_offset in this file (.nii), or in the .img beside a .hdr.
  std::string data = path;
  if (files::EndsWith(path, ".hdr") || files::EndsWith(path, ".hdr.gz"))
  {
    data = path.substr(0, path.size() - (gz ? 7 : 4)) + (gz ? ".img.gz" : ".img");
  }
  const double minimumOffset = data == path ? (nifti2 ? 544.0 : 352.0) : 0.0;
  if (voxOffset < minimumOffset || voxOffset > 1e15)
  {
    throw Error(path + ": vox_offset " + std::to_string(voxOffset) +
                " lies outside the file (at least " +
                std::to_string(static_cast<int>(minimumOffset)) + ")");
  }
  const auto offset = static_cast<std::uint64_t>(voxOffset);
  const std::uint64_t available =
    gz ? files::InflatedSize(data, 0, files::Wrapper::Gzip, offset + bytes) : files::FileSize(data);
  files::CheckComplete(data, "pixel data", offset + bytes, available);
}

// GIPL (.gipl, .gipl.gz): a 256-byte big-endian header.
void CheckGipl(const std::string& path)
{
  const bool gz = files::EndsWith(path, ".gz");
  const std::vector<std::uint8_t> head = Head(path, 256);
  if (head.size() < 256)
  {
    throw Error(path + ": the file is too short to hold a GIPL header (" +
                std::to_string(head.size()) + " of 256 bytes)");
  }
  const BinaryHeader h{ head.data(), true };
  const std::uint64_t magic = h.Unsigned(252, 4);
  if (magic != 0xefffe9b0u && magic != 0x2ae389b8u)
  {
    throw Error(path + ": not a GIPL file (its magic number is missing)");
  }
  std::vector<std::int64_t> sizes;
  for (std::size_t d = 0; d < 4; ++d)
  {
    const auto n = static_cast<std::int64_t>(h.Unsigned(2 * d, 2));
    if (d < 3 && n < 1)
    {
      throw Error(path + ": GIPL size " + std::to_string(d + 1) + " is 0");
    }
    if (d == 3 && n > 1)
    {
      throw Error(path + ": the GIPL file holds " + std::to_string(n) +
                  " volumes; a single 3-D volume is needed");
    }
    sizes.push_back(std::max<std::int64_t>(1, n));
  }
  static const std::map<std::uint64_t, std::uint64_t> typeSizes = {
    { 1, 1 }, { 7, 1 }, { 8, 1 }, { 15, 2 }, { 16, 2 }, { 31, 4 }, { 32, 4 }, { 64, 4 }, { 65, 8 }
  };
  const std::uint64_t type = h.Unsigned(8, 2);
  const auto it = typeSizes.find(type);
  if (it == typeSizes.end())
  {
    throw Error(path + ": GIPL image type " + std::to_string(type) +
                " is not a scalar type this reader takes");
  }
  for (std::size_t d = 0; d < 3; ++d)
  {
    const double spacing = h.Float(10 + 4 * d);
    if (!(spacing > 0.0) || !std::isfinite(spacing))
    {
      throw Error(path + ": GIPL pixel size " + std::to_string(d + 1) + " is " +
                  std::to_string(spacing) + "; it must be positive and finite");
    }
    CheckFinite(path, "the GIPL origin", h.Double(204 + 8 * d));
  }
  const std::uint64_t bytes = PayloadBytes(path, "the GIPL sizes", sizes, it->second);
  const std::uint64_t available =
    gz ? files::InflatedSize(path, 0, files::Wrapper::Gzip, 256 + bytes) : files::FileSize(path);
  files::CheckComplete(path, "pixel data", 256 + bytes, available);
}

// VTK legacy structured points (.vtk): text header lines, then the scalars.
std::uint64_t VtkTypeSize(const std::string& path, const std::string& type)
{
  static const std::map<std::string, std::uint64_t> sizes = {
    { "unsigned_char", 1 }, { "char", 1 },         { "signed_char", 1 }, { "unsigned_short", 2 },
    { "short", 2 },         { "unsigned_int", 4 }, { "int", 4 },         { "unsigned_long", 8 },
    { "long", 8 },          { "float", 4 },        { "double", 8 }
  };
  const auto it = sizes.find(type);
  if (it == sizes.end())
  {
    throw Error(path + ": VTK scalar type " + Quote(type) + " is not supported");
  }
  return it->second;
}

void CheckVtkImage(const std::string& path)
{
  const TextHeader header = ReadTextHeader(
    path, [](const std::string& line) { return line.rfind("LOOKUP_TABLE", 0) == 0; }, false);
  CheckNoBinary(path, header);
  if (header.lines.size() < 4 || header.lines[0].rfind("# vtk DataFile", 0) != 0)
  {
    throw Error(path + ": not a VTK legacy file (it should start with \"# vtk DataFile\")");
  }
  const std::string format = Trim(header.lines[2]);
  if (format != "ASCII" && format != "BINARY")
  {
    throw Error(path + ": line 3 should say ASCII or BINARY, not " + Quote(format));
  }
  if (Words(header.lines[3]) != std::vector<std::string>{ "DATASET", "STRUCTURED_POINTS" })
  {
    throw Error(path + ": the VTK file is not an image (DATASET STRUCTURED_POINTS)");
  }
  std::vector<std::int64_t> dims;
  std::int64_t points = -1;
  std::uint64_t typeSize = 0;
  std::uint64_t components = 1;
  for (std::size_t n = 4; n < header.lines.size(); ++n)
  {
    const std::vector<std::string> w = Words(header.lines[n]);
    if (w.empty())
    {
      continue;
    }
    if (w[0] == "DIMENSIONS" && w.size() == 4)
    {
      for (std::size_t a = 1; a < 4; ++a)
      {
        dims.push_back(Integer(path, "DIMENSIONS", w[a], 1, kMaxAxis));
      }
    }
    else if ((w[0] == "SPACING" || w[0] == "ASPECT_RATIO" || w[0] == "ORIGIN") && w.size() == 4)
    {
      for (std::size_t a = 1; a < 4; ++a)
      {
        const double v = Number(path, w[0], w[a]);
        if (w[0] != "ORIGIN" && !(v > 0.0))
        {
          throw Error(path + ": " + w[0] + " must be positive");
        }
      }
    }
    else if (w[0] == "POINT_DATA" && w.size() == 2)
    {
      points = Integer(path, "POINT_DATA", w[1], 1, std::numeric_limits<std::int64_t>::max());
    }
    else if (w[0] == "SCALARS" && (w.size() == 3 || w.size() == 4))
    {
      typeSize = VtkTypeSize(path, w[2]);
      components =
        w.size() == 4 ? static_cast<std::uint64_t>(Integer(path, "SCALARS", w[3], 1, 4)) : 1;
    }
    else if (w[0] != "LOOKUP_TABLE")
    {
      throw Error(path + ": unexpected header line " + Quote(header.lines[n]) +
                  " in a VTK image (DIMENSIONS, SPACING, ORIGIN, POINT_DATA, SCALARS expected)");
    }
  }
  if (dims.size() != 3 || points < 0 || typeSize == 0 ||
      header.lines.back().rfind("LOOKUP_TABLE", 0) != 0)
  {
    throw Error(path + ": the VTK image header is incomplete (it needs DIMENSIONS, POINT_DATA, "
                       "SCALARS and LOOKUP_TABLE)");
  }
  const std::uint64_t bytes = PayloadBytes(path, "DIMENSIONS", dims, typeSize * components);
  if (static_cast<std::uint64_t>(points) * typeSize * components != bytes)
  {
    throw Error(path + ": POINT_DATA " + std::to_string(points) + " does not match DIMENSIONS (" +
                std::to_string(dims[0] * dims[1] * dims[2]) + " points)");
  }
  if (format == "BINARY")
  {
    const std::uint64_t size = files::FileSize(path);
    files::CheckComplete(path, "pixel data", bytes, size - std::min(size, header.bytes));
  }
  else
  {
    const std::uint64_t values = bytes / typeSize;
    files::CheckComplete(
      path, "text pixel values", values, CountTextValues(path, header.bytes, values));
  }
}

ImageFormat Sniff(const std::string& path)
{
  const std::vector<std::uint8_t> head = Head(path, 348);
  auto starts = [&](const char* magic)
  {
    const std::size_t n = std::strlen(magic);
    return head.size() >= n && std::memcmp(head.data(), magic, n) == 0;
  };
  if (starts("NRRD000"))
  {
    return ImageFormat::Nrrd;
  }
  if (starts("# vtk DataFile"))
  {
    return ImageFormat::VtkLegacy;
  }
  if (files::EndsWith(path, ".mha") || files::EndsWith(path, ".mhd"))
  {
    return ImageFormat::MetaImage;
  }
  if (files::EndsWith(path, ".gipl") || files::EndsWith(path, ".gipl.gz"))
  {
    return ImageFormat::Gipl;
  }
  if (files::EndsWith(path, ".nii") || files::EndsWith(path, ".nii.gz") ||
      files::EndsWith(path, ".hdr") || files::EndsWith(path, ".hdr.gz"))
  {
    return ImageFormat::Nifti;
  }
  if (files::EndsWith(path, ".nrrd") || files::EndsWith(path, ".nhdr"))
  {
    return ImageFormat::Nrrd; // named NRRD without the magic: CheckNrrd says so
  }
  if (files::EndsWith(path, ".vtk"))
  {
    return ImageFormat::VtkLegacy;
  }
  return ImageFormat::Other;
}
} // namespace

ImageFormat CheckImageFile(const std::string& path)
{
  const ImageFormat format = Sniff(path);
  switch (format)
  {
    case ImageFormat::MetaImage:
      CheckMetaImage(path);
      break;
    case ImageFormat::Nrrd:
      CheckNrrd(path);
      break;
    case ImageFormat::Nifti:
      CheckNifti(path);
      break;
    case ImageFormat::Gipl:
      CheckGipl(path);
      break;
    case ImageFormat::VtkLegacy:
      CheckVtkImage(path);
      break;
    case ImageFormat::Other:
      break;
  }
  return format;
}

const char* ItkReaderName(ImageFormat format)
{
  switch (format)
  {
    case ImageFormat::MetaImage:
      return "MetaImageIO";
    case ImageFormat::Nrrd:
      return "NrrdImageIO";
    case ImageFormat::Nifti:
      return "NiftiImageIO";
    case ImageFormat::Gipl:
      return "GiplImageIO";
    case ImageFormat::VtkLegacy:
      return "VTKImageIO";
    case ImageFormat::Other:
      break;
  }
  return "";
}

} // namespace segrc::itkbridge
