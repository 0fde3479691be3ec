#include <gtest/gtest.h>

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
