#include "MarginQaReport.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <itkMetaDataObject.h>
#include <nlohmann/json.hpp>

#include "Error.h"
#include "FrameIO.h"
#include "ItkSupport.h"
#include "LabelDescriptionIO.h"
#include "SegmentedRayCastLogic.h"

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
        << o.name << " (label " << o.label << "): " << o.inside.voxels << " voxels, median "
        << o.inside.median << ", p95 " << o.inside.p95 << ", max " << o.inside.max << "\n";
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
      if (!st.flagged && n >= 3)
      {
        continue; // noise: the first few are enough to show what was left out
      }
      ++n;
      out << "  " << (st.flagged ? "FLAG " : "     ") << Number(st.volumeMm3, 1) << " mm3 ("
          << st.voxels << " voxels) at LPS " << Point(st.centroidLps) << " RAS "
          << Point(Ras(st.centroidLps)) << ", from " << Number(st.firstMarginMm, 1)
          << " mm (all by " << Number(st.wholeMarginMm, 1) << "), mean " << st.mean << ", peak "
          << st.peak;
      if (!st.touchesLabels.empty() || !st.touchesTubes.empty())
      {
        out << ", touches";
        for (std::uint16_t l : st.touchesLabels)
          out << " label " << l;
        for (int t : st.touchesTubes)
          out << " tube " << t;
      }
      out << "\n         " << st.reason << "\n";
    }
    if (o.structures.size() > n)
    {
      out << "       (" << o.structures.size() - n << " more noise-sized spots)\n";
    }
    out << "  => " << o.reason << "\n";
  }
  out << "\nworking memory: " << Number(static_cast<double>(report.peakWorkingBytes) / 1048576.0, 1)
      << " MiB at most (one object's grown box at a time)\n";
}

namespace
{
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
                     { "flagged", st.flagged },
                     { "reason", st.reason } };
  for (const QaPicture& p : pictures)
  {
    if (p.object == i && p.structure == s)
    {
      sj["view"] = { { "marginMm", p.marginMm },
                     { "position", Vec(p.camera.position) },
                     { "focalPoint", Vec(p.camera.focalPoint) },
                     { "viewUp", Vec(p.camera.viewUp) },
                     { "viewAngle", p.camera.viewAngle },
                     { "png", p.png } };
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
  return root.dump(2);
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
      views.push_back(p);
    }
  }
  return views;
}

Camera ShowQaFinding(SegmentedRayCastLogic& logic, const QaReport& report, const QaPicture& finding)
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
  d.objects.erase(o.object); // the object draws at the finding's margin, not its own
  // Grey from the surroundings (black) to the structure's peak (white): the find stands out
  // from the object's own bright parts instead of saturating with them.
  const ShellStructure& st = o.structures.at(finding.structure);
  const double low = o.shells.back().stats.median;
  const double high = std::max(static_cast<double>(st.peak), low + DisplayLimits::kMinWindow);
  d.window = high - low;
  d.level = 0.5 * (high + low);
  logic.SetDisplay(d);
  return finding.camera;
}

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
    const Camera camera = ShowQaFinding(logic, report, p);
    const Frame& frame = logic.Render(camera);
    const DisplayState& d = logic.Display();
    const std::uint16_t label = report.objects.at(p.object).label;
    p.png = (std::filesystem::path(folder) /
             ("qa-" + std::to_string(label) + "-" + std::to_string(++counts[label]) + ".png"))
              .string();
    std::vector<std::uint8_t> rgba = ToRgba8(frame, scene, d.window, d.level);
    for (std::size_t a = 3; a < rgba.size(); a += 4)
    {
      rgba[a] = 255; // the premultiplied colour is the picture over black
    }
    WritePng(rgba, frame.width, frame.height, 4, p.png);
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
// The label map an export writes: its voxels, its segments, and each segment's voxel count.
struct ExportedLabels
{
  std::shared_ptr<std::vector<std::uint16_t>> voxels;
  std::vector<LabelObject> segments;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> counts;
};

// The report's flagged structures as segments of their own, labelled above every scene label.
void AddFlaggedStructures(const Scene& scene,
                          const SceneObject& so,
                          const ObjectQa& report,
                          ExportedLabels& exported)
{
  std::vector<std::uint16_t>& voxels = *exported.voxels;
  std::uint16_t next = 0;
  for (const SceneObject& other : scene.Objects())
  {
    next = std::max(next, other.label);
  }
  std::size_t n = 0;
  for (const ShellStructure& st : report.structures)
  {
    if (!st.flagged || next == 65535)
    {
      continue;
    }
    ++next;
    std::uint64_t written = 0;
    for (std::uint32_t v : st.voxelIndices)
    {
      // The dilated object keeps what it covers; the structure takes the rest.
      if (voxels[v] == 0)
      {
        voxels[v] = next;
        ++written;
      }
    }
    exported.segments.push_back(
      { next, so.name + " miss " + std::to_string(++n), StructureColor(n - 1) });
    exported.counts.emplace_back(next, written);
  }
}

// 3D Slicer's segmentation fields (.seg.nrrd): one set per segment, all in one layer.
void PutSlicerSegmentFields(itk::MetaDataDictionary& dict,
                            const std::vector<LabelObject>& segments,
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
  for (std::size_t i = 0; i < segments.size(); ++i)
  {
    const std::string key = "Segment" + std::to_string(i) + "_";
    const glm::vec4& c = segments[i].color;
    put(key + "ID", "Segment_" + std::to_string(segments[i].label));
    put(key + "Name", segments[i].name);
    put(key + "Color", Number(c.r, 6) + " " + Number(c.g, 6) + " " + Number(c.b, 6));
    put(key + "ColorAutoGenerated", "0");
    put(key + "LabelValue", std::to_string(segments[i].label));
    put(key + "Layer", "0");
    put(key + "Extent", extent);
    put(key + "Tags", "Segmentation.Status:inprogress|");
  }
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
  exported.voxels = std::make_shared<std::vector<std::uint16_t>>(grid.VoxelCount(), 0);
  const std::vector<std::uint32_t> dilated = DilatedObjectVoxels(scene, object, marginMm);
  for (std::uint32_t v : dilated)
  {
    (*exported.voxels)[v] = so.label;
  }
  exported.segments.push_back({ so.label, so.name + " +" + Number(marginMm, 1) + " mm", so.color });
  exported.counts.emplace_back(so.label, dilated.size());
  if (report != nullptr)
  {
    AddFlaggedStructures(scene, so, *report, exported);
  }
  auto image = itkbridge::Wrap(grid, exported.voxels->data());
  const std::string suffix = ".seg.nrrd";
  const bool slicer = path.size() >= suffix.size() &&
                      path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  if (slicer)
  {
    PutSlicerSegmentFields(image->GetMetaDataDictionary(), exported.segments, grid);
  }
  itkbridge::Write(image.GetPointer(), path);
  if (!slicer)
  {
    WriteLabelDescriptions(exported.segments, path + ".txt");
  }
  return exported.counts;
}

} // namespace segrc
