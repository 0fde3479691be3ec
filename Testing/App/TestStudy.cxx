// vtkSegmentedRayCastStudy's calls for the programs' operations (named views and framing, the
// margin QA, exports and thresholds): each must give what the logic gives the programs, and
// refuse what the options refuse, with the same words.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkTable.h>
#include <vtkVariant.h>

#include "MarginQaReport.h"
#include "SegmentedRayCastLogic.h"
#include "Study.h"
#include "vtkSegmentedRayCastStudy.h"

using namespace segrc;

namespace
{
bool Contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

void ExpectSameCamera(vtkCamera* vtk, const Camera& c)
{
  double v[3];
  vtk->GetPosition(v);
  EXPECT_NEAR(glm::length(glm::dvec3(v[0], v[1], v[2]) - c.position), 0.0, 1e-6);
  vtk->GetFocalPoint(v);
  EXPECT_NEAR(glm::length(glm::dvec3(v[0], v[1], v[2]) - c.focalPoint), 0.0, 1e-6);
  vtk->GetViewUp(v);
  EXPECT_NEAR(glm::length(glm::dvec3(v[0], v[1], v[2]) - c.viewUp), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(vtk->GetViewAngle(), c.viewAngle);
  EXPECT_EQ(vtk->GetParallelProjection() != 0, c.parallel);
  if (c.parallel)
  {
    EXPECT_NEAR(vtk->GetParallelScale(), c.parallelScale, 1e-6);
  }
}
} // namespace

TEST(Study, FramesTheNamedViewAsTheProgramsDo)
{
  vtkNew<vtkSegmentedRayCastStudy> study;
  ASSERT_TRUE(study->LoadPhantom(96, 96, 48));
  ASSERT_TRUE(study->SetLabelMargin(3.0));
  EXPECT_EQ(study->GetView(), "anterior");
  ASSERT_TRUE(study->SetView("left"));
  ASSERT_TRUE(study->Focus("kidney"));
  vtkNew<vtkCamera> camera;
  ASSERT_TRUE(study->FrameCamera(camera, 160.0 / 128.0)) << study->GetErrorMessage();
  const SegmentedRayCastLogic& logic = study->GetLogic();
  const int kidney = static_cast<int>(logic.FindObject("kidney"));
  ExpectSameCamera(camera, logic.FramedView(StandardView::Left, 160, 128, false, kidney));

  camera->ParallelProjectionOn(); // framed as --parallel
  ASSERT_TRUE(study->Focus(""));
  ASSERT_TRUE(study->FrameCamera(camera, 1.0));
  ExpectSameCamera(camera, logic.FramedView(StandardView::Left, 64, 64, true, -1));

  EXPECT_FALSE(study->SetView("sideways"));
  EXPECT_TRUE(Contains(study->GetErrorMessage(), "unknown view \"sideways\""))
    << study->GetErrorMessage();
  EXPECT_EQ(study->GetView(), "left");
  EXPECT_FALSE(study->Focus("spleen"));
  EXPECT_TRUE(Contains(study->GetErrorMessage(), "spleen")) << study->GetErrorMessage();
  EXPECT_FALSE(study->FrameCamera(camera, 0.0));
  EXPECT_TRUE(Contains(study->GetErrorMessage(), "aspect")) << study->GetErrorMessage();
}

TEST(Study, TheMarginQaIsTheProgramsReport)
{
  vtkNew<vtkSegmentedRayCastStudy> study;
  ASSERT_TRUE(study->LoadPhantom(96, 96, 48));
  const std::string json = study->RunMarginQa("1,2,4");
  ASSERT_FALSE(json.empty()) << study->GetErrorMessage();
  const Scene& scene = study->GetLogic().GetScene();
  QaOptions options;
  options.marginsMm = { 1.0, 2.0, 4.0 };
  const QaReport report = MarginQa(scene, options);
  const std::vector<QaPicture> views = QaViews(report, scene, 512, 512);
  EXPECT_EQ(json, QaJson(report, views));

  const int kidney = study->FindObject("kidney");
  vtkTable* shells = study->GetQaShellTable(kidney);
  ASSERT_NE(shells, nullptr);
  EXPECT_EQ(shells->GetNumberOfRows(), 3);
  EXPECT_EQ(shells->GetValueByName(2, "MarginMm").ToDouble(), 4.0);
  EXPECT_EQ(study->GetQaShellTable(study->FindObject("tube:1")), nullptr);

  // The first flag of the kidney: its suggested camera, the kidney alone at the flag's margin.
  ASSERT_GT(study->GetNumberOfQaFlags(kidney), 0);
  vtkNew<vtkCamera> camera;
  ASSERT_TRUE(study->ApplyQaView(kidney, 0, camera)) << study->GetErrorMessage();
  const QaPicture* first = nullptr;
  for (const QaPicture& p : views)
  {
    first =
      !first && report.objects[p.object].object == static_cast<std::size_t>(kidney) ? &p : first;
  }
  ASSERT_NE(first, nullptr);
  ExpectSameCamera(camera, first->camera);
  EXPECT_EQ(study->GetLabelMargin(), first->marginMm);
  EXPECT_FALSE(study->GetObjectVisible(study->FindObject("organ")));
  EXPECT_FALSE(study->ApplyQaView(kidney, 99, camera));
  EXPECT_TRUE(Contains(study->GetErrorMessage(), "no flag 99")) << study->GetErrorMessage();
  // The side view is the second picture's camera; the marks go into a picture of the right kind.
  ASSERT_TRUE(study->ApplyQaView(kidney, 0, camera, true)) << study->GetErrorMessage();
  ExpectSameCamera(camera, first->sideCamera);
  vtkNew<vtkImageData> picture;
  EXPECT_FALSE(study->DrawQaMarks(kidney, 0, camera, picture));
  EXPECT_TRUE(Contains(study->GetErrorMessage(), "RGBA picture")) << study->GetErrorMessage();
  ASSERT_TRUE(study->RenderImage(camera, 64, 48, picture)) << study->GetErrorMessage();
  EXPECT_FALSE(study->DrawQaMarks(kidney, 99, camera, picture));
  EXPECT_TRUE(Contains(study->GetErrorMessage(), "DrawQaMarks: object"))
    << study->GetErrorMessage();
  ASSERT_TRUE(study->DrawQaMarks(kidney, 0, camera, picture)) << study->GetErrorMessage();

  EXPECT_EQ(study->RunMarginQa("1,x"), "");
  EXPECT_TRUE(Contains(study->GetErrorMessage(), "--margins: 'x' is not a number"))
    << study->GetErrorMessage();
}

TEST(Study, ExportsTheDilatedObjectAsSegrcQaDoes)
{
  const std::filesystem::path dir = std::filesystem::path(SEGRC_TEST_TMP_DIR) / "study-export";
  std::filesystem::create_directories(dir);
  vtkNew<vtkSegmentedRayCastStudy> study;
  ASSERT_TRUE(study->LoadPhantom(96, 96, 48));
  const std::string path = (dir / "kidney.seg.nrrd").string();
  ASSERT_TRUE(study->ExportDilatedObject(path.c_str(), "kidney", 3.0)) << study->GetErrorMessage();
  const Scene& scene = study->GetLogic().GetScene();
  const QaReport report = MarginQa(scene);
  const std::size_t kidney = study->GetLogic().FindObject("kidney");
  const auto counts = ExportDilatedObject(scene,
                                          kidney,
                                          3.0,
                                          &LabelObjectQa(report, kidney, "kidney"),
                                          (dir / "again.seg.nrrd").string());
  ASSERT_EQ(study->GetNumberOfExportedLabels(), static_cast<int>(counts.size()));
  for (std::size_t i = 0; i < counts.size(); ++i)
  {
    EXPECT_EQ(study->GetExportedLabel(static_cast<int>(i)), counts[i].first);
    EXPECT_EQ(study->GetExportedVoxels(static_cast<int>(i)), static_cast<double>(counts[i].second));
  }
  EXPECT_EQ(std::filesystem::file_size(path), std::filesystem::file_size(dir / "again.seg.nrrd"));

  // With no margin, the largest of the report's, as --margin defaults to.
  ASSERT_FALSE(study->RunMarginQa("1,2,4").empty());
  ASSERT_TRUE(study->ExportDilatedObject(path.c_str(), "2")) << study->GetErrorMessage();
  QaOptions options;
  options.marginsMm = { 1.0, 2.0, 4.0 };
  const QaReport widest = MarginQa(scene, options);
  const auto at4 = ExportDilatedObject(
    scene, kidney, 4.0, &LabelObjectQa(widest, kidney, "2"), (dir / "again.seg.nrrd").string());
  ASSERT_EQ(study->GetNumberOfExportedLabels(), static_cast<int>(at4.size()));
  EXPECT_EQ(study->GetExportedVoxels(0), static_cast<double>(at4[0].second));
  EXPECT_GT(at4[0].second, counts[0].second);

  EXPECT_FALSE(study->ExportDilatedObject(path.c_str(), "tube:1"));
  EXPECT_EQ(std::string(study->GetErrorMessage()), "tube:1 is a tube, not a label object");
}

TEST(Study, ThresholdsStandInForTheLabelMapAsTheOptionsDo)
{
  const std::string dir = std::string(SEGRC_TEST_TMP_DIR) + "/study-threshold";
  const StudyFiles files = WritePhantom(MakePhantom({ 64, 64, 32 }), dir);
  vtkNew<vtkSegmentedRayCastStudy> study;
  EXPECT_FALSE(study->SetThreshold(600, 900, "biggest"));
  EXPECT_TRUE(Contains(study->GetErrorMessage(), "--threshold-keep must be all or largest"))
    << study->GetErrorMessage();
  EXPECT_FALSE(study->SetThreshold(900, 600, ""));
  EXPECT_TRUE(Contains(study->GetErrorMessage(), "LO <= HI")) << study->GetErrorMessage();
  EXPECT_FALSE(study->SetThresholdOf(files.image.c_str()));
  EXPECT_TRUE(Contains(study->GetErrorMessage(), "--threshold-of needs --threshold"));

  ASSERT_TRUE(study->SetThreshold(600, std::numeric_limits<double>::infinity(), "largest"));
  ASSERT_TRUE(study->SetThresholdOf(files.image.c_str()));
  ASSERT_TRUE(study->Load(files.image.c_str(), "", "")) << study->GetErrorMessage();
  ASSERT_EQ(study->GetNumberOfObjects(), 1);
  StudyFiles same = files;
  same.labels.clear();
  same.labelDescriptions.clear();
  same.threshold = ThresholdSpec{ 600.0, std::numeric_limits<double>::infinity(), true };
  same.thresholdImage = files.image;
  const Scene expected = MakeScene(LoadStudy(same));
  const Scene& scene = study->GetLogic().GetScene();
  EXPECT_EQ(study->GetObjectName(0), expected.Object(0).name);
  EXPECT_EQ(scene.Boundary().objects.at(0).voxelCount,
            expected.Boundary().objects.at(0).voxelCount);

  // Back to the data's window after a user's.
  const double window = study->GetWindow();
  ASSERT_TRUE(study->SetWindowLevel(10.0, 5.0));
  ASSERT_TRUE(study->ResetWindowLevel());
  EXPECT_EQ(study->GetWindow(), window);
  study->ClearThreshold();
  ASSERT_TRUE(study->Load(files.image.c_str(), files.labels.c_str(), ""));
  EXPECT_EQ(study->GetNumberOfObjects(), 3);
}
