#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "Error.h"
#include "SegmentedRayCastLogic.h"
#include "StandardViews.h"
#include "TestSupport.h"

using namespace segrc;

TEST(SegmentedRayCastLogic, AnnouncesEveryChange)
{
  SegmentedRayCastLogic logic;
  std::vector<unsigned> seen;
  const int id =
    logic.AddObserver([&](const SegmentedRayCastLogic::Change& c) { seen.push_back(c.bits); });
  logic.LoadPhantom({ 48, 48, 24 });
  logic.SetLabelMargin(2.5);
  logic.SetLabelMargin(2.5); // no change, no event
  logic.CycleMode();
  logic.CycleCompositing();
  logic.SetObjectVisible(0, false);
  DisplayState both = logic.Display(); // two fields at once: one notice naming both
  both.window = 10.0;
  both.tubeFactor = 3.0;
  logic.SetDisplay(both);
  using L = SegmentedRayCastLogic;
  EXPECT_EQ(seen,
            (std::vector<unsigned>{ L::kStudyChanged | 0xffffu,
                                    kMarginField,
                                    kModeField,
                                    kCompositingField,
                                    L::kVisibilityChanged | kWindowLevelField,
                                    kWindowLevelField | kTubeFactorField }));
  EXPECT_EQ(logic.Display().mode, RenderMode::Superficial);
  EXPECT_EQ(logic.Display().compositing, Compositing::MinimumIntensity);
  logic.RemoveObserver(id);
  logic.SetTubeFactor(2.0);
  EXPECT_EQ(seen.size(), 6u);
  EXPECT_DOUBLE_EQ(logic.Display().labelMarginMm, 2.5);
  EXPECT_DOUBLE_EQ(logic.Display().tubeFactor, 2.0);
  // Out of its limits, a state is refused whole and nothing changes.
  const DisplayState before = logic.Display();
  EXPECT_THROW(logic.SetLabelMargin(-1.0), Error);
  EXPECT_THROW(logic.SetTubeFactor(0.0), Error);
  EXPECT_THROW(logic.SetWindowLevel(0.0, 1.0), Error);
  DisplayState tooFine = before;
  tooFine.mode = RenderMode::Deep;
  tooFine.sampleStepMm = 1e-4; // below a hundredth of the phantom's spacing
  EXPECT_THROW(logic.SetDisplay(tooFine), Error);
  DisplayState noSuchObject = before;
  noSuchObject.objects[99].labelMarginMm = 1.0;
  EXPECT_THROW(logic.SetDisplay(noSuchObject), Error);
  EXPECT_EQ(logic.Display(), before);
}

TEST(SegmentedRayCastLogic, FindsObjectsByTheNamesUsersGive)
{
  SegmentedRayCastLogic logic;
  logic.LoadPhantom({ 48, 48, 24 });
  const Scene& scene = logic.GetScene();
  EXPECT_EQ(logic.FindObject("2"), static_cast<std::size_t>(scene.FindLabelObject(2)));
  EXPECT_EQ(logic.FindObject("kidney"), static_cast<std::size_t>(scene.FindLabelObject(2)));
  EXPECT_EQ(logic.FindObject("tube:3"), static_cast<std::size_t>(scene.FindTubeObject(3)));
  try
  {
    logic.FindObject("liver");
    ADD_FAILURE();
  }
  catch (const Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("no object \"liver\" (labels: 1 \"organ\""),
              std::string::npos)
      << e.what();
  }
  EXPECT_THROW(logic.FindObject("tube:x"), Error);
  EXPECT_THROW(logic.FindObject("tube:99"), Error);
}

TEST(SegmentedRayCastLogic, ClickingAVesselHidesItsSubtreeAndUndoBringsItBack)
{
  SegmentedRayCastLogic logic;
  logic.LoadPhantom({ 64, 64, 32 });
  const Scene& scene = logic.GetScene();
  const int right = scene.FindTubeObject(PhantomTube::RightBranch);
  PickResult pick;
  pick.hit = true;
  pick.object = right;
  ASSERT_TRUE(logic.HidePicked(pick));
  for (const int tube : scene.Tubes().Subtree(PhantomTube::RightBranch))
    EXPECT_FALSE(logic.IsObjectVisible(static_cast<std::size_t>(scene.FindTubeObject(tube))));
  EXPECT_TRUE(
    logic.IsObjectVisible(static_cast<std::size_t>(scene.FindTubeObject(PhantomTube::LeftBranch))));
  // A label object: the object alone.
  pick.object = scene.FindLabelObject(2);
  logic.HidePicked(pick);
  EXPECT_FALSE(logic.IsObjectVisible(static_cast<std::size_t>(pick.object)));
  ASSERT_TRUE(logic.UndoVisibility());
  EXPECT_TRUE(logic.IsObjectVisible(static_cast<std::size_t>(pick.object)));
  EXPECT_FALSE(logic.IsObjectVisible(static_cast<std::size_t>(right)));
  logic.ShowAll();
  EXPECT_TRUE(logic.IsObjectVisible(static_cast<std::size_t>(right)));
  ASSERT_TRUE(logic.UndoVisibility()); // undo the show-all
  EXPECT_FALSE(logic.IsObjectVisible(static_cast<std::size_t>(right)));
  ASSERT_TRUE(logic.UndoVisibility());
  EXPECT_TRUE(logic.IsObjectVisible(static_cast<std::size_t>(right)));
  EXPECT_FALSE(logic.UndoVisibility());
  EXPECT_FALSE(logic.HidePicked(PickResult()));
}

TEST(SegmentedRayCastLogic, TheNextFrameShowsTheChange)
{
  SegmentedRayCastLogic logic;
  logic.LoadPhantom({ 64, 64, 32 });
  const Camera camera =
    MakeStandardView(logic.GetScene().Image().GetGrid(), StandardView::Anterior, 96, 96);
  const Frame before = Frame(logic.Render(camera));
  const int trunk = logic.GetScene().FindTubeObject(PhantomTube::Trunk);
  ASSERT_NE(std::count(before.object.begin(), before.object.end(), trunk), 0);
  logic.SetSubtreeVisible(PhantomTube::Trunk, false);
  const Frame after = Frame(logic.Render(camera));
  for (const SceneObject& o : logic.GetScene().Objects())
    if (o.kind == ObjectKind::Tube)
    {
      EXPECT_EQ(std::count(after.object.begin(),
                           after.object.end(),
                           logic.GetScene().FindTubeObject(o.tubeId)),
                0);
    }
  logic.SetLabelMargin(3.0);
  const Frame dilated = Frame(logic.Render(camera));
  EXPECT_GT(dilated.stats.markedPixels, after.stats.markedPixels);
}

TEST(SegmentedRayCastLogic, NothingLoadedIsAClearError)
{
  SegmentedRayCastLogic logic;
  EXPECT_FALSE(logic.HasStudy());
  EXPECT_THROW(logic.GetScene(), Error);
  EXPECT_THROW(logic.SetObjectVisible(0, false), Error);
  EXPECT_THROW(logic.ShowAll(), Error);
  EXPECT_FALSE(logic.UndoVisibility());
  logic.LoadPhantom({ 32, 32, 16 });
  EXPECT_THROW(logic.SetSubtreeVisible(999, false), Error);
  EXPECT_FALSE(logic.UndoVisibility()); // the failed call left nothing to undo
}

TEST(SegmentedRayCastLogic, ABadFileKeepsTheStudy)
{
  SegmentedRayCastLogic logic;
  logic.LoadPhantom({ 32, 32, 16 });
  const std::size_t objects = logic.GetScene().Objects().size();
  StudyFiles bad;
  bad.image = "/no/such/image.nrrd";
  EXPECT_THROW(logic.LoadStudy(bad), Error);
  EXPECT_EQ(logic.GetScene().Objects().size(), objects);
}

TEST(SegmentedRayCastLogic, DescribesAPick)
{
  SegmentedRayCastLogic logic;
  logic.LoadPhantom({ 64, 64, 32 });
  PickResult pick;
  pick.hit = true;
  pick.object = logic.GetScene().FindTubeObject(PhantomTube::Trunk);
  pick.point = 7;
  pick.world = { 1.0, -2.0, 3.0 };
  const std::string text = logic.Describe(pick);
  EXPECT_NE(text.find("trunk (tube 1, point 7)"), std::string::npos) << text;
  EXPECT_NE(text.find("LPS (1.0, -2.0, 3.0)"), std::string::npos) << text;
  EXPECT_NE(text.find("RAS (-1.0, 2.0, 3.0)"), std::string::npos) << text;
  EXPECT_NE(text.find("intensity"), std::string::npos) << text;
  EXPECT_EQ(text.find("MIP"), std::string::npos) << "no sample given: " << text;
  // A MIP pick also says where along the ray its value lies.
  pick.hasSample = true;
  pick.viewDepth = 100.0;
  pick.sampleDepth = 104.5;
  pick.sampleWorld = { 1.0, 2.5, 3.0 };
  const std::string deep = logic.Describe(pick);
  EXPECT_NE(deep.find("MIP "), std::string::npos) << deep;
  EXPECT_NE(deep.find("at 4.5 mm deep, LPS (1.0, 2.5, 3.0)"), std::string::npos) << deep;
}

// The grey mapping follows what is drawn until the user sets one; then it stays the user's.
TEST(SegmentedRayCastLogic, TheDataWindowFollowsVisibilityUntilTheUserSetsOne)
{
  SegmentedRayCastLogic logic;
  logic.LoadPhantom({ 48, 48, 24 });
  EXPECT_FALSE(logic.WindowLevelIsUsers());
  EXPECT_TRUE(logic.GetDataWindow().fromObjects);
  EXPECT_EQ(logic.Display().window, logic.GetDataWindow().window);
  const double all = logic.Display().level;
  for (std::size_t o = 1; o < logic.GetScene().Objects().size(); ++o)
    logic.SetObjectVisible(o, false); // only the organ is left
  EXPECT_NE(logic.Display().level, all);
  EXPECT_EQ(logic.Display().level, logic.GetDataWindow().level);
  logic.SetWindowLevel(100.0, 50.0);
  EXPECT_TRUE(logic.WindowLevelIsUsers());
  logic.ShowAll();
  EXPECT_EQ(logic.Display().window, 100.0); // kept
  EXPECT_EQ(logic.Display().level, 50.0);
  logic.ResetWindowLevel();
  EXPECT_FALSE(logic.WindowLevelIsUsers());
  EXPECT_EQ(logic.Display().level, all);
}

namespace
{
// The shares of the drawn pixels at the top of the window (white) and at its bottom (black).
struct Ends
{
  double top = 0.0;
  double bottom = 0.0;
  std::size_t drawn = 0;
};

Ends WindowEnds(SegmentedRayCastLogic& logic, StandardView view)
{
  const Frame& frame = logic.Render(logic.FramedView(view, 128, 128, false));
  const double high = logic.Display().level + 0.5 * logic.Display().window;
  const double low = logic.Display().level - 0.5 * logic.Display().window;
  Ends ends;
  for (std::size_t p = 0; p < frame.value.size(); ++p)
  {
    if (!std::isfinite(frame.viewDepth[p]))
      continue;
    ++ends.drawn;
    ends.top += frame.value[p] >= high ? 1.0 : 0.0;
    ends.bottom += frame.value[p] <= low ? 1.0 : 0.0;
  }
  ends.top /= static_cast<double>(std::max<std::size_t>(1, ends.drawn));
  ends.bottom /= static_cast<double>(std::max<std::size_t>(1, ends.drawn));
  return ends;
}
} // namespace

// An image alone is drawn as a block MIP: its window comes from what the MIP shows, so that the
// picture is not mostly white (the voxels' percentiles, mostly background, would saturate it).
TEST(SegmentedRayCastLogic, TheBlockWindowComesFromWhatTheBlockShows)
{
  const std::string dir = test::SharedData("itksnap_mricrop");
  SEGRC_REQUIRE_SHARED(dir);
  SegmentedRayCastLogic logic;
  StudyFiles files;
  files.image = dir + "/MRIcrop-orig.gipl.gz";
  logic.LoadStudy(files);
  ASSERT_EQ(logic.Display().mode, RenderMode::Block);
  EXPECT_TRUE(logic.GetDataWindow().fromBlockRays);
  for (StandardView view : { StandardView::Anterior, StandardView::Left, StandardView::Superior })
  {
    const Ends ends = WindowEnds(logic, view);
    ASSERT_GT(ends.drawn, 1000u);
    EXPECT_LT(ends.top, 0.10) << "view " << static_cast<int>(view);
    EXPECT_GT(ends.top, 0.0) << "the brightest reach white";
  }
  // The voxels' 1st..99th percentile (the window before) put a fifth of the head at white.
  const DataWindow voxels = ComputeDataWindow(logic.GetScene(), {});
  logic.SetWindowLevel(voxels.window, voxels.level);
  EXPECT_GT(WindowEnds(logic, StandardView::Anterior).top, 0.15);
}

// With labels (the phantom) in block mode the window is the whole block's, so the tissue the
// labels left out shows in grey; back in deep mode it is the objects' again.
TEST(SegmentedRayCastLogic, TheBlockWindowShowsWhatTheLabelsLeftOut)
{
  SegmentedRayCastLogic logic;
  logic.LoadPhantom({ 96, 96, 48 });
  const DataWindow objects = logic.GetDataWindow();
  EXPECT_TRUE(objects.fromObjects);
  DisplayState d = logic.Display();
  d.mode = RenderMode::Block;
  logic.SetDisplay(d);
  EXPECT_TRUE(logic.GetDataWindow().fromBlockRays);
  EXPECT_FALSE(logic.WindowLevelIsUsers());
  EXPECT_LT(logic.GetDataWindow().low, objects.low);
  const Ends ends = WindowEnds(logic, StandardView::Anterior);
  ASSERT_GT(ends.drawn, 1000u);
  EXPECT_LT(ends.top, 0.10);
  // The objects' window (before) left most of the block black: only the objects' bright range
  // showed. The block's leaves black little more than the air around the body.
  logic.SetWindowLevel(objects.window, objects.level);
  const Ends before = WindowEnds(logic, StandardView::Anterior);
  EXPECT_GT(before.bottom, 0.7);
  EXPECT_LT(ends.bottom, 0.5 * before.bottom) << "what the labels left out shows";
  logic.ResetWindowLevel();
  d = logic.Display();
  d.mode = RenderMode::Deep;
  logic.SetDisplay(d);
  EXPECT_EQ(logic.Display().window, objects.window);
  EXPECT_EQ(logic.Display().level, objects.level);
}
