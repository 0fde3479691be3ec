#pragma once
/// @file TransferFunctionPresets.h
/// @brief Named transfer functions for alpha compositing, scaled to an image's intensity range.

#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "TransferFunction.h"
#include "segrc_core_export.h"

namespace segrc
{

/// The preset names: "ramp" (opacity rising over the upper three quarters of the range, the
/// default), "bright" (only the brightest fifth, nearly opaque: vessels in MRA), "dark" (low
/// intensities opaque and high ones clear: what lies darker inside bright parenchyma, the case
/// MIP cannot show) and "xray" (a faint constant opacity: every sample counts a little).
SEGRC_CORE_EXPORT std::vector<std::string> TransferFunctionPresetNames();

/// The preset for an image whose intensities span [low, high], in `color`; nothing when the name
/// is not a preset. The ramp's colour follows the intensity as a MIP's tint does (TintGrey at
/// `tint`): dark at its foot, the colour midway, white at the top, so that the brightest parts
/// of an object read as bright, not as its (often dark) colour.
SEGRC_CORE_EXPORT std::optional<TransferFunction> MakeTransferFunctionPreset(
  const std::string& name,
  float low,
  float high,
  const glm::vec3& color,
  double tint = 1.0);

} // namespace segrc
