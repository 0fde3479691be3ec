#include "BrickExtremes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "Parallel.h"

namespace segrc
{

namespace
{
// Bricks along one axis of n voxels: its n - 1 cells (one cell when n == 1) in runs of kCells.
int BricksAlong(int n)
{
  const int cells = std::max(n - 1, 1);
  return (cells + BrickExtremes::kCells - 1) / BrickExtremes::kCells;
}

// A few units in the last place of the larger magnitude: the most float interpolation can
// stray past its corners.
float Widen(float value, float magnitude, float sign)
{
  if (!std::isfinite(value) || !std::isfinite(magnitude))
  {
    return value;
  }
  const float ulp = std::nextafter(magnitude, std::numeric_limits<float>::infinity()) - magnitude;
  return value + sign * 4.0f * ulp;
}
} // namespace

BrickExtremes BrickExtremes::Compute(const Volume& image)
{
  BrickExtremes result;
  if (image.Empty())
  {
    return result;
  }
  const glm::ivec3 n = image.GetGrid().dims;
  result.bricks = { BricksAlong(n.x), BricksAlong(n.y), BricksAlong(n.z) };
  const std::size_t count = static_cast<std::size_t>(result.bricks.x) *
                            static_cast<std::size_t>(result.bricks.y) *
                            static_cast<std::size_t>(result.bricks.z);
  result.min.assign(count, std::numeric_limits<float>::infinity());
  result.max.assign(count, -std::numeric_limits<float>::infinity());
  image.Visit(
    [&](const auto* data)
    {
      using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
      const std::size_t nx = static_cast<std::size_t>(n.x);
      const std::size_t slice = nx * static_cast<std::size_t>(n.y);
      // One task per row of bricks (fixed y and z): each writes only its own bricks.
      ParallelFor(
        static_cast<std::size_t>(result.bricks.y) * static_cast<std::size_t>(result.bricks.z),
        [&](std::size_t task)
        {
          const int by = static_cast<int>(task % result.bricks.y);
          const int bz = static_cast<int>(task / result.bricks.y);
          // The voxels a brick's samples read: its cells' corners plus the apron.
          auto range = [&](int b, int axisDims, int& lo, int& hi)
          {
            lo = std::max(0, b * kCells - 1);
            hi = std::min(axisDims - 1, (b + 1) * kCells + 1);
          };
          int y0, y1, z0, z1;
          range(by, n.y, y0, y1);
          range(bz, n.z, z0, z1);
          for (int bx = 0; bx < result.bricks.x; ++bx)
          {
            int x0, x1;
            range(bx, n.x, x0, x1);
            float lo = std::numeric_limits<float>::infinity();
            float hi = -std::numeric_limits<float>::infinity();
            for (int z = z0; z <= z1; ++z)
              for (int y = y0; y <= y1; ++y)
              {
                const T* row =
                  data + static_cast<std::size_t>(z) * slice + static_cast<std::size_t>(y) * nx;
                for (int x = x0; x <= x1; ++x)
                {
                  const float v = static_cast<float>(row[x]);
                  // Comparisons leave NaN out.
                  lo = v < lo ? v : lo;
                  hi = v > hi ? v : hi;
                }
              }
            if (std::is_floating_point_v<T>)
            {
              const float magnitude = std::max(std::abs(lo), std::abs(hi));
              lo = Widen(lo, magnitude, -1.0f);
              hi = Widen(hi, magnitude, 1.0f);
            }
            const std::size_t b = result.Index({ bx, by, bz });
            result.min[b] = lo;
            result.max[b] = hi;
          }
        });
    });
  return result;
}

} // namespace segrc
