// The panel draws each object's name in LegibleColor of the object's colour, on a dark backdrop:
// a pure function of the colour, tested here with no window and no display.
#include <gtest/gtest.h>

#include <array>

#include "vtkSegmentedRayCastPanelWidget.h"

namespace
{
double Luminance(const double c[3])
{
  return 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
}
} // namespace

TEST(LegibleColor, DarkColoursAreLightenedToAMiddleGrey)
{
  for (const auto& c : { std::array<double, 3>{ 0.0, 0.0, 0.3 },
                         std::array<double, 3>{ 0.0, 0.0, 0.0 },
                         std::array<double, 3>{ 0.4, 0.1, 0.1 } })
  {
    double out[3];
    vtkSegmentedRayCastPanelWidget::LegibleColor(c.data(), out);
    EXPECT_NEAR(Luminance(out), 0.55, 1e-9);
    for (int i = 0; i < 3; ++i) // the hue is kept: navy stays bluish, maroon reddish
      for (int j = 0; j < 3; ++j)
        if (c[i] >= c[j])
          EXPECT_GE(out[i], out[j]);
  }
}

TEST(LegibleColor, LightColoursAreKept)
{
  for (const auto& c : { std::array<double, 3>{ 1.0, 1.0, 0.0 },
                         std::array<double, 3>{ 0.6, 0.6, 0.6 },
                         std::array<double, 3>{ 1.0, 1.0, 1.0 } })
  {
    double out[3];
    vtkSegmentedRayCastPanelWidget::LegibleColor(c.data(), out);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(out[k], c[k]);
  }
}
