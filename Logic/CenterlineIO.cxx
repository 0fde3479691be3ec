// VTK PolyData centrelines (VMTK, TubeTK exports): one tube per polyline, radius from a point
// array. The files are read by the project's own parsers (PolyLines.h), so this needs no VTK.
#include <sstream>

#include "Error.h"
#include "FileChecks.h"
#include "PolyLines.h"
#include "TubeTreeIOPrivate.h"

namespace segrc
{

namespace
{
const std::vector<double>& FindRadius(const PolyLines& poly,
                                      const std::string& path,
                                      const std::string& requested)
{
  const std::vector<std::string> names =
    requested.empty() ? std::vector<std::string>{ "Radius", "MaximumInscribedSphereRadius" }
                      : std::vector<std::string>{ requested };
  for (const std::string& name : names)
  {
    const auto it = poly.pointArrays.find(name);
    if (it != poly.pointArrays.end())
    {
      return it->second;
    }
  }
  std::ostringstream available;
  for (const auto& [name, values] : poly.pointArrays)
  {
    available << (available.tellp() > 0 ? ", " : "") << (name.empty() ? "(unnamed)" : name);
  }
  for (const std::string& other : poly.otherArrays)
  {
    available << (available.tellp() > 0 ? ", " : "") << other;
  }
  throw Error(
    path + ": no one-component numeric point array named " +
    (requested.empty() ? std::string("Radius or MaximumInscribedSphereRadius") : requested) +
    " holds the radius (point arrays: " + (available.str().empty() ? "none" : available.str()) +
    "); name the radius array with the radius-array option");
}
} // namespace

VesselTree ReadCenterlineFile(const std::string& path, const TubeReadOptions& options)
{
  const PolyLines poly =
    files::EndsWith(path, ".vtp") ? ReadVtpPolyLines(path) : ReadLegacyPolyLines(path);
  if (poly.lines.empty())
  {
    throw Error(path + ": the PolyData holds no polylines (centrelines)");
  }
  const std::vector<double>& radius = FindRadius(poly, path, options.radiusArray);
  std::vector<Tube> tubes;
  for (std::size_t cell = 0; cell < poly.lines.size(); ++cell)
  {
    if (poly.lines[cell].empty())
    {
      continue;
    }
    Tube tube;
    tube.id = static_cast<int>(cell) + 1;
    tube.name = "line " + std::to_string(cell);
    for (const std::int64_t id : poly.lines[cell])
    {
      const auto p = static_cast<std::size_t>(id);
      tube.points.push_back({ poly.points[p], radius[p] });
    }
    tubes.push_back(std::move(tube));
  }
  return FinishTree(std::move(tubes), path, options, /*linkCenterlines=*/true);
}

} // namespace segrc
