// The text image headers: MetaImage, NRRD and VTK structured points.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "Error.h"
#include "FileChecks.h"
#include "ImageHeaderSupport.h"

namespace segrc::itkbridge::headers
{

namespace
{
using files::Integer;
using files::Number;
using files::Trim;
using files::Words;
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

} // namespace

namespace
{
constexpr std::size_t kMaxMetaKey = 64;
constexpr std::size_t kMaxMetaValue = 1024;
} // namespace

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
    // MetaIO copies every key, known or not, into a fixed 255-byte name field and each value
    // into a fixed array of 255 doubles, unchecked: a longer one overruns them (a fuzzer-found
    // crash). Real keys are under 30 characters and values a few hundred.
    if (key.size() > kMaxMetaKey || line.size() - eq - 1 > kMaxMetaValue)
    {
      throw Error(path + ": the MetaImage header's line " + std::to_string(n + 1) + " has a " +
                  (key.size() > kMaxMetaKey
                     ? "key longer than " + std::to_string(kMaxMetaKey)
                     : "value longer than " + std::to_string(kMaxMetaValue)) +
                  " characters (damaged header?)");
    }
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

namespace
{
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

} // namespace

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

namespace
{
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

} // namespace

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

} // namespace segrc::itkbridge::headers
