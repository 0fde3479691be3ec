#include "Volume.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "Error.h"
#include "Parallel.h"

namespace segrc
{

std::size_t BytesPerVoxel(ScalarType type)
{
  switch (type)
  {
    case ScalarType::UInt8:
      return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16:
      return 2;
    case ScalarType::Float32:
    default:
      return 4;
  }
}

const char* ScalarTypeName(ScalarType type)
{
  switch (type)
  {
    case ScalarType::UInt8:
      return "uint8";
    case ScalarType::Int16:
      return "int16";
    case ScalarType::UInt16:
      return "uint16";
    case ScalarType::Float32:
    default:
      return "float32";
  }
}

Volume::Volume(const Grid& grid,
               ScalarType type,
               std::shared_ptr<const void> owner,
               const void* data)
  : grid_(grid)
  , type_(type)
  , owner_(std::move(owner))
  , data_(data)
{
  grid_.Validate("volume");
  if (data_ == nullptr)
  {
    throw Error("volume: no pixel data");
  }
}

float Volume::Value(int i, int j, int k) const
{
  const std::size_t n = grid_.LinearIndex(i, j, k);
  return Visit([n](const auto* p) { return static_cast<float>(p[n]); });
}

namespace
{
template<typename T>
float Trilinear(const T* p, const glm::ivec3& dims, const glm::dvec3& index)
{
  // Clamp to the block of voxel centres; then split into a cell corner and weights.
  double c[3];
  int i0[3];
  int i1[3];
  double w[3];
  for (int a = 0; a < 3; ++a)
  {
    c[a] = std::clamp(index[a], 0.0, static_cast<double>(dims[a] - 1));
    i0[a] = std::min(static_cast<int>(c[a]), dims[a] - 1);
    i1[a] = std::min(i0[a] + 1, dims[a] - 1);
    w[a] = c[a] - i0[a];
  }
  const std::size_t nx = static_cast<std::size_t>(dims.x);
  const std::size_t nxy = nx * static_cast<std::size_t>(dims.y);
  auto at = [&](int x, int y, int z)
  { return static_cast<double>(p[x + nx * static_cast<std::size_t>(y) + nxy * z]); };
  const double c00 = at(i0[0], i0[1], i0[2]) * (1 - w[0]) + at(i1[0], i0[1], i0[2]) * w[0];
  const double c10 = at(i0[0], i1[1], i0[2]) * (1 - w[0]) + at(i1[0], i1[1], i0[2]) * w[0];
  const double c01 = at(i0[0], i0[1], i1[2]) * (1 - w[0]) + at(i1[0], i0[1], i1[2]) * w[0];
  const double c11 = at(i0[0], i1[1], i1[2]) * (1 - w[0]) + at(i1[0], i1[1], i1[2]) * w[0];
  const double c0 = c00 * (1 - w[1]) + c10 * w[1];
  const double c1 = c01 * (1 - w[1]) + c11 * w[1];
  return static_cast<float>(c0 * (1 - w[2]) + c1 * w[2]);
}
} // namespace

float Volume::SampleAtIndex(const glm::dvec3& index) const
{
  const glm::ivec3 dims = grid_.dims;
  return Visit([&](const auto* p) { return Trilinear(p, dims, index); });
}

Volume::Range Volume::ComputeRange() const
{
  const std::size_t n = grid_.VoxelCount();
  const std::size_t chunks = std::max<std::size_t>(1, std::min<std::size_t>(n / 65536 + 1, 256));
  std::vector<Range> partial(chunks);
  Visit(
    [&](const auto* p)
    {
      ParallelFor(chunks,
                  [&](std::size_t c)
                  {
                    const std::size_t begin = n * c / chunks;
                    const std::size_t end = n * (c + 1) / chunks;
                    float lo = std::numeric_limits<float>::infinity();
                    float hi = -std::numeric_limits<float>::infinity();
                    for (std::size_t v = begin; v < end; ++v)
                    {
                      const auto value = static_cast<float>(p[v]);
                      lo = std::min(lo, value);
                      hi = std::max(hi, value);
                    }
                    partial[c] = { lo, hi };
                  });
    });
  Range range = partial[0];
  for (const Range& r : partial)
  {
    range.min = std::min(range.min, r.min);
    range.max = std::max(range.max, r.max);
  }
  return range;
}

} // namespace segrc
