#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkXMLPolyDataWriter.h>

#include "TestSupport.h"
#include "TubeTreeIO.h"

using namespace segrc;

namespace
{
// A trunk along z and two branches: one starting on the trunk's 6th point, one starting 0.4 mm
// off the trunk's last point; a third line far away stays a root.
void WriteCenterlines(const std::string& path, const char* radiusName, bool xml)
{
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> radius;
  radius->SetName(radiusName);
  vtkNew<vtkCellArray> lines;
  auto addLine = [&](const std::vector<std::array<double, 3>>& xs, double r)
  {
    lines->InsertNextCell(static_cast<vtkIdType>(xs.size()));
    for (const auto& x : xs)
    {
      lines->InsertCellPoint(points->InsertNextPoint(x.data()));
      radius->InsertNextValue(r);
    }
  };
  std::vector<std::array<double, 3>> trunk;
  for (int z = 0; z < 10; ++z)
    trunk.push_back({ 0.0, 0.0, static_cast<double>(z) });
  addLine(trunk, 2.0);
  addLine({ { 0.0, 0.0, 5.0 }, { 3.0, 0.0, 6.0 }, { 6.0, 0.0, 7.0 } }, 1.0);
  addLine({ { 0.4, 0.0, 9.0 }, { 0.0, 4.0, 12.0 } }, 0.8);
  addLine({ { 50.0, 50.0, 0.0 }, { 50.0, 55.0, 0.0 } }, 0.5);
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetLines(lines);
  poly->GetPointData()->AddArray(radius);
  if (xml)
  {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetInputData(poly);
    writer->SetFileName(path.c_str());
    writer->Write();
  }
  else
  {
    vtkNew<vtkPolyDataWriter> writer;
    writer->SetInputData(poly);
    writer->SetFileName(path.c_str());
    writer->Write();
  }
}
} // namespace

TEST(CenterlineIO, OneTubePerPolylineWithRebuiltLinks)
{
  const std::string dir = test::ScratchDir("centerlines");
  for (const bool xml : { true, false })
  {
    const std::string path = dir + (xml ? "/c.vtp" : "/c.vtk");
    WriteCenterlines(path, "Radius", xml);
    const VesselTree tree = ReadTubeTree(path);
    ASSERT_EQ(tree.Tubes().size(), 4u);
    EXPECT_EQ(tree.PointCount(), 17u);
    EXPECT_EQ(tree.Roots(), (std::vector<int>{ 1, 4 }));
    EXPECT_EQ(tree.FindTube(2)->parentId, 1);
    EXPECT_EQ(tree.FindTube(2)->parentPoint, 5);
    EXPECT_EQ(tree.FindTube(3)->parentId, 1);
    EXPECT_EQ(tree.FindTube(3)->parentPoint, 9);
    EXPECT_DOUBLE_EQ(tree.FindTube(1)->points[0].radiusInMm, 2.0);
  }
}

TEST(CenterlineIO, RadiusArrayByNameAndInVoxels)
{
  const std::string dir = test::ScratchDir("centerlines-named");
  const std::string path = dir + "/c.vtp";
  WriteCenterlines(path, "Thickness", true);
  const std::string message = test::ErrorOf([&] { ReadTubeTree(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("Thickness"), std::string::npos) << message; // lists what is there
  TubeReadOptions options;
  options.radiusArray = "Thickness";
  options.radiusUnit = RadiusUnit::Voxel;
  options.voxelSizeInMm = 0.5;
  options.frame = CoordinateFrame::RAS;
  const VesselTree tree = ReadTubeTree(path, options);
  EXPECT_DOUBLE_EQ(tree.FindTube(1)->points[0].radiusInMm, 1.0);
  EXPECT_DOUBLE_EQ(tree.FindTube(4)->points[0].positionInWorld.x, -50.0);
  EXPECT_EQ(tree.FindTube(2)->parentId, 1);
}

TEST(CenterlineIO, BadFiles)
{
  const std::string dir = test::ScratchDir("centerlines-bad");
  const std::string notXml = test::WriteText(dir + "/bad.vtp", "<VTKFile type=\"PolyData\"><oops");
  EXPECT_NE(test::ErrorOf([&] { ReadTubeTree(notXml); }).find(notXml), std::string::npos);
  const std::string notLegacy = test::WriteText(
    dir + "/bad.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n");
  EXPECT_NE(test::ErrorOf([&] { ReadTubeTree(notLegacy); }).find("not a VTK legacy PolyData"),
            std::string::npos);
}
