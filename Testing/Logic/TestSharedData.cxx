// Loaders on the real data sets of ../shared/data (see its SOURCES.md). Each test skips when the
// data is absent, so a clone without it still passes.
#include <gtest/gtest.h>

#include <map>

#include "BoundaryVoxels.h"
#include "ImageIO.h"
#include "TestSupport.h"
#include "TubeTreeIO.h"

using namespace segrc;

namespace
{
LabelMap ReadLabels(const std::string& path,
                    const Grid* grid = nullptr,
                    const std::string& names = "")
{
  std::vector<std::string> warnings;
  LabelMapReadOptions options;
  options.imageGrid = grid;
  options.descriptionPath = names;
  LabelMap labels = ReadLabelMap(path, options, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  return labels;
}
} // namespace

TEST(SharedData, ItkSnapMrCropHasEightLabelsWithTheirCounts)
{
  const std::string dir = test::SharedData("itksnap_mricrop");
  SEGRC_REQUIRE_SHARED(dir);
  const Volume image = ReadVolume(dir + "/MRIcrop-orig.gipl.gz");
  EXPECT_EQ(image.GetGrid().dims, glm::ivec3(78, 110, 64));
  EXPECT_EQ(image.GetScalarType(), ScalarType::Int16);
  EXPECT_FLOAT_EQ(image.ComputeRange().max, 269.0f);
  const LabelMap labels =
    ReadLabels(dir + "/MRIcrop-seg.gipl.gz", &image.GetGrid(), dir + "/MRIcrop-seg.label");
  const std::map<int, std::uint64_t> counts = {
    { 1, 18138 }, { 2, 2633 }, { 3, 4775 }, { 4, 2250 },
    { 5, 2548 },  { 6, 1047 }, { 7, 7661 }, { 8, 16841 }
  };
  ASSERT_EQ(labels.Objects().size(), 8u);
  EXPECT_EQ(labels.Objects()[0].name, "vent-lat");
  EXPECT_EQ(labels.Objects()[7].name, "corpus-callosum");
  const BoundaryVoxels boundary = ExtractBoundaryVoxels(labels);
  for (const BoundaryObject& o : boundary.objects)
  {
    EXPECT_EQ(o.voxelCount, counts.at(o.label)) << "label " << o.label;
    EXPECT_GT(o.count, 0u);
    EXPECT_LE(o.count, o.voxelCount);
  }
}

TEST(SharedData, AortaGeometryIsLpsAndRasCentrelinesLandInsideTheLevelSet)
{
  const std::string dir = test::SharedData("vmtk_aorta");
  SEGRC_REQUIRE_SHARED(dir);
  const Volume image = ReadVolume(dir + "/aorta.mha");
  const Grid& g = image.GetGrid();
  EXPECT_EQ(g.dims, glm::ivec3(157, 393, 34));
  EXPECT_NEAR(g.spacing.x, 0.878906, 1e-5);
  EXPECT_NEAR(g.spacing.z, 1.50009, 1e-5);
  EXPECT_NEAR(g.origin.x, -156.445, 1e-3);
  EXPECT_NEAR(g.origin.y, -24.6094, 1e-3);
  EXPECT_DOUBLE_EQ(g.direction[0].x, -1.0);
  EXPECT_DOUBLE_EQ(g.direction[1].y, -1.0);
  EXPECT_DOUBLE_EQ(g.direction[2].z, 1.0);
  const Volume levelSet = ReadVolume(dir + "/aorta-final-levelset.mha");

  // Read as LPS (wrong), the RAS centreline falls outside and the warning names RAS.
  const VesselTree asLps = ReadTubeTree(dir + "/aorta-centerline.vtp");
  const auto warnings = CheckTubesAgainstImage(asLps, g, "aorta-centerline.vtp");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("RAS"), std::string::npos) << warnings[0];

  TubeReadOptions ras;
  ras.frame = CoordinateFrame::RAS;
  const VesselTree tree = ReadTubeTree(dir + "/aorta-centerline.vtp", ras);
  EXPECT_EQ(tree.Tubes().size(), 2u);
  EXPECT_EQ(tree.PointCount(), 409u);
  EXPECT_TRUE(CheckTubesAgainstImage(tree, g, "aorta-centerline.vtp").empty());
  std::size_t inside = 0;
  for (const Tube& t : tree.Tubes())
    for (const TubePoint& p : t.points)
      inside += levelSet.SampleAtWorld(p.positionInWorld) < 0.0f ? 1 : 0;
  EXPECT_EQ(inside, 409u);
  // Both lines start at the aorta's top: the second hangs from the first.
  EXPECT_EQ(tree.Roots().size(), 1u);

  const VesselTree branches = ReadTubeTree(dir + "/aorta-centerline-branches.vtp", ras);
  EXPECT_EQ(branches.Tubes().size(), 6u);
  EXPECT_EQ(branches.PointCount(), 417u);
  EXPECT_LT(branches.Roots().size(), 6u);
}

TEST(SharedData, UncVesselMasksFromUint16AndFloat32Nifti)
{
  const std::string dir = test::SharedData("tubetk_unc_mra");
  SEGRC_REQUIRE_SHARED(dir);
  const std::map<std::string, std::uint64_t> counts = { { "002", 71118 },
                                                        { "003", 73576 },
                                                        { "004", 71260 } };
  for (const auto& [id, count] : counts)
  {
    SCOPED_TRACE(id);
    const LabelMap mask = ReadLabels(dir + "/labels-" + id + ".nii.gz");
    EXPECT_EQ(mask.GetGrid().dims, glm::ivec3(448, 448, 128));
    EXPECT_NEAR(mask.GetGrid().spacing.x, 0.513393, 1e-5);
    EXPECT_NEAR(mask.GetGrid().spacing.z, 0.8, 1e-5);
    // NIfTI's RAS sform diag(-s, -s, s) is LPS identity in ITK.
    EXPECT_NEAR(mask.GetGrid().direction[0].x, 1.0, 1e-9);
    ASSERT_EQ(mask.Objects().size(), 1u);
    EXPECT_EQ(ExtractBoundaryVoxels(mask).objects[0].voxelCount, count);
  }
}

TEST(SharedData, UncVesselNetworksPointAndTubeCounts)
{
  const std::string dir = test::SharedData("tubetk_unc_mra");
  SEGRC_REQUIRE_SHARED(dir);
  struct Expected
  {
    const char* id;
    std::size_t points;
    std::size_t tubes;
    double inside;
  };
  for (const Expected& e : { Expected{ "002", 110708, 236, 0.99 },
                             Expected{ "003", 123917, 319, 0.999 },
                             Expected{ "004", 111192, 258, 0.999 } })
  {
    SCOPED_TRACE(e.id);
    const LabelMap mask = ReadLabels(dir + "/labels-" + std::string(e.id) + ".nii.gz");
    TubeReadOptions options;
    options.radiusUnit = RadiusUnit::Voxel; // radii are in voxels of the in-plane spacing
    options.voxelSizeInMm = mask.GetGrid().SmallestSpacing();
    const VesselTree tree =
      ReadTubeTree(dir + "/VascularNetworkFixed-" + std::string(e.id) + ".vtp", options);
    EXPECT_EQ(tree.PointCount(), e.points);
    EXPECT_EQ(tree.Tubes().size(), e.tubes);
    EXPECT_LT(tree.Roots().size(), e.tubes / 2); // links rebuilt for most tubes
    std::size_t inside = 0;
    for (const Tube& t : tree.Tubes())
      for (const TubePoint& p : t.points)
      {
        const glm::ivec3 i(glm::round(mask.GetGrid().IndexFromWorld(p.positionInWorld)));
        inside += mask.GetGrid().ContainsIndex(i) && mask.At(i.x, i.y, i.z) != 0 ? 1 : 0;
      }
    EXPECT_GE(static_cast<double>(inside) / static_cast<double>(e.points), e.inside);
  }
}

TEST(SharedData, HeadSqNrrdWithDetachedSlices)
{
  const std::string dir = test::SharedData("vtkdata/headsq");
  SEGRC_REQUIRE_SHARED(dir);
  const Volume v = ReadVolume(dir + "/quarter.nhdr");
  EXPECT_EQ(v.GetGrid().dims, glm::ivec3(64, 64, 93));
  EXPECT_NEAR(v.GetGrid().spacing.x, 3.2, 1e-6);
  EXPECT_NEAR(v.GetGrid().spacing.z, 1.5, 1e-6);
  EXPECT_EQ(v.GetScalarType(), ScalarType::Int16);
  const Volume::Range r = v.ComputeRange();
  EXPECT_FLOAT_EQ(r.min, 0.0f);
  EXPECT_FLOAT_EQ(r.max, 3926.0f);
}

TEST(SharedData, TubeTkSyntheticImages)
{
  const std::string dir = test::SharedData("tubetk_synthetic");
  SEGRC_REQUIRE_SHARED(dir);
  const Volume branch = ReadVolume(dir + "/Branch.n010.mha");
  EXPECT_EQ(branch.GetGrid().dims, glm::ivec3(100, 100, 100));
  EXPECT_FLOAT_EQ(branch.ComputeRange().min, 54.0f);
  EXPECT_FLOAT_EQ(branch.ComputeRange().max, 230.0f);
  const LabelMap seg = ReadLabels(dir + "/Segmentation.mha");
  EXPECT_EQ(seg.GetGrid().dims, glm::ivec3(184, 98, 521));
  EXPECT_EQ(ExtractBoundaryVoxels(seg).objects.at(0).voxelCount, 193782u);
}

TEST(SharedData, TubeTkTreFilesParseAndZeroRadiiAreRejected)
{
  const std::string dir = test::SharedData("tubetk_synthetic");
  SEGRC_REQUIRE_SHARED(dir);
  // These files were written by TubeTK unit tests with every radius 0: as vessels they are bad
  // input, but the parser must still read their 26-column points.
  const std::string path = dir + "/StraightTube_test1.tre";
  const std::string message = test::ErrorOf([&] { ReadTubeTree(path); });
  EXPECT_NE(message.find("radius 0"), std::string::npos) << message;
  TubeReadOptions lenient;
  lenient.validation.requirePositiveRadii = false;
  const VesselTree tree = ReadTubeTree(path, lenient);
  ASSERT_EQ(tree.Tubes().size(), 1u);
  ASSERT_EQ(tree.PointCount(), 4u);
  EXPECT_NEAR(tree.Tubes()[0].points[3].positionInWorld.x, 0.03, 1e-6);
  EXPECT_NEAR(tree.Tubes()[0].points[3].positionInWorld.y, 300.0, 1e-4);
  for (const char* name :
       { "StraightTube_test0.tre", "StraightTube_test2.tre", "SinusTube_test0.tre" })
    EXPECT_GE(ReadTubeTree(dir + "/" + name, lenient).PointCount(), 2u) << name;
}
