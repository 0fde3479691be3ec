#pragma once
/// @file Volume.h
/// @brief A scalar image volume (MRA, CT) held in its own compact pixel type.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "Grid.h"
#include "segrc_core_export.h"

namespace segrc
{

/// Pixel types a Volume keeps as they are. 8- and 16-bit data stay 1 or 2 bytes per voxel;
/// every other type (int8, 32/64-bit integers, double) is widened or narrowed to Float32 once
/// when read, which is 4 bytes per voxel.
enum class ScalarType
{
  UInt8,
  Int16,
  UInt16,
  Float32
};

SEGRC_CORE_EXPORT std::size_t BytesPerVoxel(ScalarType type);
SEGRC_CORE_EXPORT const char* ScalarTypeName(ScalarType type);

template<typename T>
struct ScalarTypeOf;
template<>
struct ScalarTypeOf<std::uint8_t>
{
  static constexpr ScalarType value = ScalarType::UInt8;
};
template<>
struct ScalarTypeOf<std::int16_t>
{
  static constexpr ScalarType value = ScalarType::Int16;
};
template<>
struct ScalarTypeOf<std::uint16_t>
{
  static constexpr ScalarType value = ScalarType::UInt16;
};
template<>
struct ScalarTypeOf<float>
{
  static constexpr ScalarType value = ScalarType::Float32;
};

/// @brief A scalar volume on a Grid.
///
/// The pixels live in a buffer that the Volume shares but need not own: a reader can hand over
/// the buffer it decoded into (an ITK image, say) with `owner` keeping it alive, so loading costs
/// no second copy. A Volume is cheap to copy (the pixels are shared) and immutable.
///
/// Sampling clamps positions to the block of voxel centres, so a sample outside the grid takes
/// the value of the nearest edge voxel; callers that must not sample outside check first.
class SEGRC_CORE_EXPORT Volume
{
public:
  Volume() = default;
  /// Takes `data` (grid.VoxelCount() values of `type`, i fastest), kept alive by `owner`.
  Volume(const Grid& grid, ScalarType type, std::shared_ptr<const void> owner, const void* data);

  /// Builds a volume that owns a copy-free moved-in vector.
  template<typename T>
  static Volume FromVector(const Grid& grid, std::shared_ptr<std::vector<T>> values)
  {
    const void* data = values->data();
    return Volume(grid, ScalarTypeOf<T>::value, std::move(values), data);
  }

  const Grid& GetGrid() const { return grid_; }
  ScalarType GetScalarType() const { return type_; }
  bool Empty() const { return data_ == nullptr; }
  std::size_t MemoryBytes() const { return grid_.VoxelCount() * BytesPerVoxel(type_); }

  /// Typed access; T must match GetScalarType().
  template<typename T>
  const T* Data() const
  {
    return type_ == ScalarTypeOf<T>::value ? static_cast<const T*>(data_) : nullptr;
  }

  /// The value of voxel (i, j, k), which must be inside the grid.
  float Value(int i, int j, int k) const;
  /// Trilinear interpolation at a continuous index.
  float SampleAtIndex(const glm::dvec3& index) const;
  /// Trilinear interpolation at a world position (mm).
  float SampleAtWorld(const glm::dvec3& world) const
  {
    return SampleAtIndex(grid_.IndexFromWorld(world));
  }

  /// Smallest and largest voxel value (one parallel pass over the pixels).
  struct Range
  {
    float min = 0.0f;
    float max = 0.0f;
  };
  Range ComputeRange() const;

  /// Calls f(const T* data) with the typed pixel pointer.
  template<typename F>
  decltype(auto) Visit(F&& f) const
  {
    switch (type_)
    {
      case ScalarType::UInt8:
        return f(static_cast<const std::uint8_t*>(data_));
      case ScalarType::Int16:
        return f(static_cast<const std::int16_t*>(data_));
      case ScalarType::UInt16:
        return f(static_cast<const std::uint16_t*>(data_));
      case ScalarType::Float32:
      default:
        return f(static_cast<const float*>(data_));
    }
  }

private:
  Grid grid_;
  ScalarType type_ = ScalarType::Float32;
  std::shared_ptr<const void> owner_;
  const void* data_ = nullptr;
};

} // namespace segrc
