#include "TubeTreeIO.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <glm/geometric.hpp>

#include "Error.h"
#include "FileChecks.h"
#include "TubeTreeIOPrivate.h"

namespace segrc
{

namespace
{
std::string LowerExtension(const std::string& path)
{
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(),
                 ext.end(),
                 ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

double FractionInside(const VesselTree& tree,
                      const Grid& image,
                      glm::dvec3 (*map)(const glm::dvec3&, const Grid&))
{
  std::size_t inside = 0;
  std::size_t total = 0;
  for (const Tube& tube : tree.Tubes())
  {
    for (const TubePoint& p : tube.points)
    {
      inside += image.ContainsWorld(map(p.positionInWorld, image)) ? 1 : 0;
      ++total;
    }
  }
  return total ? static_cast<double>(inside) / static_cast<double>(total) : 1.0;
}

std::string Percent(double fraction)
{
  std::ostringstream s;
  s.precision(3);
  s << 100.0 * fraction << "%";
  return s.str();
}
} // namespace

VesselTree FinishTree(std::vector<Tube> tubes,
                      const std::string& path,
                      const TubeReadOptions& options,
                      bool linkCenterlines)
{
  if (options.radiusUnit == RadiusUnit::Voxel && !(options.voxelSizeInMm > 0.0))
  {
    throw Error(path + ": radii in voxels need a voxel size in mm (give an image or a voxel size)");
  }
  const double radiusScale = options.radiusUnit == RadiusUnit::Voxel ? options.voxelSizeInMm : 1.0;
  for (Tube& tube : tubes)
  {
    for (TubePoint& p : tube.points)
    {
      if (options.frame == CoordinateFrame::RAS)
      {
        p.positionInWorld.x = -p.positionInWorld.x;
        p.positionInWorld.y = -p.positionInWorld.y;
      }
      p.radiusInMm *= radiusScale;
    }
  }
  if (linkCenterlines)
  {
    const std::size_t work = LinkCenterlines(tubes, options.linkToleranceInMm);
    if (options.linkWork)
    {
      *options.linkWork = work;
    }
  }
  return VesselTree::Build(std::move(tubes), path, options.validation);
}

VesselTree ReadTubeTree(const std::string& path, const TubeReadOptions& options)
{
  files::CheckRegularFile(path, "vessel tree"); // before opening: a named pipe would block
  if (!std::ifstream(path).good())
  {
    throw Error(path + ": the file cannot be opened for reading (permissions?)");
  }
  const std::string ext = LowerExtension(path);
  if (ext == ".tre")
  {
    return ReadTreFile(path, options);
  }
  if (ext == ".vtp" || ext == ".vtk")
  {
    return ReadCenterlineFile(path, options);
  }
  if (ext == ".json")
  {
    return ReadMarkupsCurves(path, options);
  }
  throw Error(path + ": unknown vessel tree format \"" + ext +
              "\" (expected .tre, .vtp/.vtk centrelines or .mrk.json Slicer curves)");
}

std::vector<std::string> CheckTubesAgainstImage(const VesselTree& tree,
                                                const Grid& image,
                                                const std::string& path)
{
  std::vector<std::string> warnings;
  if (tree.Empty())
  {
    return warnings;
  }
  const double asIs =
    FractionInside(tree, image, [](const glm::dvec3& p, const Grid&) { return p; });
  if (asIs >= 0.5)
  {
    return warnings;
  }
  struct Guess
  {
    const char* cause;
    double fraction;
  };
  const Guess guesses[] = {
    { "the file is probably in RAS (x and y negated); read it with the RAS option",
      FractionInside(tree,
                     image,
                     [](const glm::dvec3& p, const Grid&)
                     { return glm::dvec3(-p.x, -p.y, p.z); }) },
    { "the positions are probably voxel indices, not mm",
      FractionInside(
        tree, image, [](const glm::dvec3& p, const Grid& g) { return g.WorldFromIndex(p); }) },
    { "the positions are probably RAS voxel indices",
      FractionInside(tree,
                     image,
                     [](const glm::dvec3& p, const Grid& g)
                     { return g.WorldFromIndex(glm::dvec3(-p.x, -p.y, p.z)); }) },
  };
  const Guess* best = &guesses[0];
  for (const Guess& g : guesses)
  {
    best = g.fraction > best->fraction ? &g : best;
  }
  std::string message =
    path + ": " + Percent(1.0 - asIs) + " of the tube points fall outside the image";
  if (best->fraction >= 0.5)
  {
    message +=
      "; " + std::string(best->cause) + " (then " + Percent(best->fraction) + " fall inside)";
  }
  else
  {
    message += "; neither RAS nor voxel coordinates explain it: is this the right image?";
  }
  warnings.push_back(message);
  return warnings;
}

} // namespace segrc
