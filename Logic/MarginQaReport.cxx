#include "MarginQaReport.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

#include <glm/geometric.hpp>
#include <itkMetaDataObject.h>
#include <itkVectorImage.h>
#include <nlohmann/json.hpp>

#include "Error.h"
#include "FrameIO.h"
#include "ItkSupport.h"
#include "LabelDescriptionIO.h"
#include "ObjectDistance.h"
#include "PrintableText.h"
#include "SegmentedRayCastLogic.h"
#include "StandardViews.h"

namespace segrc
{
namespace
{

glm::dvec3 Ras(const glm::dvec3& lps)
{
  return { -lps.x, -lps.y, lps.z };
}

std::string Point(const glm::dvec3& p)
{
  std::ostringstream out;
  // What rounds to 0 prints as 0: "-0.0" would read as a sign that means something.
  auto clean = [](double v) { return std::abs(v) < 0.05 ? 0.0 : v; };
  out << std::fixed << std::setprecision(1) << "(" << clean(p.x) << ", " << clean(p.y) << ", "
      << clean(p.z) << ")";
  return out.str();
}

nlohmann::json Stats(const IntensityStats& s)
{
  return { { "voxels", s.voxels }, { "median", s.median }, { "p95", s.p95 }, { "max", s.max } };
}

nlohmann::json Vec(const glm::dvec3& v)
{
  return nlohmann::json::array({ v.x, v.y, v.z });
}

// Colours for the exported structures: saturated, far from the usual organ colours.
glm::vec4 StructureColor(std::size_t n)
{
  static const glm::vec4 colors[] = { { 1.0f, 0.9f, 0.0f, 1.0f },
                                      { 1.0f, 0.0f, 1.0f, 1.0f },
                                      { 0.0f, 1.0f, 1.0f, 1.0f },
                                      { 1.0f, 0.5f, 0.0f, 1.0f } };
  return colors[n % 4];
}

std::string Number(double v, int digits)
{
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

} // namespace

void WriteQaTable(const QaReport& report, std::ostream& out)
{
  out.precision(4);
  out << "Margin QA: " << report.objects.size() << " label object"
      << (report.objects.size() == 1 ? "" : "s") << "; shells as the renderer dilates (voxels "
      << "in no object), bright = above the object's own 95th percentile; structures under "
      << Number(report.minStructureMm3, 1) << " mm3 are noise\n";
  for (const ObjectQa& o : report.objects)
  {
    out << "\n"
        << PrintableText(o.name) << " (label " << o.label << "): " << o.inside.voxels
        << " voxels, median " << o.inside.median << ", p95 " << o.inside.p95 << ", max "
        << o.inside.max << "\n";
    out << "  margin   voxels    median    p95       max       bright\n";
    for (const ShellStats& s : o.shells)
    {
      out << "  " << std::setw(4) << Number(s.marginMm, 1) << " mm " << std::setw(9)
          << s.stats.voxels << " " << std::setw(9) << s.stats.median << " " << std::setw(9)
          << s.stats.p95 << " " << std::setw(9) << s.stats.max << " " << std::setw(6)
          << Number(100.0 * s.brightShare, 1) << "%\n";
    }
    std::size_t n = 0;
    for (const ShellStructure& st : o.structures)
    {
      if (!st.flagged && !st.passing && n >= 3)
      {
        continue; // noise: the first few are enough to show what was left out
      }
      ++n;
      out << "  "
          << (st.flagged   ? "FLAG "
              : st.passing ? "PASS "
                           : "     ")
          << Number(st.volumeMm3, 1) << " mm3 (" << st.voxels << " voxels) at LPS "
          << Point(st.centroidLps) << " RAS " << Point(Ras(st.centroidLps)) << ", from "
          << Number(st.firstMarginMm, 1) << " mm (all by " << Number(st.wholeMarginMm, 1)
          << "), mean " << st.mean << ", peak " << st.peak << ", " << st.shape;
      if (st.passing)
      {
        out << " passing (traced to " << Number(st.reachMm, 1) << " mm)";
      }
      if (!st.touchesLabels.empty() || !st.touchesTubes.empty())
      {
        out << ", touches";
        for (std::uint16_t l : st.touchesLabels)
          out << " label " << l;
        for (int t : st.touchesTubes)
          out << " tube " << t;
      }
      out << "\n         " << PrintableText(st.reason) << "\n";
    }
    if (o.structures.size() > n)
    {
      out << "       (" << o.structures.size() - n << " more noise-sized spots)\n";
    }
    out << "  => " << PrintableText(o.reason) << "\n";
  }
  out << "\nworking memory: " << Number(static_cast<double>(report.peakWorkingBytes) / 1048576.0, 1)
      << " MiB at most (one object's grown box at a time)\n";
}

namespace
{
// One of a flag's pictures: its camera, its PNG and, once drawn, where its ring is, in the
// PNG's pixel coordinates (origin at the top-left corner, y down; pixel (i, j) spans
// [i, i+1) x [j, j+1)).
nlohmann::json ViewJson(const Camera& camera,
                        double marginMm,
                        const std::string& png,
                        const QaMarks& marks,
                        const char* name)
{
  nlohmann::json j{ { "marginMm", marginMm },
                    { "position", Vec(camera.position) },
                    { "focalPoint", Vec(camera.focalPoint) },
                    { "viewUp", Vec(camera.viewUp) },
                    { "viewAngle", camera.viewAngle },
                    { "png", png } };
  if (!png.empty())
  {
    j["marker"] = { { "view", name },
                    { "png", png },
                    { "px", { marks.centre.x, marks.height - marks.centre.y } },
                    { "origin", "top-left, y down" },
                    { "radiusPx", marks.radius },
                    { "rgb", marks.rgb },
                    { "inPicture", marks.visible },
                    { "markedPixels", marks.pixels.size() } };
  }
  return j;
}

// One structure of object `i` as JSON, with the view of its picture when there is one.
nlohmann::json StructureJson(const ShellStructure& st,
                             std::size_t i,
                             std::size_t s,
                             const std::vector<QaPicture>& pictures)
{
  nlohmann::json sj{ { "voxels", st.voxels },
                     { "volumeMm3", st.volumeMm3 },
                     { "centroidLps", Vec(st.centroidLps) },
                     { "centroidRas", Vec(Ras(st.centroidLps)) },
                     { "firstMarginMm", st.firstMarginMm },
                     { "wholeMarginMm", st.wholeMarginMm },
                     { "nearestMm", st.nearestMm },
                     { "peak", st.peak },
                     { "touchesLabels", st.touchesLabels },
                     { "touchesTubes", st.touchesTubes },
                     { "shareInTubes", st.shareInTubes },
                     { "passing", st.passing },
                     { "shape", st.shape },
                     { "axesMm", Vec(st.axesMm) },
                     { "reachMm", st.reachMm },
                     { "flagged", st.flagged },
                     { "reason", st.reason } };
  for (const QaPicture& p : pictures)
  {
    if (p.object == i && p.structure == s)
    {
      sj["view"] = ViewJson(p.camera, p.marginMm, p.png, p.marks, "suggested");
      sj["sideView"] = ViewJson(p.sideCamera, p.marginMm, p.sidePng, p.sideMarks, "side");
    }
  }
  return sj;
}

// Object `i` of the report as JSON: its statistics, shells and structures.
nlohmann::json ObjectJson(const ObjectQa& o, std::size_t i, const std::vector<QaPicture>& pictures)
{
  nlohmann::json j;
  j["label"] = o.label;
  j["name"] = o.name;
  j["sceneObject"] = o.object;
  j["inside"] = Stats(o.inside);
  j["flagged"] = o.flagged;
  j["reason"] = o.reason;
  j["shells"] = nlohmann::json::array();
  for (const ShellStats& s : o.shells)
  {
    nlohmann::json sj = Stats(s.stats);
    sj["marginMm"] = s.marginMm;
    sj["brightShare"] = s.brightShare;
    j["shells"].push_back(sj);
  }
  j["structures"] = nlohmann::json::array();
  for (std::size_t s = 0; s < o.structures.size(); ++s)
  {
    j["structures"].push_back(StructureJson(o.structures[s], i, s, pictures));
  }
  return j;
}
} // namespace

std::vector<double> ParseQaMargins(const std::string& text)
{
  std::vector<double> margins;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
  {
    char* end = nullptr;
    const double m = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0')
    {
      throw Error("--margins: '" + item + "' is not a number (give e.g. 1,2,3,5)");
    }
    margins.push_back(m);
  }
  return margins;
}

std::string QaJson(const QaReport& report, const std::vector<QaPicture>& pictures)
{
  nlohmann::json root;
  root["marginsMm"] = report.marginsMm;
  root["minStructureMm3"] = report.minStructureMm3;
  root["peakWorkingBytes"] = report.peakWorkingBytes;
  root["objects"] = nlohmann::json::array();
  for (std::size_t i = 0; i < report.objects.size(); ++i)
  {
    root["objects"].push_back(ObjectJson(report.objects[i], i, pictures));
  }
  // Control characters are escaped by the JSON writer (\u001b); bytes that are not UTF-8 (a
  // Latin-1 name) become U+FFFD rather than an exception, so the report stays valid JSON.
  return root.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

void WriteQaJson(const QaReport& report,
                 const std::vector<QaPicture>& pictures,
                 const std::string& path)
{
  std::ofstream file(path);
  file << QaJson(report, pictures) << "\n";
  if (!file)
  {
    throw Error(path + ": cannot write the QA report (no permission, or a full disk?)");
  }
}

const ObjectQa& LabelObjectQa(const QaReport& report, std::size_t object, const std::string& name)
{
  for (const ObjectQa& o : report.objects)
  {
    if (o.object == object)
    {
      return o;
    }
  }
  throw Error(name + " is a tube, not a label object");
}

std::vector<QaPicture> QaViews(const QaReport& report, const Scene& scene, int width, int height)
{
  std::vector<QaPicture> views;
  for (std::size_t i = 0; i < report.objects.size(); ++i)
  {
    const ObjectQa& o = report.objects[i];
    for (std::size_t s = 0; s < o.structures.size(); ++s)
    {
      if (!o.structures[s].flagged)
      {
        continue;
      }
      QaPicture p;
      p.object = i;
      p.structure = s;
      p.marginMm = o.structures[s].wholeMarginMm; // where all of it is drawn
      p.camera = SuggestedView(scene, o, o.structures[s], p.marginMm, width, height);
      p.sideCamera = QaSideView(scene, report, p);
      views.push_back(p);
    }
  }
  return views;
}

Camera QaSideView(const Scene& scene, const QaReport& report, const QaPicture& finding)
{
  const ObjectQa& o = report.objects.at(finding.object);
  const ShellStructure& st = o.structures.at(finding.structure);
  // A quarter turn of the eye about the up axis through the structure: what lay along the line
  // of sight of the first picture lies across this one.
  Camera side = finding.camera;
  const glm::dvec3 back = side.position - st.centroidLps;
  const double distance = std::max(glm::length(back), 1.0);
  side.focalPoint = st.centroidLps;
  side.position = st.centroidLps + distance * glm::cross(finding.camera.Up(), glm::normalize(back));
  side.viewUp = finding.camera.Up();
  Bounds bounds = ObjectBounds(scene, o.label, finding.marginMm);
  bounds.Add(st.bounds.lo);
  bounds.Add(st.bounds.hi);
  return FrameBounds(side, bounds, 0.08);
}

Camera ShowQaFinding(SegmentedRayCastLogic& logic,
                     const QaReport& report,
                     const QaPicture& finding,
                     bool side)
{
  const ObjectQa& o = report.objects.at(finding.object);
  const Scene& scene = logic.GetScene();
  for (std::size_t k = 0; k < scene.Objects().size(); ++k)
  {
    logic.SetObjectVisible(k, k == o.object);
  }
  DisplayState d = logic.Display();
  d.mode = RenderMode::Deep;
  d.compositing = Compositing::MaximumIntensity;
  d.labelMarginMm = finding.marginMm;
  d.tint = 0.0;              // grey: the marks' colour is then the only colour in the picture
  d.objects.erase(o.object); // the object draws at the finding's margin, not its own
  // Grey from the surroundings (black) to the structure's peak (white): the find stands out
  // from the object's own bright parts instead of saturating with them.
  const ShellStructure& st = o.structures.at(finding.structure);
  const double low = o.shells.back().stats.median;
  const double high = std::max(static_cast<double>(st.peak), low + DisplayLimits::kMinWindow);
  d.window = high - low;
  d.level = 0.5 * (high + low);
  logic.SetDisplay(d);
  return side ? finding.sideCamera : finding.camera;
}

std::array<std::uint8_t, 3> QaMarkColour(const Scene& scene)
{
  static const std::array<std::uint8_t, 3> candidates[] = { { 255, 0, 255 }, { 0, 255, 0 },
                                                            { 255, 255, 0 }, { 0, 255, 255 },
                                                            { 255, 0, 0 },   { 0, 0, 255 } };
  // The first candidate far from every object colour (magenta, unless an object is near it:
  // bright over any grey); failing that, the one whose nearest object colour is farthest.
  std::array<std::uint8_t, 3> best = candidates[0];
  double bestDistance = -1.0;
  for (const auto& c : candidates)
  {
    double nearest = 1e300;
    for (const SceneObject& so : scene.Objects())
    {
      const glm::dvec3 d = glm::dvec3(c[0], c[1], c[2]) / 255.0 - glm::dvec3(so.color);
      nearest = std::min(nearest, glm::length(d));
    }
    if (nearest >= 0.5)
    {
      return c;
    }
    if (nearest > bestDistance)
    {
      bestDistance = nearest;
      best = c;
    }
  }
  return best;
}

namespace
{
// The pixels each voxel of the structure covers on the screen: its centre projected, widened
// to half the voxel's largest side at its depth (at least the pixel it falls in).
std::vector<char> StructureFootprint(const Scene& scene,
                                     const ShellStructure& st,
                                     const Camera& camera)
{
  const Grid& grid = scene.LabelGrid();
  const double half = 0.5 * std::max({ grid.spacing.x, grid.spacing.y, grid.spacing.z });
  std::vector<char> inside(static_cast<std::size_t>(camera.width) * camera.height, 0);
  const ViewFrame view(camera);
  for (std::uint32_t v : st.voxelIndices)
  {
    const glm::dvec3 at = view.Project(grid.WorldFromIndex(glm::dvec3(grid.IndexFromLinear(v))));
    if (!camera.parallel && at.z <= 0.0)
    {
      continue; // behind the eye
    }
    // Capped: a voxel right at the eye would otherwise cover the whole screen many times over
    // (past the cap a close view shows the voxels' squares apart, each outlined).
    const double r = std::min(half * camera.PixelsPerMm(at.z), 32.0);
    const int x0 = std::max(0, static_cast<int>(std::floor(at.x - r)));
    const int x1 = std::min(camera.width - 1, static_cast<int>(std::floor(at.x + r)));
    const int y0 = std::max(0, static_cast<int>(std::floor(at.y - r)));
    const int y1 = std::min(camera.height - 1, static_cast<int>(std::floor(at.y + r)));
    for (int y = y0; y <= y1; ++y)
    {
      for (int x = x0; x <= x1; ++x)
      {
        inside[static_cast<std::size_t>(y) * camera.width + x] = 1;
      }
    }
  }
  return inside;
}

// The footprint's outline: its pixels with a side on a pixel outside it (or on the edge).
void AddOutline(const std::vector<char>& inside, int width, int height, std::vector<char>& marked)
{
  auto in = [&](int x, int y)
  {
    return x >= 0 && y >= 0 && x < width && y < height &&
           inside[static_cast<std::size_t>(y) * width + x] != 0;
  };
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      if (in(x, y) && (!in(x - 1, y) || !in(x + 1, y) || !in(x, y - 1) || !in(x, y + 1)))
      {
        marked[static_cast<std::size_t>(y) * width + x] = 1;
      }
    }
  }
}

// The ring: the pixels whose centres lie within a pixel of the circle.
void AddRing(const QaMarks& marks, std::vector<char>& marked)
{
  const int x0 = std::max(0, static_cast<int>(std::floor(marks.centre.x - marks.radius - 2)));
  const int x1 = std::min(marks.width - 1, static_cast<int>(marks.centre.x + marks.radius + 2));
  const int y0 = std::max(0, static_cast<int>(std::floor(marks.centre.y - marks.radius - 2)));
  const int y1 = std::min(marks.height - 1, static_cast<int>(marks.centre.y + marks.radius + 2));
  for (int y = y0; y <= y1; ++y)
  {
    for (int x = x0; x <= x1; ++x)
    {
      const double d = glm::length(glm::dvec2(x + 0.5, y + 0.5) - marks.centre);
      if (std::abs(d - marks.radius) <= 1.0)
      {
        marked[static_cast<std::size_t>(y) * marks.width + x] = 1;
      }
    }
  }
}
} // namespace

QaMarks QaFindingMarks(const Scene& scene,
                       const QaReport& report,
                       const QaPicture& finding,
                       const Camera& camera)
{
  camera.Validate();
  const ShellStructure& st = report.objects.at(finding.object).structures.at(finding.structure);
  QaMarks marks;
  marks.width = camera.width;
  marks.height = camera.height;
  marks.rgb = QaMarkColour(scene);
  const glm::dvec3 at = camera.Project(st.centroidLps);
  marks.visible = (camera.parallel || at.z > 0.0) && at.x >= 0.0 && at.y >= 0.0 &&
                  at.x <= camera.width && at.y <= camera.height;
  marks.centre = { at.x, at.y };
  // Large enough to be seen beside the find at any size, small enough not to frame the object.
  marks.radius = std::max(6.0, 0.04 * std::min(camera.width, camera.height));
  std::vector<char> marked(static_cast<std::size_t>(camera.width) * camera.height, 0);
  AddOutline(StructureFootprint(scene, st, camera), camera.width, camera.height, marked);
  if (marks.visible)
  {
    AddRing(marks, marked);
  }
  for (std::size_t p = 0; p < marked.size(); ++p)
  {
    if (marked[p] != 0)
    {
      marks.pixels.push_back(static_cast<std::uint32_t>(p));
    }
  }
  return marks;
}

void DrawQaMarks(const QaMarks& marks, std::vector<std::uint8_t>& rgba)
{
  if (rgba.size() != 4 * static_cast<std::size_t>(marks.width) * marks.height)
  {
    throw Error("the marks are for a " + std::to_string(marks.width) + "x" +
                std::to_string(marks.height) + " picture; this one has " +
                std::to_string(rgba.size() / 4) + " pixels");
  }
  for (std::uint32_t p : marks.pixels)
  {
    std::copy(marks.rgb.begin(), marks.rgb.end(), rgba.begin() + 4 * std::size_t(p));
    rgba[4 * std::size_t(p) + 3] = 255;
  }
}

namespace
{
// One of a finding's pictures: shown, rendered in its window, marked and written to `png`.
QaMarks WriteQaPicture(SegmentedRayCastLogic& logic,
                       const QaReport& report,
                       const QaPicture& finding,
                       bool side,
                       const std::string& png)
{
  const Camera camera = ShowQaFinding(logic, report, finding, side);
  const Frame& frame = logic.Render(camera);
  const DisplayState& d = logic.Display();
  std::vector<std::uint8_t> rgba = ToRgba8(frame, logic.GetScene(), d.window, d.level, d.tint);
  for (std::size_t a = 3; a < rgba.size(); a += 4)
  {
    rgba[a] = 255; // the premultiplied colour is the picture over black
  }
  QaMarks marks = QaFindingMarks(logic.GetScene(), report, finding, camera);
  DrawQaMarks(marks, rgba);
  WritePng(rgba, frame.width, frame.height, 4, png);
  return marks;
}
} // namespace

void RenderQaPictures(SegmentedRayCastLogic& logic,
                      const QaReport& report,
                      std::vector<QaPicture>& pictures,
                      const std::string& folder)
{
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error)
  {
    throw Error(folder + ": cannot make the pictures' folder (" + error.message() + ")");
  }
  const Scene& scene = logic.GetScene();
  std::vector<char> visible;
  for (std::size_t k = 0; k < scene.Objects().size(); ++k)
  {
    visible.push_back(logic.IsObjectVisible(k) ? 1 : 0);
  }
  std::map<std::uint16_t, int> counts;
  for (QaPicture& p : pictures)
  {
    const std::uint16_t label = report.objects.at(p.object).label;
    const std::string stem = (std::filesystem::path(folder) / ("qa-" + std::to_string(label) + "-" +
                                                               std::to_string(++counts[label])))
                               .string();
    p.png = stem + ".png";
    p.sidePng = stem + "-b.png";
    p.marks = WriteQaPicture(logic, report, p, false, p.png);
    p.sideMarks = WriteQaPicture(logic, report, p, true, p.sidePng);
  }
  for (std::size_t k = 0; k < visible.size(); ++k)
  {
    logic.SetObjectVisible(k, visible[k] != 0);
  }
}

namespace
{
bool EndsWith(const std::string& text, const std::string& end)
{
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

// Said before ITK is asked to write: a folder that is not there, or a format that is no label
// map's, would only reach ITK's error path (which leaks teem's state for NRRD).
void CheckExportPath(const std::string& path)
{
  std::string lower = path;
  for (char& c : lower)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  bool known = false;
  for (const char* ext : { ".nrrd", ".nhdr", ".nii", ".nii.gz", ".mha", ".mhd" })
  {
    known = known || EndsWith(lower, ext);
  }
  if (!known)
  {
    throw Error(path + ": a label map is written as .seg.nrrd (3D Slicer), .nrrd, .nii(.gz) or "
                       ".mha; this extension is none of them");
  }
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!folder.empty() && !std::filesystem::is_directory(folder, error))
  {
    throw Error(path + ": the folder " + folder.string() + " does not exist");
  }
}
} // namespace

namespace
{
// The label map an export writes: its layers' voxels (a second layer only for a .seg.nrrd whose
// finds overlap the dilated object), its segments with their layers, and each segment's voxel
// count, counted in the written voxels.
struct ExportedLabels
{
  std::vector<std::shared_ptr<std::vector<std::uint16_t>>> layers;
  std::vector<LabelObject> segments;
  std::vector<int> segmentLayers;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> counts;
};

// Whether any voxel of the structure is already the dilated object's.
bool OverlapsObject(const ShellStructure& st, const std::vector<std::uint16_t>& voxels)
{
  return std::any_of(st.voxelIndices.begin(),
                     st.voxelIndices.end(),
                     [&](std::uint32_t v) { return voxels[v] != 0; });
}

// The report's flagged structures as segments of their own, labelled above every scene label,
// every voxel of each kept: where a structure overlaps the dilated object it goes to a second
// layer of a layered file (`layered`), or, in a plain label map, wins over the dilation there.
void AddFlaggedStructures(const Scene& scene,
                          const SceneObject& so,
                          const ObjectQa& report,
                          bool layered,
                          ExportedLabels& exported)
{
  std::uint16_t next = 0;
  for (const SceneObject& other : scene.Objects())
  {
    next = std::max(next, other.label);
  }
  std::size_t n = 0;
  for (const ShellStructure& st : report.structures)
  {
    if (!st.flagged || next == 65535 || st.voxelIndices.empty())
    {
      continue;
    }
    ++next;
    const bool overlaps = layered && OverlapsObject(st, *exported.layers.front());
    if (overlaps && exported.layers.size() == 1)
    {
      exported.layers.push_back(
        std::make_shared<std::vector<std::uint16_t>>(exported.layers.front()->size(), 0));
    }
    std::vector<std::uint16_t>& voxels = *exported.layers[overlaps ? 1 : 0];
    for (std::uint32_t v : st.voxelIndices)
    {
      voxels[v] = next;
    }
    exported.segments.push_back(
      { next, so.name + " miss " + std::to_string(++n), StructureColor(n - 1) });
    exported.segmentLayers.push_back(overlaps ? 1 : 0);
  }
}

// Each segment's voxels as written (a find that won over the dilation took the object's there).
void CountSegments(ExportedLabels& exported)
{
  std::vector<std::vector<std::uint64_t>> histograms;
  for (const auto& layer : exported.layers)
  {
    std::vector<std::uint64_t> h(65536, 0);
    for (std::uint16_t v : *layer)
    {
      ++h[v];
    }
    histograms.push_back(std::move(h));
  }
  exported.counts.clear();
  for (std::size_t s = 0; s < exported.segments.size(); ++s)
  {
    const std::uint16_t label = exported.segments[s].label;
    exported.counts.emplace_back(label, histograms[exported.segmentLayers[s]][label]);
  }
}

// 3D Slicer's segmentation fields (.seg.nrrd): one set per segment, each in its layer.
void PutSlicerSegmentFields(itk::MetaDataDictionary& dict,
                            const ExportedLabels& exported,
                            const Grid& grid)
{
  auto put = [&](const std::string& key, const std::string& value)
  { itk::EncapsulateMetaData<std::string>(dict, key, value); };
  put("Segmentation_MasterRepresentation", "Binary labelmap");
  put("Segmentation_ContainedRepresentationNames", "Binary labelmap|");
  put("Segmentation_ReferenceImageExtentOffset", "0 0 0");
  const std::string extent = "0 " + std::to_string(grid.dims.x - 1) + " 0 " +
                             std::to_string(grid.dims.y - 1) + " 0 " +
                             std::to_string(grid.dims.z - 1);
  for (std::size_t i = 0; i < exported.segments.size(); ++i)
  {
    const LabelObject& segment = exported.segments[i];
    const std::string key = "Segment" + std::to_string(i) + "_";
    const glm::vec4& c = segment.color;
    put(key + "ID", "Segment_" + std::to_string(segment.label));
    put(key + "Name", segment.name);
    put(key + "Color", Number(c.r, 6) + " " + Number(c.g, 6) + " " + Number(c.b, 6));
    put(key + "ColorAutoGenerated", "0");
    put(key + "LabelValue", std::to_string(segment.label));
    put(key + "Layer", std::to_string(exported.segmentLayers[i]));
    put(key + "Extent", extent);
    put(key + "Tags", "Segmentation.Status:inprogress|");
  }
}

// Two layers as one image of two components a voxel (the layer axis first, as Slicer writes
// overlapping segments), with the label grid's geometry.
void WriteLayered(const ExportedLabels& exported, const Grid& grid, const std::string& path)
{
  auto geometry = itkbridge::Wrap(grid, exported.layers.front()->data());
  using LayeredImage = itk::VectorImage<std::uint16_t, 3>;
  auto image = LayeredImage::New();
  image->SetRegions(geometry->GetLargestPossibleRegion());
  image->SetSpacing(geometry->GetSpacing());
  image->SetOrigin(geometry->GetOrigin());
  image->SetDirection(geometry->GetDirection());
  const unsigned layers = static_cast<unsigned>(exported.layers.size());
  image->SetNumberOfComponentsPerPixel(layers);
  image->Allocate();
  std::uint16_t* out = image->GetBufferPointer();
  const std::size_t count = grid.VoxelCount();
  for (std::size_t v = 0; v < count; ++v)
  {
    for (unsigned l = 0; l < layers; ++l)
    {
      out[v * layers + l] = (*exported.layers[l])[v];
    }
  }
  PutSlicerSegmentFields(image->GetMetaDataDictionary(), exported, grid);
  itkbridge::Write(image.GetPointer(), path);
}

// Writes the export: a .seg.nrrd with Slicer's fields (layered when finds overlap the object),
// or a plain label map with an ITK-SNAP label description file beside it.
void WriteExport(const ExportedLabels& exported, const Grid& grid, const std::string& path)
{
  if (!EndsWith(path, ".seg.nrrd"))
  {
    auto image = itkbridge::Wrap(grid, exported.layers.front()->data());
    itkbridge::Write(image.GetPointer(), path);
    WriteLabelDescriptions(exported.segments, path + ".txt");
    return;
  }
  if (exported.layers.size() > 1)
  {
    WriteLayered(exported, grid, path);
    return;
  }
  auto image = itkbridge::Wrap(grid, exported.layers.front()->data());
  PutSlicerSegmentFields(image->GetMetaDataDictionary(), exported, grid);
  itkbridge::Write(image.GetPointer(), path);
}
} // namespace

std::vector<std::pair<std::uint16_t, std::uint64_t>> ExportDilatedObject(const Scene& scene,
                                                                         std::size_t object,
                                                                         double marginMm,
                                                                         const ObjectQa* report,
                                                                         const std::string& path)
{
  CheckExportPath(path);
  const SceneObject& so = scene.Object(object);
  const Grid& grid = scene.LabelGrid();
  ExportedLabels exported;
  exported.layers.push_back(std::make_shared<std::vector<std::uint16_t>>(grid.VoxelCount(), 0));
  for (std::uint32_t v : DilatedObjectVoxels(scene, object, marginMm))
  {
    (*exported.layers.front())[v] = so.label;
  }
  exported.segments.push_back({ so.label, so.name + " +" + Number(marginMm, 1) + " mm", so.color });
  exported.segmentLayers.push_back(0);
  if (report != nullptr)
  {
    AddFlaggedStructures(scene, so, *report, EndsWith(path, ".seg.nrrd"), exported);
  }
  CountSegments(exported);
  // An empty segment would be listed in the file with nothing in it: left out, and said.
  for (std::size_t s = exported.segments.size(); s-- > 0;)
  {
    if (exported.counts[s].second == 0)
    {
      exported.segments.erase(exported.segments.begin() + static_cast<std::ptrdiff_t>(s));
      exported.segmentLayers.erase(exported.segmentLayers.begin() + static_cast<std::ptrdiff_t>(s));
    }
  }
  WriteExport(exported, grid, path);
  return exported.counts;
}

} // namespace segrc
