#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "Error.h"
#include "VesselTree.h"

using segrc::Tube;
using segrc::VesselTree;

namespace
{
Tube T(int id, int parent, int parentPoint = -1, double radius = 1.0)
{
  Tube t;
  t.id = id;
  t.parentId = parent;
  t.parentPoint = parentPoint;
  for (int p = 0; p < 4; ++p)
    t.points.push_back({ glm::dvec3(id, p, 0), radius });
  return t;
}

// 1 -> {2, 3}, 2 -> {4, 5}, 5 -> {6}; 10 -> {11}
std::vector<Tube> Forest()
{
  return { T(1, -1),   T(2, 1, 3), T(3, 1, 3), T(4, 2, 0),
           T(5, 2, 1), T(6, 5, 2), T(10, -1),  T(11, 10) };
}

std::string BuildError(std::vector<Tube> tubes)
{
  try
  {
    VesselTree::Build(std::move(tubes), "vessels.tre");
  }
  catch (const segrc::Error& e)
  {
    return e.what();
  }
  return "";
}
} // namespace

TEST(VesselTree, Queries)
{
  const VesselTree tree = VesselTree::Build(Forest(), "test");
  EXPECT_EQ(tree.Roots(), (std::vector<int>{ 1, 10 }));
  EXPECT_EQ(tree.Children(1), (std::vector<int>{ 2, 3 }));
  EXPECT_EQ(tree.Children(6), std::vector<int>{});
  EXPECT_EQ(tree.Subtree(2), (std::vector<int>{ 2, 4, 5, 6 }));
  EXPECT_EQ(tree.Subtree(1).size(), 6u);
  EXPECT_EQ(tree.RootOf(6), 1);
  EXPECT_EQ(tree.RootOf(10), 10);
  EXPECT_EQ(tree.PointCount(), 32u);
  ASSERT_NE(tree.FindTube(5), nullptr);
  EXPECT_EQ(tree.FindTube(5)->parentPoint, 1);
  EXPECT_EQ(tree.FindTube(99), nullptr);
  EXPECT_THROW(tree.Children(99), segrc::Error);
}

TEST(VesselTree, SubtreeVisibility)
{
  VesselTree tree = VesselTree::Build(Forest(), "test");
  tree.SetSubtreeVisible(2, false);
  for (int id : { 2, 4, 5, 6 })
    EXPECT_FALSE(tree.IsTubeVisible(id));
  for (int id : { 1, 3, 10, 11 })
    EXPECT_TRUE(tree.IsTubeVisible(id));
  EXPECT_FALSE(tree.IsSubtreeVisible(1));
  EXPECT_TRUE(tree.IsSubtreeVisible(10));
  tree.SetTubeVisible(5, true); // one branch back on its own
  EXPECT_TRUE(tree.IsTubeVisible(5));
  EXPECT_FALSE(tree.IsTubeVisible(6));
  tree.SetSubtreeVisible(2, true);
  EXPECT_TRUE(tree.IsSubtreeVisible(1));
  tree.SetSubtreeVisible(1, false);
  tree.ShowAll();
  EXPECT_TRUE(tree.IsSubtreeVisible(1));
}

TEST(VesselTree, RejectsMissingParent)
{
  auto tubes = Forest();
  tubes[3].parentId = 42;
  const std::string message = BuildError(tubes);
  EXPECT_NE(message.find("vessels.tre"), std::string::npos) << message;
  EXPECT_NE(message.find("parent 42"), std::string::npos) << message;
}

TEST(VesselTree, RejectsCycles)
{
  auto tubes = Forest();
  tubes[0].parentId = 6; // 1 -> 2 -> 5 -> 6 -> 1
  const std::string message = BuildError(tubes);
  EXPECT_NE(message.find("cycle"), std::string::npos) << message;
  EXPECT_NE(BuildError({ T(3, 3) }).find("cycle"), std::string::npos);
}

TEST(VesselTree, RejectsBadRadii)
{
  for (double r : { 0.0, -1.5, std::nan(""), std::numeric_limits<double>::infinity() })
  {
    auto tubes = Forest();
    tubes[4].points[2].radiusInMm = r;
    const std::string message = BuildError(tubes);
    EXPECT_NE(message.find("tube 5"), std::string::npos) << message;
    EXPECT_NE(message.find("radius"), std::string::npos) << message;
  }
  auto zero = Forest();
  zero[0].points[0].radiusInMm = 0.0;
  segrc::TreeValidation lenient;
  lenient.requirePositiveRadii = false;
  EXPECT_NO_THROW(VesselTree::Build(zero, "format-test", lenient));
}

TEST(VesselTree, RejectsDuplicateIdsAndBadParentPoints)
{
  auto duplicate = Forest();
  duplicate[7].id = 3;
  EXPECT_NE(BuildError(duplicate).find("two tubes"), std::string::npos);
  auto far = Forest();
  far[1].parentPoint = 4;
  EXPECT_NE(BuildError(far).find("point 4"), std::string::npos);
}
