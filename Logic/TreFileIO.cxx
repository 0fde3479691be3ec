// .tre files through MetaIO's own scene classes rather than itk::SpatialObjectReader: the latter
// has been seen (ITK 5.2.1) to drop a tube's Offset, and here every transform is applied by hand.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <metaGroup.h>
#include <metaScene.h>
#include <metaTube.h>

#include "Error.h"
#include "TubeTreeIO.h"
#include "TubeTreeIOPrivate.h"

namespace segrc
{

namespace
{
// One object of the scene with its transform to its parent: x_parent = matrix * x + offset.
struct SceneNode
{
  const MetaObject* object = nullptr;
  glm::dmat3 matrix{ 1.0 };
  glm::dvec3 offset{ 0.0 };
};

SceneNode NodeOf(const MetaObject* object)
{
  SceneNode node;
  node.object = object;
  const int n = object->NDims();
  for (int r = 0; r < 3 && r < n; ++r)
  {
    node.offset[r] = object->Offset()[r];
    for (int c = 0; c < 3 && c < n; ++c)
    {
      // MetaIO stores the matrix row by row.
      node.matrix[c][r] = object->TransformMatrix()[r * n + c];
    }
  }
  return node;
}

// Counts the point rows in the file after each "Points =" line, and checks that every value in
// them is a finite number. MetaIO does not always report a short point list, and it reads a
// value like "nan" as 0: both would become a silent wrong tree.
std::vector<long> ScanPointRows(const std::string& path)
{
  std::ifstream in(path);
  std::vector<long> rows;
  std::string line;
  std::string id = "?";
  bool inPoints = false;
  long lineNumber = 0;
  while (std::getline(in, line))
  {
    ++lineNumber;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos)
    {
      continue;
    }
    if (line.find('=') != std::string::npos)
    {
      inPoints = line.compare(first, 6, "Points") == 0;
      if (line.compare(first, 2, "ID") == 0 && line.find('=') < line.size())
      {
        std::istringstream value(line.substr(line.find('=') + 1));
        value >> id;
      }
      if (inPoints)
      {
        rows.push_back(0);
      }
      continue;
    }
    if (!inPoints)
    {
      continue;
    }
    ++rows.back();
    std::istringstream tokens(line);
    std::string token;
    while (tokens >> token)
    {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (*end != '\0' || !std::isfinite(v))
      {
        throw Error(path + ": line " + std::to_string(lineNumber) + " (tube " + id + ", point " +
                    std::to_string(rows.back() - 1) + ") holds \"" + token +
                    "\", which is not a finite number");
      }
    }
  }
  return rows;
}

bool IsBinary(const std::string& path)
{
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
  {
    if (line.find("BinaryData") != std::string::npos && line.find("True") != std::string::npos)
    {
      return true;
    }
  }
  return false;
}
} // namespace

VesselTree ReadTreFile(const std::string& path, const TubeReadOptions& options)
{
  // MetaIO reads a file that is not a scene at all as one empty tube, so check the first line.
  {
    std::ifstream in(path);
    std::string first;
    while (std::getline(in, first) && first.find_first_not_of(" \t\r") == std::string::npos)
    {
    }
    const auto start = first.find_first_not_of(" \t");
    if (start == std::string::npos || first.compare(start, 10, "ObjectType") != 0)
    {
      throw Error(path +
                  ": not a MetaIO scene (.tre) file: it should start with \"ObjectType = Scene\"");
    }
  }
  MetaScene scene;
  if (!scene.Read(path.c_str()))
  {
    throw Error(path + ": not a readable MetaIO scene (.tre) file");
  }
  std::map<int, SceneNode> nodes; // by ID: groups and tubes that other objects can name
  std::vector<const MetaTube*> tubes;
  for (const MetaObject* object : *scene.GetObjectList())
  {
    const std::string type = object->ObjectTypeName();
    if (type == "Tube")
    {
      tubes.push_back(static_cast<const MetaTube*>(object));
    }
    if (object->ID() >= 0)
    {
      nodes[object->ID()] = NodeOf(object);
    }
  }
  if (tubes.empty())
  {
    throw Error(path + ": the file holds no Tube objects");
  }
  if (!IsBinary(path))
  {
    const std::vector<long> rows = ScanPointRows(path);
    for (std::size_t t = 0; t < tubes.size() && t < rows.size(); ++t)
    {
      if (rows[t] < tubes[t]->NPoints())
      {
        throw Error(path + ": tube " + std::to_string(tubes[t]->ID()) + " declares NPoints = " +
                    std::to_string(tubes[t]->NPoints()) + " but the file holds only " +
                    std::to_string(rows[t]) + " point rows (truncated file?)");
      }
    }
  }

  // Tubes without an ID (-1, as some writers leave them) get fresh ids above every real one.
  int nextId = nodes.empty() ? 1 : std::max(1, nodes.rbegin()->first + 1);
  std::vector<Tube> result;
  for (const MetaTube* meta : tubes)
  {
    Tube tube;
    tube.id = meta->ID() >= 0 ? meta->ID() : nextId++;
    tube.name = meta->Name();
    tube.parentPoint = meta->ParentPoint() >= 0 && meta->ParentID() >= 0 ? meta->ParentPoint() : -1;
    for (int c = 0; c < 4; ++c)
    {
      tube.color[c] = meta->Color()[c];
    }
    if (static_cast<int>(meta->GetPoints().size()) != meta->NPoints())
    {
      throw Error(path + ": tube " + std::to_string(tube.id) +
                  " declares NPoints = " + std::to_string(meta->NPoints()) + " but " +
                  std::to_string(meta->GetPoints().size()) +
                  " points could be read (truncated file?)");
    }
    const std::string dims = std::string(" ") + meta->PointDim() + " ";
    if (dims.find(" x ") == std::string::npos || dims.find(" y ") == std::string::npos ||
        dims.find(" z ") == std::string::npos)
    {
      throw Error(path + ": tube " + std::to_string(tube.id) + " has PointDim \"" +
                  meta->PointDim() + "\", which lacks an x, y or z column");
    }

    // Walk up the parent chain: the nearest Tube ancestor is the tree parent; every node on the
    // way (groups included) contributes its transform.
    glm::dmat3 matrix = NodeOf(meta).matrix;
    glm::dvec3 offset = NodeOf(meta).offset;
    int parent = meta->ParentID();
    int parentTube = -1;
    std::size_t steps = 0;
    while (parent >= 0)
    {
      const auto it = nodes.find(parent);
      if (it == nodes.end())
      {
        throw Error(path + ": tube " + std::to_string(tube.id) + " has ParentID " +
                    std::to_string(parent) + ", but no object in the file has that ID");
      }
      if (++steps > nodes.size())
      {
        throw Error(path + ": the ParentID links above tube " + std::to_string(tube.id) +
                    " form a cycle, so the tubes are not a tree");
      }
      const SceneNode& node = it->second;
      if (parentTube < 0 && std::string(node.object->ObjectTypeName()) == "Tube")
      {
        parentTube = parent;
      }
      offset = node.matrix * offset + node.offset;
      matrix = node.matrix * matrix;
      parent = node.object->ParentID();
    }
    tube.parentId = parentTube;
    if (parentTube < 0)
    {
      tube.parentPoint = -1;
    }

    // ElementSpacing scales positions and radii into the object's space (as ITK's converter
    // does); the radius then takes the transform's mean scale.
    const glm::dvec3 spacing(
      meta->ElementSpacing()[0], meta->ElementSpacing()[1], meta->ElementSpacing()[2]);
    const double scale =
      (glm::length(matrix[0]) + glm::length(matrix[1]) + glm::length(matrix[2])) / 3.0;
    for (const TubePnt* p : meta->GetPoints())
    {
      const glm::dvec3 local(p->m_X[0] * spacing.x, p->m_X[1] * spacing.y, p->m_X[2] * spacing.z);
      tube.points.push_back({ matrix * local + offset, p->m_R * spacing.x * scale });
    }
    result.push_back(std::move(tube));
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
