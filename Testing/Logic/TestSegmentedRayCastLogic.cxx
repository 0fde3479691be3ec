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
  std::vector<SegmentedRayCastLogic::Change> seen;
  const int id = logic.AddObserver([&](SegmentedRayCastLogic::Change c) { seen.push_back(c); });
  logic.LoadPhantom({ 48, 48, 24 });
  logic.SetLabelMargin(2.5);
  logic.SetLabelMargin(2.5); // no change, no event
  logic.ToggleMode();
  logic.CycleCompositing();
  logic.SetObjectVisible(0, false);
  using C = SegmentedRayCastLogic::Change;
  EXPECT_EQ(seen, (std::vector<C>{ C::Study, C::Display, C::Display, C::Display, C::Visibility }));
  EXPECT_EQ(logic.GetMode(), RenderMode::Superficial);
  EXPECT_EQ(logic.GetCompositing(), Compositing::MinimumIntensity);
  logic.RemoveObserver(id);
  logic.SetTubeFactor(2.0);
  EXPECT_EQ(seen.size(), 5u);
  const RenderSettings s = logic.Settings(Camera());
  EXPECT_DOUBLE_EQ(s.labelMarginMm, 2.5);
  EXPECT_DOUBLE_EQ(s.tubeFactor, 2.0);
  EXPECT_EQ(s.mode, RenderMode::Superficial);
  EXPECT_THROW(logic.SetLabelMargin(-1.0), Error);
  EXPECT_THROW(logic.SetTubeFactor(0.0), Error);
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
  const Frame before = Render(logic.GetScene(), logic.Settings(camera));
  const int trunk = logic.GetScene().FindTubeObject(PhantomTube::Trunk);
  ASSERT_NE(std::count(before.object.begin(), before.object.end(), trunk), 0);
  logic.SetSubtreeVisible(PhantomTube::Trunk, false);
  const Frame after = Render(logic.GetScene(), logic.Settings(camera));
  for (const SceneObject& o : logic.GetScene().Objects())
    if (o.kind == ObjectKind::Tube)
    {
      EXPECT_EQ(std::count(after.object.begin(),
                           after.object.end(),
                           logic.GetScene().FindTubeObject(o.tubeId)),
                0);
    }
  logic.SetLabelMargin(3.0);
  const Frame dilated = Render(logic.GetScene(), logic.Settings(camera));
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
}
