#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "Error.h"
#include "Grid.h"

using segrc::Grid;

namespace
{
Grid ObliqueGrid()
{
  Grid g;
  g.dims = { 10, 20, 5 };
  g.spacing = { 0.5, 0.75, 2.0 };
  g.origin = { -10.0, 4.0, 7.5 };
  // 30 degrees about z, then 10 about x: a proper rotation.
  const glm::dmat4 r = glm::rotate(
    glm::rotate(glm::dmat4(1.0), glm::radians(30.0), { 0, 0, 1 }), glm::radians(10.0), { 1, 0, 0 });
  g.direction = glm::dmat3(r);
  return g;
}
} // namespace

TEST(Grid, WorldFromIndexFollowsItkConvention)
{
  const Grid g = ObliqueGrid();
  const glm::dvec3 index{ 2.0, 3.0, 1.0 };
  // ITK: physical = origin + direction * (spacing .* index), with direction columns = axes.
  glm::dvec3 expected = g.origin;
  for (int a = 0; a < 3; ++a)
  {
    expected += g.direction[a] * (g.spacing[a] * index[a]);
  }
  const glm::dvec3 world = g.WorldFromIndex(index);
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_NEAR(world[a], expected[a], 1e-12);
  }
}

TEST(Grid, IndexFromWorldInvertsWorldFromIndex)
{
  const Grid g = ObliqueGrid();
  for (const glm::dvec3 index :
       { glm::dvec3(0, 0, 0), glm::dvec3(9, 19, 4), glm::dvec3(3.25, -1.5, 2.75) })
  {
    const glm::dvec3 back = g.IndexFromWorld(g.WorldFromIndex(index));
    for (int a = 0; a < 3; ++a)
    {
      EXPECT_NEAR(back[a], index[a], 1e-12);
    }
  }
}

TEST(Grid, LinearIndexRoundTrip)
{
  const Grid g = ObliqueGrid();
  EXPECT_EQ(g.VoxelCount(), 1000u);
  EXPECT_EQ(g.LinearIndex(1, 2, 3), 1u + 10u * (2u + 20u * 3u));
  EXPECT_EQ(g.IndexFromLinear(g.LinearIndex(7, 13, 4)), glm::ivec3(7, 13, 4));
}

TEST(Grid, ContainsCoversHalfAVoxelBeyondCentres)
{
  const Grid g = ObliqueGrid();
  EXPECT_TRUE(g.ContainsContinuousIndex({ -0.5, -0.5, -0.5 }));
  EXPECT_TRUE(g.ContainsContinuousIndex({ 9.5, 19.5, 4.5 }));
  EXPECT_FALSE(g.ContainsContinuousIndex({ 9.6, 0, 0 }));
  EXPECT_FALSE(g.ContainsContinuousIndex({ 0, 0, std::nan("") }));
  EXPECT_TRUE(g.ContainsWorld(g.WorldFromIndex({ 5, 5, 2 })));
}

TEST(Grid, HalfVoxelDiagonal)
{
  Grid g;
  g.spacing = { 3.0, 4.0, 12.0 };
  EXPECT_DOUBLE_EQ(g.HalfVoxelDiagonal(), 6.5);
  EXPECT_DOUBLE_EQ(g.SmallestSpacing(), 3.0);
}

TEST(Grid, ValidateRejectsBadGeometry)
{
  Grid g = ObliqueGrid();
  EXPECT_NO_THROW(g.Validate("x"));
  Grid empty = g;
  empty.dims.y = 0;
  EXPECT_THROW(empty.Validate("x"), segrc::Error);
  Grid negative = g;
  negative.spacing.z = -1.0;
  EXPECT_THROW(negative.Validate("x"), segrc::Error);
  Grid skew = g;
  skew.direction[0] = glm::dvec3(1.0, 1.0, 0.0);
  EXPECT_THROW(skew.Validate("x"), segrc::Error);
}

TEST(Grid, SameGeometry)
{
  const Grid g = ObliqueGrid();
  Grid h = g;
  EXPECT_TRUE(g.SameGeometry(h));
  h.origin.x += 1e-7;
  EXPECT_TRUE(g.SameGeometry(h));
  h.origin.x += 0.1;
  EXPECT_FALSE(g.SameGeometry(h));
}
