#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "BoundaryVoxels.h"
#include "Error.h"
#include "LabelMap.h"
#include "Parallel.h"
#include "Scene.h"

using segrc::BoundaryVoxels;
using segrc::Grid;
using segrc::LabelMap;

namespace
{
// The paper's definition, voxel by voxel, with no cleverness: non-zero, and on the block's outer
// face or with a face neighbour of another value.
std::map<std::uint16_t, std::vector<std::uint32_t>> BruteForce(const LabelMap& labels)
{
  std::map<std::uint16_t, std::vector<std::uint32_t>> result;
  const Grid& g = labels.GetGrid();
  const glm::ivec3 offsets[6] = { { 1, 0, 0 },  { -1, 0, 0 }, { 0, 1, 0 },
                                  { 0, -1, 0 }, { 0, 0, 1 },  { 0, 0, -1 } };
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
      {
        const std::uint16_t l = labels.At(i, j, k);
        if (l == 0)
          continue;
        bool boundary = false;
        for (const glm::ivec3& o : offsets)
        {
          const glm::ivec3 n = glm::ivec3(i, j, k) + o;
          if (!g.ContainsIndex(n) || labels.At(n.x, n.y, n.z) != l)
            boundary = true;
        }
        if (boundary)
          result[l].push_back(static_cast<std::uint32_t>(g.LinearIndex(i, j, k)));
      }
  return result;
}

// Random blobs of a few labels plus one-voxel objects, some against the volume's faces.
LabelMap RandomLabels(unsigned seed, glm::ivec3 dims)
{
  std::mt19937 rng(seed);
  Grid g;
  g.dims = dims;
  auto voxels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  std::uniform_int_distribution<int> labelOf(1, 6);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int blob = 0; blob < 8; ++blob)
  {
    const glm::dvec3 c(unit(rng) * dims.x, unit(rng) * dims.y, unit(rng) * dims.z);
    const double r = 1.0 + unit(rng) * 5.0;
    const auto l = static_cast<std::uint16_t>(labelOf(rng));
    for (int k = 0; k < dims.z; ++k)
      for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i)
        {
          const glm::dvec3 d = glm::dvec3(i, j, k) - c;
          // Ragged edges: a noisy radius makes thin parts and holes.
          if (glm::dot(d, d) < r * r * (0.6 + 0.8 * unit(rng)))
            (*voxels)[g.LinearIndex(i, j, k)] = l;
        }
  }
  // One-voxel objects: one inside, one in a corner, one on a face.
  (*voxels)[g.LinearIndex(dims.x / 2, 1, dims.z / 2)] = 40;
  (*voxels)[g.LinearIndex(0, 0, 0)] = 41;
  (*voxels)[g.LinearIndex(dims.x - 1, dims.y / 2, dims.z / 3)] = 65535;
  LabelMap labels = LabelMap::FromVector(g, voxels);
  labels.DiscoverObjects();
  return labels;
}

void ExpectMatchesBruteForce(const LabelMap& labels, const BoundaryVoxels& extracted)
{
  const auto expected = BruteForce(labels);
  ASSERT_EQ(extracted.objects.size(), labels.Objects().size());
  std::size_t total = 0;
  for (const segrc::BoundaryObject& object : extracted.objects)
  {
    const auto it = expected.find(object.label);
    ASSERT_NE(it, expected.end()) << "label " << object.label;
    const std::vector<std::uint32_t> got(extracted.indices.begin() + object.first,
                                         extracted.indices.begin() + object.first + object.count);
    EXPECT_EQ(got, it->second) << "label " << object.label;
    total += object.count;
  }
  EXPECT_EQ(total, extracted.indices.size());
}
} // namespace

TEST(BoundaryVoxels, MatchesBruteForceOnRandomLabelMaps)
{
  for (unsigned seed = 1; seed <= 12; ++seed)
  {
    const glm::ivec3 dims(7 + static_cast<int>(seed % 5) * 3,
                          9 + static_cast<int>(seed % 3) * 4,
                          5 + static_cast<int>(seed % 4) * 3);
    const LabelMap labels = RandomLabels(seed, dims);
    SCOPED_TRACE(seed);
    ExpectMatchesBruteForce(labels, segrc::ExtractBoundaryVoxels(labels));
  }
}

TEST(BoundaryVoxels, CountsAndBoundsMatchTheVoxels)
{
  const LabelMap labels = RandomLabels(99, { 20, 17, 13 });
  const BoundaryVoxels b = segrc::ExtractBoundaryVoxels(labels);
  const Grid& g = labels.GetGrid();
  for (const segrc::BoundaryObject& object : b.objects)
  {
    std::uint64_t count = 0;
    glm::ivec3 lo(1 << 30), hi(-1);
    for (int k = 0; k < g.dims.z; ++k)
      for (int j = 0; j < g.dims.y; ++j)
        for (int i = 0; i < g.dims.x; ++i)
          if (labels.At(i, j, k) == object.label)
          {
            ++count;
            lo = glm::min(lo, glm::ivec3(i, j, k));
            hi = glm::max(hi, glm::ivec3(i, j, k));
          }
    EXPECT_EQ(object.voxelCount, count);
    EXPECT_EQ(object.boundsMin, lo);
    EXPECT_EQ(object.boundsMax, hi);
  }
  const segrc::BoundaryObject* single = b.FindObject(65535);
  ASSERT_NE(single, nullptr);
  EXPECT_EQ(single->count, 1u);
  EXPECT_EQ(single->voxelCount, 1u);
}

TEST(BoundaryVoxels, SolidBlockHasOnlyItsFacesAsBoundary)
{
  Grid g;
  g.dims = { 6, 5, 4 };
  auto voxels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 3);
  LabelMap labels = LabelMap::FromVector(g, voxels);
  labels.DiscoverObjects();
  const BoundaryVoxels b = segrc::ExtractBoundaryVoxels(labels);
  ASSERT_EQ(b.objects.size(), 1u);
  EXPECT_EQ(b.objects[0].count, 6u * 5u * 4u - 4u * 3u * 2u);
}

TEST(BoundaryVoxels, SameResultOnAnyThreadCount)
{
  const LabelMap labels = RandomLabels(7, { 31, 23, 70 });
  const unsigned saved = segrc::GetThreadCount();
  segrc::SetThreadCount(1);
  const BoundaryVoxels one = segrc::ExtractBoundaryVoxels(labels);
  for (unsigned threads : { 2u, 3u, 8u })
  {
    segrc::SetThreadCount(threads);
    const BoundaryVoxels many = segrc::ExtractBoundaryVoxels(labels);
    EXPECT_EQ(one.indices, many.indices);
    ASSERT_EQ(one.objects.size(), many.objects.size());
    for (std::size_t o = 0; o < one.objects.size(); ++o)
    {
      EXPECT_EQ(one.objects[o].first, many.objects[o].first);
      EXPECT_EQ(one.objects[o].count, many.objects[o].count);
    }
  }
  segrc::SetThreadCount(saved);
}

TEST(BoundaryVoxels, UndiscoveredLabelIsAnError)
{
  Grid g;
  g.dims = { 3, 3, 3 };
  auto voxels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  (*voxels)[13] = 5;
  const LabelMap labels = LabelMap::FromVector(g, voxels); // objects never discovered
  EXPECT_THROW(segrc::ExtractBoundaryVoxels(labels), segrc::Error);
}

TEST(BoundaryVoxels, EmptyLabelMapHasNoObjects)
{
  Grid g;
  g.dims = { 4, 4, 4 };
  LabelMap labels =
    LabelMap::FromVector(g, std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0));
  labels.DiscoverObjects();
  const BoundaryVoxels b = segrc::ExtractBoundaryVoxels(labels);
  EXPECT_TRUE(b.objects.empty());
  EXPECT_TRUE(b.indices.empty());
}

namespace
{
// `layers` objects whose boundaries are the same voxels (fully overlapping label layers, as a
// layered segmentation holds them): the faces of a 10^3 cube in a 14^3 grid.
BoundaryVoxels OverlappingLayers(const Grid& grid, int layers)
{
  std::vector<std::uint32_t> cube;
  for (int k = 2; k < 12; ++k)
    for (int j = 2; j < 12; ++j)
      for (int i = 2; i < 12; ++i)
        if (i == 2 || i == 11 || j == 2 || j == 11 || k == 2 || k == 11)
          cube.push_back(static_cast<std::uint32_t>(grid.LinearIndex(i, j, k)));
  BoundaryVoxels b;
  for (int l = 0; l < layers; ++l)
  {
    segrc::BoundaryObject o;
    o.label = static_cast<std::uint16_t>(l + 1);
    o.first = static_cast<std::uint32_t>(b.indices.size());
    o.count = static_cast<std::uint32_t>(cube.size());
    b.indices.insert(b.indices.end(), cube.begin(), cube.end());
    b.objects.push_back(o);
  }
  return b;
}
} // namespace

// Where label layers overlap, every object touches every other, each boundary voxel's mask holds
// its neighbours on the cube's faces (brute force), and the search's work grows with the layers,
// not with their square: it read every owner at every neighbour before, 16x the work for 4x the
// layers.
TEST(TouchingObjects, OverlappingLayersCostWorkInProportionToTheLayers)
{
  Grid grid;
  grid.dims = { 14, 14, 14 };
  std::size_t work[2] = {};
  for (const int layers : { 10, 40 })
  {
    const BoundaryVoxels b = OverlappingLayers(grid, layers);
    const segrc::TouchingObjects t = segrc::BoundaryNeighboursOfOtherObjects(grid, b);
    const std::vector<std::uint32_t> cube(b.indices.begin(),
                                          b.indices.begin() + b.objects[0].count);
    for (int o = 0; o < layers; ++o)
    {
      ASSERT_EQ(t.touching[o].size(), static_cast<std::size_t>(layers - 1)) << o;
      for (int p = 0, n = 0; p < layers; ++p)
      {
        if (p != o)
        {
          EXPECT_EQ(t.touching[o][n++], static_cast<std::uint32_t>(p));
        }
      }
    }
    for (std::size_t k = 0; k < b.indices.size(); ++k)
    {
      const glm::ivec3 v = grid.IndexFromLinear(b.indices[k]);
      std::uint32_t mask = 0;
      for (int n = 0; n < 26; ++n)
      {
        const glm::ivec3 w = v + segrc::NeighbourOffset(n);
        if (std::binary_search(cube.begin(),
                               cube.end(),
                               static_cast<std::uint32_t>(grid.LinearIndex(w.x, w.y, w.z))))
          mask |= 1u << n;
      }
      ASSERT_EQ(t.masks[k], mask) << k;
    }
    work[layers == 10 ? 0 : 1] = t.work;
  }
  EXPECT_LT(static_cast<double>(work[1]), 6.0 * static_cast<double>(work[0]))
    << work[0] << " for 10 layers, " << work[1] << " for 40";
}
