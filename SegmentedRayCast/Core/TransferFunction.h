#pragma once
/// @file TransferFunction.h
/// @brief Colour and opacity over intensity, piecewise linear, for alpha compositing.

#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "segrc_core_export.h"

namespace segrc
{

/// @brief A piecewise-linear map from intensity to RGBA, as VTK's colour and opacity transfer
/// functions together. Opacity is per millimetre of ray: a sample `step` mm long takes
/// 1 - (1 - a)^step, so the picture does not change with the sample step.
class SEGRC_CORE_EXPORT TransferFunction
{
public:
  struct Node
  {
    float intensity = 0.0f;
    glm::vec4 rgba{ 0.0f };
    bool operator==(const Node& o) const { return intensity == o.intensity && rgba == o.rgba; }
  };

  TransferFunction() = default;
  /// Nodes in any order; they are sorted by intensity.
  explicit TransferFunction(std::vector<Node> nodes);
  /// A ramp: transparent black at `low`, `color` with opacity `opacity` at `high`.
  static TransferFunction Ramp(float low, float high, const glm::vec3& color, float opacity);

  bool Empty() const { return nodes_.empty(); }
  const std::vector<Node>& Nodes() const { return nodes_; }
  bool operator==(const TransferFunction& o) const { return nodes_ == o.nodes_; }
  bool operator!=(const TransferFunction& o) const { return !(*this == o); }
  /// RGBA at an intensity; constant beyond the first and last nodes.
  glm::vec4 Evaluate(float intensity) const;

private:
  std::vector<Node> nodes_;
};

} // namespace segrc
