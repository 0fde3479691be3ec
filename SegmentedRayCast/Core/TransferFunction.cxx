#include "TransferFunction.h"

#include <algorithm>

namespace segrc
{

TransferFunction::TransferFunction(std::vector<Node> nodes)
  : nodes_(std::move(nodes))
{
  std::stable_sort(nodes_.begin(),
                   nodes_.end(),
                   [](const Node& a, const Node& b) { return a.intensity < b.intensity; });
}

TransferFunction TransferFunction::Ramp(float low,
                                        float high,
                                        const glm::vec3& color,
                                        float opacity)
{
  return TransferFunction({ { low, { 0.0f, 0.0f, 0.0f, 0.0f } }, { high, { color, opacity } } });
}

glm::vec4 TransferFunction::Evaluate(float intensity) const
{
  if (nodes_.empty())
  {
    return glm::vec4(0.0f);
  }
  if (intensity <= nodes_.front().intensity)
  {
    return nodes_.front().rgba;
  }
  if (intensity >= nodes_.back().intensity)
  {
    return nodes_.back().rgba;
  }
  const auto upper = std::upper_bound(nodes_.begin(),
                                      nodes_.end(),
                                      intensity,
                                      [](float v, const Node& n) { return v < n.intensity; });
  const Node& b = *upper;
  const Node& a = *(upper - 1);
  const float w = (intensity - a.intensity) / (b.intensity - a.intensity);
  return a.rgba + w * (b.rgba - a.rgba);
}

} // namespace segrc
