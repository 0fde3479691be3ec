// The margin QA report as a user gets it: the exports reload (in this reader, as 3D Slicer's and
// ITK-SNAP's files) with the voxel counts the report gave, the JSON holds the flags and their
// views, the pictures are written without changing what the user had shown, and segrc_qa says
// what it found and what was wrong with its options.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ImageIO.h"
#include "MarginQaReport.h"
#include "SegmentedRayCastLogic.h"
#include "TestSupport.h"

using namespace segrc;

namespace
{
const std::string kQa = SEGRC_QA_PROGRAM;
const std::string kPhantom = SEGRC_PHANTOM_PROGRAM;

std::map<std::uint16_t, std::uint64_t> Count(const LabelMap& labels)
{
  std::map<std::uint16_t, std::uint64_t> counts;
  for (std::size_t v = 0; v < labels.GetGrid().VoxelCount(); ++v)
    if (labels.Voxels()[v] != 0)
      ++counts[labels.Voxels()[v]];
  return counts;
}

struct Loaded
{
  SegmentedRayCastLogic logic;
  QaReport report;
  std::size_t organ = 0; // index in report.objects
};

// The voxels of each segment of an export as read back, by name, over all its layers.
std::map<std::string, std::uint64_t> CountByName(const std::vector<LabelMap>& layers)
{
  std::map<std::string, std::uint64_t> counts;
  for (const LabelMap& layer : layers)
    for (const auto& [label, n] : Count(layer))
      counts[layer.FindObject(label) ? layer.FindObject(label)->name : "?"] += n;
  return counts;
}

std::unique_ptr<Loaded> LoadPhantom()
{
  auto l = std::make_unique<Loaded>();
  l->logic.LoadPhantom();
  l->report = MarginQa(l->logic.GetScene());
  while (l->report.objects[l->organ].name != "organ")
    ++l->organ;
  return l;
}
} // namespace

TEST(MarginQaReport, ExportsReloadWithTheReportsVoxelCounts)
{
  const auto l = LoadPhantom();
  const ObjectQa& organ = l->report.objects[l->organ];
  const std::string dir = test::ScratchDir("qa-export");
  const Study& study = l->logic.GetStudy();
  for (const std::string name : { "organ.seg.nrrd", "organ.nrrd", "organ.nii.gz" })
  {
    const std::string path = dir + "/" + name;
    const auto written = ExportDilatedObject(l->logic.GetScene(), organ.object, 3.0, &organ, path);
    ASSERT_EQ(written.size(), 2u) << "the organ and its one flagged structure";
    const bool slicer = name == "organ.seg.nrrd";
    // The dilated organ is the report's: the organ's voxels plus its 3 mm shell (in a plain
    // label map less the find's voxels there, which win).
    const std::uint64_t dilated = organ.inside.voxels + organ.shells[2].stats.voxels;
    EXPECT_EQ(written[0].first, 1);
    if (slicer)
      EXPECT_EQ(written[0].second, dilated);
    else
      EXPECT_GE(written[0].second + written[1].second, dilated);
    EXPECT_GT(written[1].first, 3) << "a new label after the study's";
    EXPECT_GT(written[1].second, 100u);

    LabelMapReadOptions options;
    options.imageGrid = &study.image.GetGrid();
    if (!slicer)
      options.descriptionPath = path + ".txt";
    std::vector<std::string> warnings;
    const std::vector<LabelMap> layers = ReadLabelLayers(path, options, warnings);
    // The find reaches into the 3 mm shell: Slicer's file holds it in a layer of its own.
    ASSERT_EQ(layers.size(), slicer ? 2u : 1u) << name;
    EXPECT_TRUE(warnings.empty()) << name << ": " << warnings.front();
    const auto counts = CountByName(layers);
    ASSERT_EQ(counts.size(), 2u) << name;
    EXPECT_EQ(counts.at("organ +3.0 mm"), written[0].second) << name;
    EXPECT_EQ(counts.at("organ miss 1"), written[1].second) << name;
    const LabelObject* object = layers.front().FindObject(1);
    ASSERT_NE(object, nullptr);
    EXPECT_EQ(object->name, "organ +3.0 mm") << name;
    const glm::vec4 colour = l->logic.GetScene().Object(organ.object).color;
    EXPECT_NEAR(object->color.r, colour.r, 1e-2) << name;
    EXPECT_NEAR(object->color.g, colour.g, 1e-2) << name;
  }
  // Without the report: the dilated object alone.
  const auto alone =
    ExportDilatedObject(l->logic.GetScene(), organ.object, 1.0, nullptr, dir + "/a.nrrd");
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_EQ(alone[0].second, organ.inside.voxels + organ.shells[0].stats.voxels);
  // Refused before anything is written: a missing folder, a format that holds no label map.
  const std::string noFolder = test::ErrorOf(
    [&]
    {
      ExportDilatedObject(
        l->logic.GetScene(), organ.object, 1.0, nullptr, dir + "/no-such-folder/a.nrrd");
    });
  EXPECT_NE(noFolder.find("no-such-folder/a.nrrd: the folder"), std::string::npos) << noFolder;
  const std::string png = test::ErrorOf(
    [&] { ExportDilatedObject(l->logic.GetScene(), organ.object, 1.0, nullptr, dir + "/a.png"); });
  EXPECT_NE(png.find("a.png: a label map is written as"), std::string::npos) << png;
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.png"));
}

// At a margin larger than the report's, the dilated object covers its finds: every find is still
// written whole (a second layer of a .seg.nrrd; over the dilation in a plain label map).
TEST(MarginQaReport, ExportsKeepEveryFindWhateverTheMargin)
{
  const auto l = LoadPhantom();
  const std::string dir = test::ScratchDir("qa-export-finds");
  const Study& study = l->logic.GetStudy();
  for (const ObjectQa& o : l->report.objects)
  {
    std::vector<const ShellStructure*> flagged;
    for (const ShellStructure& st : o.structures)
      if (st.flagged)
        flagged.push_back(&st);
    if (flagged.empty())
      continue;
    const std::uint64_t dilated = DilatedObjectVoxels(l->logic.GetScene(), o.object, 8.0).size();
    for (const std::string ext : { ".seg.nrrd", ".nrrd", ".nii.gz", ".mha" })
    {
      const std::string path = dir + "/" + o.name + ext;
      const auto written = ExportDilatedObject(l->logic.GetScene(), o.object, 8.0, &o, path);
      ASSERT_EQ(written.size(), 1 + flagged.size()) << path;
      LabelMapReadOptions options;
      options.imageGrid = &study.image.GetGrid();
      if (ext != ".seg.nrrd")
        options.descriptionPath = path + ".txt";
      std::vector<std::string> warnings;
      const std::vector<LabelMap> layers = ReadLabelLayers(path, options, warnings);
      EXPECT_TRUE(warnings.empty()) << path << ": " << warnings.front();
      const auto counts = CountByName(layers);
      EXPECT_EQ(counts.size(), 1 + flagged.size()) << path << ": no segment is empty";
      std::uint64_t finds = 0;
      for (std::size_t f = 0; f < flagged.size(); ++f)
      {
        const std::string name = o.name + " miss " + std::to_string(f + 1);
        ASSERT_EQ(counts.count(name), 1u) << path << ": " << name;
        EXPECT_EQ(counts.at(name), flagged[f]->voxels) << path << ": " << name;
        EXPECT_EQ(written[f + 1].second, flagged[f]->voxels) << path << ": " << name;
        finds += flagged[f]->voxels;
      }
      const std::uint64_t object = counts.at(o.name + " +8.0 mm");
      if (ext == ".seg.nrrd")
      {
        EXPECT_EQ(layers.size(), 2u) << path << ": the finds overlap the dilated object";
        EXPECT_EQ(object, dilated) << path << ": the dilated object stays whole";
      }
      else
      {
        EXPECT_LT(object, dilated) << path << ": the finds win over the dilation";
        EXPECT_GE(object + finds, dilated) << path;
      }
    }
  }
}

// A segment that would be empty is left out of the file (and its count of 0 returned, for the
// caller to say so); a flagged structure with no voxels is no segment at all.
TEST(MarginQaReport, AnExportListsNoEmptySegment)
{
  const auto l = LoadPhantom();
  const Scene& scene = l->logic.GetScene();
  ObjectQa covering = l->report.objects[l->organ];
  covering.structures.assign(2, ShellStructure{});
  covering.structures[0].flagged = true; // no voxels
  covering.structures[1].flagged = true; // every voxel of the dilated organ
  covering.structures[1].voxelIndices = DilatedObjectVoxels(scene, covering.object, 2.0);
  covering.structures[1].voxels = covering.structures[1].voxelIndices.size();
  const std::string dir = test::ScratchDir("qa-export-empty");
  const Grid& grid = l->logic.GetStudy().image.GetGrid();
  for (const std::string name : { "all.nrrd", "all.seg.nrrd" })
  {
    const std::string path = dir + "/" + name;
    const auto written = ExportDilatedObject(scene, covering.object, 2.0, &covering, path);
    ASSERT_EQ(written.size(), 2u) << name << ": the structure with no voxels is no segment";
    EXPECT_EQ(written[1].second, covering.structures[1].voxels) << name;
    LabelMapReadOptions options;
    options.imageGrid = &grid;
    if (name == "all.nrrd")
      options.descriptionPath = path + ".txt";
    std::vector<std::string> warnings;
    const auto counts = CountByName(ReadLabelLayers(path, options, warnings));
    if (name == "all.nrrd")
    {
      // The find won over every voxel of the organ: the organ's segment is left out.
      EXPECT_EQ(written[0].second, 0u);
      EXPECT_EQ(counts.size(), 1u);
      EXPECT_EQ(counts.count("organ +2.0 mm"), 0u);
      std::ifstream in(path + ".txt");
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      EXPECT_EQ(text.find("organ +2.0 mm"), std::string::npos) << text;
    }
    else
    {
      EXPECT_EQ(written[0].second, covering.structures[1].voxels); // layered: both whole
      EXPECT_EQ(counts.size(), 2u);
    }
  }
}

TEST(MarginQaReport, JsonHoldsTheFlagsAndTheirViewsAndPicturesLeaveVisibilityAlone)
{
  const auto l = LoadPhantom();
  const std::string dir = test::ScratchDir("qa-json");
  std::vector<QaPicture> views = QaViews(l->report, l->logic.GetScene(), 96, 80);
  ASSERT_EQ(views.size(), 2u) << "the missed vessel and the hilum";
  l->logic.SetObjectVisible(0, false);
  RenderQaPictures(l->logic, l->report, views, dir + "/pictures");
  EXPECT_FALSE(l->logic.IsObjectVisible(0));
  for (std::size_t k = 1; k < l->logic.GetScene().Objects().size(); ++k)
    EXPECT_TRUE(l->logic.IsObjectVisible(k));
  for (const QaPicture& p : views)
  {
    ASSERT_TRUE(std::filesystem::exists(p.png)) << p.png;
    EXPECT_GT(std::filesystem::file_size(p.png), 500u);
    // What the picture shows: from its camera, the pixel over the structure's centroid is the
    // object's, and its deep MIP is the find, brighter than anything the object holds.
    const ObjectQa& o = l->report.objects[p.object];
    const ShellStructure& st = o.structures[p.structure];
    const Camera camera = ShowQaFinding(l->logic, l->report, p);
    const Frame& frame = l->logic.Render(camera);
    const glm::dvec3 at = camera.Project(st.centroidLps);
    ASSERT_GT(at.z, 0.0);
    const std::size_t pixel = frame.Index(static_cast<int>(at.x), static_cast<int>(at.y));
    EXPECT_EQ(frame.object[pixel], static_cast<std::int32_t>(o.object)) << o.name;
    EXPECT_GT(frame.value[pixel], o.inside.max) << o.name;
    EXPECT_DOUBLE_EQ(l->logic.Display().labelMarginMm, p.marginMm);
  }
  WriteQaJson(l->report, views, dir + "/qa.json");
  std::ifstream in(dir + "/qa.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["objects"].size(), 3u);
  std::size_t flagged = 0;
  std::size_t withView = 0;
  for (const auto& o : j["objects"])
  {
    EXPECT_EQ(o["shells"].size(), 4u);
    for (const auto& s : o["structures"])
    {
      flagged += s["flagged"].get<bool>() ? 1 : 0;
      if (s.contains("view"))
      {
        ++withView;
        EXPECT_TRUE(s["flagged"].get<bool>());
        EXPECT_EQ(s["view"]["position"].size(), 3u);
        EXPECT_FALSE(s["view"]["png"].get<std::string>().empty());
      }
      // Every structure says whether it passes through the margin, and its shape.
      EXPECT_TRUE(s["passing"].is_boolean());
      EXPECT_NE(std::string("tube sheet blob").find(s["shape"].get<std::string>()),
                std::string::npos)
        << s["shape"];
      EXPECT_EQ(s["axesMm"].size(), 3u);
      // RAS is LPS with x and y negated.
      EXPECT_DOUBLE_EQ(s["centroidRas"][0].get<double>(), -s["centroidLps"][0].get<double>());
    }
  }
  EXPECT_EQ(flagged, 2u);
  EXPECT_EQ(withView, 2u);
  EXPECT_NE(test::ErrorOf([&] { WriteQaJson(l->report, views, dir + "/none/qa.json"); })
              .find("none/qa.json"),
            std::string::npos);
}

TEST(MarginQaReport, APassingStructureIsListedWithItsShape)
{
  // A report with one structure that passes through the margin: the table marks it PASS with
  // its shape and how far it was traced, and the JSON carries the same.
  QaReport report;
  report.marginsMm = { 5.0 };
  ObjectQa o;
  o.label = 4;
  o.name = "edema";
  o.shells.resize(1);
  ShellStructure st;
  st.voxels = 40;
  st.volumeMm3 = 40.0;
  st.passing = true;
  st.shape = "sheet";
  st.axesMm = { 4.0, 3.0, 0.5 };
  st.reachMm = 8.4;
  st.reason = "a sheet that runs on past the 5.0 mm margin";
  o.structures.push_back(st);
  o.reason = "complete: in its margin only 1 passing structure";
  report.objects.push_back(o);
  std::ostringstream table;
  WriteQaTable(report, table);
  EXPECT_NE(table.str().find("  PASS 40.0 mm3"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("sheet passing (traced to 8.4 mm)"), std::string::npos) << table.str();
  const nlohmann::json j = nlohmann::json::parse(QaJson(report, {}));
  const auto& s = j["objects"][0]["structures"][0];
  EXPECT_TRUE(s["passing"].get<bool>());
  EXPECT_EQ(s["shape"], "sheet");
  EXPECT_DOUBLE_EQ(s["reachMm"].get<double>(), 8.4);
  EXPECT_DOUBLE_EQ(s["axesMm"][2].get<double>(), 0.5);
  EXPECT_FALSE(s["flagged"].get<bool>());
}

TEST(MarginQaReport, ProgramReportsExportsAndRefusesBadOptions)
{
  const std::string dir = test::ScratchDir("qa-program");
  std::string out;
  ASSERT_EQ(test::Run(kPhantom + " --output " + dir, out), 0) << out;
  ASSERT_EQ(test::Run(kQa + " --phantom " + dir + " --json " + dir + "/qa.json --pictures " + dir +
                        "/pictures --size 64x64 --export " + dir +
                        "/kidney.seg.nrrd --object kidney --margin 2",
                      out),
            0)
    << out;
  for (const char* expected : { "organ (label 1)",
                                "kidney (label 2)",
                                "tumour (label 3)",
                                "in neither the label map nor the tubes, a likely miss",
                                "notch of the kidney",
                                "=> complete",
                                "picture: ",
                                "exported " })
    EXPECT_NE(out.find(expected), std::string::npos) << expected << "\n" << out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/qa.json"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/kidney.seg.nrrd"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/pictures/qa-2-1.png"));

  EXPECT_EQ(test::Run(kQa + " --phantom " + dir + " --margins 3,1", out), 1) << out;
  EXPECT_NE(out.find("margins ascend"), std::string::npos) << out;
  EXPECT_EQ(test::Run(kQa + " --phantom " + dir + " --margins 1,x", out), 2) << out;
  EXPECT_NE(out.find("'x' is not a number"), std::string::npos) << out;
  EXPECT_EQ(test::Run(kQa + " --phantom " + dir + " --export a.nrrd", out), 2) << out;
  EXPECT_NE(out.find("--export needs --object"), std::string::npos) << out;
  EXPECT_EQ(test::Run(kQa + " --phantom " + dir + " --export a.nrrd --object tube:1", out), 2)
    << out;
  EXPECT_NE(out.find("is a tube"), std::string::npos) << out;
}

TEST(MarginQaReport, ThresholdOfALevelSetAndTheAortasEdge)
{
  // VMTK's level set of the aorta as its label (<= 0), and the same drawn 1.5 mm inside the wall.
  const std::string folder = test::SharedData("vmtk_aorta");
  SEGRC_REQUIRE_SHARED(folder);
  for (const double inside : { 0.0, -1.5 })
  {
    StudyFiles files;
    files.image = folder + "/aorta.mha";
    files.thresholdImage = folder + "/aorta-final-levelset.mha";
    files.threshold = ThresholdSpec{ -1e9, inside, false };
    SegmentedRayCastLogic logic;
    logic.LoadStudy(files);
    const QaReport report = MarginQa(logic.GetScene());
    ASSERT_EQ(report.objects.size(), 1u);
    const ObjectQa& aorta = report.objects.front();
    EXPECT_GT(aorta.inside.voxels, 4000u);
    EXPECT_EQ(aorta.edgeOutside, inside < 0.0) << inside << ": " << aorta.reason;
    EXPECT_EQ(aorta.flagged, inside < 0.0) << inside << ": " << aorta.reason;
  }
}

TEST(MarginQaReport, ThresholdOfAnImageOffTheGridIsRefused)
{
  const std::string dir = test::ScratchDir("qa-threshold-of");
  std::string out;
  ASSERT_EQ(test::Run(kPhantom + " --size 32x32x16 --output " + dir + "/small", out), 0) << out;
  ASSERT_EQ(test::Run(kPhantom + " --size 40x32x16 --output " + dir + "/other", out), 0) << out;
  StudyFiles files;
  files.image = dir + "/small/phantom-image.mha";
  files.thresholdImage = dir + "/other/phantom-image.mha";
  files.threshold = ThresholdSpec{ 200.0, 1e9, false };
  const std::string error = test::ErrorOf([&] { LoadStudy(files); });
  EXPECT_NE(error.find("other/phantom-image.mha: not on the grid of"), std::string::npos) << error;
  files.threshold.reset();
  EXPECT_NE(test::ErrorOf([&] { LoadStudy(files); }).find("needs --threshold"), std::string::npos);
  EXPECT_EQ(test::Run(kQa + " --image " + files.image + " --threshold-of " + files.image, out), 2)
    << out;
  EXPECT_NE(out.find("--threshold-of needs --threshold"), std::string::npos) << out;
}
