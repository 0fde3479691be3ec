#include "Threshold.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <vector>

#include "Error.h"

namespace segrc
{

namespace
{
bool ParseNumber(const std::string& text, double& value)
{
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && std::isfinite(value);
}

std::string Format(double v)
{
  if (std::isinf(v))
  {
    return "inf";
  }
  std::ostringstream s;
  s << v;
  return s.str();
}

// Flood fills the 6-connected component of `seed` whose voxels hold `from`, setting them to `to`;
// returns its size. The queue is the only memory used, and it is reused between calls.
std::size_t Fill(std::vector<std::uint16_t>& voxels,
                 const glm::ivec3& n,
                 std::size_t seed,
                 std::uint16_t from,
                 std::uint16_t to,
                 std::vector<std::uint32_t>& queue)
{
  const std::size_t sx = 1;
  const std::size_t sy = static_cast<std::size_t>(n.x);
  const std::size_t sz = sy * static_cast<std::size_t>(n.y);
  queue.clear();
  queue.push_back(static_cast<std::uint32_t>(seed));
  voxels[seed] = to;
  std::size_t head = 0;
  while (head < queue.size())
  {
    const std::size_t v = queue[head++];
    const std::size_t i = v % sy;
    const std::size_t j = (v / sy) % static_cast<std::size_t>(n.y);
    const std::size_t k = v / sz;
    auto visit = [&](bool inside, std::size_t w)
    {
      if (inside && voxels[w] == from)
      {
        voxels[w] = to;
        queue.push_back(static_cast<std::uint32_t>(w));
      }
    };
    visit(i > 0, v - sx);
    visit(i + 1 < static_cast<std::size_t>(n.x), v + sx);
    visit(j > 0, v - sy);
    visit(j + 1 < static_cast<std::size_t>(n.y), v + sy);
    visit(k > 0, v - sz);
    visit(k + 1 < static_cast<std::size_t>(n.z), v + sz);
  }
  return queue.size();
}
} // namespace

ThresholdSpec ParseThreshold(const std::string& text, const std::string& what)
{
  ThresholdSpec spec;
  const std::size_t colon = text.find(':');
  const bool ok = colon == std::string::npos
                    ? ParseNumber(text, spec.low)
                    : ParseNumber(text.substr(0, colon), spec.low) &&
                        ParseNumber(text.substr(colon + 1), spec.high) && spec.high >= spec.low;
  if (!ok)
  {
    throw Error(what + " needs LO or LO:HI with LO <= HI (intensities), not \"" + text + "\"");
  }
  if (colon == std::string::npos)
  {
    spec.high = std::numeric_limits<double>::infinity();
  }
  return spec;
}

LabelMap ThresholdImage(const Volume& image, const ThresholdSpec& spec)
{
  const Grid& grid = image.GetGrid();
  const std::size_t count = grid.VoxelCount();
  auto voxels = std::make_shared<std::vector<std::uint16_t>>(count, 0);
  std::size_t inside = 0;
  image.Visit(
    [&](const auto* data)
    {
      for (std::size_t v = 0; v < count; ++v)
      {
        const double value = static_cast<double>(data[v]);
        if (value >= spec.low && value <= spec.high) // false for NaN
        {
          (*voxels)[v] = 1;
          ++inside;
        }
      }
    });
  const std::string name = "threshold " + Format(spec.low) + ".." + Format(spec.high);
  if (inside == 0)
  {
    const Volume::Range range = image.ComputeRange();
    throw Error("--threshold " + Format(spec.low) + ".." + Format(spec.high) +
                ": no voxel of the image is in that range (the image holds " + Format(range.min) +
                " to " + Format(range.max) + ")");
  }
  if (spec.largestComponent)
  {
    // Each component is filled with 2 once (so it is seen once); the largest is then filled
    // again with 3, and only it is kept.
    std::vector<std::uint32_t> queue;
    std::size_t largestSeed = 0;
    std::size_t largestSize = 0;
    for (std::size_t v = 0; v < count; ++v)
    {
      if ((*voxels)[v] == 1)
      {
        const std::size_t size = Fill(*voxels, grid.dims, v, 1, 2, queue);
        if (size > largestSize)
        {
          largestSize = size;
          largestSeed = v;
        }
      }
    }
    Fill(*voxels, grid.dims, largestSeed, 2, 3, queue);
    for (std::uint16_t& l : *voxels)
    {
      l = l == 3 ? 1 : 0;
    }
  }
  LabelMap labels = LabelMap::FromVector(grid, voxels);
  LabelObject object;
  object.label = 1;
  object.name = name;
  object.color = DefaultLabelColor(1);
  labels.DiscoverObjects({ object });
  return labels;
}

} // namespace segrc
