#include "BoundaryVoxels.h"

#include <algorithm>
#include <limits>
#include <string>

#include "Error.h"
#include "Parallel.h"

namespace segrc
{

const BoundaryObject* BoundaryVoxels::FindObject(std::uint16_t label) const
{
  for (const BoundaryObject& object : objects)
  {
    if (object.label == label)
    {
      return &object;
    }
  }
  return nullptr;
}

namespace
{
constexpr std::uint32_t kNoObject = std::numeric_limits<std::uint32_t>::max();

// What one slab of slices found, per object (dense object numbers, not label values).
struct SlabResult
{
  std::vector<std::uint32_t> boundary; // linear indices, ascending
  std::vector<std::uint32_t> boundaryCount;
  std::vector<std::uint64_t> voxelCount;
  std::vector<glm::ivec3> boundsMin;
  std::vector<glm::ivec3> boundsMax;
  std::uint16_t unknownLabel = 0;
};

void ScanSlab(const LabelMap& labels,
              const std::vector<std::uint32_t>& objectOfLabel,
              int kBegin,
              int kEnd,
              SlabResult& out)
{
  const glm::ivec3 n = labels.GetGrid().dims;
  const std::uint16_t* p = labels.Voxels();
  const std::size_t nx = static_cast<std::size_t>(n.x);
  const std::size_t nxy = nx * static_cast<std::size_t>(n.y);
  for (int k = kBegin; k < kEnd; ++k)
  {
    const bool zFace = k == 0 || k == n.z - 1;
    for (int j = 0; j < n.y; ++j)
    {
      const bool yzFace = zFace || j == 0 || j == n.y - 1;
      const std::size_t row = static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(k) * nxy;
      for (int i = 0; i < n.x; ++i)
      {
        const std::size_t v = row + static_cast<std::size_t>(i);
        const std::uint16_t label = p[v];
        if (label == 0)
        {
          continue;
        }
        const std::uint32_t object = objectOfLabel[label];
        if (object == kNoObject)
        {
          out.unknownLabel = label;
          return;
        }
        ++out.voxelCount[object];
        out.boundsMin[object] = glm::min(out.boundsMin[object], glm::ivec3(i, j, k));
        out.boundsMax[object] = glm::max(out.boundsMax[object], glm::ivec3(i, j, k));
        // The face tests come first so that the neighbour reads below never leave the block.
        const bool boundary = yzFace || i == 0 || i == n.x - 1 || p[v - 1] != label ||
                              p[v + 1] != label || p[v - nx] != label || p[v + nx] != label ||
                              p[v - nxy] != label || p[v + nxy] != label;
        if (boundary)
        {
          out.boundary.push_back(static_cast<std::uint32_t>(v));
          ++out.boundaryCount[object];
        }
      }
    }
  }
}

// Each label value's dense object number (its place in `objects`), kNoObject for the rest.
std::vector<std::uint32_t> ObjectOfLabel(const std::vector<LabelObject>& objects)
{
  std::vector<std::uint32_t> objectOfLabel(65536, kNoObject);
  for (std::size_t o = 0; o < objects.size(); ++o)
  {
    objectOfLabel[objects[o].label] = static_cast<std::uint32_t>(o);
  }
  return objectOfLabel;
}

// Every slab's scan, in parallel. Fixed slabs (not one per thread) keep the work split
// independent of the thread count. Throws for a voxel label that no object has.
std::vector<SlabResult> ScanSlabs(const LabelMap& labels,
                                  const std::vector<std::uint32_t>& objectOfLabel,
                                  std::size_t objectCount)
{
  const int nz = labels.GetGrid().dims.z;
  const int slabCount = std::min(nz, 64);
  std::vector<SlabResult> slabs(static_cast<std::size_t>(slabCount));
  ParallelFor(slabs.size(),
              [&](std::size_t s)
              {
                SlabResult& slab = slabs[s];
                slab.boundaryCount.assign(objectCount, 0);
                slab.voxelCount.assign(objectCount, 0);
                slab.boundsMin.assign(objectCount, glm::ivec3(std::numeric_limits<int>::max()));
                slab.boundsMax.assign(objectCount, glm::ivec3(-1));
                const auto begin =
                  static_cast<int>(static_cast<long>(nz) * static_cast<long>(s) / slabCount);
                const auto end =
                  static_cast<int>(static_cast<long>(nz) * static_cast<long>(s + 1) / slabCount);
                ScanSlab(labels, objectOfLabel, begin, end, slab);
              });
  for (const SlabResult& slab : slabs)
  {
    if (slab.unknownLabel != 0)
    {
      throw Error("label map: voxel label " + std::to_string(slab.unknownLabel) +
                  " is not among the map's objects");
    }
  }
  return slabs;
}

// Each object's summary from its slabs' counts and bounds, with where its voxels start in
// `indices` (the objects one after another); returns the number of boundary voxels.
std::size_t SumObjects(const std::vector<LabelObject>& objects,
                       const std::vector<SlabResult>& slabs,
                       std::vector<BoundaryObject>& out)
{
  out.resize(objects.size());
  std::size_t total = 0;
  for (std::size_t o = 0; o < objects.size(); ++o)
  {
    BoundaryObject& object = out[o];
    object.label = objects[o].label;
    object.first = static_cast<std::uint32_t>(total);
    object.boundsMin = glm::ivec3(std::numeric_limits<int>::max());
    for (const SlabResult& slab : slabs)
    {
      object.count += slab.boundaryCount[o];
      object.voxelCount += slab.voxelCount[o];
      object.boundsMin = glm::min(object.boundsMin, slab.boundsMin[o]);
      object.boundsMax = glm::max(object.boundsMax, slab.boundsMax[o]);
    }
    if (object.voxelCount == 0)
    {
      object.boundsMin = glm::ivec3(0);
    }
    total += object.count;
  }
  return total;
}

// Where each slab's first boundary voxel of each object goes in `indices`.
std::vector<std::vector<std::uint32_t>> SlabOffsets(const std::vector<BoundaryObject>& objects,
                                                    const std::vector<SlabResult>& slabs)
{
  std::vector<std::vector<std::uint32_t>> slabOffsets(slabs.size());
  std::vector<std::uint32_t> cursor(objects.size());
  for (std::size_t o = 0; o < objects.size(); ++o)
  {
    cursor[o] = objects[o].first;
  }
  for (std::size_t s = 0; s < slabs.size(); ++s)
  {
    slabOffsets[s] = cursor;
    for (std::size_t o = 0; o < objects.size(); ++o)
    {
      cursor[o] += slabs[s].boundaryCount[o];
    }
  }
  return slabOffsets;
}
} // namespace

BoundaryVoxels ExtractBoundaryVoxels(const LabelMap& labels)
{
  BoundaryVoxels result;
  if (labels.Empty())
  {
    return result;
  }
  const auto& objects = labels.Objects();
  const std::vector<std::uint32_t> objectOfLabel = ObjectOfLabel(objects);
  const std::vector<SlabResult> slabs = ScanSlabs(labels, objectOfLabel, objects.size());
  result.indices.resize(SumObjects(objects, slabs, result.objects));
  // Each slab scatters its voxels to precomputed offsets, in parallel; slabs run in slice order,
  // so every object's indices come out ascending.
  std::vector<std::vector<std::uint32_t>> slabOffsets = SlabOffsets(result.objects, slabs);
  const std::uint16_t* p = labels.Voxels();
  ParallelFor(slabs.size(),
              [&](std::size_t s)
              {
                std::vector<std::uint32_t>& offset = slabOffsets[s];
                for (const std::uint32_t v : slabs[s].boundary)
                {
                  result.indices[offset[objectOfLabel[p[v]]]++] = v;
                }
              });
  return result;
}

} // namespace segrc
