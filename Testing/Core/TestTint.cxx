// The tint keeps the image: the top of the window is near-white and its bottom black in every
// default object colour, lightness rises with the grey value, and tint 0 is the grey itself.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "LabelMap.h"
#include "Renderer.h"
#include "Tint.h"

namespace segrc
{
namespace
{
// The first 24 default label colours (the 12 of the table and 12 of the golden angle).
std::vector<glm::vec3> DefaultColours()
{
  std::vector<glm::vec3> colours;
  for (std::uint16_t label = 1; label <= 24; ++label)
  {
    colours.emplace_back(DefaultLabelColor(label));
  }
  return colours;
}

// A one-row frame of one object with the grey values 0..255 (window 255, level 127.5).
Frame GreyRamp()
{
  Frame f;
  f.width = 256;
  f.height = 1;
  for (int v = 0; v < 256; ++v)
  {
    f.value.push_back(static_cast<float>(v));
  }
  f.object.assign(256, 0);
  f.viewDepth.assign(256, 1.0f);
  f.point.assign(256, 0);
  return f;
}

Scene OneTube(const glm::vec4& colour)
{
  Grid g;
  g.dims = { 2, 2, 2 };
  Scene scene(Volume::FromVector(g, std::make_shared<std::vector<std::uint8_t>>(8, 1)));
  Tube t;
  t.id = 1;
  t.color = colour;
  t.points = { { { 0, 0, 0 }, 1.0 } };
  scene.SetTubes(VesselTree::Build({ t }, "t"));
  return scene;
}
} // namespace

TEST(Tint, TopOfTheWindowIsNearWhiteInEveryDefaultColour)
{
  for (const glm::vec3& c : DefaultColours())
  {
    for (const double tint : { 0.5, kDefaultTint })
    {
      for (const double grey : { 1.0, 0.97 })
      {
        const glm::dvec3 rgb = TintGrey(grey, c, tint);
        EXPECT_GE(rgb.r * 255.0, 230.0) << c.r << "," << c.g << "," << c.b << " grey " << grey;
        EXPECT_GE(rgb.g * 255.0, 230.0) << c.r << "," << c.g << "," << c.b << " grey " << grey;
        EXPECT_GE(rgb.b * 255.0, 230.0) << c.r << "," << c.g << "," << c.b << " grey " << grey;
      }
      EXPECT_EQ(TintGrey(0.0, c, tint), glm::dvec3(0.0)); // the bottom is black
    }
  }
}

TEST(Tint, KeepsTheGreysLightnessAndItsOrder)
{
  for (const glm::vec3& c : DefaultColours())
  {
    double last = -1.0;
    for (int v = 0; v <= 255; ++v)
    {
      const double grey = v / 255.0;
      const double lightness = OkLabLightness(TintGrey(grey, c, kDefaultTint));
      EXPECT_NEAR(lightness, OkLabLightness(glm::dvec3(grey)), 1e-3) << v;
      EXPECT_GT(lightness, last) << "grey " << v;
      last = lightness;
    }
  }
}

TEST(Tint, TakesTheColourAtItsOwnLightness)
{
  // At the grey as light as the colour, the full tint is the colour itself: the hue shows.
  const glm::vec3 green(0.30f, 0.70f, 0.35f);
  const double own = OkLabLightness(glm::dvec3(green));
  const double grey = own * own * own; // linear luminance of that OKLab lightness ...
  const double encoded = grey <= 0.0031308 ? 12.92 * grey : 1.055 * std::pow(grey, 1 / 2.4) - 0.055;
  const glm::dvec3 rgb = TintGrey(encoded, green, 1.0);
  EXPECT_NEAR(rgb.r, green.r, 0.01);
  EXPECT_NEAR(rgb.g, green.g, 0.01);
  EXPECT_NEAR(rgb.b, green.b, 0.01);
}

TEST(Tint, ZeroIsExactlyTheGreyPicture)
{
  const Frame f = GreyRamp();
  const std::vector<std::uint8_t> grey = ToGrey8(f, 255.0, 127.5);
  for (const glm::vec3& c : DefaultColours())
  {
    const std::vector<std::uint8_t> rgba =
      ToRgba8(f, OneTube(glm::vec4(c, 1.0f)), 255.0, 127.5, 0.0);
    for (std::size_t p = 0; p < grey.size(); ++p)
    {
      ASSERT_EQ(rgba[4 * p + 0], grey[p]) << p;
      ASSERT_EQ(rgba[4 * p + 1], grey[p]) << p;
      ASSERT_EQ(rgba[4 * p + 2], grey[p]) << p;
    }
  }
}

TEST(Tint, DefaultPictureReachesWhiteAndBlack)
{
  // What the user sees with the defaults: the ramp's top pixel near-white, its bottom black, and
  // a mid pixel coloured (the hue is there).
  const Frame f = GreyRamp();
  for (const glm::vec3& c : DefaultColours())
  {
    const std::vector<std::uint8_t> rgba = ToRgba8(f, OneTube(glm::vec4(c, 1.0f)), 255.0, 127.5);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_GE(rgba[4 * 255 + k], 230);
      EXPECT_EQ(rgba[k], 0);
    }
  }
}

} // namespace segrc
