// 3D Slicer Markups files (.mrk.json): each curve becomes a vessel tube. The JSON is parsed by
// nlohmann::json (which throws on malformed input, never crashes); the file is size-checked
// before it is read and every value is type-checked before it is used.
#include <cmath>
#include <cstdint>
#include <sstream>

#include <nlohmann/json.hpp>

#include "Error.h"
#include "FileChecks.h"
#include "TubeTreeIOPrivate.h"

namespace segrc
{

namespace
{
using nlohmann::json;

std::string Lower(std::string s)
{
  for (char& c : s)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

// The per-point values of a measurement named like "Radius" (Slicer's markups schema keeps them
// in "controlPointValues"); null when there is none.
const json* PointRadii(const json& markup)
{
  const auto measurements = markup.find("measurements");
  if (measurements == markup.end() || !measurements->is_array())
  {
    return nullptr;
  }
  for (const json& m : *measurements)
  {
    if (!m.is_object() || !m.contains("name") || !m["name"].is_string())
    {
      continue;
    }
    const std::string name = Lower(m["name"].get<std::string>());
    if ((name == "radius" || name == "maximuminscribedsphereradius") &&
        m.contains("controlPointValues") && m["controlPointValues"].is_array())
    {
      return &m["controlPointValues"];
    }
  }
  return nullptr;
}

bool Finite3(const json& v)
{
  if (!v.is_array() || v.size() != 3)
  {
    return false;
  }
  for (const json& c : v)
  {
    if (!c.is_number() || !std::isfinite(c.get<double>()))
    {
      return false;
    }
  }
  return true;
}

// A parsed JSON value costs far more memory than its text: 18 MB of nested brackets took
// 700 MB. So the text is measured before it is parsed: how deep it nests (Slicer's Markups nest
// six deep) and how many values it holds at most, each of which costs up to about 128 bytes
// parsed. docs/UserGuide.md states both limits.
constexpr std::size_t kMaxJsonDepth = 64;
constexpr std::uint64_t kMaxJsonValues = 8'000'000;
constexpr std::uint64_t kMaxJsonBytes = 256u << 20;

void CheckJsonShape(const std::string& path, const std::string& text)
{
  std::size_t depth = 0;
  std::uint64_t values = 1;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i)
  {
    const char c = text[i];
    if (inString)
    {
      i += c == '\\' ? 1 : 0;
      inString = c != '"';
      continue;
    }
    if (c == '"')
    {
      inString = true;
    }
    else if (c == '[' || c == '{')
    {
      values += 2; // the container and its first element
      if (++depth > kMaxJsonDepth)
      {
        throw Error(path + ": the JSON nests deeper than " + std::to_string(kMaxJsonDepth) +
                    " levels (a Markups file nests 6); refused before parsing");
      }
    }
    else if (c == ']' || c == '}')
    {
      depth -= depth > 0 ? 1 : 0;
    }
    else if (c == ',')
    {
      ++values;
    }
  }
  if (values > kMaxJsonValues)
  {
    throw Error(path + ": the JSON holds up to " + std::to_string(values) +
                " values, which would need up to " + std::to_string(values * 128 >> 20) +
                " MiB parsed; the limit is " + std::to_string(kMaxJsonValues) +
                " values (about 1 GiB)");
  }
}

json ReadMarkupsDocument(const std::string& path)
{
  json document;
  try
  {
    const std::string text = files::ReadSmallFile(path, kMaxJsonBytes);
    CheckJsonShape(path, text);
    document = json::parse(text);
  }
  catch (const json::exception& e)
  {
    throw Error(path + ": not a readable Markups JSON file: " + e.what());
  }
  if (!document.is_object() || !document.contains("markups") || !document["markups"].is_array())
  {
    throw Error(path + ": not a 3D Slicer Markups file (no \"markups\" list)");
  }
  return document;
}

std::string MarkupType(const json& markup)
{
  return markup.contains("type") && markup["type"].is_string() ? markup["type"].get<std::string>()
                                                               : "";
}

// The curve's coordinateSystem ("LPS" unless it says "RAS"); its units must be mm.
std::string CurveFrame(const std::string& path, const json& markup, const std::string& what)
{
  std::string frame = "LPS";
  if (markup.contains("coordinateSystem"))
  {
    frame =
      markup["coordinateSystem"].is_string() ? markup["coordinateSystem"].get<std::string>() : "";
    if (frame != "LPS" && frame != "RAS")
    {
      throw Error(path + ": " + what + "'s coordinateSystem must be \"LPS\" or \"RAS\"");
    }
  }
  if (markup.contains("coordinateUnits") &&
      !(markup["coordinateUnits"].is_string() && markup["coordinateUnits"] == "mm"))
  {
    throw Error(path + ": " + what + "'s coordinateUnits must be \"mm\"");
  }
  return frame;
}

// Points Slicer marks as not placed yet carry no position worth drawing.
bool IsPlaced(const json& point)
{
  return !(point.contains("positionStatus") && point["positionStatus"].is_string() &&
           point["positionStatus"] != "defined");
}

// The curves read so far, and what the warnings report.
struct CurveReading
{
  std::vector<Tube> tubes;
  std::vector<std::string> skipped; // the types of the markups that are not curves
  bool defaultRadiusUsed = false;
};

// One curve's control point `p` (placed) as a tube point in LPS.
TubePoint CurvePoint(const std::string& path,
                     const std::string& what,
                     const json& point,
                     std::size_t p,
                     const std::string& frame,
                     const json* radii,
                     const TubeReadOptions& options,
                     CurveReading& reading)
{
  glm::dvec3 position(point["position"][0].get<double>(),
                      point["position"][1].get<double>(),
                      point["position"][2].get<double>());
  if (frame == "RAS")
  {
    position.x = -position.x;
    position.y = -position.y;
  }
  if (!radii)
  {
    reading.defaultRadiusUsed = true;
    return { position, options.curveRadiusMm };
  }
  const json& r = (*radii)[p];
  if (!r.is_number() || !std::isfinite(r.get<double>()))
  {
    throw Error(path + ": " + what + "'s Radius of control point " + std::to_string(p + 1) +
                " is not a number");
  }
  return { position, r.get<double>() };
}

// Markup `index` (counted from 1), a Curve or ClosedCurve of `type`, as a tube of its placed
// points.
Tube ReadCurve(const std::string& path,
               const json& markup,
               int index,
               const std::string& type,
               const TubeReadOptions& options,
               CurveReading& reading)
{
  const std::string what = "markup " + std::to_string(index);
  const std::string frame = CurveFrame(path, markup, what);
  if (!markup.contains("controlPoints") || !markup["controlPoints"].is_array())
  {
    throw Error(path + ": " + what + " (a " + type + ") has no controlPoints list");
  }
  const json& points = markup["controlPoints"];
  const json* radii = PointRadii(markup);
  if (radii && radii->size() != points.size())
  {
    throw Error(path + ": " + what + "'s Radius measurement has " + std::to_string(radii->size()) +
                " values for " + std::to_string(points.size()) + " control points");
  }
  Tube tube;
  tube.id = index;
  tube.name = markup.contains("name") && markup["name"].is_string()
                ? markup["name"].get<std::string>()
                : "curve " + std::to_string(index);
  for (std::size_t p = 0; p < points.size(); ++p)
  {
    const json& point = points[p];
    if (!point.is_object() || !point.contains("position") || !Finite3(point["position"]))
    {
      throw Error(path + ": " + what + ", control point " + std::to_string(p + 1) +
                  " has no position of three numbers");
    }
    if (IsPlaced(point))
    {
      tube.points.push_back(CurvePoint(path, what, point, p, frame, radii, options, reading));
    }
  }
  if (type == "ClosedCurve" && tube.points.size() > 1)
  {
    tube.points.push_back(tube.points.front());
  }
  return tube;
}

void WarnAboutCurves(const std::string& path,
                     const TubeReadOptions& options,
                     const CurveReading& reading)
{
  if (reading.defaultRadiusUsed)
  {
    std::ostringstream w;
    w << path << ": curves without a Radius measurement are drawn with a radius of "
      << options.curveRadiusMm << " mm (set it with --curve-radius)";
    options.warnings->push_back(w.str());
  }
  if (!reading.skipped.empty())
  {
    options.warnings->push_back(path + ": " + std::to_string(reading.skipped.size()) +
                                " markups that are not curves (" + reading.skipped.front() +
                                (reading.skipped.size() > 1 ? ", ..." : "") + ") were left out");
  }
}

} // namespace

VesselTree ReadMarkupsCurves(const std::string& path, const TubeReadOptions& options)
{
  const json document = ReadMarkupsDocument(path);
  CurveReading reading;
  int index = 0;
  for (const json& markup : document["markups"])
  {
    ++index;
    if (!markup.is_object())
    {
      throw Error(path + ": markup " + std::to_string(index) + " is not a JSON object");
    }
    const std::string type = MarkupType(markup);
    if (type != "Curve" && type != "ClosedCurve")
    {
      reading.skipped.push_back(type.empty() ? "(untyped)" : type);
      continue;
    }
    Tube tube = ReadCurve(path, markup, index, type, options, reading);
    if (!tube.points.empty())
    {
      reading.tubes.push_back(std::move(tube));
    }
  }
  if (reading.tubes.empty())
  {
    throw Error(path + ": the Markups file holds no curve with placed points" +
                (reading.skipped.empty() ? std::string()
                                         : " (it holds " + reading.skipped.front() + " markups)"));
  }
  if (options.warnings)
  {
    WarnAboutCurves(path, options, reading);
  }
  // Positions are LPS now; radii are in mm as Slicer measures them.
  TubeReadOptions lps = options;
  lps.frame = CoordinateFrame::LPS;
  lps.radiusUnit = RadiusUnit::Millimetre;
  return FinishTree(std::move(reading.tubes), path, lps, /*linkCenterlines=*/true);
}

} // namespace segrc
