#include "Tint.h"

#include <algorithm>
#include <cmath>

namespace segrc
{

namespace
{
// The sRGB transfer curve, both ways (IEC 61966-2-1).
double ToLinear(double c)
{
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double ToEncoded(double c)
{
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

// Linear sRGB to OKLab and back, with the matrices of Björn Ottosson's definition of OKLab.
glm::dvec3 LinearToLab(const glm::dvec3& c)
{
  const double l = std::cbrt(0.4122214708 * c.r + 0.5363325363 * c.g + 0.0514459929 * c.b);
  const double m = std::cbrt(0.2119034982 * c.r + 0.6806995451 * c.g + 0.1073969566 * c.b);
  const double s = std::cbrt(0.0883024619 * c.r + 0.2817188376 * c.g + 0.6299787005 * c.b);
  return { 0.2104542553 * l + 0.7936177850 * m - 0.0040720468 * s,
           1.9779984951 * l - 2.4285922050 * m + 0.4505937099 * s,
           0.0259040371 * l + 0.7827717662 * m - 0.8086757660 * s };
}

glm::dvec3 LabToLinear(const glm::dvec3& lab)
{
  const double l = std::pow(lab.x + 0.3963377774 * lab.y + 0.2158037573 * lab.z, 3.0);
  const double m = std::pow(lab.x - 0.1055613458 * lab.y - 0.0638541728 * lab.z, 3.0);
  const double s = std::pow(lab.x - 0.0894841775 * lab.y - 1.2914855480 * lab.z, 3.0);
  return { 4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s,
           -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s,
           -0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s };
}

bool InGamut(const glm::dvec3& c)
{
  const double eps = 1e-9;
  return c.r >= -eps && c.g >= -eps && c.b >= -eps && c.r <= 1 + eps && c.g <= 1 + eps &&
         c.b <= 1 + eps;
}

// How much of the colour's chroma a grey of lightness L takes: all of it at the colour's own
// lightness, none at black or white; linearly towards black, and quadratically towards white so
// that the highlights are near-white, not pastel.
double ChromaShare(double lightness, double colourLightness)
{
  if (lightness <= colourLightness)
  {
    return colourLightness > 0.0 ? lightness / colourLightness : 0.0;
  }
  const double toWhite = colourLightness < 1.0 ? (1.0 - lightness) / (1.0 - colourLightness) : 0.0;
  return toWhite * toWhite;
}

// The linear colour of lightness L and chroma (a, b), with the chroma cut (by halving search)
// until it fits in sRGB: lightness is what keeps the image readable, so it never changes.
glm::dvec3 FitToGamut(double lightness, double a, double b)
{
  glm::dvec3 c = LabToLinear({ lightness, a, b });
  if (InGamut(c))
  {
    return c;
  }
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 20; ++i)
  {
    const double mid = 0.5 * (lo + hi);
    (InGamut(LabToLinear({ lightness, mid * a, mid * b })) ? lo : hi) = mid;
  }
  return LabToLinear({ lightness, lo * a, lo * b });
}
} // namespace

double OkLabLightness(const glm::dvec3& srgb)
{
  return LinearToLab({ ToLinear(srgb.r), ToLinear(srgb.g), ToLinear(srgb.b) }).x;
}

glm::dvec3 TintGrey(double grey, const glm::vec3& colour, double tint)
{
  grey = std::clamp(grey, 0.0, 1.0);
  tint = std::clamp(tint, 0.0, 1.0);
  if (tint == 0.0 || grey == 0.0 || grey == 1.0)
  {
    return glm::dvec3(grey); // exactly the grey: no round trip through OKLab
  }
  const glm::dvec3 lab =
    LinearToLab({ ToLinear(colour.r), ToLinear(colour.g), ToLinear(colour.b) });
  const double lightness = std::cbrt(ToLinear(grey)); // OKLab L of a neutral grey
  const double share = tint * ChromaShare(lightness, lab.x);
  const glm::dvec3 c = FitToGamut(lightness, share * lab.y, share * lab.z);
  return { std::clamp(ToEncoded(std::max(c.r, 0.0)), 0.0, 1.0),
           std::clamp(ToEncoded(std::max(c.g, 0.0)), 0.0, 1.0),
           std::clamp(ToEncoded(std::max(c.b, 0.0)), 0.0, 1.0) };
}

TintTable MakeTintTable(const glm::vec3& colour, double tint)
{
  TintTable table;
  for (std::size_t i = 0; i < table.size(); ++i)
  {
    const double grey = static_cast<double>(i) / 255.0;
    table[i] = tint <= 0.0 ? glm::dvec3(grey) : TintGrey(grey, colour, tint);
  }
  return table;
}

} // namespace segrc
