// The display state: its limits, its names, what a change reports; and the one chord function.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "DepthBuffers.h"
#include "DisplayState.h"
#include "Error.h"
#include "Grid.h"

namespace segrc
{
namespace
{

void ExpectRefused(const DisplayState& state, const std::string& words, const Grid* grid = nullptr)
{
  try
  {
    state.Validate(grid);
    ADD_FAILURE() << "accepted a state that should be refused (" << words << ")";
  }
  catch (const Error& e)
  {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(DisplayState, TheDefaultsAreValidAndTheLimitsHold)
{
  DisplayState s;
  EXPECT_NO_THROW(s.Validate());
  s.labelMarginMm = DisplayLimits::kMaxLabelMarginMm;
  s.tubeFactor = DisplayLimits::kMaxTubeFactor;
  s.sampleStepMm = DisplayLimits::kMaxSampleStepMm;
  EXPECT_NO_THROW(s.Validate());

  DisplayState bad;
  bad.labelMarginMm = -0.5;
  ExpectRefused(bad, "label margin must be 0 to 1000 mm, not -0.5");
  bad = DisplayState();
  bad.labelMarginMm = std::nan("");
  ExpectRefused(bad, "label margin");
  bad = DisplayState();
  bad.tubeFactor = 0.0;
  ExpectRefused(bad, "tube factor must be above 0 and at most 100");
  bad.tubeFactor = 100.5;
  ExpectRefused(bad, "tube factor");
  bad = DisplayState();
  bad.sampleStepMm = 1001;
  ExpectRefused(bad, "sample step");
  bad = DisplayState();
  bad.window = 0.0;
  ExpectRefused(bad, "window must be a positive width");
  bad = DisplayState();
  bad.level = std::numeric_limits<double>::infinity();
  ExpectRefused(bad, "level a finite number");
  bad = DisplayState();
  bad.transferPreset = "neon";
  ExpectRefused(bad, "unknown transfer function \"neon\" (ramp, bright, dark, xray)");
  bad = DisplayState();
  bad.objects[3].labelMarginMm = 2000.0;
  ExpectRefused(bad, "object 3's margin must be 0 to 1000 mm");
  bad = DisplayState();
  bad.objects[1].tubeFactor = -1.0;
  ExpectRefused(bad, "object 1's tube factor");
  bad = DisplayState();
  bad.objects[0].transfer = TransferFunction({ { 0, { 1, 1, 1, std::nanf("") } } });
  ExpectRefused(bad, "object 0's transfer function");
}

TEST(DisplayState, TheStepIsHeldToTheImagesSpacing)
{
  Grid grid;
  grid.dims = { 4, 4, 4 };
  grid.spacing = { 0.5, 1.0, 2.0 };
  DisplayState s;
  s.sampleStepMm = 0.005; // a hundredth of 0.5 mm
  EXPECT_NO_THROW(s.Validate(&grid));
  s.sampleStepMm = 0.004;
  EXPECT_NO_THROW(s.Validate()); // without an image there is nothing to hold it to
  ExpectRefused(s, "below a hundredth of the smallest voxel spacing (0.5 mm)", &grid);
}

TEST(DisplayState, OverridesAreOptionalPerObject)
{
  DisplayState s;
  s.labelMarginMm = 1.0;
  s.tubeFactor = 2.0;
  s.objects[2].labelMarginMm = 5.0;
  s.objects[4].tubeFactor = 0.5;
  EXPECT_EQ(s.LabelMarginOf(0), 1.0);
  EXPECT_EQ(s.LabelMarginOf(2), 5.0);
  EXPECT_EQ(s.TubeFactorOf(2), 2.0); // a margin override leaves the factor alone
  EXPECT_EQ(s.TubeFactorOf(4), 0.5);
  EXPECT_EQ(s.TransferOf(2), nullptr);
  s.objects[2].transfer = TransferFunction::Ramp(0, 1, { 1, 0, 0 }, 0.5f);
  ASSERT_NE(s.TransferOf(2), nullptr);
  EXPECT_EQ(*s.TransferOf(2), TransferFunction::Ramp(0, 1, { 1, 0, 0 }, 0.5f));
}

TEST(DisplayState, ChangesNameExactlyTheFieldsThatDiffer)
{
  const DisplayState a;
  DisplayState b = a;
  EXPECT_EQ(a.Changes(b), 0u);
  EXPECT_EQ(a, b);
  b.labelMarginMm = 2.0;
  EXPECT_EQ(a.Changes(b), unsigned(kMarginField));
  b.level = 7.0;
  EXPECT_EQ(a.Changes(b), unsigned(kMarginField | kWindowLevelField));
  b = a;
  b.mode = RenderMode::Superficial;
  b.compositing = Compositing::Alpha;
  EXPECT_EQ(a.Changes(b), unsigned(kModeField | kCompositingField));
  b = a;
  b.objects[1].tubeFactor = 3.0;
  EXPECT_EQ(a.Changes(b), unsigned(kOverridesField));
  b = a;
  b.transferPreset = "xray";
  b.sampleStepMm = 0.3;
  b.tubeFactor = 1.5;
  EXPECT_EQ(a.Changes(b), unsigned(kTransferField | kSamplingField | kTubeFactorField));
  EXPECT_NE(a, b);
}

TEST(DisplayState, NamesParseAndFormatBothWays)
{
  for (const RenderMode m : { RenderMode::Superficial, RenderMode::Deep })
    EXPECT_EQ(ParseMode(ModeName(m), "--mode"), m);
  for (const Compositing c :
       { Compositing::MaximumIntensity, Compositing::MinimumIntensity, Compositing::Alpha })
    EXPECT_EQ(ParseCompositing(CompositingName(c), "--compositing"), c);
  EXPECT_THROW(ParseMode("sideways", "--mode"), Error);
  try
  {
    ParseCompositing("MIP", "--compositing"); // the panel's label is not an option value
    ADD_FAILURE();
  }
  catch (const Error& e)
  {
    EXPECT_STREQ(e.what(), "--compositing must be mip, minip or alpha, not \"MIP\"");
  }
  EXPECT_EQ(NextCompositing(Compositing::MaximumIntensity), Compositing::MinimumIntensity);
  EXPECT_EQ(NextCompositing(Compositing::MinimumIntensity), Compositing::Alpha);
  EXPECT_EQ(NextCompositing(Compositing::Alpha), Compositing::MaximumIntensity);
  DisplayState s;
  s.mode = RenderMode::Superficial;
  s.compositing = Compositing::MinimumIntensity;
  s.labelMarginMm = 2.5;
  s.tubeFactor = 1.25;
  s.sampling = Sampling::Step;
  EXPECT_EQ(FormatPanelLine(s), "superficial | MinIP step | margin 2.5 mm | tubes x1.2");
  s.sampling = Sampling::Exact;
  s.compositing = Compositing::Alpha;
  EXPECT_EQ(FormatPanelLine(s), "superficial | alpha | margin 2.5 mm | tubes x1.2");
  // The hatched margin shell is said where it is drawn: MIP and MinIP, not alpha.
  DisplayState hatched = s;
  hatched.showMargin = true;
  EXPECT_EQ(s.Changes(hatched), static_cast<unsigned>(kShowMarginField));
  EXPECT_EQ(FormatPanelLine(hatched), "superficial | alpha | margin 2.5 mm | tubes x1.2");
  hatched.compositing = Compositing::MaximumIntensity;
  EXPECT_EQ(FormatPanelLine(hatched),
            "superficial | MIP exact | margin 2.5 mm hatched | tubes x1.2");
  EXPECT_EQ(ParseSampling("exact", "--sampling"), Sampling::Exact);
  EXPECT_EQ(std::string(SamplingName(Sampling::Step)), "step");
  EXPECT_THROW(ParseSampling("fast", "--sampling"), Error);
  DisplayState other = s;
  other.sampling = Sampling::Step;
  EXPECT_EQ(s.Changes(other), unsigned(kSamplingField));
}

TEST(Chord, LabelSpheresGiveTheExactChordAndTubesTheirDiameter)
{
  // A ray along +z that misses the centre of a sphere of radius 5 by 1.8 mm, starting 10 mm
  // before it; and the chord for a miss of 3 mm (a 3-4-5 triangle).
  const Ray ray{ { 3.0 * 0.6, 0.0, -10.0 }, { 0.0, 0.0, 1.0 } };
  const Sphere sphere{ { 0.0, 0.0, 0.0 }, 5.0, 0, 0 };
  EXPECT_DOUBLE_EQ(ChordHalfLength(1.8 * 1.8, 5.0, false), std::sqrt(25.0 - 1.8 * 1.8));
  EXPECT_DOUBLE_EQ(ChordHalfLength(9.0, 5.0, false), 4.0);
  EXPECT_DOUBLE_EQ(ChordHalfLength(9.0, 5.0, true), 5.0);   // a tube: the full diameter
  EXPECT_DOUBLE_EQ(ChordHalfLength(25.0, 5.0, false), 0.0); // grazing
  const auto label = SphereInterval(ray, sphere, false);
  ASSERT_TRUE(label);
  const double half = std::sqrt(25.0 - 1.8 * 1.8);
  EXPECT_NEAR(label->lo, 10.0 - half, 1e-12);
  EXPECT_NEAR(label->hi, 10.0 + half, 1e-12);
  const auto tube = SphereInterval(ray, sphere, true);
  ASSERT_TRUE(tube);
  EXPECT_NEAR(tube->lo, 5.0, 1e-12);
  EXPECT_NEAR(tube->hi, 15.0, 1e-12);
  const Ray miss{ { 5.01, 0.0, -10.0 }, { 0.0, 0.0, 1.0 } };
  EXPECT_FALSE(SphereInterval(miss, sphere, false));
  EXPECT_FALSE(SphereInterval(miss, sphere, true));
}

} // namespace
} // namespace segrc
