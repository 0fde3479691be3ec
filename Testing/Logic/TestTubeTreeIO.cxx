#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "Phantom.h"
#include "TestSupport.h"
#include "TubeTreeIO.h"

using namespace segrc;

namespace
{
const char* const kHeader = "ObjectType = Scene\nNDims = 3\nNObjects = 3\n";

std::string Group(const char* offset = "0 0 0")
{
  return std::string("ObjectType = Group\nNDims = 3\nID = 0\nTransformMatrix = 1 0 0 0 1 0 0 0 "
                     "1\nOffset = ") +
         offset + "\nCenterOfRotation = 0 0 0\nElementSpacing = 1 1 1\nEndGroup = \n";
}

// A tube in the layout TubeTK writes; `rows` are the point lines after "Points =".
std::string TubeText(int id,
                     int parent,
                     const std::string& rows,
                     int npoints,
                     const char* matrix = "1 0 0 0 1 0 0 0 1",
                     const char* offset = "0 0 0",
                     const char* spacing = "1 1 1",
                     int parentPoint = 0)
{
  return "ObjectType = Tube\nObjectSubType = Vessel\nNDims = 3\nID = " + std::to_string(id) +
         "\nParentID = " + std::to_string(parent) +
         "\nParentPoint = " + std::to_string(parentPoint) + "\nTransformMatrix = " + matrix +
         "\nOffset = " + offset + "\nCenterOfRotation = 0 0 0\nElementSpacing = " + spacing +
         "\nRoot = False\nArtery = True\nPointDim = x y z r\nNPoints = " + std::to_string(npoints) +
         "\nPoints = \n" + rows;
}

std::string Write(const std::string& name, const std::string& text)
{
  const std::string dir = test::ScratchDir("tre-" + name);
  return test::WriteText(dir + "/" + name + ".tre", text);
}

void ExpectNear(const glm::dvec3& a, const glm::dvec3& b, double tolerance = 1e-5)
{
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}
} // namespace

TEST(TubeTreeIO, AppliesOffsetTransformAndSpacing)
{
  // Tube 1: rotated 90 degrees about z, offset (10, 20, 30), spacing 2, inside a group offset by
  // (100, 0, 0). Tube 2 hangs from tube 1 with an identity transform of its own.
  const std::string path = Write(
    "transforms",
    kHeader + Group("100 0 0") +
      TubeText(1, 0, "1 0 0 0.5\n0 1 0 0.75\n", 2, "0 -1 0 1 0 0 0 0 1", "10 20 30", "2 2 2") +
      TubeText(2, 1, "0 0 0 1\n0 0 5 1\n", 2, "1 0 0 0 1 0 0 0 1", "0 0 0", "1 1 1", 1));
  const VesselTree tree = ReadTubeTree(path);
  ASSERT_EQ(tree.Tubes().size(), 2u);
  const Tube& t1 = *tree.FindTube(1);
  // Row-major matrix [0 -1 0; 1 0 0; 0 0 1] maps (2, 0, 0) to (0, 2, 0).
  ExpectNear(t1.points[0].positionInWorld, { 110.0, 22.0, 30.0 });
  ExpectNear(t1.points[1].positionInWorld, { 108.0, 20.0, 30.0 });
  EXPECT_NEAR(t1.points[0].radiusInMm, 1.0, 1e-6);
  EXPECT_NEAR(t1.points[1].radiusInMm, 1.5, 1e-6);
  EXPECT_EQ(t1.parentId, -1); // its parent is the group: a root of the tree
  const Tube& t2 = *tree.FindTube(2);
  EXPECT_EQ(t2.parentId, 1);
  EXPECT_EQ(t2.parentPoint, 1);
  // Tube 2 sits in tube 1's frame: rotation, spacing-free offset, and the group's offset.
  ExpectNear(t2.points[0].positionInWorld, { 110.0, 20.0, 30.0 });
  ExpectNear(t2.points[1].positionInWorld, { 110.0, 20.0, 35.0 });
}

TEST(TubeTreeIO, PhantomRoundTrip)
{
  const Phantom phantom = MakePhantom({ 32, 32, 16 });
  const std::string dir = test::ScratchDir("tre-roundtrip");
  WriteTubeTree(phantom.tubes, dir + "/v.tre");
  const VesselTree back = ReadTubeTree(dir + "/v.tre");
  ASSERT_EQ(back.Tubes().size(), phantom.tubes.Tubes().size());
  for (const Tube& original : phantom.tubes.Tubes())
  {
    const Tube* t = back.FindTube(original.id);
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(t->name, original.name);
    EXPECT_EQ(t->parentId, original.parentId);
    EXPECT_EQ(t->parentPoint, original.parentPoint);
    ASSERT_EQ(t->points.size(), original.points.size());
    for (std::size_t p = 0; p < t->points.size(); ++p)
    {
      ExpectNear(t->points[p].positionInWorld, original.points[p].positionInWorld, 1e-4);
      EXPECT_NEAR(t->points[p].radiusInMm, original.points[p].radiusInMm, 1e-5);
    }
  }
  EXPECT_EQ(back.Subtree(PhantomTube::RightBranch),
            phantom.tubes.Subtree(PhantomTube::RightBranch));
}

TEST(TubeTreeIO, RasAndVoxelRadiusOptions)
{
  const std::string path =
    Write("frames", kHeader + Group() + TubeText(1, 0, "1 2 3 2\n4 5 6 2\n", 2));
  TubeReadOptions options;
  options.frame = CoordinateFrame::RAS;
  options.radiusUnit = RadiusUnit::Voxel;
  options.voxelSizeInMm = 0.5;
  const VesselTree tree = ReadTubeTree(path, options);
  ExpectNear(tree.FindTube(1)->points[0].positionInWorld, { -1.0, -2.0, 3.0 });
  EXPECT_NEAR(tree.FindTube(1)->points[0].radiusInMm, 1.0, 1e-9);
}

TEST(TubeTreeIO, BadRadiiAreErrors)
{
  for (const char* radius : { "-1", "0" })
  {
    const std::string path =
      Write(std::string("radius") + radius,
            kHeader + Group() + TubeText(1, 0, std::string("0 0 0 1\n0 0 1 ") + radius + "\n", 2));
    const std::string message = test::ErrorOf([&] { ReadTubeTree(path); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("tube 1 point 1"), std::string::npos) << message;
    EXPECT_NE(message.find("radius"), std::string::npos) << message;
  }
}

TEST(TubeTreeIO, NanRadiusIsAnError)
{
  // MetaIO itself would read "nan" as 0; the error must say what the file holds.
  const std::string path =
    Write("radius-nan", kHeader + Group() + TubeText(1, 0, "0 0 0 1\n0 0 1 nan\n", 2));
  const std::string message = test::ErrorOf([&] { ReadTubeTree(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("tube 1, point 1"), std::string::npos) << message;
  EXPECT_NE(message.find("\"nan\", which is not a finite number"), std::string::npos) << message;
  const std::string inf =
    Write("position-inf", kHeader + Group() + TubeText(1, 0, "0 0 0 1\ninf 0 1 1\n", 2));
  EXPECT_NE(test::ErrorOf([&] { ReadTubeTree(inf); }).find("\"inf\""), std::string::npos);
}

TEST(TubeTreeIO, ParentIdThatNamesNothing)
{
  const std::string path = Write("orphan",
                                 kHeader + Group() + TubeText(1, 0, "0 0 0 1\n0 0 1 1\n", 2) +
                                   TubeText(2, 7, "0 0 0 1\n0 0 1 1\n", 2));
  const std::string message = test::ErrorOf([&] { ReadTubeTree(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("ParentID 7"), std::string::npos) << message;
}

TEST(TubeTreeIO, ParentCycle)
{
  const std::string path = Write("cycle",
                                 kHeader + Group() + TubeText(1, 2, "0 0 0 1\n0 0 1 1\n", 2) +
                                   TubeText(2, 1, "0 0 0 1\n0 0 1 1\n", 2));
  const std::string message = test::ErrorOf([&] { ReadTubeTree(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("cycle"), std::string::npos) << message;
}

TEST(TubeTreeIO, TruncatedPointList)
{
  const std::string path =
    Write("truncated", kHeader + Group() + TubeText(1, 0, "0 0 0 1\n0 0 1 1\n0 0 2", 5));
  const std::string message = test::ErrorOf([&] { ReadTubeTree(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("NPoints = 5"), std::string::npos) << message;
}

TEST(TubeTreeIO, MissingAndUnknownFiles)
{
  EXPECT_NE(test::ErrorOf([] { ReadTubeTree("/no/such/vessels.tre"); })
              .find("/no/such/vessels.tre: no such file"),
            std::string::npos);
  const std::string dir = test::ScratchDir("tre-unknown");
  const std::string csv = test::WriteText(dir + "/points.csv", "x,y,z,r\n");
  EXPECT_NE(test::ErrorOf([&] { ReadTubeTree(csv); }).find("unknown vessel tree format"),
            std::string::npos);
  const std::string garbage = test::WriteText(dir + "/garbage.tre", "this is not a scene\n");
  EXPECT_NE(test::ErrorOf([&] { ReadTubeTree(garbage); }).find(garbage + ": not a MetaIO scene"),
            std::string::npos);
  const std::string empty = test::WriteText(dir + "/empty.tre", "");
  EXPECT_NE(test::ErrorOf([&] { ReadTubeTree(empty); }).find(empty + ": not a MetaIO scene"),
            std::string::npos);
}

TEST(TubeTreeIO, WarnsWhenPointsFallOutsideTheImage)
{
  const Phantom phantom = MakePhantom({ 32, 32, 16 });
  Grid image = phantom.image.GetGrid();
  EXPECT_TRUE(CheckTubesAgainstImage(phantom.tubes, image, "v.tre").empty());
  // Move the image by 150 mm in x and y, and write the tubes moved with it but in RAS: read as
  // LPS they fall outside, and negating x and y brings them back in.
  image.origin += glm::dvec3(150.0, 150.0, 0.0);
  std::vector<Tube> ras = phantom.tubes.Tubes();
  for (Tube& t : ras)
    for (TubePoint& p : t.points)
      p.positionInWorld = glm::dvec3(
        -(p.positionInWorld.x + 150.0), -(p.positionInWorld.y + 150.0), p.positionInWorld.z);
  const VesselTree rasTree = VesselTree::Build(ras, "ras");
  const auto warnings = CheckTubesAgainstImage(rasTree, image, "v.tre");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("fall outside the image"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("RAS"), std::string::npos) << warnings[0];
}
