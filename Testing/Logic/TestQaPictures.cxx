// The margin QA's pictures point at the find: each flag's two PNGs (the suggested view and the
// one from 90 degrees round) carry a ring in a colour no object uses at the pixel the JSON gives,
// and that colour outlines where the structure's voxels project through the picture's camera.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <itkImageFileReader.h>
#include <itkPNGImageIOFactory.h>
#include <itkRGBAPixel.h>
#include <nlohmann/json.hpp>

#include "LabelDescriptionIO.h"
#include "MarginQaReport.h"
#include "Phantom.h"
#include "SegmentedRayCastLogic.h"
#include "Study.h"
#include "TestSupport.h"

using namespace segrc;

namespace
{
// A PNG as RGB rows, top row first (the file's order).
struct Png
{
  int width = 0;
  int height = 0;
  std::vector<itk::RGBAPixel<std::uint8_t>> pixels;
  bool Is(int x, int y, const std::array<std::uint8_t, 3>& rgb) const
  {
    if (x < 0 || y < 0 || x >= width || y >= height)
      return false;
    const auto& p = pixels[static_cast<std::size_t>(y) * width + x];
    return p[0] == rgb[0] && p[1] == rgb[1] && p[2] == rgb[2];
  }
};

Png ReadPng(const std::string& path)
{
  itk::PNGImageIOFactory::RegisterOneFactory();
  using ImageType = itk::Image<itk::RGBAPixel<std::uint8_t>, 2>;
  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(path);
  reader->Update();
  const auto size = reader->GetOutput()->GetLargestPossibleRegion().GetSize();
  Png png;
  png.width = static_cast<int>(size[0]);
  png.height = static_cast<int>(size[1]);
  const auto* p = reader->GetOutput()->GetBufferPointer();
  png.pixels.assign(p, p + size[0] * size[1]);
  return png;
}

// Where the structure's voxel centres fall in the PNG (top row first), and how far a marked
// pixel of the outline may lie from them (half a voxel on the screen, plus a pixel).
struct Projected
{
  std::vector<glm::dvec2> centres;
  double slack = 1.5;
};

Projected ProjectStructure(const Scene& scene, const ShellStructure& st, const Camera& camera)
{
  const Grid& grid = scene.LabelGrid();
  Projected p;
  double half = 0.5 * std::max({ grid.spacing.x, grid.spacing.y, grid.spacing.z });
  for (std::uint32_t v : st.voxelIndices)
  {
    const glm::dvec3 at = camera.Project(grid.WorldFromIndex(glm::dvec3(grid.IndexFromLinear(v))));
    p.centres.push_back({ at.x, camera.height - at.y });
    p.slack = std::max(p.slack, 1.5 + 1.42 * half * camera.PixelsPerMm(at.z));
  }
  return p;
}

// One picture of a flag against its JSON marker: the ring at px in rgb, and every other pixel
// of that colour near a projected voxel centre of the structure.
void CheckMarkedPicture(const nlohmann::json& view,
                        const Scene& scene,
                        const ShellStructure& st,
                        const Camera& camera,
                        const std::string& what)
{
  ASSERT_TRUE(view.contains("marker")) << what;
  const nlohmann::json& m = view["marker"];
  const std::string png = m["png"].get<std::string>();
  ASSERT_TRUE(std::filesystem::exists(png)) << what << ": " << png;
  const Png picture = ReadPng(png);
  const std::array<std::uint8_t, 3> rgb = m["rgb"].get<std::array<std::uint8_t, 3>>();
  const double x = m["px"][0].get<double>();
  const double y = m["px"][1].get<double>();
  const double r = m["radiusPx"].get<double>();
  ASSERT_TRUE(m["inPicture"].get<bool>()) << what;
  // The centroid, projected through the picture's camera, is the ring's centre.
  const glm::dvec3 c = camera.Project(st.centroidLps);
  EXPECT_NEAR(x, c.x, 1e-6) << what;
  EXPECT_NEAR(y, camera.height - c.y, 1e-6) << what;
  int onRing = 0;
  for (int k = 0; k < 8; ++k)
  {
    const double a = k * 3.14159265358979 / 4.0;
    const int px = static_cast<int>(std::floor(x + r * std::cos(a)));
    const int py = static_cast<int>(std::floor(y + r * std::sin(a)));
    if (px >= 0 && py >= 0 && px < picture.width && py < picture.height)
    {
      ++onRing;
      EXPECT_TRUE(picture.Is(px, py, rgb)) << what << ": ring point " << px << "," << py;
    }
  }
  EXPECT_GE(onRing, 4) << what << ": the ring lies mostly in the picture";
  const Projected projected = ProjectStructure(scene, st, camera);
  std::size_t outline = 0;
  for (int py = 0; py < picture.height; ++py)
    for (int px = 0; px < picture.width; ++px)
    {
      const double d = glm::length(glm::dvec2(px + 0.5, py + 0.5) - glm::dvec2(x, y));
      if (!picture.Is(px, py, rgb) || std::abs(d - r) <= 1.01)
        continue; // not marked, or the ring's
      ++outline;
      double nearest = 1e300;
      for (const glm::dvec2& v : projected.centres)
        nearest = std::min(nearest, glm::length(glm::dvec2(px + 0.5, py + 0.5) - v));
      EXPECT_LE(nearest, projected.slack) << what << ": marked pixel " << px << "," << py
                                          << " lies where no voxel of the structure projects";
    }
  EXPECT_GT(outline, 3u) << what << ": the structure's outline is drawn";
}

// Every object's colour differs from the marks' (so a marked pixel is no object's).
void CheckColourIsNoObjects(const Scene& scene, const std::array<std::uint8_t, 3>& rgb)
{
  for (const SceneObject& so : scene.Objects())
  {
    const glm::dvec3 d = glm::dvec3(rgb[0], rgb[1], rgb[2]) / 255.0 - glm::dvec3(so.color);
    EXPECT_GT(glm::length(d), 0.3) << so.name;
  }
}

// Renders the pictures of a study's report into `dir` and checks both pictures of every flag.
void CheckStudyPictures(SegmentedRayCastLogic& logic, const std::string& dir, int width, int height)
{
  const QaReport report = MarginQa(logic.GetScene());
  std::vector<QaPicture> views = QaViews(report, logic.GetScene(), width, height);
  ASSERT_FALSE(views.empty()) << "the report flags something";
  RenderQaPictures(logic, report, views, dir);
  const nlohmann::json j = nlohmann::json::parse(QaJson(report, views));
  for (const QaPicture& p : views)
  {
    const ShellStructure& st = report.objects[p.object].structures[p.structure];
    const nlohmann::json& s = j["objects"][p.object]["structures"][p.structure];
    const std::string what = report.objects[p.object].name + " flag " + std::to_string(p.structure);
    EXPECT_EQ(s["view"]["marker"]["view"], "suggested");
    EXPECT_EQ(s["sideView"]["marker"]["view"], "side");
    EXPECT_NE(p.png, p.sidePng);
    EXPECT_EQ(p.sidePng.substr(p.sidePng.size() - 6), "-b.png");
    // The side camera looks across the first one's line of sight.
    EXPECT_NEAR(glm::dot(p.camera.Forward(), p.sideCamera.Forward()), 0.0, 0.05) << what;
    CheckColourIsNoObjects(logic.GetScene(), s["view"]["marker"]["rgb"]);
    CheckMarkedPicture(s["view"], logic.GetScene(), st, p.camera, what + " (suggested)");
    CheckMarkedPicture(s["sideView"], logic.GetScene(), st, p.sideCamera, what + " (side)");
  }
}
} // namespace

TEST(QaPictures, EachFlagsTwoPicturesMarkTheStructureWhereTheJsonSays)
{
  SegmentedRayCastLogic logic;
  logic.LoadPhantom();
  CheckStudyPictures(logic, test::ScratchDir("qa-marks"), 160, 128);
}

TEST(QaPictures, TheMarksColourIsNoObjectsColour)
{
  SegmentedRayCastLogic logic;
  logic.LoadPhantom();
  const auto rgb = QaMarkColour(logic.GetScene());
  CheckColourIsNoObjects(logic.GetScene(), rgb);
  // The phantom's objects are red, green, yellow and the like: magenta is farthest.
  EXPECT_EQ(rgb, (std::array<std::uint8_t, 3>{ 255, 0, 255 }));
}

// A study whose objects are magenta and green gets marks in neither colour.
TEST(QaPictures, TheMarksAvoidTheObjectsColours)
{
  const std::string dir = test::ScratchDir("qa-marks-colours");
  StudyFiles files = WritePhantom(MakePhantom({ 48, 48, 24 }), dir);
  files.labelDescriptions = dir + "/colours.txt";
  WriteLabelDescriptions({ { 1, "organ", { 1.0f, 0.0f, 1.0f, 1.0f } },
                           { 2, "kidney", { 0.0f, 1.0f, 0.0f, 1.0f } },
                           { 3, "tumour", { 0.9f, 0.1f, 0.9f, 1.0f } } },
                         files.labelDescriptions);
  SegmentedRayCastLogic logic;
  logic.LoadStudy(files);
  const auto rgb = QaMarkColour(logic.GetScene());
  CheckColourIsNoObjects(logic.GetScene(), rgb);
  EXPECT_NE(rgb, (std::array<std::uint8_t, 3>{ 255, 0, 255 }));
  EXPECT_NE(rgb, (std::array<std::uint8_t, 3>{ 0, 255, 0 }));
}

TEST(QaPictures, TheItkSnapMrCropsFlagsArePicturedWithMarks)
{
  const std::string dir = test::SharedData("itksnap_mricrop");
  SEGRC_REQUIRE_SHARED(dir);
  SegmentedRayCastLogic logic;
  StudyFiles files;
  files.image = dir + "/MRIcrop-orig.gipl.gz";
  files.labels = dir + "/MRIcrop-seg.gipl.gz";
  files.labelDescriptions = dir + "/MRIcrop-seg.label";
  logic.LoadStudy(files);
  CheckStudyPictures(logic, test::ScratchDir("qa-marks-mricrop"), 256, 256);
}
