// .tre files (MetaIO scenes of Group and Tube objects, as TubeTK and ITK write them). Reading is
// the project's own parser: MetaIO's reader trusts its header (NDims = -3 or NObjects = 2e9 hang
// it, NPoints = 2147483647 allocates without end, a Group line in the wrong place is cast to a
// Tube, short rows shift every later point), and reports most problems only on stdout. Here
// every field is checked, every count is held against the bytes the file has before anything is
// reserved, and every row must hold exactly its PointDim numbers. Writing goes through MetaIO.
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <metaGroup.h>
#include <metaScene.h>
#include <metaTube.h>

#include "Error.h"
#include "FileChecks.h"
#include "TubeTreeIO.h"
#include "TubeTreeIOPrivate.h"

namespace segrc
{

namespace
{
using files::Integer;
using files::Number;
using files::Trim;
using files::Words;

constexpr std::int64_t kMaxId = std::numeric_limits<std::int32_t>::max() - 1;

// One object of the scene as the file gives it.
struct TreObject
{
  std::string type;
  long line = 0; // where its ObjectType line is
  std::map<std::string, std::string> fields;
  std::vector<double> values; // NPoints x columns, row by row (tubes)
  std::vector<std::string> columns;
  int id = -1;
  int parentId = -1;
  glm::dmat3 matrix{ 1.0 }; // x_parent = matrix * x + offset
  glm::dvec3 offset{ 0.0 };
  glm::dvec3 spacing{ 1.0 };
};

bool IsTube(const std::string& type)
{
  return type == "Tube" || type == "VesselTube" || type == "DTITube";
}

// Walks the file line by line; the point rows (text) or bytes (binary) follow a "Points =" line.
class TreParser
{
public:
  TreParser(std::string path, std::string text)
    : path_(std::move(path))
    , text_(std::move(text))
  {
  }

  std::vector<TreObject> Parse()
  {
    std::vector<TreObject> objects;
    std::string line;
    while (NextLine(line))
    {
      if (Blank(line))
      {
        continue;
      }
      const auto eq = line.find('=');
      if (objects.empty() && (eq == std::string::npos || Trim(line.substr(0, eq)) != "ObjectType"))
      {
        throw Error(
          path_ + ": not a MetaIO scene (.tre) file: it should start with \"ObjectType = Scene\"");
      }
      if (eq == std::string::npos)
      {
        Fail("is not \"Key = Value\" (a point row where none belongs, or NPoints is smaller "
             "than the rows given?)");
      }
      const std::string key = Trim(line.substr(0, eq));
      const std::string value = Trim(line.substr(eq + 1));
      if (key == "ObjectType")
      {
        objects.push_back({});
        objects.back().type = value;
        objects.back().line = lineNumber_;
        continue;
      }
      TreObject& object = objects.back();
      if (!object.fields.emplace(key, value).second)
      {
        Fail("gives " + key + " a second time for the same object (lines out of order?)");
      }
      if (key == "Points")
      {
        ReadPoints(object);
      }
    }
    return objects;
  }

private:
  static bool Blank(const std::string& s)
  {
    return s.find_first_not_of(" \t\r") == std::string::npos;
  }

  bool NextLine(std::string& line)
  {
    if (at_ >= text_.size())
    {
      return false;
    }
    const auto end = text_.find('\n', at_);
    const std::size_t stop = end == std::string::npos ? text_.size() : end;
    line.assign(text_, at_, stop - at_);
    at_ = stop + 1;
    ++lineNumber_;
    return true;
  }

  [[noreturn]] void Fail(const std::string& what) const
  {
    throw Error(path_ + ": line " + std::to_string(lineNumber_) + " " + what);
  }

  std::string Field(const TreObject& o, const std::string& key) const
  {
    const auto it = o.fields.find(key);
    if (it == o.fields.end())
    {
      Fail("starts the point list, but the object (line " + std::to_string(o.line) + ") has no " +
           key + " field");
    }
    return it->second;
  }

  void ReadPoints(TreObject& o)
  {
    o.columns = Words(Field(o, "PointDim"));
    if (o.columns.empty() || o.columns.size() > 200)
    {
      Fail("PointDim must name 1 to 200 columns");
    }
    const std::int64_t count = Integer(path_,
                                       "NPoints (line " + std::to_string(lineNumber_) + ")",
                                       Field(o, "NPoints"),
                                       0,
                                       std::numeric_limits<std::int32_t>::max());
    const auto columns = static_cast<std::int64_t>(o.columns.size());
    const auto binary = o.fields.count("BinaryData") &&
                        (o.fields["BinaryData"] == "True" || o.fields["BinaryData"] == "true");
    CheckPointsFit(count, columns, binary);
    o.values.reserve(static_cast<std::size_t>(count * columns));
    if (binary)
    {
      ReadBinaryPoints(o, count * columns);
    }
    else
    {
      ReadTextPoints(o, count, columns);
    }
  }

  // The points must fit in what is left of the file before anything is reserved for them.
  void CheckPointsFit(std::int64_t count, std::int64_t columns, bool binary) const
  {
    const std::uint64_t left = text_.size() - std::min(at_, text_.size());
    // Each value takes at least 2 characters as text ("0 "), 4 bytes as binary float32.
    const std::uint64_t needed =
      static_cast<std::uint64_t>(count) * static_cast<std::uint64_t>(columns) * (binary ? 4 : 2);
    // (Text: the file's last value may end without a separator.)
    if (needed > left + (binary ? 0 : 1))
    {
      Fail("declares NPoints = " + std::to_string(count) + " with " + std::to_string(columns) +
           " columns, which needs at least " + std::to_string(needed) + " bytes; " +
           std::to_string(left) + " are left in the file (truncated file, or a wrong NPoints?)");
    }
  }

  // `values` little-endian float32 values right after the "Points =" line.
  void ReadBinaryPoints(TreObject& o, std::int64_t values)
  {
    if (o.fields.count("ElementType") && o.fields["ElementType"] != "MET_FLOAT")
    {
      Fail("binary points must be MET_FLOAT, not " + o.fields["ElementType"]);
    }
    for (std::int64_t v = 0; v < values; ++v)
    {
      std::uint32_t bits = 0;
      for (int b = 0; b < 4; ++b)
      {
        bits |= static_cast<std::uint32_t>(static_cast<unsigned char>(text_[at_++])) << (8 * b);
      }
      float f = 0;
      std::memcpy(&f, &bits, 4);
      o.values.push_back(f);
    }
    // The binary block ends its line.
    const auto end = text_.find('\n', at_);
    at_ = end == std::string::npos ? text_.size() : end + 1;
  }

  // `count` text rows of `columns` numbers each.
  void ReadTextPoints(TreObject& o, std::int64_t count, std::int64_t columns)
  {
    std::string line;
    for (std::int64_t row = 0; row < count; ++row)
    {
      if (!NextLine(line) || line.find('=') != std::string::npos)
      {
        throw Error(path_ + ": the object at line " + std::to_string(o.line) +
                    " declares NPoints = " + std::to_string(count) + " but the file holds only " +
                    std::to_string(row) + " point rows (truncated file?)");
      }
      ReadRow(line,
              columns,
              "tube " + (o.fields.count("ID") ? o.fields["ID"] : "?") + ", point " +
                std::to_string(row));
      o.values.insert(o.values.end(), row_.begin(), row_.end());
    }
  }

  void ReadRow(const std::string& line, std::int64_t columns, const std::string& where)
  {
    row_.clear();
    const char* p = line.c_str();
    while (*p)
    {
      while (*p == ' ' || *p == '\t' || *p == '\r')
      {
        ++p;
      }
      if (!*p)
      {
        break;
      }
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      const bool separated = *end == '\0' || *end == ' ' || *end == '\t' || *end == '\r';
      if (end == p || !separated || !std::isfinite(v))
      {
        const char* stop = p;
        while (*stop && *stop != ' ' && *stop != '\t')
        {
          ++stop;
        }
        Fail("(" + where + ") holds \"" + std::string(p, stop).substr(0, 40) +
             "\", which is not a finite number");
      }
      row_.push_back(v);
      p = end;
    }
    if (static_cast<std::int64_t>(row_.size()) != columns)
    {
      Fail("(" + where + ") holds " + std::to_string(row_.size()) +
           " numbers, but PointDim names " + std::to_string(columns) + " columns");
    }
  }

  std::string path_;
  std::string text_;
  std::size_t at_ = 0;
  long lineNumber_ = 0;
  std::vector<double> row_;
};

// The object's own fields: ids, NDims and its transform to its parent.
void ReadTransform(TreObject& o, const std::string& path)
{
  const std::string where = " (object at line " + std::to_string(o.line) + ")";
  auto field = [&](const char* key) -> const std::string*
  {
    const auto it = o.fields.find(key);
    return it == o.fields.end() ? nullptr : &it->second;
  };
  if (const std::string* n = field("NDims"))
  {
    if (Integer(path, "NDims" + where, *n, 1, 10) != 3)
    {
      throw Error(path + ": NDims" + where + " is " + *n + "; only 3-D scenes are read");
    }
  }
  if (const std::string* id = field("ID"))
  {
    o.id = static_cast<int>(Integer(path, "ID" + where, *id, -1, kMaxId));
  }
  if (const std::string* parent = field("ParentID"))
  {
    o.parentId = static_cast<int>(Integer(path, "ParentID" + where, *parent, -1, kMaxId));
  }
  auto vector = [&](std::initializer_list<const char*> keys, std::size_t count)
  {
    std::vector<double> v;
    for (const char* key : keys)
    {
      if (const std::string* text = field(key))
      {
        const std::vector<std::string> words = Words(*text);
        if (words.size() != count)
        {
          throw Error(path + ": " + key + where + " holds " + std::to_string(words.size()) +
                      " numbers; " + std::to_string(count) + " are needed");
        }
        for (const std::string& w : words)
        {
          v.push_back(Number(path, key + where, w));
        }
      }
    }
    return v;
  };
  const std::vector<double> matrix = vector({ "TransformMatrix", "Rotation", "Orientation" }, 9);
  for (std::size_t k = 0; k < matrix.size() && k < 9; ++k)
  {
    o.matrix[static_cast<int>(k % 3)][static_cast<int>(k / 3)] = matrix[k]; // row by row
  }
  const std::vector<double> offset = vector({ "Offset", "Position", "Origin" }, 3);
  for (std::size_t k = 0; k < offset.size() && k < 3; ++k)
  {
    o.offset[static_cast<int>(k)] = offset[k];
  }
  const std::vector<double> spacing = vector({ "ElementSpacing" }, 3);
  for (std::size_t k = 0; k < spacing.size() && k < 3; ++k)
  {
    o.spacing[static_cast<int>(k)] = spacing[k];
  }
}

int Column(const TreObject& o, std::initializer_list<const char*> names)
{
  for (const char* name : names)
  {
    for (std::size_t c = 0; c < o.columns.size(); ++c)
    {
      if (o.columns[c] == name)
      {
        return static_cast<int>(c);
      }
    }
  }
  return -1;
}

Tube MakeTube(const TreObject& o, const std::string& path)
{
  Tube tube;
  tube.id = o.id;
  const auto name = o.fields.find("Name");
  tube.name = name == o.fields.end() ? "" : name->second;
  const auto color = o.fields.find("Color");
  if (color != o.fields.end())
  {
    const std::vector<std::string> c = Words(color->second);
    for (std::size_t k = 0; k < 4 && k < c.size(); ++k)
    {
      tube.color[static_cast<int>(k)] = static_cast<float>(Number(path, "Color", c[k]));
    }
  }
  const auto parentPoint = o.fields.find("ParentPoint");
  if (parentPoint != o.fields.end())
  {
    tube.parentPoint = static_cast<int>(Integer(
      path, "ParentPoint", parentPoint->second, -1, std::numeric_limits<std::int32_t>::max()));
  }
  const int x = Column(o, { "x" });
  const int y = Column(o, { "y" });
  const int z = Column(o, { "z" });
  const int r = Column(o, { "r", "R" });
  if (x < 0 || y < 0 || z < 0 || r < 0)
  {
    throw Error(path + ": the tube at line " + std::to_string(o.line) +
                " has a PointDim that lacks an x, y, z or r column");
  }
  const std::size_t columns = o.columns.size();
  if (o.values.empty())
  {
    throw Error(path + ": the tube at line " + std::to_string(o.line) +
                " has no points (NPoints = 0)");
  }
  for (std::size_t p = 0; p * columns < o.values.size(); ++p)
  {
    const double* row = &o.values[p * columns];
    tube.points.push_back({ { row[x], row[y], row[z] }, row[r] });
  }
  return tube;
}

// The first object must be the Scene; its NObjects is only checked as a number: writers are
// loose with it, and MetaIO reads what is there rather than what it says (a truncated point list
// is caught by NPoints instead).
void CheckScene(const std::string& path, const std::vector<TreObject>& objects)
{
  if (objects.empty() || objects.front().type != "Scene")
  {
    throw Error(path +
                ": not a MetaIO scene (.tre) file: it should start with \"ObjectType = Scene\"");
  }
  const auto declared = objects.front().fields.find("NObjects");
  if (declared != objects.front().fields.end())
  {
    Integer(path, "NObjects", declared->second, 0, std::numeric_limits<std::int32_t>::max());
  }
}

// The scene's objects by what they are to the tree.
struct SceneIndex
{
  std::map<int, const TreObject*> nodes; // by ID: groups and tubes that other objects can name
  std::vector<const TreObject*> tubes;
};

// Reads each object's own fields and indexes it; IDs must be unique, tubes need points.
SceneIndex IndexObjects(const std::string& path, std::vector<TreObject>& objects)
{
  SceneIndex index;
  for (TreObject& object : objects)
  {
    ReadTransform(object, path);
    if (IsTube(object.type))
    {
      if (!object.fields.count("Points"))
      {
        throw Error(path + ": the tube at line " + std::to_string(object.line) +
                    " has no point list (\"Points =\")");
      }
      index.tubes.push_back(&object);
    }
    if (object.id >= 0 && &object != &objects.front() &&
        !index.nodes.emplace(object.id, &object).second)
    {
      throw Error(path + ": two objects have the ID " + std::to_string(object.id));
    }
  }
  if (index.tubes.empty())
  {
    throw Error(path + ": the file holds no Tube objects");
  }
  return index;
}

// A tube's place in the tree: its transform to the scene and its nearest Tube ancestor.
struct Placement
{
  glm::dmat3 matrix{ 1.0 };
  glm::dvec3 offset{ 0.0 };
  int parentTube = -1;
};

// Walks up the parent chain: the nearest Tube ancestor is the tree parent; every node on the
// way (groups included) contributes its transform.
Placement Place(const std::string& path, const TreObject& meta, int id, const SceneIndex& index)
{
  Placement place{ meta.matrix, meta.offset, -1 };
  int parent = meta.parentId;
  std::size_t steps = 0;
  while (parent >= 0)
  {
    const auto it = index.nodes.find(parent);
    if (it == index.nodes.end())
    {
      throw Error(path + ": tube " + std::to_string(id) + " has ParentID " +
                  std::to_string(parent) + ", but no object in the file has that ID");
    }
    if (++steps > index.nodes.size())
    {
      throw Error(path + ": the ParentID links above tube " + std::to_string(id) +
                  " form a cycle, so the tubes are not a tree");
    }
    const TreObject& node = *it->second;
    if (place.parentTube < 0 && IsTube(node.type))
    {
      place.parentTube = parent;
    }
    place.offset = node.matrix * place.offset + node.offset;
    place.matrix = node.matrix * place.matrix;
    parent = node.parentId;
  }
  return place;
}

// The tube of `meta` in scene space, with its tree parent; tubes without an ID (-1, as some
// writers leave them) take `nextId`, which then moves on.
Tube SceneTube(const std::string& path,
               const TreObject& meta,
               const SceneIndex& index,
               std::int64_t& nextId)
{
  Tube tube = MakeTube(meta, path);
  if (tube.id < 0)
  {
    if (nextId > kMaxId)
    {
      throw Error(path + ": no tube id is left to give the tube at line " +
                  std::to_string(meta.line) + " (the file uses the largest ids)");
    }
    tube.id = static_cast<int>(nextId++);
  }
  const Placement place = Place(path, meta, tube.id, index);
  tube.parentId = place.parentTube;
  if (place.parentTube < 0) // a root, or a tube below groups only
  {
    tube.parentPoint = -1;
  }
  // ElementSpacing scales positions and radii into the object's space (as ITK's converter
  // does); the radius then takes the transform's mean scale.
  const glm::dvec3 spacing = meta.spacing;
  const glm::dmat3& matrix = place.matrix;
  const double scale =
    (glm::length(matrix[0]) + glm::length(matrix[1]) + glm::length(matrix[2])) / 3.0;
  for (TubePoint& p : tube.points)
  {
    p.positionInWorld = matrix * (p.positionInWorld * spacing) + place.offset;
    p.radiusInMm *= spacing.x * scale;
  }
  return tube;
}
} // namespace

VesselTree ReadTreFile(const std::string& path, const TubeReadOptions& options)
{
  const std::string text = files::ReadSmallFile(path, files::MaxPayloadBytes());
  std::vector<TreObject> objects = TreParser(path, text).Parse();
  CheckScene(path, objects);
  const SceneIndex index = IndexObjects(path, objects);
  // Fresh ids for tubes without one start above every real one.
  const auto& nodes = index.nodes;
  std::int64_t nextId = nodes.empty() ? 1 : std::max<std::int64_t>(1, nodes.rbegin()->first + 1);
  std::vector<Tube> result;
  for (const TreObject* meta : index.tubes)
  {
    result.push_back(SceneTube(path, *meta, index, nextId));
  }
  return FinishTree(std::move(result), path, options);
}

void WriteTubeTree(const VesselTree& tree, const std::string& path)
{
  // The scene deletes the objects it holds.
  MetaScene scene(3);
  auto* group = new MetaGroup(3);
  group->ID(0);
  group->Name("vessels");
  scene.AddObject(group);
  for (const Tube& tube : tree.Tubes())
  {
    if (tube.id <= 0)
    {
      throw Error(path + ": tube ids must be positive to be written (id 0 is the group)");
    }
    auto* meta = new MetaTube(3);
    meta->ID(tube.id);
    meta->Name(tube.name.c_str());
    meta->ParentID(tube.parentId >= 0 ? tube.parentId : 0);
    meta->ParentPoint(tube.parentPoint);
    meta->Root(tube.parentId < 0);
    meta->Artery(true);
    meta->Color(tube.color.r, tube.color.g, tube.color.b, tube.color.a);
    meta->ObjectSubTypeName("Vessel");
    for (const TubePoint& point : tube.points)
    {
      auto* p = new TubePnt(3);
      for (int a = 0; a < 3; ++a)
      {
        p->m_X[a] = static_cast<float>(point.positionInWorld[a]);
      }
      p->m_R = static_cast<float>(point.radiusInMm);
      meta->GetPoints().push_back(p);
    }
    meta->NPoints(static_cast<int>(tube.points.size()));
    scene.AddObject(meta);
  }
  if (!scene.Write(path.c_str()))
  {
    throw Error(path + ": writing the .tre file failed");
  }
}

} // namespace segrc
