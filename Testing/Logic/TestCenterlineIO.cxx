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
// How the file is written: VTK's XML writer's data mode (ascii, binary, appended), compression,
// base64-encoded appended data, 64-bit headers and byte order; or the legacy writer's type and
// file version.
struct WriterMode
{
  int xmlDataMode = 2; // vtkXMLWriter::Appended
  bool compressed = true;
  bool encodeAppended = false;
  bool header64 = false;
  bool bigEndian = false;
  bool legacyBinary = false;
  int legacyVersion = 51;
};

void WriteCenterlines(const std::string& path,
                      const char* radiusName,
                      bool xml,
                      const WriterMode& mode = {})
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
    writer->SetDataMode(mode.xmlDataMode);
    if (mode.compressed)
      writer->SetCompressorTypeToZLib();
    else
      writer->SetCompressorTypeToNone();
    writer->SetEncodeAppendedData(mode.encodeAppended);
    if (mode.header64)
      writer->SetHeaderTypeToUInt64();
    if (mode.bigEndian)
      writer->SetByteOrderToBigEndian();
    writer->Write();
  }
  else
  {
    vtkNew<vtkPolyDataWriter> writer;
    writer->SetInputData(poly);
    writer->SetFileName(path.c_str());
    if (mode.legacyBinary)
      writer->SetFileTypeToBinary();
    writer->SetFileVersion(mode.legacyVersion);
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

// The project reads PolyData with its own parsers: every way VTK 9.1 writes a file must read back
// as the same tree.
TEST(CenterlineIO, EveryWayVtkWritesPolyDataReadsTheSame)
{
  const std::string dir = test::ScratchDir("centerlines-modes");
  std::vector<std::pair<std::string, WriterMode>> modes;
  for (const int data : { 0, 1, 2 })
    for (const bool compressed : { false, true })
      for (const bool encode : { false, true })
        for (const bool header64 : { false, true })
          for (const bool big : { false, true })
          {
            if (data != 2 && encode)
              continue;
            WriterMode m;
            m.xmlDataMode = data;
            m.compressed = compressed;
            m.encodeAppended = encode;
            m.header64 = header64;
            m.bigEndian = big;
            modes.emplace_back(".vtp", m);
          }
  for (const bool binary : { false, true })
    for (const int version : { 42, 51 })
    {
      WriterMode m;
      m.legacyBinary = binary;
      m.legacyVersion = version;
      modes.emplace_back(".vtk", m);
    }
  int n = 0;
  for (const auto& [extension, mode] : modes)
  {
    const std::string path = dir + "/m" + std::to_string(n++) + extension;
    SCOPED_TRACE(path);
    WriteCenterlines(path, "Radius", extension == ".vtp", mode);
    const VesselTree tree = ReadTubeTree(path);
    ASSERT_EQ(tree.Tubes().size(), 4u);
    EXPECT_EQ(tree.PointCount(), 17u);
    EXPECT_EQ(tree.FindTube(2)->parentPoint, 5);
    EXPECT_DOUBLE_EQ(tree.FindTube(3)->points[1].radiusInMm, 0.8);
    EXPECT_DOUBLE_EQ(tree.FindTube(3)->points[1].positionInWorld.y, 4.0);
    EXPECT_DOUBLE_EQ(tree.FindTube(4)->points[1].positionInWorld.y, 55.0);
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
