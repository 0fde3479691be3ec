#pragma once
/// @file Tint.h
/// @brief Grey tinted with an object's colour so that the image stays readable: the tinted
/// pixel keeps the perceptual lightness (OKLab L) of its grey value and takes the colour's hue,
/// most strongly at the colour's own lightness and fading to none at black and at white. The
/// top of the window is therefore white and its bottom black in every colour, and lightness
/// rises with the grey value, whatever the object's colour.

#include <array>
#include <cstdint>

#include <glm/vec3.hpp>

#include "segrc_core_export.h"

namespace segrc
{

/// DisplayState::tint's default: the full colour at the colour's own lightness.
constexpr double kDefaultTint = 1.0;

/// The tinted colour (sRGB, 0..1) of the grey value `grey` (0..1, sRGB-encoded as the picture
/// shows it) in `colour` (sRGB, 0..1) at strength `tint` (0 = the grey itself, 1 = the colour
/// where the grey's lightness equals the colour's). Out-of-gamut results keep their lightness
/// and lose chroma.
SEGRC_CORE_EXPORT glm::dvec3 TintGrey(double grey, const glm::vec3& colour, double tint);

/// OKLab lightness (0..1) of an sRGB colour (0..1): what the tests hold monotonic.
SEGRC_CORE_EXPORT double OkLabLightness(const glm::dvec3& srgb);

/// TintGrey at the 256 grey levels of an 8-bit picture, for converting frames quickly: entry i
/// is the tint of grey i/255 (entry i is exactly i/255 in every channel at tint 0).
using TintTable = std::array<glm::dvec3, 256>;
SEGRC_CORE_EXPORT TintTable MakeTintTable(const glm::vec3& colour, double tint);

} // namespace segrc
