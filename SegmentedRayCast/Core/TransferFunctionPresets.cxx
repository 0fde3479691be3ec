#include "TransferFunctionPresets.h"

namespace segrc
{

std::vector<std::string> TransferFunctionPresetNames()
{
  return { "ramp", "bright", "dark", "xray" };
}

std::optional<TransferFunction> MakeTransferFunctionPreset(const std::string& name,
                                                           float low,
                                                           float high,
                                                           const glm::vec3& color)
{
  const float span = high > low ? high - low : 1.0f;
  auto at = [&](float f) { return low + f * span; };
  if (name == "ramp")
  {
    return TransferFunction::Ramp(at(0.25f), high, color, 0.5f);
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
