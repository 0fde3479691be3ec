// 3D Slicer's own files, written here to Slicer's documented formats: segmentations (.seg.nrrd,
// one layer or several with overlapping segments), colour tables (.ctbl and colour .txt) and
// Markups curves (.mrk.json), and what a user sees when one is damaged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "ImageIO.h"
#include "LabelDescriptionIO.h"
#include "SegmentedRayCastLogic.h"
#include "StandardViews.h"
#include "Study.h"
#include "TestSupport.h"
#include "TubeTreeIO.h"

namespace
{
using namespace segrc;

constexpr int kN = 24;

struct Segment
{
  std::string name;
  std::string color; // "r g b" in 0..1
  int value;
  int layer;
};

// A .seg.nrrd as Slicer 5 writes it: uint8 voxels, one component per layer ("list" axis first),
// the segment table as key:=value pairs. `voxel(i, j, k, layer)` gives the value.
template<typename F>
std::string WriteSegNrrd(const std::string& path,
                         int layers,
                         const std::vector<Segment>& segments,
                         F voxel,
                         bool withValuesAndLayers = true)
{
  std::ostringstream h;
  h << "NRRD0004\n# Complete NRRD file format specification at:\n"
    << "# http://teem.sourceforge.net/nrrd/format.html\n"
    << "type: unsigned char\n"
    << "dimension: " << (layers > 1 ? 4 : 3) << "\nspace: left-posterior-superior\n"
    << "sizes: " << (layers > 1 ? std::to_string(layers) + " " : "") << kN << " " << kN << " " << kN
    << "\nspace directions: " << (layers > 1 ? "none " : "")
    << "(1,0,0) (0,1,0) (0,0,1)\nkinds: " << (layers > 1 ? "list " : "")
    << "domain domain domain\nencoding: raw\nspace origin: (0,0,0)\n"
    << "Segmentation_MasterRepresentation:=Binary labelmap\n";
  for (std::size_t s = 0; s < segments.size(); ++s)
  {
    const std::string p = "Segment" + std::to_string(s) + "_";
    h << p << "Color:=" << segments[s].color << "\n"
      << p << "ID:=Segment_" << s + 1 << "\n"
      << p << "Name:=" << segments[s].name << "\n";
    if (withValuesAndLayers)
    {
      h << p << "LabelValue:=" << segments[s].value << "\n"
        << p << "Layer:=" << segments[s].layer << "\n";
    }
    h << p << "Tags:=|\n";
  }
  h << "\n";
  std::string bytes = h.str();
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i)
        for (int l = 0; l < layers; ++l)
          bytes.push_back(static_cast<char>(voxel(i, j, k, l)));
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// A grey image on the same grid: brighter towards +x.
std::string WriteGrey(const std::string& dir)
{
  Grid grid;
  grid.dims = { kN, kN, kN };
  auto values = std::make_shared<std::vector<float>>(grid.VoxelCount());
  for (std::size_t v = 0; v < values->size(); ++v)
  {
    (*values)[v] = static_cast<float>(100 + v % kN);
  }
  const std::string path = dir + "/grey.nrrd";
  WriteVolume(Volume::FromVector(grid, values), path);
  return path;
}

bool InBall(int i, int j, int k, int ci)
{
  return (i - ci) * (i - ci) + (j - 12) * (j - 12) + (k - 12) * (k - 12) < 36;
}

const SceneObject* ObjectNamed(const Scene& scene, const std::string& name)
{
  for (const SceneObject& o : scene.Objects())
    if (o.name == name)
      return &o;
  return nullptr;
}
} // namespace

TEST(SlicerFiles, ASegmentationNamesColoursAndKeepsItsLabelValues)
{
  const std::string dir = test::ScratchDir("slicer-seg");
  StudyFiles files;
  files.image = WriteGrey(dir);
  files.labels =
    WriteSegNrrd(dir + "/organs.seg.nrrd",
                 1,
                 { { "liver", "0.8 0.2 0.1", 3, 0 }, { "right kidney", "0.1 0.3 0.9", 7, 0 } },
                 [](int i, int j, int k, int) {
                   return InBall(i, j, k, 7) ? 3 : InBall(i, j, k, 17) ? 7 : 0;
                 });
  const Study study = LoadStudy(files);
  const Scene scene = MakeScene(study);
  ASSERT_EQ(scene.Objects().size(), 2u);
  const SceneObject* liver = ObjectNamed(scene, "liver");
  const SceneObject* kidney = ObjectNamed(scene, "right kidney");
  ASSERT_TRUE(liver && kidney);
  EXPECT_EQ(liver->label, 3);
  EXPECT_EQ(kidney->label, 7);
  EXPECT_NEAR(liver->color.r, 0.8f, 1e-6);
  EXPECT_NEAR(kidney->color.b, 0.9f, 1e-6);
  SegmentedRayCastLogic logic;
  logic.LoadStudy(files);
  EXPECT_EQ(logic.GetScene().Object(logic.FindObject("right kidney")).label, 7);
}

TEST(SlicerFiles, ALayeredSegmentationKeepsOverlappingSegmentsWhole)
{
  const std::string dir = test::ScratchDir("slicer-layers");
  StudyFiles files;
  files.image = WriteGrey(dir);
  // Two balls whose centres are 6 voxels apart, radius 6: they overlap, so Slicer stores them
  // in two layers.
  files.labels = WriteSegNrrd(
    dir + "/balls.seg.nrrd",
    2,
    { { "left ball", "0.9 0.2 0.2", 1, 0 }, { "right ball", "0.2 0.4 0.9", 1, 1 } },
    [](int i, int j, int k, int layer) { return InBall(i, j, k, layer == 0 ? 9 : 15) ? 1 : 0; });
  const Study study = LoadStudy(files);
  EXPECT_EQ(study.moreLayers.size(), 1u);
  const Scene scene = MakeScene(study);
  ASSERT_EQ(scene.Objects().size(), 2u);
  std::size_t ballVoxels = 0;
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i)
        ballVoxels += InBall(i, j, k, 9) ? 1 : 0;
  // Each segment has every voxel of its ball, the shared ones included.
  for (std::size_t o = 0; o < 2; ++o)
  {
    EXPECT_EQ(scene.Boundary().objects[o].voxelCount, ballVoxels) << o;
  }
  EXPECT_EQ(scene.Objects()[0].name, "left ball");
  EXPECT_EQ(scene.Objects()[1].name, "right ball");
  EXPECT_NE(scene.Objects()[0].label, scene.Objects()[1].label); // unique across layers

  // Hiding one ball shows the other's whole surface, where the two overlapped too.
  SegmentedRayCastLogic logic;
  logic.LoadStudy(files);
  const Camera camera = logic.FramedView(StandardView::Superior, 64, 64, true);
  auto owned = [&](std::int32_t object)
  {
    const Frame& f = logic.Render(camera);
    return std::count(f.object.begin(), f.object.end(), object);
  };
  const auto rightAlone = [&]
  {
    logic.SetObjectVisible(0, false);
    return owned(1);
  }();
  logic.SetObjectVisible(0, true);
  EXPECT_LT(owned(1), rightAlone); // in front of it, the left ball owned the overlap
  EXPECT_GT(rightAlone, 0);

  // Slicer before 4.11: no LabelValue, no Layer: one layer per segment, value 1.
  files.labels = WriteSegNrrd(
    dir + "/old.seg.nrrd",
    2,
    { { "a", "1 0 0", 1, 0 }, { "b", "0 1 0", 1, 1 } },
    [](int i, int j, int k, int layer) { return InBall(i, j, k, layer == 0 ? 9 : 15) ? 1 : 0; },
    false);
  EXPECT_EQ(MakeScene(LoadStudy(files)).Objects().size(), 2u);
}

TEST(SlicerFiles, DamagedSegmentationsAreNamedNotGuessed)
{
  const std::string dir = test::ScratchDir("slicer-bad-seg");
  StudyFiles files;
  files.image = WriteGrey(dir);
  auto one = [](int i, int j, int k, int) { return InBall(i, j, k, 12) ? 1 : 0; };
  files.labels = WriteSegNrrd(dir + "/layer.seg.nrrd", 2, { { "x", "1 0 0", 1, 5 } }, one);
  std::string e = test::ErrorOf([&] { LoadStudy(files); });
  EXPECT_NE(e.find("layer.seg.nrrd: Segment0_Layer is 5 but the file has 2 layers"),
            std::string::npos)
    << e;
  files.labels = WriteSegNrrd(dir + "/colour.seg.nrrd", 1, { { "x", "1 0 red", 1, 0 } }, one);
  e = test::ErrorOf([&] { LoadStudy(files); });
  EXPECT_NE(e.find("colour.seg.nrrd: Segment0_Color is \"1 0 red\""), std::string::npos) << e;
  files.labels = WriteSegNrrd(
    dir + "/twice.seg.nrrd", 1, { { "x", "1 0 0", 1, 0 }, { "y", "0 1 0", 1, 0 } }, one);
  e = test::ErrorOf([&] { LoadStudy(files); });
  EXPECT_NE(e.find("both have the label value 1"), std::string::npos) << e;
  // Several components and no segment table: not a segmentation, and said so.
  files.labels = WriteSegNrrd(dir + "/vector.nrrd", 3, {}, one);
  e = test::ErrorOf([&] { LoadStudy(files); });
  EXPECT_NE(e.find("vector.nrrd: the label map has 3 components per voxel"), std::string::npos)
    << e;
}

TEST(SlicerFiles, ColourTablesNameAndColourLabels)
{
  const std::string dir = test::ScratchDir("slicer-ctbl");
  for (const char* name : { "/organs.ctbl", "/organs.txt" })
  {
    const std::string path = test::WriteText(dir + name,
                                             "# Color table file organs\n# 3 values\n"
                                             "0 Background 0 0 0 0\n"
                                             "1 liver 221 130 101 255\n"
                                             "2 left kidney 185 102 83 128\n"
                                             "3 spleen 157 108 162\n");
    const std::vector<LabelObject> objects = ReadLabelDescriptions(path);
    ASSERT_EQ(objects.size(), 3u) << name;
    EXPECT_EQ(objects[0].name, "liver");
    EXPECT_EQ(objects[1].name, "left kidney"); // a name with a space
    EXPECT_NEAR(objects[0].color.r, 221.0f / 255.0f, 1e-6);
    EXPECT_NEAR(objects[1].color.a, 128.0f / 255.0f, 1e-6);
    EXPECT_FLOAT_EQ(objects[2].color.a, 1.0f); // no alpha: opaque
  }
  const std::string bad = test::WriteText(dir + "/bad.ctbl", "1 liver 221 130\n");
  const std::string e = test::ErrorOf([&] { ReadLabelDescriptions(bad); });
  EXPECT_NE(e.find("bad.ctbl: line 1 is not a Slicer colour table entry"), std::string::npos) << e;
}

namespace
{
std::string Curve(const std::string& type,
                  const std::string& frame,
                  const std::vector<glm::dvec3>& points,
                  const std::vector<double>& radii)
{
  std::ostringstream m;
  m.precision(17);
  m << "{\"type\": \"" << type << "\", \"coordinateSystem\": \"" << frame
    << "\", \"coordinateUnits\": \"mm\", \"name\": \"" << type << " " << frame
    << "\", \"controlPoints\": [";
  for (std::size_t p = 0; p < points.size(); ++p)
  {
    m << (p ? ", " : "") << "{\"id\": \"" << p + 1 << "\", \"label\": \"C-" << p + 1
      << "\", \"position\": [" << points[p].x << ", " << points[p].y << ", " << points[p].z
      << "], \"orientation\": [-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0], "
         "\"selected\": true, \"locked\": false, \"visibility\": true, \"positionStatus\": "
         "\"defined\"}";
  }
  m << "], \"measurements\": [{\"name\": \"length\", \"enabled\": true, \"value\": 10.0, "
       "\"units\": \"mm\"}";
  if (!radii.empty())
  {
    m << ", {\"name\": \"Radius\", \"enabled\": true, \"units\": \"mm\", \"controlPointValues\": [";
    for (std::size_t p = 0; p < radii.size(); ++p)
      m << (p ? ", " : "") << radii[p];
    m << "]}";
  }
  m << "]}";
  return m.str();
}

std::string Markups(const std::vector<std::string>& markups)
{
  std::string s = "{\"@schema\": \"https://raw.githubusercontent.com/slicer/slicer/master/Modules/"
                  "Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#\", \"markups\": [";
  for (std::size_t m = 0; m < markups.size(); ++m)
    s += (m ? ", " : "") + markups[m];
  return s + "]}";
}
} // namespace

TEST(SlicerFiles, MarkupsCurvesBecomeTubesInLps)
{
  const std::string dir = test::ScratchDir("slicer-markups");
  const std::string path = test::WriteText(
    dir + "/vessels.mrk.json",
    Markups({ Curve("Curve", "LPS", { { 1, 2, 3 }, { 4, 5, 6 }, { 7, 8, 9 } }, { 1.5, 1.25, 1.0 }),
              Curve("ClosedCurve", "RAS", { { 10, 20, 30 }, { 11, 20, 30 }, { 11, 21, 30 } }, {}),
              "{\"type\": \"Fiducial\", \"controlPoints\": []}" }));
  std::vector<std::string> warnings;
  TubeReadOptions options;
  options.curveRadiusMm = 0.75;
  options.warnings = &warnings;
  const VesselTree tree = ReadTubeTree(path, options);
  ASSERT_EQ(tree.Tubes().size(), 2u);
  const Tube& lps = tree.Tubes()[0];
  ASSERT_EQ(lps.points.size(), 3u);
  EXPECT_EQ(lps.points[1].positionInWorld, glm::dvec3(4, 5, 6));
  EXPECT_DOUBLE_EQ(lps.points[0].radiusInMm, 1.5);
  const Tube& ras = tree.Tubes()[1];
  ASSERT_EQ(ras.points.size(), 4u);                                   // closed: back to the start
  EXPECT_EQ(ras.points[0].positionInWorld, glm::dvec3(-10, -20, 30)); // RAS -> LPS
  EXPECT_EQ(ras.points[3].positionInWorld, ras.points[0].positionInWorld);
  EXPECT_DOUBLE_EQ(ras.points[0].radiusInMm, 0.75); // the stated default
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("radius of 0.75 mm"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("not curves (Fiducial)"), std::string::npos) << warnings[1];
}

TEST(SlicerFiles, DamagedMarkupsAreNamed)
{
  const std::string dir = test::ScratchDir("slicer-bad-markups");
  auto error = [&](const std::string& name, const std::string& text)
  {
    const std::string path = test::WriteText(dir + "/" + name, text);
    return test::ErrorOf([&] { ReadTubeTree(path); });
  };
  EXPECT_NE(error("cut.mrk.json", "{\"markups\": [{\"type\": \"Cur")
              .find("cut.mrk.json: not a "
                    "readable Markups JSON"),
            std::string::npos);
  EXPECT_NE(error("none.mrk.json", "{\"x\": 1}").find("no \"markups\" list"), std::string::npos);
  EXPECT_NE(error("radii.mrk.json",
                  Markups({ Curve("Curve", "LPS", { { 0, 0, 0 }, { 1, 0, 0 } }, { 1.0 }) }))
              .find("Radius measurement has 1 values for 2 control points"),
            std::string::npos);
  EXPECT_NE(error("frame.mrk.json", Markups({ Curve("Curve", "XYZ", { { 0, 0, 0 } }, {}) }))
              .find("coordinateSystem must be \"LPS\" or \"RAS\""),
            std::string::npos);
  EXPECT_NE(
    error("fiducials.mrk.json", Markups({ "{\"type\": \"Fiducial\"}" })).find("holds no curve"),
    std::string::npos);
  // Deep nesting is refused by the parser's limits or parsed without a crash either way.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_FALSE(error("deep.mrk.json", deep).empty());
}

// The VMTK aorta's centrelines (RAS, with MaximumInscribedSphereRadius), written out as a Slicer
// curve with a Radius measurement, read back as the same tube.
TEST(SlicerFiles, TheAortaCentrelineAsAMarkupsCurve)
{
  const std::string vtp = test::SharedData("vmtk_aorta/aorta-centerline.vtp");
  SEGRC_REQUIRE_SHARED(vtp);
  TubeReadOptions ras;
  ras.frame = CoordinateFrame::RAS;
  const VesselTree fromVtp = ReadTubeTree(vtp, ras);
  std::vector<std::string> curves;
  for (const Tube& t : fromVtp.Tubes())
  {
    std::vector<glm::dvec3> points;
    std::vector<double> radii;
    for (const TubePoint& p : t.points)
    {
      points.push_back({ -p.positionInWorld.x, -p.positionInWorld.y, p.positionInWorld.z });
      radii.push_back(p.radiusInMm);
    }
    curves.push_back(Curve("Curve", "RAS", points, radii));
  }
  const std::string dir = test::ScratchDir("slicer-aorta");
  const std::string path = test::WriteText(dir + "/aorta.mrk.json", Markups(curves));
  const VesselTree fromMarkups = ReadTubeTree(path);
  ASSERT_EQ(fromMarkups.Tubes().size(), fromVtp.Tubes().size());
  for (std::size_t t = 0; t < fromVtp.Tubes().size(); ++t)
  {
    const Tube& a = fromVtp.Tubes()[t];
    const Tube& b = fromMarkups.Tubes()[t];
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t p = 0; p < a.points.size(); ++p)
    {
      EXPECT_NEAR(
        glm::distance(a.points[p].positionInWorld, b.points[p].positionInWorld), 0.0, 1e-4);
      EXPECT_NEAR(a.points[p].radiusInMm, b.points[p].radiusInMm, 1e-4);
    }
  }
  EXPECT_EQ(fromMarkups.Roots().size(), fromVtp.Roots().size()); // linked the same way
}

// A label map whose direction matrix flips it off the image (as a NIfTI written with another
// orientation does): the warning says why nothing is left, not just "empty".
TEST(SlicerFiles, ALabelMapPlacedElsewhereSaysWhyNothingIsLeft)
{
  const std::string dir = test::ScratchDir("slicer-flipped");
  StudyFiles files;
  files.image = WriteGrey(dir);
  Grid flipped;
  flipped.dims = { kN, kN, kN };
  flipped.direction = glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1));
  auto voxels = std::make_shared<std::vector<std::uint16_t>>(flipped.VoxelCount(), 0);
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i)
        (*voxels)[flipped.LinearIndex(i, j, k)] = InBall(i, j, k, 12) ? 1 : 0;
  files.labels = dir + "/flipped.nrrd";
  WriteLabelMap(LabelMap::FromVector(flipped, voxels), files.labels);
  const Study study = LoadStudy(files);
  std::string all;
  for (const std::string& w : study.warnings)
    all += w + "\n";
  EXPECT_NE(all.find("none of the label map's 895 labelled voxels lies on the image"),
            std::string::npos)
    << all;
  EXPECT_NE(all.find("origin or direction"), std::string::npos) << all;
}

// A layered segmentation stored as floats may hold anything: huge values, fractions and NaN are
// voxels no segment names (a warning), never a wrong label or undefined behaviour.
TEST(SlicerFiles, AFloatLayerWithValuesNoSegmentNames)
{
  const std::string dir = test::ScratchDir("slicer-float-layers");
  StudyFiles files;
  files.image = WriteGrey(dir);
  std::ostringstream h;
  h << "NRRD0004\ntype: float\ndimension: 4\nspace: left-posterior-superior\nsizes: 2 " << kN << " "
    << kN << " " << kN
    << "\nspace directions: none (1,0,0) (0,1,0) (0,0,1)\nkinds: list domain domain domain\n"
       "endian: little\nencoding: raw\nspace origin: (0,0,0)\n"
       "Segment0_Name:=a\nSegment0_LabelValue:=1\nSegment0_Layer:=0\n"
       "Segment1_Name:=b\nSegment1_LabelValue:=2\nSegment1_Layer:=1\n\n";
  std::string bytes = h.str();
  const float odd[] = { 1e30f, -3.0f, 2.5f, std::nanf(""), 70000.0f };
  std::size_t oddCount = 0;
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i)
      {
        float v[2] = { InBall(i, j, k, 9) ? 1.0f : 0.0f, InBall(i, j, k, 15) ? 2.0f : 0.0f };
        if (i == 0 && j < 5 && k == 0)
        {
          v[1] = odd[j]; // five voxels of layer 2 hold values no segment names
          ++oddCount;
        }
        bytes.append(reinterpret_cast<const char*>(v), sizeof(v)); // little-endian here
      }
  files.labels = dir + "/float.seg.nrrd";
  std::ofstream(files.labels, std::ios::binary) << bytes;
  const Study study = LoadStudy(files);
  const Scene scene = MakeScene(study);
  ASSERT_EQ(scene.Objects().size(), 2u);
  EXPECT_EQ(scene.Objects()[1].name, "b");
  std::string all;
  for (const std::string& w : study.warnings)
    all += w + "\n";
  EXPECT_NE(all.find(std::to_string(oddCount) + " voxels hold values that no segment"),
            std::string::npos)
    << all;
  for (int j = 0; j < 5; ++j)
    EXPECT_EQ(study.moreLayers.at(0).At(0, j, 0), 0) << j; // left out, not a label
}

namespace
{
// Two-point curves in a compact Markups file: `chained` curves each start where the one before
// ends; otherwise they lie apart.
std::string TwoPointCurves(int n, bool chained)
{
  std::ostringstream m;
  m << "{\"markups\": [";
  for (int c = 0; c < n; ++c)
  {
    const double x = chained ? c : 10.0 * c;
    m << (c ? "," : "") << "{\"type\": \"Curve\", \"controlPoints\": [{\"position\": [" << x
      << ", 0, 0]}, {\"position\": [" << x + 1 << ", 0, 0]}]}";
  }
  m << "]}";
  return m.str();
}

std::size_t LinkWork(const std::string& path, VesselTree* tree = nullptr)
{
  std::size_t work = 0;
  TubeReadOptions options;
  options.linkWork = &work;
  VesselTree read = ReadTubeTree(path, options);
  if (tree)
  {
    *tree = std::move(read);
  }
  return work;
}

// The linking rule stated the direct way (every start against every point), as a reference.
std::vector<std::pair<int, int>> DirectLinks(std::vector<Tube> tubes, double tolerance)
{
  for (Tube& t : tubes)
  {
    t.parentId = -1;
  }
  auto root = [&](std::size_t t)
  {
    while (tubes[t].parentId != -1)
    {
      t = static_cast<std::size_t>(tubes[t].parentId - 1); // ids are 1..n in order
    }
    return t;
  };
  for (std::size_t t = 0; t < tubes.size(); ++t)
  {
    double best = INFINITY;
    std::size_t bestTube = tubes.size(), bestPoint = 0;
    for (std::size_t u = 0; u < tubes.size(); ++u)
      for (std::size_t p = 0; u != t && p < tubes[u].points.size(); ++p)
      {
        const TubePoint& q = tubes[u].points[p];
        const double d = glm::distance(tubes[t].points.front().positionInWorld, q.positionInWorld);
        if (d <= std::max(tolerance, q.radiusInMm) && d < best)
        {
          best = d;
          bestTube = u;
          bestPoint = p;
        }
      }
    if (bestTube == tubes.size() || (bestPoint == 0 && bestTube > t) || root(bestTube) == t)
    {
      continue;
    }
    tubes[t].parentId = tubes[bestTube].id;
    tubes[t].parentPoint = static_cast<int>(bestPoint);
  }
  std::vector<std::pair<int, int>> links;
  for (const Tube& t : tubes)
  {
    links.emplace_back(t.parentId, t.parentPoint);
  }
  return links;
}
} // namespace

// 100,000 curves took 91 s when every start was compared with every point: the work must grow
// about as n (n log n at most), for chained curves and for curves apart.
TEST(SlicerFiles, MarkupsLinkingGrowsAboutLinearly)
{
  const std::string dir = test::ScratchDir("slicer-markups-scaling");
  for (const bool chained : { false, true })
  {
    const std::string name = chained ? "/chained" : "/apart";
    VesselTree small, large;
    const std::size_t n = LinkWork(
      test::WriteText(dir + name + "-2000.mrk.json", TwoPointCurves(2000, chained)), &small);
    const std::size_t n4 = LinkWork(
      test::WriteText(dir + name + "-8000.mrk.json", TwoPointCurves(8000, chained)), &large);
    EXPECT_GT(n, 0u);
    EXPECT_LT(n4, 6 * n) << (chained ? "chained" : "apart") << ": " << n << " then " << n4;
    ASSERT_EQ(large.Tubes().size(), 8000u);
    for (const Tube& t : large.Tubes())
    {
      EXPECT_EQ(t.parentId, chained && t.id > 1 ? t.id - 1 : -1) << t.id;
      if (chained && t.id > 1)
      {
        EXPECT_EQ(t.parentPoint, 1) << t.id;
      }
    }
  }
}

// The grid finds the same parents as comparing every start with every point: crowded curves,
// shared starts, points at the same place, radii from tiny to huge, cycles left out.
TEST(SlicerFiles, MarkupsLinkingMatchesTheDirectComparison)
{
  const std::string dir = test::ScratchDir("slicer-markups-links");
  std::uint32_t seed = 12345;
  auto next = [&](int range)
  {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<int>((seed >> 8) % static_cast<std::uint32_t>(range));
  };
  for (int round = 0; round < 6; ++round)
  {
    std::vector<std::string> curves;
    for (int c = 0; c < 150; ++c)
    {
      std::vector<glm::dvec3> points;
      std::vector<double> radii;
      const int count = 1 + next(4);
      for (int p = 0; p < count; ++p)
      {
        // A coarse lattice, so that starts often meet points exactly and at equal distances.
        points.push_back(glm::dvec3(next(12), next(6), next(3)) * 0.5);
        const int r = next(20);
        radii.push_back(r == 0 ? 1e5 : r < 3 ? 1e-3 : 0.25 * r);
      }
      curves.push_back(Curve("Curve", "LPS", points, round % 2 ? radii : std::vector<double>{}));
    }
    VesselTree tree;
    LinkWork(test::WriteText(dir + "/round.mrk.json", Markups(curves)), &tree);
    std::vector<Tube> tubes = tree.Tubes();
    std::sort(tubes.begin(), tubes.end(), [](const Tube& a, const Tube& b) { return a.id < b.id; });
    const std::vector<std::pair<int, int>> expected = DirectLinks(tubes, 1.0);
    for (std::size_t t = 0; t < tubes.size(); ++t)
    {
      EXPECT_EQ(tubes[t].parentId, expected[t].first) << "round " << round << ", curve " << t + 1;
      if (tubes[t].parentId != -1)
      {
        EXPECT_EQ(tubes[t].parentPoint, expected[t].second)
          << "round " << round << ", curve " << t + 1;
      }
    }
  }
}

// Parsed JSON costs far more than its text: deep nesting and a flood of values are refused
// before parsing, with the limit named.
TEST(SlicerFiles, MarkupsJsonThatWouldBalloonIsRefusedBeforeParsing)
{
  const std::string dir = test::ScratchDir("slicer-markups-balloon");
  const std::string deep =
    test::WriteText(dir + "/deep.mrk.json",
                    "{\"markups\": " + std::string(1000, '[') + std::string(1000, ']') + "}");
  const std::string deepError = test::ErrorOf([&] { ReadTubeTree(deep); });
  EXPECT_NE(deepError.find("deep.mrk.json: the JSON nests deeper than 64 levels"),
            std::string::npos)
    << deepError;
  std::string flood = "{\"markups\": [{\"type\": \"Curve\", \"x\": [0";
  for (int v = 0; v < 8'100'000; ++v)
  {
    flood += ",0";
  }
  flood += "]}]}";
  const std::string many = test::WriteText(dir + "/many.mrk.json", flood);
  const std::string manyError = test::ErrorOf([&] { ReadTubeTree(many); });
  EXPECT_NE(manyError.find("many.mrk.json: the JSON holds up to"), std::string::npos) << manyError;
  EXPECT_NE(manyError.find("the limit is 8000000 values"), std::string::npos) << manyError;
}
