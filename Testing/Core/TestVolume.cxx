#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "Error.h"
#include "Volume.h"

using segrc::Grid;
using segrc::Volume;

namespace
{
Grid SmallGrid()
{
  Grid g;
  g.dims = { 4, 3, 5 };
  g.spacing = { 1.0, 2.0, 0.5 };
  g.origin = { 10.0, 0.0, -1.0 };
  return g;
}

// A linear function of the index: trilinear interpolation must reproduce it exactly.
double Linear(double i, double j, double k)
{
  return 3.0 * i - 2.0 * j + 5.0 * k + 100.0;
}

template<typename T>
Volume LinearVolume()
{
  const Grid g = SmallGrid();
  auto values = std::make_shared<std::vector<T>>(g.VoxelCount());
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
        (*values)[g.LinearIndex(i, j, k)] = static_cast<T>(Linear(i, j, k));
  return Volume::FromVector(g, values);
}
} // namespace

TEST(Volume, KeepsPixelTypeCompact)
{
  EXPECT_EQ(segrc::BytesPerVoxel(segrc::ScalarType::UInt8), 1u);
  EXPECT_EQ(segrc::BytesPerVoxel(segrc::ScalarType::Int16), 2u);
  EXPECT_EQ(segrc::BytesPerVoxel(segrc::ScalarType::UInt16), 2u);
  EXPECT_EQ(segrc::BytesPerVoxel(segrc::ScalarType::Float32), 4u);
  const Volume v = LinearVolume<std::int16_t>();
  EXPECT_EQ(v.GetScalarType(), segrc::ScalarType::Int16);
  EXPECT_EQ(v.MemoryBytes(), 60u * 2u);
  EXPECT_NE(v.Data<std::int16_t>(), nullptr);
  EXPECT_EQ(v.Data<float>(), nullptr);
}

TEST(Volume, SharesPixelsWithoutCopy)
{
  const Grid g = SmallGrid();
  auto values = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 7);
  const std::uint16_t* raw = values->data();
  const Volume v = Volume::FromVector(g, values);
  const Volume copy = v;
  EXPECT_EQ(v.Data<std::uint16_t>(), raw);
  EXPECT_EQ(copy.Data<std::uint16_t>(), raw);
}

TEST(Volume, TrilinearReproducesLinearFunctions)
{
  const Volume v = LinearVolume<float>();
  for (const glm::dvec3 p : { glm::dvec3(0, 0, 0),
                              glm::dvec3(1.5, 0.5, 2.5),
                              glm::dvec3(2.25, 1.75, 3.125),
                              glm::dvec3(3, 2, 4) })
  {
    EXPECT_NEAR(v.SampleAtIndex(p), Linear(p.x, p.y, p.z), 1e-4) << p.x << " " << p.y << " " << p.z;
  }
  EXPECT_FLOAT_EQ(v.Value(2, 1, 3), static_cast<float>(Linear(2, 1, 3)));
}

TEST(Volume, SamplingAtWorldUsesGeometry)
{
  const Volume v = LinearVolume<float>();
  const glm::dvec3 index{ 1.5, 1.0, 2.0 };
  const glm::dvec3 world = v.GetGrid().WorldFromIndex(index);
  EXPECT_NEAR(world.x, 11.5, 1e-12);
  EXPECT_NEAR(world.y, 2.0, 1e-12);
  EXPECT_NEAR(world.z, 0.0, 1e-12);
  EXPECT_NEAR(v.SampleAtWorld(world), Linear(1.5, 1.0, 2.0), 1e-4);
}

TEST(Volume, SamplingClampsToTheBlock)
{
  const Volume v = LinearVolume<std::uint8_t>();
  EXPECT_FLOAT_EQ(v.SampleAtIndex({ -3.0, 0.0, 0.0 }), v.Value(0, 0, 0));
  EXPECT_FLOAT_EQ(v.SampleAtIndex({ 10.0, 9.0, 9.0 }), v.Value(3, 2, 4));
}

TEST(Volume, Range)
{
  const Volume v = LinearVolume<std::int16_t>();
  const Volume::Range r = v.ComputeRange();
  EXPECT_FLOAT_EQ(r.min, static_cast<float>(Linear(0, 2, 0)));
  EXPECT_FLOAT_EQ(r.max, static_cast<float>(Linear(3, 0, 4)));
}

TEST(Volume, RejectsMissingData)
{
  EXPECT_THROW(Volume(SmallGrid(), segrc::ScalarType::Float32, nullptr, nullptr), segrc::Error);
}
