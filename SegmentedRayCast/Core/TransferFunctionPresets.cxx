#include "TransferFunctionPresets.h"

#include <utility>

#include "Tint.h"

namespace segrc
{

std::vector<std::string> TransferFunctionPresetNames()
{
  return { "ramp", "bright", "dark", "xray" };
}

namespace
{
// Opacity rising from none at a quarter of the span to 0.5 per mm at its top, in the tinted grey
// of each intensity (sampled at 16 nodes: the tint is not linear in the intensity).
TransferFunction TintedRamp(float low, float span, const glm::vec3& color, double tint)
{
  std::vector<TransferFunction::Node> nodes;
  const int steps = 16;
  for (int i = 0; i <= steps; ++i)
  {
    const float f = 0.25f + 0.75f * static_cast<float>(i) / steps;
    const glm::vec3 rgb(TintGrey(f, color, tint));
    nodes.push_back({ low + f * span, { rgb, 0.5f * static_cast<float>(i) / steps } });
  }
  return TransferFunction(std::move(nodes));
}
} // namespace

std::optional<TransferFunction> MakeTransferFunctionPreset(const std::string& name,
                                                           float low,
                                                           float high,
                                                           const glm::vec3& color,
                                                           double tint)
{
  const float span = high > low ? high - low : 1.0f;
  auto at = [&](float f) { return low + f * span; };
  if (name == "ramp")
  {
    return TintedRamp(low, span, color, tint);
  }
  if (name == "bright")
  {
    return TransferFunction(
      { { at(0.8f), { 0.0f, 0.0f, 0.0f, 0.0f } }, { at(0.85f), { color, 0.9f } } });
  }
  if (name == "dark")
  {
    return TransferFunction({ { at(0.15f), { color, 0.9f } }, { at(0.35f), { color, 0.0f } } });
  }
  if (name == "xray")
  {
    return TransferFunction({ { low, { color, 0.02f } }, { high, { color, 0.02f } } });
  }
  return std::nullopt;
}

} // namespace segrc
