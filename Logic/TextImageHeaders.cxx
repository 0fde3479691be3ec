// The text image headers: MetaImage, NRRD and VTK structured points.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>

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

using Fields = std::map<std::string, std::string>;

const std::string* Find(const Fields& fields, const std::string& key)
{
  const auto it = fields.find(key);
  return it == fields.end() ? nullptr : &it->second;
}

// Header line `number` (counted from 1), "Key = Value", into `fields`.
void AddMetaField(const std::string& path,
                  const std::string& line,
                  std::size_t number,
                  Fields& fields)
{
  const auto eq = line.find('=');
  if (eq == std::string::npos)
  {
    // Binary bytes where a header line belongs: the ElementDataFile line (always the last)
    // was lost, and MetaIO would read the pixels as header text.
    throw Error(path +
                ": the MetaImage header has no ElementDataFile line, so it is not known "
                "where the pixels are (line " +
                std::to_string(number) + ", " + Quote(line) +
                ", is not \"Key = Value\"; damaged header?)");
  }
  const std::string key = Trim(line.substr(0, eq));
  // MetaIO copies every key, known or not, into a fixed 255-byte name field and each value
  // into a fixed array of 255 doubles, unchecked: a longer one overruns them (a fuzzer-found
  // crash). Real keys are under 30 characters and values a few hundred.
  if (key.size() > kMaxMetaKey || line.size() - eq - 1 > kMaxMetaValue)
  {
    throw Error(path + ": the MetaImage header's line " + std::to_string(number) + " has a " +
                (key.size() > kMaxMetaKey ? "key longer than " + std::to_string(kMaxMetaKey)
                                          : "value longer than " + std::to_string(kMaxMetaValue)) +
                " characters (damaged header?)");
  }
  if (!fields.emplace(key, Trim(line.substr(eq + 1))).second)
  {
    throw Error(path + ": the header gives " + key + " twice");
  }
}

// Every "Key = Value" line of the header, each key once; blank lines are skipped.
Fields ReadMetaFields(const std::string& path, const TextHeader& header)
{
  Fields fields;
  for (std::size_t n = 0; n < header.lines.size(); ++n)
  {
    if (!Trim(header.lines[n]).empty())
    {
      AddMetaField(path, header.lines[n], n + 1, fields);
    }
  }
  return fields;
}

void CheckMetaRequiredFields(const std::string& path, const Fields& fields)
{
  if (!Find(fields, "ElementDataFile"))
  {
    throw Error(path + ": the MetaImage header has no ElementDataFile line, so it is not known "
                       "where the pixels are (damaged header?)");
  }
  if (!Find(fields, "NDims") || !Find(fields, "DimSize") || !Find(fields, "ElementType"))
  {
    throw Error(path + ": the MetaImage header lacks NDims, DimSize or ElementType");
  }
}

// NDims and DimSize: the image's size along each of its 2 to 4 axes.
std::vector<std::int64_t> MetaSizes(const std::string& path, const Fields& fields)
{
  const auto dims = static_cast<std::size_t>(Integer(path, "NDims", *Find(fields, "NDims"), 1, 4));
  if (dims < 2)
  {
    throw Error(path + ": NDims = " + std::to_string(dims) + "; a 2-D or 3-D image is needed");
  }
  const std::vector<std::string> dimWords = Words(*Find(fields, "DimSize"));
  if (dimWords.size() != dims)
  {
    throw Error(path + ": DimSize holds " + std::to_string(dimWords.size()) +
                " sizes but NDims = " + std::to_string(dims));
  }
  return AxisSizes(path, "DimSize", dimWords);
}

std::uint64_t MetaChannels(const std::string& path, const Fields& fields)
{
  const std::string* c = Find(fields, "ElementNumberOfChannels");
  return c ? static_cast<std::uint64_t>(Integer(path, "ElementNumberOfChannels", *c, 1, 64)) : 1;
}

// The spacing, origin and orientation fields: `dims` numbers each (a matrix: dims x dims), the
// spacings positive.
void CheckMetaGeometry(const std::string& path, const Fields& fields, std::size_t dims)
{
  for (const char* key : { "ElementSpacing", "ElementSize" })
  {
    if (const std::string* v = Find(fields, key))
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
    if (const std::string* v = Find(fields, key))
    {
      Numbers(path, key, *v, dims);
    }
  }
  for (const char* key : { "TransformMatrix", "Rotation", "Orientation" })
  {
    if (const std::string* v = Find(fields, key))
    {
      Numbers(path, key, *v, dims * dims);
    }
  }
}

void CheckMetaBinaryData(const std::string& path, const Fields& fields)
{
  if (const std::string* binary = Find(fields, "BinaryData"); binary && !IsTrue(*binary))
  {
    throw Error(path + ": BinaryData = False (pixels as text) is not supported; save the "
                       "image with binary pixel data");
  }
}

// How the pixels are stored: compressed or not, and HeaderSize (-1: the file's last bytes).
struct MetaStorage
{
  bool compressed = false;
  std::int64_t headerSize = 0;
};

MetaStorage ReadMetaStorage(const std::string& path, const Fields& fields)
{
  MetaStorage storage;
  storage.compressed = Find(fields, "CompressedData") && IsTrue(*Find(fields, "CompressedData"));
  if (const std::string* h = Find(fields, "HeaderSize"))
  {
    storage.headerSize =
      Integer(path, "HeaderSize", *h, -1, std::numeric_limits<std::int32_t>::max());
  }
  if (const std::string* c = Find(fields, "CompressedDataSize"))
  {
    Integer(path, "CompressedDataSize", *c, 0, std::numeric_limits<std::int64_t>::max());
  }
  return storage;
}

// Where the pixels start: a file and the byte in it.
struct DataStart
{
  std::string file;
  std::uint64_t offset = 0;
};

// ElementDataFile: LOCAL (after the header) or one file beside the header.
DataStart MetaDataStart(const std::string& path,
                        const Fields& fields,
                        const TextHeader& header,
                        const MetaStorage& storage)
{
  const std::string& value = *Find(fields, "ElementDataFile");
  const std::vector<std::string> source = Words(value);
  if (source.empty())
  {
    throw Error(path + ": ElementDataFile is empty");
  }
  if (source.size() == 1 && source[0] == "LOCAL")
  {
    return { path, header.bytes };
  }
  if (source[0] == "LIST" || source.size() > 1 || source[0].find('%') != std::string::npos)
  {
    throw Error(path + ": ElementDataFile = " + Quote(value) +
                " (a list or pattern of slice files) is not supported; save the image as one "
                "file");
  }
  return { DataPath(path, source[0]),
           storage.headerSize > 0 ? static_cast<std::uint64_t>(storage.headerSize) : 0 };
}

// The pixel bytes the header claims against those the data file holds or decompresses to.
void CheckMetaPixels(const std::string& path,
                     const DataStart& data,
                     const MetaStorage& storage,
                     std::uint64_t bytes)
{
  const std::uint64_t fileBytes = files::FileSize(data.file);
  if (storage.compressed)
  {
    if (storage.headerSize < 0 || data.offset > fileBytes)
    {
      throw Error(path + ": HeaderSize does not fit compressed pixel data");
    }
    CheckCompressedPixels(data.file, data.offset, files::Wrapper::Zlib, bytes);
    return;
  }
  // HeaderSize = -1: the pixels are the last bytes of the file, so all of it counts.
  CheckRawPixels(data.file, fileBytes, storage.headerSize < 0 ? 0 : data.offset, bytes);
}

} // namespace

void CheckMetaImage(const std::string& path, const DecodingCost& decoding)
{
  const TextHeader header = ReadTextHeader(
    path,
    [](const std::string& line) { return Trim(line).rfind("ElementDataFile", 0) == 0; },
    false);
  const Fields fields = ReadMetaFields(path, header);
  CheckMetaRequiredFields(path, fields);
  const std::vector<std::int64_t> sizes = MetaSizes(path, fields);
  const std::uint64_t channels = MetaChannels(path, fields);
  CheckMetaGeometry(path, fields, sizes.size());
  CheckMetaBinaryData(path, fields);
  const std::string& type = *Find(fields, "ElementType");
  const std::uint64_t bytes =
    PayloadBytes(path, "DimSize", sizes, MetaTypeSize(path, type) * channels);
  CheckDecoding(
    path, decoding, { sizes, channels, MetaTypeSize(path, type), type == "MET_USHORT" });
  const MetaStorage storage = ReadMetaStorage(path, fields);
  CheckMetaPixels(path, MetaDataStart(path, fields, header, storage), storage, bytes);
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

// The "field: value" lines after the magic line, each field once, under its standard name;
// after "data file: LIST" the lines are the data files' names instead.
struct NrrdFields
{
  Fields fields;
  std::vector<std::string> following; // lines after "data file: LIST"
};

bool ListsDataFiles(const Fields& fields)
{
  const std::string* source = Find(fields, "data file");
  const std::vector<std::string> words = source ? Words(*source) : std::vector<std::string>{};
  return !words.empty() && words[0] == "LIST";
}

// A field under its standard name: the old spellings without spaces, as NRRD readers accept them.
std::string StandardNrrdField(const std::string& key)
{
  static const std::map<std::string, std::string> spellings = {
    { "datafile", "data file" },
    { "lineskip", "line skip" },
    { "byteskip", "byte skip" },
    { "blocksize", "block size" },
    { "spacedimension", "space dimension" },
    { "axismins", "axis mins" },
    { "axismaxs", "axis maxs" },
    { "spacedirections", "space directions" },
    { "centerings", "centers" },
    { "spaceunits", "space units" },
    { "spaceorigin", "space origin" },
    { "measurementframe", "measurement frame" },
  };
  const auto it = spellings.find(key);
  return it == spellings.end() ? key : it->second;
}

// NRRD readers take a field only when what it depends on came before it: the per-axis fields
// after "dimension", the space vectors and units after "space" (or "space dimension", never
// both), a data file pattern or list after "sizes". ITK's reader refuses such a header with
// "don't yet have a valid dimension", which names no field.
void CheckNrrdFieldOrder(const std::string& path,
                         const Fields& before,
                         const std::string& key,
                         const std::string& value)
{
  static const std::set<std::string> perAxis = { "sizes",     "spacings",  "thicknesses",
                                                 "axis mins", "axis maxs", "space directions",
                                                 "centers",   "kinds",     "labels",
                                                 "units" };
  static const std::set<std::string> perSpaceAxis = {
    "space directions", "space units", "space origin", "measurement frame"
  };
  const bool hasSpace = before.count("space") || before.count("space dimension");
  const auto after = [&](const char* needed)
  {
    return Error(path + ": the \"" + key + "\" field comes before \"" + needed +
                 "\", which NRRD readers need first (a damaged or hand-edited header?)");
  };
  if (perAxis.count(key) && !before.count("dimension"))
  {
    throw after("dimension");
  }
  if (perSpaceAxis.count(key) && !hasSpace)
  {
    throw after("space");
  }
  if ((key == "space" && before.count("space dimension")) ||
      (key == "space dimension" && before.count("space")))
  {
    throw Error(path + ": the header gives both \"space\" and \"space dimension\"; give one "
                       "(a space names its dimension)");
  }
  const std::vector<std::string> words =
    key == "data file" ? Words(value) : std::vector<std::string>{};
  const bool manyFiles =
    !words.empty() && (words[0] == "LIST" || value.find('%') != std::string::npos);
  if (manyFiles && !before.count("sizes"))
  {
    throw after("sizes");
  }
}

NrrdFields ReadNrrdFields(const std::string& path, const TextHeader& header)
{
  NrrdFields result;
  for (std::size_t n = 1; n < header.lines.size(); ++n)
  {
    const std::string& line = header.lines[n];
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    if (ListsDataFiles(result.fields))
    {
      result.following.push_back(line);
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
    const std::string key = StandardNrrdField(line.substr(0, colon));
    const std::string value = Trim(line.substr(colon + 1));
    CheckNrrdFieldOrder(path, result.fields, key, value);
    if (!result.fields.emplace(key, value).second)
    {
      throw Error(path + ": the header gives \"" + key + "\" twice");
    }
  }
  return result;
}

void CheckNrrdRequiredFields(const std::string& path, const Fields& fields)
{
  for (const char* required : { "dimension", "type", "sizes", "encoding" })
  {
    if (!fields.count(required))
    {
      throw Error(path + ": the NRRD header lacks the \"" + std::string(required) + "\" field");
    }
  }
}

// "dimension" and "sizes": the image's size along each axis.
std::vector<std::int64_t> NrrdSizes(const std::string& path, const Fields& fields)
{
  const auto dims =
    static_cast<std::size_t>(Integer(path, "dimension", fields.at("dimension"), 1, 16));
  const std::vector<std::string> sizeWords = Words(fields.at("sizes"));
  if (sizeWords.size() != dims)
  {
    throw Error(path + ": \"sizes\" holds " + std::to_string(sizeWords.size()) +
                " sizes but the dimension is " + std::to_string(dims));
  }
  return AxisSizes(path, "sizes", sizeWords);
}

// The per-axis numbers (nan allowed where an axis has none) and the space vectors: all finite.
void CheckNrrdGeometry(const std::string& path, const Fields& fields)
{
  for (const char* key : { "spacings", "thicknesses", "axis mins", "axis maxs" })
  {
    if (const std::string* value = Find(fields, key))
    {
      for (const std::string& w : Words(*value))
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
    if (const std::string* value = Find(fields, key))
    {
      CheckNrrdVectors(path, key, *value);
    }
  }
}

// The quoted values of "labels", "units" or "space units", counted: each in double quotes (\" for
// a quote inside one), apart by white space, nothing outside them.
std::size_t CountQuoted(const std::string& path, const std::string& key, const std::string& value)
{
  std::size_t count = 0;
  for (std::size_t i = value.find_first_not_of(" \t"); i != std::string::npos;
       i = value.find_first_not_of(" \t", i))
  {
    if (value[i] != '"')
    {
      throw Error(path + ": the \"" + key + "\" field holds " + Quote(value.substr(i)) +
                  " outside quotes; NRRD quotes each of its values");
    }
    for (++i; i < value.size() && value[i] != '"'; ++i)
    {
      if (value[i] == '\\' && i + 1 < value.size() && value[i + 1] == '"')
      {
        ++i; // an escaped quote, inside the value
      }
    }
    if (i == value.size())
    {
      throw Error(path + ": a quote in the \"" + key + "\" field is not closed");
    }
    ++i;
    ++count;
  }
  return count;
}

// One label and one unit per axis. (The space's units are one per space axis, which only the
// space's name gives; their quoting is checked.)
void CheckNrrdQuotedFields(const std::string& path, const Fields& fields, std::size_t axes)
{
  for (const char* key : { "labels", "units" })
  {
    const std::string* value = Find(fields, key);
    if (const std::size_t count = value ? CountQuoted(path, key, *value) : axes; count != axes)
    {
      throw Error(path + ": the \"" + key + "\" field holds " + std::to_string(count) +
                  " values, but the image has " + std::to_string(axes) + " axes");
    }
  }
  if (const std::string* value = Find(fields, "space units"))
  {
    CountQuoted(path, "space units", *value);
  }
}

// Multi-byte raw or gzip data is unreadable without its byte order.
void CheckNrrdEndian(const std::string& path, const Fields& fields, std::uint64_t typeSize)
{
  const std::string& encoding = fields.at("encoding");
  if (typeSize > 1 && !fields.count("endian") && (encoding == "raw" || encoding.find("gz") == 0))
  {
    throw Error(path + ": the NRRD header lacks \"endian\", which a " + fields.at("type") +
                " image needs");
  }
}

// "line skip" and "byte skip": what comes before the data in each data file (byte skip -1:
// the data are the file's last bytes).
struct NrrdSkips
{
  std::int64_t lines = 0;
  std::int64_t bytes = 0;
};

NrrdSkips ReadNrrdSkips(const std::string& path, const Fields& fields)
{
  NrrdSkips skips;
  if (const std::string* lines = Find(fields, "line skip"))
  {
    skips.lines = Integer(path, "line skip", *lines, 0, 1 << 20);
  }
  if (const std::string* bytes = Find(fields, "byte skip"))
  {
    skips.bytes = Integer(path, "byte skip", *bytes, -1, std::numeric_limits<std::int32_t>::max());
  }
  return skips;
}

// The files holding the data: those "data file" names, or this one after its header.
std::vector<DataStart> NrrdDataStarts(const std::string& path,
                                      const NrrdFields& header,
                                      std::uint64_t headerBytes)
{
  const std::string* source = Find(header.fields, "data file");
  if (!source)
  {
    return { { path, headerBytes } };
  }
  std::vector<DataStart> starts;
  for (const std::string& file : NrrdDataFiles(path, *source, header.following))
  {
    starts.push_back({ file, 0 }); // a detached header's data start at the top of each file
  }
  if (starts.empty())
  {
    throw Error(path + ": the \"data file\" list names no file");
  }
  return starts;
}
// Line skip: whole lines before the data (counted here as the bytes up to that newline).
std::uint64_t SkipLines(const std::string& file, std::uint64_t offset, std::int64_t lines)
{
  if (lines > 0)
  {
    std::ifstream in(file, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(offset));
    std::string skipped;
    for (std::int64_t l = 0; l < lines && std::getline(in, skipped); ++l)
    {
      offset += skipped.size() + 1;
    }
  }
  return offset;
}

// What each data file must hold, in the header's encoding.
struct NrrdPayload
{
  std::string encoding;
  std::uint64_t bytes = 0; // per data file
  std::uint64_t typeSize = 0;
  NrrdSkips skips;
};

// One data file's data from `offset` (after the skipped lines) against the payload.
void CheckNrrdData(const std::string& path,
                   const std::string& file,
                   std::uint64_t fileBytes,
                   std::uint64_t offset,
                   const NrrdPayload& payload)
{
  const std::string& encoding = payload.encoding;
  const auto byteSkip = static_cast<std::uint64_t>(payload.skips.bytes);
  if (encoding == "raw")
  {
    // Byte skip -1: the data are the file's last bytes, so all of it counts.
    CheckRawPixels(file, fileBytes, payload.skips.bytes < 0 ? 0 : offset + byteSkip, payload.bytes);
  }
  else if (encoding == "gz" || encoding == "gzip")
  {
    if (payload.skips.bytes < 0)
    {
      throw Error(path + ": \"byte skip: -1\" cannot be used with gzip encoding");
    }
    CheckCompressedPixels(file, offset, files::Wrapper::Gzip, payload.bytes + byteSkip);
  }
  else if (encoding == "ascii" || encoding == "text" || encoding == "txt")
  {
    CheckTextPixels(file, offset, payload.bytes / payload.typeSize);
  }
  else if (encoding == "hex")
  {
    // Two digits a byte; white space between them only makes the file longer.
    files::CheckComplete(
      file, "hex pixel data", 2 * payload.bytes, fileBytes > offset ? fileBytes - offset : 0);
  }
  else
  {
    throw Error(path + ": NRRD encoding " + Quote(encoding) +
                " is not supported (raw, gzip, ascii or hex)");
  }
}

// The data bytes the header claims, split equally over its data files.
std::uint64_t BytesPerFile(const std::string& path, std::uint64_t bytes, std::size_t fileCount)
{
  if (fileCount > 1 && bytes % fileCount != 0)
  {
    throw Error(path + ": " + std::to_string(fileCount) +
                " data files cannot hold equal parts of " + std::to_string(bytes) + " bytes");
  }
  return bytes / fileCount;
}

// A 4-D NRRD is read as a 3-D image with the first axis as its components (a .seg.nrrd's layers).
PixelLayout NrrdLayout(const std::vector<std::int64_t>& sizes,
                       const std::string& type,
                       std::uint64_t typeSize)
{
  PixelLayout layout;
  layout.grid = sizes;
  if (sizes.size() == 4)
  {
    layout.components = static_cast<std::uint64_t>(sizes[0]);
    layout.grid.erase(layout.grid.begin());
  }
  layout.typeSize = typeSize;
  layout.uint16 = typeSize == 2 && (type.rfind("u", 0) == 0);
  return layout;
}

} // namespace

void CheckNrrd(const std::string& path, const DecodingCost& decoding)
{
  const TextHeader header = ReadTextHeader(
    path, [](const std::string&) { return false; }, true);
  CheckNoBinary(path, header);
  if (header.lines.empty() || header.lines[0].rfind("NRRD000", 0) != 0)
  {
    throw Error(path + ": not a NRRD file (it should start with NRRD0001 ... NRRD0005)");
  }
  const NrrdFields nrrd = ReadNrrdFields(path, header);
  const Fields& fields = nrrd.fields;
  CheckNrrdRequiredFields(path, fields);
  const std::vector<std::int64_t> sizes = NrrdSizes(path, fields);
  CheckNrrdGeometry(path, fields);
  CheckNrrdQuotedFields(path, fields, sizes.size());
  NrrdPayload payload;
  payload.typeSize = NrrdTypeSize(path, fields.at("type"));
  const std::uint64_t bytes = PayloadBytes(path, "sizes", sizes, payload.typeSize);
  CheckDecoding(path, decoding, NrrdLayout(sizes, fields.at("type"), payload.typeSize));
  CheckNrrdEndian(path, fields, payload.typeSize);
  payload.skips = ReadNrrdSkips(path, fields);
  const std::vector<DataStart> data = NrrdDataStarts(path, nrrd, header.bytes);
  payload.encoding = fields.at("encoding");
  payload.bytes = BytesPerFile(path, bytes, data.size());
  for (const DataStart& start : data)
  {
    const std::uint64_t fileBytes = files::FileSize(start.file);
    const std::uint64_t offset = SkipLines(start.file, start.offset, payload.skips.lines);
    CheckNrrdData(path, start.file, fileBytes, offset, payload);
  }
}

std::optional<RawNrrdData> FindRawNrrdData(const std::string& path)
{
  // The header was checked when the file was opened; this reads it again for the data's place.
  const TextHeader header = ReadTextHeader(
    path, [](const std::string&) { return false; }, true);
  const NrrdFields nrrd = ReadNrrdFields(path, header);
  const Fields& fields = nrrd.fields;
  const std::vector<std::int64_t> sizes = NrrdSizes(path, fields);
  if (fields.at("encoding") != "raw" || sizes.size() != 3)
  {
    return std::nullopt;
  }
  const std::vector<DataStart> data = NrrdDataStarts(path, nrrd, header.bytes);
  if (data.size() != 1)
  {
    return std::nullopt;
  }
  RawNrrdData raw;
  raw.file = data[0].file;
  raw.typeSize = NrrdTypeSize(path, fields.at("type"));
  raw.bytes = PayloadBytes(path, "sizes", sizes, raw.typeSize);
  const std::string* endian = Find(fields, "endian");
  if (raw.typeSize > 1 && !(endian && (*endian == "big" || *endian == "little")))
  {
    return std::nullopt; // ITK's reader says what is wrong with it
  }
  raw.bigEndian = raw.typeSize > 1 && *endian == "big";
  const NrrdSkips skips = ReadNrrdSkips(path, fields);
  // Byte skip -1: the data are the file's last bytes.
  raw.offset = skips.bytes < 0 ? files::FileSize(raw.file) - raw.bytes
                               : SkipLines(raw.file, data[0].offset, skips.lines) +
                                   static_cast<std::uint64_t>(skips.bytes);
  return raw;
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

// Lines 1, 3 and 4: the magic line, ASCII or BINARY (returned) and the dataset type.
std::string ReadVtkImageFormat(const std::string& path, const TextHeader& header)
{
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
  return format;
}

// What the structured points header gives: the grid, the point count and the scalars' type.
struct VtkImageFields
{
  std::vector<std::int64_t> dims;
  std::int64_t points = -1;
  std::uint64_t typeSize = 0;
  std::uint64_t components = 1;
};

// One header line after line 4, split into words `w` (not empty).
void ReadVtkImageLine(const std::string& path,
                      const std::string& line,
                      const std::vector<std::string>& w,
                      VtkImageFields& fields)
{
  if (w[0] == "DIMENSIONS" && w.size() == 4)
  {
    const std::vector<std::int64_t> dims =
      AxisSizes(path, "DIMENSIONS", std::vector<std::string>(w.begin() + 1, w.end()));
    fields.dims.insert(fields.dims.end(), dims.begin(), dims.end());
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
    fields.points = Integer(path, "POINT_DATA", w[1], 1, std::numeric_limits<std::int64_t>::max());
  }
  else if (w[0] == "SCALARS" && (w.size() == 3 || w.size() == 4))
  {
    fields.typeSize = VtkTypeSize(path, w[2]);
    fields.components =
      w.size() == 4 ? static_cast<std::uint64_t>(Integer(path, "SCALARS", w[3], 1, 4)) : 1;
  }
  else if (w[0] != "LOOKUP_TABLE")
  {
    throw Error(path + ": unexpected header line " + Quote(line) +
                " in a VTK image (DIMENSIONS, SPACING, ORIGIN, POINT_DATA, SCALARS expected)");
  }
}

VtkImageFields ReadVtkImageFields(const std::string& path, const TextHeader& header)
{
  VtkImageFields fields;
  for (std::size_t n = 4; n < header.lines.size(); ++n)
  {
    const std::vector<std::string> w = Words(header.lines[n]);
    if (!w.empty())
    {
      ReadVtkImageLine(path, header.lines[n], w, fields);
    }
  }
  if (fields.dims.size() != 3 || fields.points < 0 || fields.typeSize == 0 ||
      header.lines.back().rfind("LOOKUP_TABLE", 0) != 0)
  {
    throw Error(path + ": the VTK image header is incomplete (it needs DIMENSIONS, POINT_DATA, "
                       "SCALARS and LOOKUP_TABLE)");
  }
  return fields;
}

} // namespace

void CheckVtkImage(const std::string& path, const DecodingCost& decoding)
{
  const TextHeader header = ReadTextHeader(
    path, [](const std::string& line) { return line.rfind("LOOKUP_TABLE", 0) == 0; }, false);
  CheckNoBinary(path, header);
  const std::string format = ReadVtkImageFormat(path, header);
  const VtkImageFields f = ReadVtkImageFields(path, header);
  const std::uint64_t bytes = PayloadBytes(path, "DIMENSIONS", f.dims, f.typeSize * f.components);
  CheckDecoding(path, decoding, { f.dims, f.components, f.typeSize, false });
  if (static_cast<std::uint64_t>(f.points) * f.typeSize * f.components != bytes)
  {
    throw Error(path + ": POINT_DATA " + std::to_string(f.points) + " does not match DIMENSIONS (" +
                std::to_string(f.dims[0] * f.dims[1] * f.dims[2]) + " points)");
  }
  if (format == "BINARY")
  {
    CheckRawPixels(path, files::FileSize(path), header.bytes, bytes);
  }
  else
  {
    CheckTextPixels(path, header.bytes, bytes / f.typeSize);
  }
}

} // namespace segrc::itkbridge::headers
