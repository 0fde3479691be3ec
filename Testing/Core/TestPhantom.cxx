#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>

#include <glm/geometric.hpp>

#include "BoundaryVoxels.h"
#include "Parallel.h"
#include "Phantom.h"

using segrc::Phantom;

namespace
{
std::uint64_t Hash(const Phantom& p)
{
  std::uint64_t h = 1469598103934665603ull;
  const std::size_t n = p.image.GetGrid().VoxelCount();
  const auto* image = p.image.Data<std::int16_t>();
  for (std::size_t v = 0; v < n; ++v)
  {
    h = (h ^ static_cast<std::uint16_t>(image[v])) * 1099511628211ull;
    h = (h ^ p.labels.Voxels()[v]) * 1099511628211ull;
  }
  return h;
}

const Phantom& Standard()
{
  static const Phantom phantom = segrc::MakePhantom();
  return phantom;
}

glm::ivec3 NearestIndex(const Phantom& p, const glm::dvec3& world)
{
  return glm::ivec3(glm::round(p.image.GetGrid().IndexFromWorld(world)));
}

std::uint16_t LabelAt(const Phantom& p, const glm::dvec3& world)
{
  const glm::ivec3 i = NearestIndex(p, world);
  return p.labels.At(i.x, i.y, i.z);
}

// Mean image value over the 3x3x3 voxels around a world position (averages out the noise).
double MeanAt(const Phantom& p, const glm::dvec3& world)
{
  const glm::ivec3 c = NearestIndex(p, world);
  double sum = 0;
  for (int k = -1; k <= 1; ++k)
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i)
        sum += p.image.Value(c.x + i, c.y + j, c.z + k);
  return sum / 27.0;
}
} // namespace

TEST(Phantom, DefaultSizeAndGeometry)
{
  const Phantom& p = Standard();
  const segrc::Grid& g = p.image.GetGrid();
  EXPECT_EQ(g.dims, glm::ivec3(256, 256, 100));
  EXPECT_DOUBLE_EQ(g.spacing.x, 0.8);
  EXPECT_DOUBLE_EQ(g.spacing.z, 1.0);
  EXPECT_TRUE(g.SameGeometry(p.labels.GetGrid()));
  EXPECT_EQ(p.image.GetScalarType(), segrc::ScalarType::Int16);
  ASSERT_EQ(p.labels.Objects().size(), 3u);
  EXPECT_EQ(p.labels.Objects()[0].name, "organ");
  EXPECT_EQ(p.labels.Objects()[1].name, "kidney");
  EXPECT_EQ(p.labels.Objects()[2].name, "tumour");
}

TEST(Phantom, DeterministicOnAnyThreadCount)
{
  const unsigned saved = segrc::GetThreadCount();
  segrc::SetThreadCount(1);
  const std::uint64_t one = Hash(segrc::MakePhantom({ 64, 64, 32 }, 5));
  segrc::SetThreadCount(3);
  const std::uint64_t three = Hash(segrc::MakePhantom({ 64, 64, 32 }, 5));
  segrc::SetThreadCount(saved);
  EXPECT_EQ(one, three);
  EXPECT_NE(one, Hash(segrc::MakePhantom({ 64, 64, 32 }, 6))); // the seed drives the noise
}

TEST(Phantom, VesselTreeHasBranchesAndParentLinks)
{
  const Phantom& p = Standard();
  EXPECT_EQ(p.tubes.Tubes().size(), 7u);
  EXPECT_EQ(p.tubes.Roots(), std::vector<int>{ segrc::PhantomTube::Trunk });
  EXPECT_EQ(p.tubes.Subtree(segrc::PhantomTube::RightBranch).size(), 3u);
  const segrc::Tube* left = p.tubes.FindTube(segrc::PhantomTube::LeftBranch);
  const segrc::Tube* trunk = p.tubes.FindTube(segrc::PhantomTube::Trunk);
  ASSERT_TRUE(left && trunk);
  // A child starts where it attaches to its parent.
  EXPECT_LT(
    glm::distance(left->points.front().positionInWorld,
                  trunk->points[static_cast<std::size_t>(left->parentPoint)].positionInWorld),
    1e-9);
  // Vessels are bright along their centreline (TOF MRA).
  const auto& mid = trunk->points[trunk->points.size() / 2].positionInWorld;
  EXPECT_GT(MeanAt(p, mid), 500.0);
}

TEST(Phantom, TortuousBranchCoils)
{
  const Phantom& p = Standard();
  const segrc::Tube* t = p.tubes.FindTube(segrc::PhantomTube::Tortuous);
  ASSERT_NE(t, nullptr);
  double path = 0;
  for (std::size_t i = 1; i < t->points.size(); ++i)
    path += glm::distance(t->points[i - 1].positionInWorld, t->points[i].positionInWorld);
  const double chord =
    glm::distance(t->points.front().positionInWorld, t->points.back().positionInWorld);
  EXPECT_GT(path / chord, 1.5);
}

TEST(Phantom, OrganHasBrighterVesselsInside)
{
  const Phantom& p = Standard();
  const auto& l = p.layout;
  EXPECT_EQ(LabelAt(p, l.organCentre), 1);
  const double parenchyma = MeanAt(p, l.organCentre + glm::dvec3(10, -15, 0));
  EXPECT_NEAR(parenchyma, l.parenchyma, 20.0);
  // The first inner vessel runs from centre + (-20, 0, -10) to centre + (20, 5, 10).
  EXPECT_GT(MeanAt(p, l.organCentre + glm::dvec3(0, 2.5, 0)), l.parenchyma + 150.0);
}

TEST(Phantom, KidneySegmentationLeavesOutTheHilum)
{
  const Phantom& p = Standard();
  const auto& l = p.layout;
  EXPECT_EQ(LabelAt(p, l.kidneyCentre + glm::dvec3(5, 0, 0)), 2);
  EXPECT_EQ(LabelAt(p, l.hilumCentre), 0);
  // The renal vessel reaches into the hilum, which the label leaves out.
  const segrc::Tube* renal = p.tubes.FindTube(segrc::PhantomTube::Renal);
  ASSERT_NE(renal, nullptr);
  const glm::dvec3 end = renal->points.back().positionInWorld;
  EXPECT_EQ(LabelAt(p, end), 0);
  EXPECT_LT(glm::distance(end, l.hilumCentre), l.hilumRadius);
  EXPECT_GT(MeanAt(p, end), 500.0);
}

TEST(Phantom, TumourTailIsOneVoxelThick)
{
  const Phantom& p = Standard();
  const auto& l = p.layout;
  const glm::dvec3 onTail = l.tumourCentre + glm::dvec3(l.tumourRadius + 0.5 * l.tailLength, 0, 0);
  const glm::ivec3 c = NearestIndex(p, onTail);
  EXPECT_EQ(p.labels.At(c.x, c.y, c.z), 3);
  for (const glm::ivec3 o :
       { glm::ivec3(0, 1, 0), glm::ivec3(0, -1, 0), glm::ivec3(0, 0, 1), glm::ivec3(0, 0, -1) })
    EXPECT_EQ(p.labels.At(c.x + o.x, c.y + o.y, c.z + o.z), 0);
  EXPECT_GT(p.image.Value(c.x, c.y, c.z), l.tumour - 80);
  // Every tail voxel is a boundary voxel of the tumour.
  segrc::LabelMap labels = p.labels;
  const segrc::BoundaryVoxels b = segrc::ExtractBoundaryVoxels(labels);
  const segrc::BoundaryObject* tumour = b.FindObject(3);
  ASSERT_NE(tumour, nullptr);
  const auto v = static_cast<std::uint32_t>(p.labels.GetGrid().LinearIndex(c.x, c.y, c.z));
  EXPECT_TRUE(std::binary_search(
    b.indices.begin() + tumour->first, b.indices.begin() + tumour->first + tumour->count, v));
}

TEST(Phantom, MissedVesselIsBesideTheOrganInNoLabel)
{
  const Phantom& p = Standard();
  const auto& l = p.layout;
  const glm::dvec3 vessel =
    l.organCentre - glm::dvec3(l.organSemiAxes.x + l.missedVesselGap + l.missedVesselRadius, 0, 0);
  EXPECT_EQ(LabelAt(p, vessel), 0);
  EXPECT_GT(MeanAt(p, vessel), 450.0);
  // Between the organ and the vessel there is background.
  const glm::dvec3 gap =
    l.organCentre - glm::dvec3(l.organSemiAxes.x + 0.5 * l.missedVesselGap, 0, 0);
  EXPECT_LT(MeanAt(p, gap), l.parenchyma);
  // It is in no tube either.
  for (const segrc::Tube& t : p.tubes.Tubes())
    for (const segrc::TubePoint& pt : t.points)
      EXPECT_GT(glm::distance(pt.positionInWorld, vessel), 10.0);
}
