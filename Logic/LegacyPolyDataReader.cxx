// VTK legacy PolyData (.vtk), read by the project's own parser (see PolyLines.h for why): a text
// header, then keyword sections (POINTS, LINES, POINT_DATA with SCALARS and FIELD arrays), their
// values as text (ASCII) or big-endian bytes (BINARY) after the keyword line.
#include <cmath>
#include <cstring>
#include <limits>

#include "Error.h"
#include "FileChecks.h"
#include "PolyLines.h"

namespace segrc
{

namespace
{

bool Lookup(const std::string& name, NumberType& t)
{
  static const std::map<std::string, NumberType> types = {
    { "unsigned_char", { 1, 'u' } }, { "char", { 1, 'i' } },
    { "signed_char", { 1, 'i' } },   { "unsigned_short", { 2, 'u' } },
    { "short", { 2, 'i' } },         { "unsigned_int", { 4, 'u' } },
    { "int", { 4, 'i' } },           { "unsigned_long", { 8, 'u' } },
    { "long", { 8, 'i' } },          { "float", { 4, 'f' } },
    { "double", { 8, 'f' } },        { "vtkIdType", { 8, 'i' } },
    { "vtktypeint64", { 8, 'i' } },  { "vtktypeuint64", { 8, 'u' } },
    { "vtktypeint32", { 4, 'i' } },  { "vtktypeuint32", { 4, 'u' } },
  };
  const auto it = types.find(name);
  if (it == types.end())
  {
    return false;
  }
  t = it->second;
  return true;
}

class LegacyFile
{
public:
  explicit LegacyFile(const std::string& path)
    : path_(path)
    , text_(files::ReadSmallFile(path, files::MaxPayloadBytes()))
  {
  }

  PolyLines Read()
  {
    const bool offsetLayout = ReadHeader() >= 5.0;
    PolyLines poly;
    for (std::string keyword = Word(); !keyword.empty(); keyword = Word())
    {
      ReadSection(keyword, offsetLayout, poly);
    }
    CheckLineIds(poly, path_);
    return poly;
  }

private:
  // The magic line (its version returned), the title, ASCII or BINARY and the dataset type.
  double ReadHeader()
  {
    const std::string magic = Line();
    if (magic.rfind("# vtk DataFile Version", 0) != 0)
    {
      throw Error(path_ + ": not a VTK legacy file (it should start with \"# vtk DataFile\")");
    }
    const double version = std::atof(magic.c_str() + 22);
    Line(); // the title
    const std::string format = Trimmed(Line());
    if (format != "ASCII" && format != "BINARY")
    {
      throw Error(path_ + ": line 3 should say ASCII or BINARY, not \"" + format.substr(0, 40) +
                  "\"");
    }
    binary_ = format == "BINARY";
    if (Word() != "DATASET" || Word() != "POLYDATA")
    {
      throw Error(path_ + ": not a VTK legacy PolyData file (DATASET POLYDATA expected)");
    }
    return version;
  }

  // The section `keyword` starts (cells in the 5.x layout when `offsetLayout`).
  void ReadSection(const std::string& keyword, bool offsetLayout, PolyLines& poly)
  {
    if (keyword == "POINTS")
    {
      ReadPoints(poly);
    }
    else if (keyword == "VERTICES" || keyword == "LINES" || keyword == "POLYGONS" ||
             keyword == "TRIANGLE_STRIPS")
    {
      std::vector<std::vector<std::int64_t>> cells = Cells(keyword, offsetLayout);
      if (keyword == "LINES")
      {
        poly.lines = std::move(cells);
      }
    }
    else if (keyword == "POINT_DATA" || keyword == "CELL_DATA")
    {
      StartAttributes(keyword, poly);
    }
    else if (keyword == "SCALARS")
    {
      ReadScalars();
    }
    else if (keyword == "FIELD")
    {
      ReadField();
    }
    else if (keyword == "VECTORS" || keyword == "NORMALS")
    {
      const std::string name = Word();
      Store(name, 3, Values(attributeCount_ * 3, Word(), "array " + name.substr(0, 40)));
    }
    else if (keyword == "METADATA")
    {
      SkipMetadata();
    }
    else
    {
      throw Error(path_ + ": unexpected keyword \"" + keyword.substr(0, 40) +
                  "\" (POINTS, LINES, POINT_DATA, SCALARS, FIELD ... expected)");
    }
  }

  void ReadPoints(PolyLines& poly)
  {
    pointCount_ = Size("POINTS");
    const std::vector<double> xyz = Values(pointCount_ * 3, Word(), "the points");
    for (std::size_t i = 0; i < pointCount_; ++i)
    {
      poly.points.push_back({ xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2] });
    }
  }

  // POINT_DATA or CELL_DATA n: the arrays after it have n tuples; only point arrays are kept.
  void StartAttributes(const std::string& keyword, PolyLines& poly)
  {
    const std::size_t n = Size(keyword);
    const bool points = keyword == "POINT_DATA";
    if (points && n != pointCount_)
    {
      throw Error(path_ + ": POINT_DATA " + std::to_string(n) + " does not match POINTS " +
                  std::to_string(pointCount_));
    }
    attributes_ = points ? &poly : nullptr;
    attributeCount_ = n;
  }

  // SCALARS name type [components], LOOKUP_TABLE name, then the values.
  void ReadScalars()
  {
    const std::string name = Word();
    const std::string type = Word();
    std::string next = Word();
    std::size_t components = 1;
    if (next != "LOOKUP_TABLE")
    {
      components = static_cast<std::size_t>(files::Integer(path_, "SCALARS", next, 1, 4));
      next = Word();
    }
    if (next != "LOOKUP_TABLE")
    {
      throw Error(path_ + ": SCALARS " + name.substr(0, 40) + " lacks its LOOKUP_TABLE line");
    }
    Word(); // the table's name
    Store(
      name, components, Values(attributeCount_ * components, type, "array " + name.substr(0, 40)));
  }

  // FIELD name n, then n arrays, each "name components tuples type" and its values.
  void ReadField()
  {
    Word(); // the field's name
    const std::size_t arrays = Size("FIELD");
    for (std::size_t a = 0; a < arrays; ++a)
    {
      const std::string name = Word();
      const std::size_t components = Size("FIELD array " + name.substr(0, 40));
      const std::size_t tuples = Size("FIELD array " + name.substr(0, 40));
      if (attributes_ && tuples != attributeCount_)
      {
        throw Error(path_ + ": FIELD array " + name.substr(0, 40) + " has " +
                    std::to_string(tuples) + " tuples for " + std::to_string(attributeCount_) +
                    " points");
      }
      const std::string type = Word();
      Store(name,
            components,
            Values(files::Multiply(path_, "FIELD array size", components, tuples),
                   type,
                   "array " + name.substr(0, 40)));
    }
  }

  std::string Line()
  {
    const auto end = text_.find('\n', at_);
    const std::size_t stop = end == std::string::npos ? text_.size() : end;
    std::string line = text_.substr(at_, stop - at_);
    at_ = std::min(text_.size(), stop + 1);
    return line;
  }

  static std::string Trimmed(std::string s)
  {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
    {
      s.pop_back();
    }
    return s;
  }

  std::string Word()
  {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_])))
    {
      ++at_;
    }
    const std::size_t start = at_;
    while (at_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[at_])))
    {
      ++at_;
    }
    return text_.substr(start, std::min<std::size_t>(at_ - start, 200));
  }

  std::size_t Size(const std::string& what)
  {
    const auto limit = static_cast<std::int64_t>(text_.size()) + 1;
    return static_cast<std::size_t>(files::Integer(path_, what + " (a count)", Word(), 0, limit));
  }

  // `count` values of a type, as text words or as big-endian bytes right after the line.
  std::vector<double> Values(std::size_t count,
                             const std::string& typeName,
                             const std::string& what)
  {
    NumberType type{};
    if (!Lookup(typeName, type))
    {
      throw Error(path_ + ": " + what + " has type \"" + typeName.substr(0, 40) +
                  "\"; a number type is needed");
    }
    std::vector<double> values;
    if (!binary_)
    {
      if (count > text_.size() - at_)
      {
        throw Error(path_ + ": " + what + " should hold " + std::to_string(count) +
                    " values, more than the rest of the file can");
      }
      values.reserve(std::min(count, (text_.size() - at_) / 2 + 1)); // 2 bytes a value at least
      for (std::size_t v = 0; v < count; ++v)
      {
        const std::string w = Word();
        if (w.empty())
        {
          throw Error(path_ + ": the file ends inside " + what + " (" + std::to_string(v) + " of " +
                      std::to_string(count) + " values; truncated file?)");
        }
        values.push_back(files::Number(path_, what, w));
      }
      return values;
    }
    Line(); // the rest of the keyword line; the bytes start on the next
    const std::uint64_t bytes = files::Multiply(path_, what, count, type.size);
    if (bytes > text_.size() - at_)
    {
      throw Error(path_ + ": " + what + " need " + std::to_string(bytes) + " bytes; " +
                  std::to_string(text_.size() - at_) + " are left in the file (truncated file?)");
    }
    values.reserve(count);
    for (std::size_t v = 0; v < count; ++v)
    {
      const double value =
        DecodeNumber(reinterpret_cast<const unsigned char*>(text_.data() + at_), type, true);
      at_ += type.size;
      if (type.kind == 'f' && !std::isfinite(value))
      {
        throw Error(path_ + ": " + what + " hold a value that is not a finite number");
      }
      values.push_back(value);
    }
    return values;
  }

  // A cell section: old layout "LINES n size" + n runs of (count, ids); 5.x layout
  // "LINES offsets connectivity" + OFFSETS and CONNECTIVITY arrays.
  std::vector<std::vector<std::int64_t>> Cells(const std::string& keyword, bool offsetLayout)
  {
    const std::size_t first = Size(keyword);
    const std::size_t second = Size(keyword);
    return offsetLayout ? OffsetCells(keyword, first, second)
                        : CountedCells(keyword, first, second);
  }

  std::int64_t PointId(const std::string& keyword, double v) const
  {
    if (!(v >= 0.0 && v <= 9e15))
    {
      throw Error(path_ + ": " + keyword + " holds the point id " + FormatNumber(v) +
                  ", which is not a point");
    }
    return static_cast<std::int64_t>(v);
  }

  // The 5.x layout: `offsetCount` offsets into `idCount` point ids.
  std::vector<std::vector<std::int64_t>> OffsetCells(const std::string& keyword,
                                                     std::size_t offsetCount,
                                                     std::size_t idCount)
  {
    if (Word() != "OFFSETS")
    {
      throw Error(path_ + ": " + keyword + " lacks its OFFSETS array");
    }
    const std::vector<double> offsets = Values(offsetCount, Word(), keyword + " offsets");
    if (Word() != "CONNECTIVITY")
    {
      throw Error(path_ + ": " + keyword + " lacks its CONNECTIVITY array");
    }
    const std::vector<double> ids = Values(idCount, Word(), keyword + " connectivity");
    std::vector<std::vector<std::int64_t>> cells;
    for (std::size_t c = 0; c + 1 < offsets.size(); ++c)
    {
      if (!(offsets[c] >= 0 && offsets[c] <= offsets[c + 1] &&
            offsets[c + 1] <= static_cast<double>(ids.size())))
      {
        throw Error(path_ + ": the " + keyword +
                    " offsets are not increasing within the "
                    "connectivity array");
      }
      std::vector<std::int64_t> cell;
      for (auto k = static_cast<std::size_t>(offsets[c]);
           k < static_cast<std::size_t>(offsets[c + 1]);
           ++k)
      {
        cell.push_back(PointId(keyword, ids[k]));
      }
      cells.push_back(std::move(cell));
    }
    return cells;
  }

  // The old layout: `cellCount` runs of (count, ids) in `valueCount` values.
  std::vector<std::vector<std::int64_t>> CountedCells(const std::string& keyword,
                                                      std::size_t cellCount,
                                                      std::size_t valueCount)
  {
    const std::vector<double> runs =
      Values(valueCount, binary_ ? "int" : "double", keyword + " cells");
    std::vector<std::vector<std::int64_t>> cells;
    std::size_t at = 0;
    for (std::size_t c = 0; c < cellCount; ++c)
    {
      if (at >= runs.size() ||
          !(runs[at] >= 0 && runs[at] <= static_cast<double>(runs.size() - at - 1)))
      {
        throw Error(path_ + ": " + keyword + " cell " + std::to_string(c) +
                    " runs past the section's " + std::to_string(valueCount) + " values");
      }
      const auto n = static_cast<std::size_t>(runs[at++]);
      std::vector<std::int64_t> cell;
      for (std::size_t k = 0; k < n; ++k)
      {
        cell.push_back(PointId(keyword, runs[at++]));
      }
      cells.push_back(std::move(cell));
    }
    if (at != runs.size())
    {
      throw Error(path_ + ": " + keyword + " declares " + std::to_string(valueCount) +
                  " values but its cells use " + std::to_string(at));
    }
    return cells;
  }

  void Store(const std::string& name, std::size_t components, std::vector<double> values)
  {
    if (!attributes_)
    {
      return; // cell data: not needed
    }
    if (components == 1)
    {
      attributes_->pointArrays[name] = std::move(values);
    }
    else
    {
      attributes_->otherArrays.push_back(name + " (" + std::to_string(components) + " components)");
    }
  }

  // METADATA: lines up to the next blank line.
  void SkipMetadata()
  {
    Line();
    while (at_ < text_.size() && !Trimmed(Line()).empty())
    {
    }
  }

  std::string path_;
  std::string text_;
  std::size_t at_ = 0;
  bool binary_ = false;
  std::size_t pointCount_ = 0;
  PolyLines* attributes_ = nullptr;
  std::size_t attributeCount_ = 0;
};
} // namespace

PolyLines ReadLegacyPolyLines(const std::string& path)
{
  return LegacyFile(path).Read();
}

} // namespace segrc
