// VTK XML PolyData (.vtp), read by the project's own parser (see PolyLines.h for why). The file
// is XML up to an optional <AppendedData> section; each DataArray is ascii text, inline base64
// ("binary") or a block of the appended section, each binary block a header of UInt32 or UInt64
// words (the byte count, or for zlib-compressed data the block table) followed by the data.
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "Error.h"
#include "FileChecks.h"
#include "PolyLines.h"
#include "XmlElements.h"

namespace segrc
{

namespace
{

bool LookupType(const std::string& name, NumberType& info)
{
  static const std::map<std::string, NumberType> types = {
    { "Int8", { 1, 'i' } },    { "UInt8", { 1, 'u' } },  { "Int16", { 2, 'i' } },
    { "UInt16", { 2, 'u' } },  { "Int32", { 4, 'i' } },  { "UInt32", { 4, 'u' } },
    { "Int64", { 8, 'i' } },   { "UInt64", { 8, 'u' } }, { "Float32", { 4, 'f' } },
    { "Float64", { 8, 'f' } }, { "Char", { 1, 'i' } },   { "Int", { 4, 'i' } },
    { "Float", { 4, 'f' } },   { "Double", { 8, 'f' } },
  };
  const auto it = types.find(name);
  if (it == types.end())
  {
    return false;
  }
  info = it->second;
  return true;
}

int Base64Digit(char c)
{
  if (c >= 'A' && c <= 'Z')
    return c - 'A';
  if (c >= 'a' && c <= 'z')
    return c - 'a' + 26;
  if (c >= '0' && c <= '9')
    return c - '0' + 52;
  if (c == '+')
    return 62;
  if (c == '/')
    return 63;
  return -1;
}

// Decodes base64 (no white space in `chars`), stopping at padding.
std::string Base64(const std::string& path, const char* chars, std::size_t n)
{
  std::string out;
  out.reserve(n / 4 * 3 + 3);
  std::uint32_t group = 0;
  int bits = 0;
  for (std::size_t i = 0; i < n && chars[i] != '='; ++i)
  {
    const int d = Base64Digit(chars[i]);
    if (d < 0)
    {
      throw Error(path + ": binary array data holds a character that is not base64");
    }
    group = (group << 6) | static_cast<std::uint32_t>(d);
    bits += 6;
    if (bits >= 8)
    {
      bits -= 8;
      out += static_cast<char>((group >> bits) & 0xFF);
    }
  }
  return out;
}

// One binary block: its header words and the bytes after them.
struct Block
{
  std::vector<std::uint64_t> header;
  std::string data;
};

class VtpFile
{
public:
  explicit VtpFile(const std::string& path)
    : path_(path)
    , text_(files::ReadSmallFile(path, files::MaxPayloadBytes()))
  {
    const auto appended = text_.find("<AppendedData");
    xmlEnd_ = appended == std::string::npos ? text_.size() : appended;
    elements_ = ScanXml(path_, text_, xmlEnd_);
    if (appended != std::string::npos)
    {
      const auto close = text_.find('>', appended);
      const auto underscore = close == std::string::npos ? close : text_.find('_', close);
      if (underscore == std::string::npos)
      {
        throw Error(path_ + ": the AppendedData section has no '_' where its data starts");
      }
      const std::string tag = text_.substr(appended, close - appended);
      appendedBase64_ = tag.find("base64") != std::string::npos;
      appendedStart_ = underscore + 1;
    }
    const XmlElement* root = Child(-1, "VTKFile");
    if (!root || Attribute(*root, "type") != "PolyData")
    {
      throw Error(path_ + ": not a VTK XML PolyData file (<VTKFile type=\"PolyData\">)");
    }
    swap_ = Attribute(*root, "byte_order") == "BigEndian";
    const std::string header = Attribute(*root, "header_type");
    if (!header.empty() && header != "UInt32" && header != "UInt64")
    {
      throw Error(path_ + ": header_type \"" + header.substr(0, 40) + "\" is not UInt32 or UInt64");
    }
    word_ = header == "UInt64" ? 8 : 4;
    const std::string compressor = Attribute(*root, "compressor");
    if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
    {
      throw Error(path_ + ": compressor \"" + compressor.substr(0, 40) +
                  "\" is not supported; save the file uncompressed or with zlib");
    }
    compressed_ = !compressor.empty();
    root_ = static_cast<int>(root - elements_.data());
  }

  PolyLines Read()
  {
    PolyLines poly;
    const XmlElement* data = Child(root_, "PolyData");
    if (!data)
    {
      throw Error(path_ + ": the file has no <PolyData> element");
    }
    bool first = true;
    for (std::size_t p = 0; p < elements_.size(); ++p)
    {
      if (elements_[p].parent == Index(data) && elements_[p].name == "Piece")
      {
        ReadPiece(static_cast<int>(p), poly, first);
        first = false;
      }
    }
    CheckLineIds(poly, path_);
    return poly;
  }

private:
  int Index(const XmlElement* e) const { return static_cast<int>(e - elements_.data()); }

  const XmlElement* Child(int parent,
                          const std::string& name,
                          const std::string& attributeName = "",
                          const std::string& attributeValue = "") const
  {
    for (const XmlElement& e : elements_)
    {
      if (e.parent == parent && e.name == name &&
          (attributeName.empty() || Attribute(e, attributeName) == attributeValue))
      {
        return &e;
      }
    }
    return nullptr;
  }

  static std::string Attribute(const XmlElement& e, const std::string& key)
  {
    const auto it = e.attributes.find(key);
    return it == e.attributes.end() ? "" : it->second;
  }

  std::int64_t Count(const XmlElement& e, const std::string& key) const
  {
    const std::string value = Attribute(e, key);
    return value.empty()
             ? 0
             : files::Integer(
                 path_, key, value, 0, static_cast<std::int64_t>(files::MaxPayloadBytes() / 8));
  }

  void ReadPiece(int piece, PolyLines& poly, bool first)
  {
    const XmlElement& e = elements_[static_cast<std::size_t>(piece)];
    const auto points = static_cast<std::size_t>(Count(e, "NumberOfPoints"));
    const auto lines = static_cast<std::size_t>(Count(e, "NumberOfLines"));
    const auto base = static_cast<std::int64_t>(poly.points.size());
    if (points > 0)
    {
      ReadPiecePoints(piece, points, poly);
    }
    if (lines > 0)
    {
      ReadPieceLines(piece, lines, points, base, poly);
    }
    ReadPointData(piece, points, poly, first);
  }

  void ReadPiecePoints(int piece, std::size_t points, PolyLines& poly)
  {
    const XmlElement* holder = Child(piece, "Points");
    const XmlElement* array = holder ? Child(Index(holder), "DataArray") : nullptr;
    if (!array)
    {
      throw Error(path_ + ": a piece with " + std::to_string(points) + " points has no <Points>");
    }
    const std::vector<double> xyz = Decode(*array, "the points", points * 3);
    for (std::size_t i = 0; i < points; ++i)
    {
      poly.points.push_back({ xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2] });
    }
  }

  // The piece's `lines` lines, their ids (into its `points` points) moved on by `base`, the
  // points of the pieces before it.
  void ReadPieceLines(int piece,
                      std::size_t lines,
                      std::size_t points,
                      std::int64_t base,
                      PolyLines& poly)
  {
    const XmlElement* holder = Child(piece, "Lines");
    const XmlElement* offsets =
      holder ? Child(Index(holder), "DataArray", "Name", "offsets") : nullptr;
    const XmlElement* connectivity =
      holder ? Child(Index(holder), "DataArray", "Name", "connectivity") : nullptr;
    if (!offsets || !connectivity)
    {
      throw Error(path_ + ": a piece with " + std::to_string(lines) +
                  " lines lacks their connectivity or offsets array");
    }
    const std::vector<double> ends = Decode(*offsets, "the line offsets", lines);
    const double total = ends.back();
    if (!(total >= 0 && total <= 8.0 * static_cast<double>(text_.size()) + 8))
    {
      throw Error(path_ + ": the line offsets end at " + FormatNumber(total) +
                  ", more point ids than the file can hold");
    }
    const std::vector<double> ids =
      Decode(*connectivity, "the line connectivity", static_cast<std::size_t>(total));
    double begin = 0;
    for (const double end : ends)
    {
      if (!(end >= begin && end <= total))
      {
        throw Error(path_ + ": the line offsets are not increasing (" + FormatNumber(end) +
                    " after " + FormatNumber(begin) + ")");
      }
      std::vector<std::int64_t> line;
      for (auto k = static_cast<std::size_t>(begin); k < static_cast<std::size_t>(end); ++k)
      {
        if (!(ids[k] >= 0.0 && ids[k] < static_cast<double>(points)))
        {
          throw Error(path_ + ": line " + std::to_string(poly.lines.size()) + " names point " +
                      FormatNumber(ids[k]) + ", but its piece has " + std::to_string(points) +
                      " points");
        }
        line.push_back(static_cast<std::int64_t>(ids[k]) + base);
      }
      poly.lines.push_back(std::move(line));
      begin = end;
    }
  }

  void ReadPointData(int piece, std::size_t points, PolyLines& poly, bool first)
  {
    const XmlElement* holder = Child(piece, "PointData");
    std::map<std::string, std::vector<double>> found;
    for (std::size_t a = 0; holder && a < elements_.size(); ++a)
    {
      const XmlElement& array = elements_[a];
      if (array.parent != Index(holder) || array.name != "DataArray")
      {
        continue;
      }
      const std::string name = Attribute(array, "Name");
      const std::string components = Attribute(array, "NumberOfComponents");
      NumberType type{};
      if (!LookupType(Attribute(array, "type"), type))
      {
        poly.otherArrays.push_back(name + " (" + Attribute(array, "type").substr(0, 20) + ")");
        continue;
      }
      if (!components.empty() && components != "1")
      {
        poly.otherArrays.push_back(name + " (" + components.substr(0, 10) + " components)");
        continue;
      }
      found[name] = Decode(array, "point array " + name.substr(0, 60), points);
    }
    if (first)
    {
      poly.pointArrays = std::move(found);
      return;
    }
    for (auto it = poly.pointArrays.begin(); it != poly.pointArrays.end();)
    {
      const auto more = found.find(it->first);
      if (more == found.end())
      {
        poly.otherArrays.push_back(it->first + " (not in every piece)");
        it = poly.pointArrays.erase(it);
        continue;
      }
      it->second.insert(it->second.end(), more->second.begin(), more->second.end());
      ++it;
    }
  }

  // The array's `count` values as doubles, whatever its format.
  std::vector<double> Decode(const XmlElement& array, const std::string& what, std::size_t count)
  {
    NumberType type{};
    if (!LookupType(Attribute(array, "type"), type))
    {
      throw Error(path_ + ": " + what + " are of type \"" + Attribute(array, "type").substr(0, 20) +
                  "\"; a number type (Int8 ... Float64) is needed");
    }
    files::CheckPayloadSize(path_, what, files::Multiply(path_, what, count, type.size));
    const std::string format = Attribute(array, "format");
    if (format == "ascii" || format.empty())
    {
      return DecodeAscii(array, what, count);
    }
    return DecodeBinary(ReadBlock(array, format, what), type, what, count);
  }

  std::vector<double> DecodeAscii(const XmlElement& array,
                                  const std::string& what,
                                  std::size_t count)
  {
    const std::vector<std::string> words = files::Words(
      std::string_view(text_).substr(array.contentBegin, array.contentEnd - array.contentBegin));
    if (words.size() != count)
    {
      throw Error(path_ + ": " + what + " hold " + std::to_string(words.size()) + " values; " +
                  std::to_string(count) + " are needed");
    }
    std::vector<double> values; // reserved once the file is known to hold the values
    values.reserve(count);
    for (const std::string& w : words)
    {
      values.push_back(files::Number(path_, what, w));
    }
    return values;
  }

  // The array's binary block: inline base64 ("binary") or in the appended section.
  Block ReadBlock(const XmlElement& array, const std::string& format, const std::string& what) const
  {
    if (format == "binary")
    {
      std::string chars;
      for (std::size_t i = array.contentBegin; i < array.contentEnd; ++i)
      {
        if (!std::isspace(static_cast<unsigned char>(text_[i])))
        {
          chars += text_[i];
        }
      }
      return FromBase64(chars.data(), chars.size(), what);
    }
    if (format != "appended")
    {
      throw Error(path_ + ": " + what + " have format \"" + format.substr(0, 20) +
                  "\" (ascii, binary or appended expected)");
    }
    if (appendedStart_ == 0)
    {
      throw Error(path_ + ": " + what + " are appended, but the file has no appended data");
    }
    const std::uint64_t offset = static_cast<std::uint64_t>(files::Integer(
      path_, "offset", Attribute(array, "offset"), 0, static_cast<std::int64_t>(text_.size())));
    if (appendedStart_ + offset > text_.size())
    {
      throw Error(path_ + ": " + what + " start past the end of the file");
    }
    const char* start = text_.data() + appendedStart_ + offset;
    const std::size_t left = text_.size() - appendedStart_ - offset;
    return appendedBase64_ ? FromBase64(start, Base64Length(start, left), what)
                           : FromRaw(start, left, what);
  }

  // The block's data (decompressed when the file is compressed) as `count` values of `type`.
  std::vector<double> DecodeBinary(const Block& block,
                                   const NumberType& type,
                                   const std::string& what,
                                   std::size_t count) const
  {
    const std::uint64_t needed = static_cast<std::uint64_t>(count) * type.size;
    const std::string bytes = compressed_ ? Inflate(block, what, needed) : block.data;
    if (bytes.size() != needed)
    {
      throw Error(path_ + ": " + what + " hold " + std::to_string(bytes.size()) + " bytes; " +
                  std::to_string(needed) + " are needed (" + std::to_string(count) + " values)");
    }
    std::vector<double> values;
    values.reserve(count);
    for (std::size_t v = 0; v < count; ++v)
    {
      values.push_back(DecodeNumber(
        reinterpret_cast<const unsigned char*>(bytes.data()) + v * type.size, type, swap_));
      if (type.kind == 'f' && !std::isfinite(values.back()))
      {
        throw Error(path_ + ": " + what + " hold a value that is not a finite number");
      }
    }
    return values;
  }

  std::size_t Base64Length(const char* p, std::size_t left) const
  {
    std::size_t n = 0;
    while (n < left && (Base64Digit(p[n]) >= 0 || p[n] == '='))
    {
      ++n;
    }
    return n;
  }

  // A header word, decoded as an integer (all 64 bits of a UInt64 header can be set).
  std::uint64_t Word(const std::string& bytes, std::size_t index) const
  {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + index * word_;
    std::uint64_t u = 0;
    for (std::size_t k = 0; k < word_; ++k)
    {
      u = (u << 8) | p[swap_ ? k : word_ - 1 - k];
    }
    return u;
  }

  // The number of header words: one (the byte count), or 3 + the block count when compressed.
  std::size_t HeaderWords(const std::string& firstWord, const std::string& what) const
  {
    if (!compressed_)
    {
      return 1;
    }
    const std::uint64_t blocks = Word(firstWord, 0);
    if (blocks > text_.size())
    {
      throw Error(path_ + ": " + what + " claim " + std::to_string(blocks) +
                  " compressed blocks, more than the file can hold");
    }
    return 3 + static_cast<std::size_t>(blocks);
  }

  Block FromRaw(const char* p, std::size_t left, const std::string& what) const
  {
    Block block;
    if (left < word_)
    {
      throw Error(path_ + ": " + what + " end before their header does");
    }
    const std::size_t headerBytes = HeaderWords(std::string(p, word_), what) * word_;
    if (left < headerBytes)
    {
      throw Error(path_ + ": " + what + " end before their header does");
    }
    const std::string header(p, headerBytes);
    for (std::size_t w = 0; w < headerBytes / word_; ++w)
    {
      block.header.push_back(Word(header, w));
    }
    const std::uint64_t size = DataSize(block, what);
    if (size > left - headerBytes)
    {
      throw Error(path_ + ": " + what + " need " + std::to_string(size) + " bytes; " +
                  std::to_string(left - headerBytes) + " are left in the file (truncated file?)");
    }
    block.data.assign(p + headerBytes, static_cast<std::size_t>(size));
    return block;
  }

  // Base64: the header may be encoded on its own (VTK does so) or run on into the data.
  Block FromBase64(const char* p, std::size_t n, const std::string& what) const
  {
    Block block;
    const std::string firstWord = Base64(path_, p, std::min<std::size_t>(n, 4 * ((word_ + 2) / 3)));
    if (firstWord.size() < word_)
    {
      throw Error(path_ + ": " + what + " end before their header does");
    }
    const std::size_t headerBytes = HeaderWords(firstWord, what) * word_;
    const std::size_t encoded = 4 * ((headerBytes + 2) / 3);
    if (encoded > n)
    {
      throw Error(path_ + ": " + what + " end before their header does");
    }
    std::string header;
    if (headerBytes % 3 == 0 || p[encoded - 1] == '=')
    {
      header = Base64(path_, p, encoded);
      block.data = Base64(path_, p + encoded, n - encoded);
    }
    else
    {
      const std::string all = Base64(path_, p, n);
      header = all.substr(0, std::min(all.size(), headerBytes));
      block.data = all.size() > headerBytes ? all.substr(headerBytes) : "";
    }
    if (header.size() < headerBytes)
    {
      throw Error(path_ + ": " + what + " end before their header does");
    }
    for (std::size_t w = 0; w < headerBytes / word_; ++w)
    {
      block.header.push_back(Word(header, w));
    }
    const std::uint64_t size = DataSize(block, what);
    if (size > block.data.size())
    {
      throw Error(path_ + ": " + what + " need " + std::to_string(size) + " bytes; " +
                  std::to_string(block.data.size()) + " are there (truncated file?)");
    }
    block.data.resize(static_cast<std::size_t>(size));
    return block;
  }

  // Bytes the block's data takes in the file: the byte count, or the compressed sizes' sum.
  std::uint64_t DataSize(const Block& block, const std::string& what) const
  {
    if (!compressed_)
    {
      return block.header[0];
    }
    std::uint64_t sum = 0;
    for (std::size_t b = 3; b < block.header.size(); ++b)
    {
      sum += std::min<std::uint64_t>(block.header[b], text_.size() + 1);
      if (sum > text_.size())
      {
        throw Error(path_ + ": " + what + " claim more compressed bytes than the file holds");
      }
    }
    return sum;
  }

  // Decompresses the block table's blocks; the sizes it claims must add up to `needed` (what
  // the array's declared count takes) before anything is allocated.
  std::string Inflate(const Block& block, const std::string& what, std::uint64_t needed) const
  {
    const std::uint64_t blocks = block.header[0];
    const std::uint64_t blockSize = block.header[1];
    const std::uint64_t lastSize = block.header[2] == 0 ? blockSize : block.header[2];
    if (blocks == 0)
    {
      return ""; // an empty array: the size check after this says whether that is right
    }
    if (blockSize == 0 || lastSize > blockSize)
    {
      throw Error(path_ + ": " + what + " have a damaged compression header");
    }
    const std::uint64_t total = files::Multiply(path_, what, blocks - 1, blockSize) + lastSize;
    if (total != needed)
    {
      throw Error(path_ + ": " + what + " decompress to " + std::to_string(total) + " bytes; " +
                  std::to_string(needed) + " are needed");
    }
    std::string out(static_cast<std::size_t>(total), '\0');
    std::size_t in = 0;
    std::size_t at = 0;
    for (std::uint64_t b = 0; b < blocks; ++b)
    {
      const auto compressedSize = static_cast<std::size_t>(block.header[3 + b]);
      uLongf size = static_cast<uLongf>(b + 1 == blocks ? lastSize : blockSize);
      const uLongf expected = size;
      const int status = uncompress(reinterpret_cast<Bytef*>(out.data() + at),
                                    &size,
                                    reinterpret_cast<const Bytef*>(block.data.data() + in),
                                    static_cast<uLong>(compressedSize));
      if (status != Z_OK || size != expected)
      {
        throw Error(path_ + ": " + what + ": compressed block " + std::to_string(b + 1) + " of " +
                    std::to_string(blocks) + " is corrupt or has the wrong size");
      }
      in += compressedSize;
      at += size;
    }
    return out;
  }

  std::string path_;
  std::string text_;
  std::size_t xmlEnd_ = 0;
  std::vector<XmlElement> elements_;
  std::size_t appendedStart_ = 0;
  bool appendedBase64_ = false;
  bool swap_ = false;
  bool compressed_ = false;
  std::size_t word_ = 4;
  int root_ = -1;
};
} // namespace

double DecodeNumber(const unsigned char* p, const NumberType& type, bool bigEndian)
{
  std::uint64_t u = 0;
  for (std::size_t k = 0; k < type.size; ++k)
  {
    const std::size_t at = bigEndian ? k : type.size - 1 - k; // most significant byte first
    u = (u << 8) | p[at];
  }
  if (type.kind == 'f')
  {
    if (type.size == 4)
    {
      const auto bits = static_cast<std::uint32_t>(u);
      float f = 0;
      std::memcpy(&f, &bits, 4);
      return f;
    }
    double d = 0;
    std::memcpy(&d, &u, 8);
    return d;
  }
  if (type.kind == 'u')
  {
    return static_cast<double>(u);
  }
  const auto shift = static_cast<unsigned>(64 - 8 * type.size);
  return static_cast<double>(static_cast<std::int64_t>(u << shift) >> shift);
}

PolyLines ReadVtpPolyLines(const std::string& path)
{
  return VtpFile(path).Read();
}

void CheckLineIds(const PolyLines& poly, const std::string& path)
{
  const auto n = static_cast<std::int64_t>(poly.points.size());
  for (std::size_t l = 0; l < poly.lines.size(); ++l)
  {
    for (const std::int64_t id : poly.lines[l])
    {
      if (id < 0 || id >= n)
      {
        throw Error(path + ": line " + std::to_string(l) + " names point " + std::to_string(id) +
                    ", but the file has " + std::to_string(n) + " points (ids 0 to " +
                    std::to_string(n - 1) + ")");
      }
    }
  }
}

} // namespace segrc
