#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "Error.h"
#include "LabelMap.h"

using segrc::Grid;
using segrc::LabelMap;

TEST(LabelMap, DiscoversObjectsAndKeepsDescriptions)
{
  Grid g;
  g.dims = { 4, 4, 2 };
  auto voxels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  (*voxels)[3] = 7;
  (*voxels)[9] = 2;
  (*voxels)[30] = 65535;
  LabelMap labels = LabelMap::FromVector(g, voxels);
  labels.DiscoverObjects({ { 2, "liver", { 0.1f, 0.2f, 0.3f, 0.5f } }, { 9, "absent", {} } });
  ASSERT_EQ(labels.Objects().size(), 3u);
  EXPECT_EQ(labels.Objects()[0].label, 2);
  EXPECT_EQ(labels.Objects()[0].name, "liver");
  EXPECT_FLOAT_EQ(labels.Objects()[0].color.a, 0.5f);
  EXPECT_EQ(labels.Objects()[1].name, "Label 7");
  EXPECT_EQ(labels.Objects()[1].color, segrc::DefaultLabelColor(7));
  EXPECT_EQ(labels.Objects()[2].label, 65535);
  EXPECT_EQ(labels.FindObject(9), nullptr);
  EXPECT_NE(labels.FindObject(7), nullptr);
}

TEST(LabelMap, DefaultPaletteIsStableAndDistinct)
{
  EXPECT_EQ(segrc::DefaultLabelColor(1), segrc::DefaultLabelColor(1));
  for (std::uint16_t a = 1; a < 40; ++a)
  {
    const glm::vec4 c = segrc::DefaultLabelColor(a);
    EXPECT_FLOAT_EQ(c.a, 1.0f);
    EXPECT_NE(c, segrc::DefaultLabelColor(static_cast<std::uint16_t>(a + 1)));
  }
  EXPECT_FLOAT_EQ(segrc::DefaultLabelColor(0).a, 0.0f);
}

TEST(LabelMap, RejectsWrongSize)
{
  Grid g;
  g.dims = { 4, 4, 2 };
  EXPECT_THROW(LabelMap::FromVector(g, std::make_shared<std::vector<std::uint16_t>>(5)),
               segrc::Error);
}
