// Real VTK events into a window that hosts the module: clicks, a slider drag and key presses,
// asserted on the logic's state and on the next frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include "MarginQaReport.h"
#include "ModuleLoader.h"
#include "SegmentedRayCastLogic.h"
#include "SegmentedRayCastModuleTesting.h"
#include "Study.h"
#include "TubeTreeIO.h"
#include "vtkSegmentedRayCastConversions.h"
#include "vtkSegmentedRayCastDilationWidget.h"
#include "vtkSegmentedRayCastMapper.h"
#include "vtkSegmentedRayCastPanelWidget.h"
#include "vtkSegmentedRayCastQaListWidget.h"
#include "vtkSegmentedRayCastStudy.h"

using namespace segrc;

namespace
{
struct Viewer
{
  ModuleLoader loader;
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  plugin::Module* module = nullptr;
  // The module's parts, by their own types, from its test interface (not the plugin API).
  ModuleTesting* parts = nullptr;
  vtkSegmentedRayCastMapper* mapper = nullptr;
  vtkSegmentedRayCastPanelWidget* panel = nullptr;
  vtkSegmentedRayCastDilationWidget* margin = nullptr;
  vtkSegmentedRayCastStudy* study = nullptr;
  SegmentedRayCastLogic& Logic() { return study->GetLogic(); }

  Viewer()
  {
    std::vector<std::string> messages;
    loader.LoadFrom({ SEGRC_MODULE_DIR }, messages);
    module = loader.Modules().at(0);
    const auto testing =
      reinterpret_cast<segrc_module_testing_fn>(loader.EntryPoint(module, "segrc_module_testing"));
    parts = testing ? testing(module) : nullptr;
    if (!parts)
      throw std::runtime_error("the module has no test interface");
    study = parts->Study();
    mapper = study->GetMapper();
    panel = parts->Panel();
    margin = parts->MarginSlider();
    window->SetOffScreenRendering(1);
    window->SetMultiSamples(0);
    window->SetSize(400, 400);
    window->AddRenderer(renderer);
    interactor->SetRenderWindow(window);
    interactor->SetInteractorStyle(style);
    interactor->Initialize();
    module->AddToViewer(renderer, interactor);
    std::string message;
    EXPECT_EQ(module->LoadExample(128, 128, 50, message), 0) << message;
    vtkCamera* c = renderer->GetActiveCamera();
    c->SetFocalPoint(0, 0, 0);
    c->SetPosition(0, -1, 0);
    c->SetViewUp(0, 0, 1);
    renderer->ResetCamera();
    c->Zoom(2.0);
    renderer->ResetCameraClippingRange();
    window->Render();
  }
  ~Viewer() { module->RemoveFromViewer(); }

  const Frame& LastFrame() { return mapper->GetLastFrame(); }
  void Send(unsigned long event, int x, int y)
  {
    interactor->SetEventInformation(x, y);
    interactor->InvokeEvent(event);
  }
  void Click(int x, int y)
  {
    Send(vtkCommand::MouseMoveEvent, x, y);
    Send(vtkCommand::LeftButtonPressEvent, x, y);
    Send(vtkCommand::LeftButtonReleaseEvent, x, y);
  }
  void Key(char key)
  {
    interactor->SetKeyEventInformation(0, 0, key, 0, nullptr);
    interactor->InvokeEvent(vtkCommand::KeyPressEvent);
  }
  // How many of the marks' pixels the rendered window shows in the marks' colour.
  std::size_t MarkedPixels(const QaMarks& marks)
  {
    window->Render();
    vtkNew<vtkUnsignedCharArray> rgb;
    window->GetPixelData(0, 0, marks.width - 1, marks.height - 1, 0, rgb);
    std::size_t n = 0;
    for (std::uint32_t p : marks.pixels)
    {
      const unsigned char* c = rgb->GetPointer(3 * static_cast<vtkIdType>(p));
      n += c[0] == marks.rgb[0] && c[1] == marks.rgb[1] && c[2] == marks.rgb[2];
    }
    return n;
  }
  // A display position whose pixel the frame gives to `object`.
  bool Find(int object, int& x, int& y)
  {
    const Frame& f = LastFrame();
    for (int py = f.height / 4; py < f.height; ++py)
      for (int px = 0; px < f.width; ++px)
        if (f.object[f.Index(px, py)] == object)
        {
          x = px;
          y = py;
          return true;
        }
    return false;
  }
  std::size_t Count(int object)
  {
    const Frame& f = LastFrame();
    return static_cast<std::size_t>(std::count(f.object.begin(), f.object.end(), object));
  }
};
} // namespace

TEST(Interaction, ClickingAVesselHidesItsSubtree)
{
  Viewer v;
  const Scene& scene = v.Logic().GetScene();
  const int right = scene.FindTubeObject(PhantomTube::RightBranch);
  int x = 0, y = 0;
  ASSERT_TRUE(v.Find(right, x, y));
  v.Click(x, y);
  for (const int tube : scene.Tubes().Subtree(PhantomTube::RightBranch))
  {
    EXPECT_FALSE(scene.Tubes().IsTubeVisible(tube));
    EXPECT_EQ(v.Count(scene.FindTubeObject(tube)), 0u) << "tube " << tube; // the next frame
  }
  EXPECT_GT(v.Count(scene.FindTubeObject(PhantomTube::Trunk)), 0u);
  v.Key('u'); // undo brings it back
  EXPECT_TRUE(scene.Tubes().IsSubtreeVisible(PhantomTube::RightBranch));
  EXPECT_GT(v.Count(right), 0u);
}

TEST(Interaction, ClickingAnObjectOrItsNameHidesIt)
{
  Viewer v;
  const Scene& scene = v.Logic().GetScene();
  const int organ = scene.FindLabelObject(1);
  int x = 0, y = 0;
  ASSERT_TRUE(v.Find(organ, x, y));
  v.Click(x, y);
  EXPECT_FALSE(scene.Object(static_cast<std::size_t>(organ)).visible);
  EXPECT_EQ(v.Count(organ), 0u);
  // The panel's list: entry 2 is the tumour.
  int p[2];
  ASSERT_TRUE(v.panel->GetEntryDisplayPosition(2, p));
  const std::size_t tumour = static_cast<std::size_t>(scene.FindLabelObject(3));
  v.Click(p[0], p[1]);
  EXPECT_FALSE(scene.Object(tumour).visible);
  v.Click(p[0], p[1]);
  EXPECT_TRUE(scene.Object(tumour).visible);
  v.Key('a'); // show all
  EXPECT_TRUE(scene.Object(static_cast<std::size_t>(organ)).visible);
}

// The share of a frame's pixels that are drawn: a moving frame may be cast on a coarser grid
// (the mapper's frame budget), so drawn pixels are compared as shares of their frames.
double DrawnShare(const Frame& f)
{
  return static_cast<double>(f.stats.markedPixels) / (static_cast<double>(f.width) * f.height);
}

TEST(Interaction, DraggingTheSliderDilatesLive)
{
  Viewer v;
  const double before = DrawnShare(v.LastFrame());
  vtkSegmentedRayCastDilationWidget* slider = v.margin;
  // Grab the knob (at 0 mm), drag it to 6 mm and on to 3 mm, release.
  int knob[2], at6[2], at3[2];
  slider->GetHandleDisplayPosition(knob);
  slider->GetTrackDisplayPosition(6.0, at6);
  slider->GetTrackDisplayPosition(3.0, at3);
  v.Send(vtkCommand::MouseMoveEvent, knob[0], knob[1]);
  v.Send(vtkCommand::LeftButtonPressEvent, knob[0], knob[1]);
  v.Send(vtkCommand::MouseMoveEvent, at6[0], at6[1]);
  const double pressed = v.Logic().Display().labelMarginMm;
  v.Send(vtkCommand::MouseMoveEvent, (at6[0] + at3[0]) / 2, at3[1]);
  const double dragging = v.Logic().Display().labelMarginMm; // live, before the release
  const double whileDragging = DrawnShare(v.LastFrame());
  v.Send(vtkCommand::MouseMoveEvent, at3[0], at3[1]);
  v.Send(vtkCommand::LeftButtonReleaseEvent, at3[0], at3[1]);
  EXPECT_NEAR(pressed, 6.0, 0.4);
  EXPECT_GT(dragging, 3.2);
  EXPECT_LT(dragging, 5.8);
  EXPECT_GT(whileDragging, before); // the frame followed the drag
  EXPECT_NEAR(v.Logic().Display().labelMarginMm, 3.0, 0.4);
  EXPECT_GT(DrawnShare(v.LastFrame()), before);
  v.Key('-');
  EXPECT_NEAR(v.Logic().Display().labelMarginMm, slider->GetValue(), 1e-9);
}

TEST(Interaction, KeysSwitchModesAndShowHelp)
{
  Viewer v;
  SegmentedRayCastLogic& logic = v.Logic();
  EXPECT_EQ(logic.Display().mode, RenderMode::Deep);
  v.Key('d');
  EXPECT_EQ(logic.Display().mode, RenderMode::Superficial);
  EXPECT_EQ(v.mapper->GetDisplayState(), logic.Display()); // the mapper reads the same state
  EXPECT_EQ(logic.Display().sampling, Sampling::Exact);    // the default for MIP
  EXPECT_NE(v.panel->GetModeText().find("MIP exact"), std::string::npos) << v.panel->GetModeText();
  v.Key('x');
  EXPECT_EQ(logic.Display().sampling, Sampling::Step);
  EXPECT_EQ(v.mapper->GetDisplayState().sampling, Sampling::Step);
  EXPECT_NE(v.panel->GetModeText().find("MIP step"), std::string::npos) << v.panel->GetModeText();
  v.Key('x');
  v.Key('c');
  EXPECT_EQ(logic.Display().compositing, Compositing::MinimumIntensity);
  v.Key('c');
  EXPECT_EQ(logic.Display().compositing, Compositing::Alpha);
  EXPECT_FALSE(v.LastFrame().rgba.empty()); // the next frame composites
  int mode[2];
  ASSERT_TRUE(v.panel->GetModeDisplayPosition(mode));
  v.Click(mode[0], mode[1]); // superficial -> block: the whole image block
  EXPECT_EQ(logic.Display().mode, RenderMode::Block);
  EXPECT_EQ(v.margin->GetEnabled(), 0); // no margin applies to the block
  v.Click(mode[0], mode[1]);
  EXPECT_EQ(logic.Display().mode, RenderMode::Deep);
  EXPECT_EQ(v.margin->GetEnabled(), 1);
  EXPECT_FALSE(v.panel->GetHelpVisible());
  v.Key('h');
  EXPECT_TRUE(v.panel->GetHelpVisible());
}

TEST(Interaction, TheReadoutFollowsTheMouse)
{
  Viewer v;
  const Scene& scene = v.Logic().GetScene();
  int x = 0, y = 0;
  ASSERT_TRUE(v.Find(scene.FindLabelObject(2), x, y));
  v.Send(vtkCommand::MouseMoveEvent, x, y);
  const std::string text = v.panel->GetReadout();
  EXPECT_NE(text.find("kidney (label 2)"), std::string::npos) << text;
  EXPECT_NE(text.find("LPS ("), std::string::npos) << text;
  EXPECT_NE(text.find("RAS ("), std::string::npos) << text;
  v.Send(vtkCommand::MouseMoveEvent, 2, 398);
  EXPECT_EQ(v.panel->GetReadout(), "");
}

// One change, one notice, and the panel updates only what changed: a margin step leaves the
// object list alone and sets the slider it did not come from; a hide updates the list in place.
TEST(Interaction, EachChangeUpdatesOnlyWhatItChanged)
{
  Viewer v;
  int panelChanges = 0;
  vtkNew<vtkCallbackCommand> counter;
  counter->SetClientData(&panelChanges);
  counter->SetCallback([](vtkObject*, unsigned long, void* count, void*)
                       { ++*static_cast<int*>(count); });
  v.panel->AddObserver(vtkCommand::ModifiedEvent, counter);
  std::vector<unsigned> notices;
  v.Logic().AddObserver([&](const SegmentedRayCastLogic::Change& c) { notices.push_back(c.bits); });
  int entry[2];
  ASSERT_TRUE(v.panel->GetEntryDisplayPosition(0, entry));

  v.Key('+'); // margin 0 -> 0.5 mm
  EXPECT_EQ(notices, std::vector<unsigned>{ kMarginField });
  EXPECT_EQ(panelChanges, 0);                  // the list was not rebuilt
  EXPECT_DOUBLE_EQ(v.margin->GetValue(), 0.5); // the slider follows a key
  EXPECT_NE(v.panel->GetModeText().find("margin 0.5 mm"), std::string::npos);

  v.Key('+');
  v.Key('-');
  EXPECT_EQ(notices.size(), 3u);
  EXPECT_EQ(panelChanges, 0);

  v.Click(entry[0], entry[1]); // hide the organ by its name
  // One notice: the visibility, and the grey mapping that follows what is drawn.
  EXPECT_EQ(notices.back(),
            unsigned(SegmentedRayCastLogic::kVisibilityChanged) | kWindowLevelField);
  EXPECT_EQ(notices.size(), 4u);
  EXPECT_EQ(panelChanges, 1); // updated once, in place
  int again[2];
  ASSERT_TRUE(v.panel->GetEntryDisplayPosition(0, again));
  EXPECT_EQ(again[0], entry[0]); // the same entries, where they were
  EXPECT_EQ(again[1], entry[1]);
}

namespace
{
// The box of the pixels drawn in the last frame (any object), and whether one touches the edge.
struct Drawn
{
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  bool Touches(int w, int h) const { return x0 <= 0 || y0 <= 0 || x1 >= w - 1 || y1 >= h - 1; }
};
Drawn DrawnBox(const Frame& f, int object = -3)
{
  Drawn d;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x)
    {
      const std::int32_t o = f.object[f.Index(x, y)];
      if (object == -3 ? o >= 0 : o == object)
      {
        d.x0 = std::min(d.x0, x);
        d.y0 = std::min(d.y0, y);
        d.x1 = std::max(d.x1, x);
        d.y1 = std::max(d.y1, y);
      }
    }
  return d;
}
} // namespace

// f frames the object under the mouse; r frames everything drawn again (not the image block).
TEST(Interaction, KeysFrameTheObjectUnderTheMouseAndEverything)
{
  Viewer v;
  const Scene& scene = v.Logic().GetScene();
  const int kidney = scene.FindLabelObject(2);
  v.Key('r');
  const Drawn all = DrawnBox(v.LastFrame());
  EXPECT_FALSE(all.Touches(400, 400));                        // everything in view ...
  EXPECT_GT(std::max(all.x1 - all.x0, all.y1 - all.y0), 300); // ... and filling it
  const std::size_t before = v.Count(kidney);
  int x = 0, y = 0;
  ASSERT_TRUE(v.Find(kidney, x, y));
  v.interactor->SetEventInformation(x, y);
  v.Key('f');
  const Drawn k = DrawnBox(v.LastFrame(), kidney);
  EXPECT_GT(v.Count(kidney), 3 * before);
  EXPECT_NEAR(0.5 * (k.x0 + k.x1), 200.0, 40.0); // centred
  EXPECT_NEAR(0.5 * (k.y0 + k.y1), 200.0, 40.0);
  // The host's own reset (vtkRenderer::ResetCamera) frames the objects too.
  v.renderer->ResetCamera();
  v.window->Render();
  EXPECT_FALSE(DrawnBox(v.LastFrame()).Touches(400, 400));
  EXPECT_GT(DrawnBox(v.LastFrame()).x1 - DrawnBox(v.LastFrame()).x0, 200);
}

// A network of many trees: the list pages (20 a page) and stays readable, each tree has its own
// colour, a name on a later page still toggles its tree, and a study without label objects shows
// no margin slider (one without tubes no factor slider).
TEST(Interaction, AHundredTreesPageAndOnlyControlsThatApplyShow)
{
  Viewer v;
  const std::string dir = std::string(SEGRC_TEST_TMP_DIR) + "/many-trees";
  const StudyFiles phantom = WritePhantom(MakePhantom({ 48, 48, 24 }), dir);
  std::vector<Tube> tubes;
  for (int t = 0; t < 110; ++t)
  {
    Tube tube;
    tube.id = t + 1;
    const double x = -20.0 + 40.0 * (t % 11) / 10.0;
    const double z = -8.0 + 16.0 * (t / 11) / 9.0;
    tube.points = { { { x, -5.0, z }, 0.6 }, { { x, 5.0, z }, 0.6 } };
    tubes.push_back(tube);
  }
  const std::string tre = dir + "/many.tre";
  WriteTubeTree(VesselTree::Build(tubes, "test"), tre);
  std::string message;
  ASSERT_EQ(v.module->Load({ { "image", phantom.image }, { "tubes", tre } }, message), 0)
    << message;
  v.window->Render();
  EXPECT_EQ(v.panel->GetNumberOfPages(), 6); // 110 trees, 20 a page
  int position[2];
  EXPECT_TRUE(v.panel->GetEntryDisplayPosition(3, position));
  EXPECT_FALSE(v.panel->GetEntryDisplayPosition(45, position)); // on page 3, not shown
  ASSERT_TRUE(v.panel->GetPagerDisplayPosition(position));
  v.Key(']');
  v.Key(']');
  EXPECT_EQ(v.panel->GetPage(), 2);
  ASSERT_TRUE(v.panel->GetEntryDisplayPosition(45, position));
  v.Click(position[0], position[1]);
  EXPECT_FALSE(v.Logic().GetScene().Tubes().IsTubeVisible(46)); // entry 45 is tube 46's tree
  EXPECT_EQ(v.panel->GetPage(), 2);                             // the page stays
  // Distinct colours, tree by tree.
  const Scene& scene = v.Logic().GetScene();
  EXPECT_NE(scene.Object(0).color, scene.Object(1).color);
  EXPECT_NE(scene.Object(1).color, scene.Object(2).color);
  // No label objects: no margin slider; tubes: the factor slider.
  vtkSegmentedRayCastDilationWidget* factor = v.parts->FactorSlider();
  EXPECT_EQ(v.margin->GetEnabled(), 0);
  EXPECT_EQ(factor->GetEnabled(), 1);
  ASSERT_EQ(v.module->Load({ { "image", phantom.image }, { "labels", phantom.labels } }, message),
            0)
    << message;
  EXPECT_EQ(v.margin->GetEnabled(), 1);
  EXPECT_EQ(factor->GetEnabled(), 0);
  EXPECT_EQ(v.panel->GetNumberOfPages(), 1);
  EXPECT_FALSE(v.panel->GetPagerDisplayPosition(position));
  // The image alone: block mode, and the panel says why (as stderr does).
  ASSERT_EQ(v.module->Load({ { "image", phantom.image } }, message), 0) << message;
  EXPECT_EQ(v.Logic().Display().mode, RenderMode::Block);
  EXPECT_NE(v.panel->GetReadout().find("warning: "), std::string::npos) << v.panel->GetReadout();
  EXPECT_NE(v.panel->GetReadout().find("block mode"), std::string::npos) << v.panel->GetReadout();
  EXPECT_EQ(factor->GetEnabled(), 0);
  EXPECT_GT(v.Count(kBlockObject), 1000u); // never an empty picture
}

TEST(Interaction, TheQaListLooksAtAFindingAndWritesTheObject)
{
  Viewer v;
  // The phantom from files, so that the export lands beside its label map.
  const std::string dir = std::string(SEGRC_TEST_TMP_DIR) + "/qa-viewer";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const StudyFiles files = WritePhantom(MakePhantom({ 128, 128, 50 }), dir);
  v.Logic().LoadStudy(files);
  vtkSegmentedRayCastQaListWidget* qa = v.parts->QaList();
  ASSERT_NE(qa, nullptr);
  EXPECT_FALSE(qa->GetListVisible());
  v.Key('v');
  ASSERT_TRUE(qa->GetListVisible());
  ASSERT_EQ(qa->GetNumberOfLines(), 2) << "the missed vessel and the hilum";
  EXPECT_NE(qa->GetLine(0).find("organ"), std::string::npos) << qa->GetLine(0);
  EXPECT_NE(qa->GetLine(1).find("kidney"), std::string::npos) << qa->GetLine(1);

  // A click on the kidney's line: the kidney alone, at the margin holding the find, seen from
  // the suggested view, which looks at the hilum from outside (-x, the kidney's medial side).
  int p[2];
  ASSERT_TRUE(qa->GetLineDisplayPosition(1, p));
  v.Click(p[0], p[1]);
  EXPECT_EQ(qa->GetSelected(), 1);
  const Scene& scene = v.Logic().GetScene();
  const int kidney = scene.FindLabelObject(2);
  for (std::size_t k = 0; k < scene.Objects().size(); ++k)
    EXPECT_EQ(v.Logic().IsObjectVisible(k), static_cast<int>(k) == kidney) << k;
  EXPECT_EQ(v.Logic().Display().mode, RenderMode::Deep);
  EXPECT_GT(v.Logic().Display().labelMarginMm, 1.0);
  double position[3];
  v.renderer->GetActiveCamera()->GetPosition(position);
  EXPECT_LT(position[0], PhantomLayout().hilumCentre.x);
  EXPECT_GT(v.Count(kidney), 500u);
  EXPECT_NE(v.panel->GetReadout().find("notch"), std::string::npos) << v.panel->GetReadout();
  // The window shows the finding's marks as segrc_qa draws them: the ring and the outline, in
  // the colour of QaFindingMarks for this camera (the kidney's flag is the report's second).
  const QaReport report = MarginQa(scene);
  const std::vector<QaPicture> views = QaViews(report, scene, 400, 400);
  ASSERT_EQ(views.size(), 2u);
  const QaMarks marks =
    QaFindingMarks(scene, report, views[1], CameraFromVtk(v.renderer->GetActiveCamera(), 400, 400));
  ASSERT_TRUE(marks.visible);
  ASSERT_GT(marks.pixels.size(), 30u);
  EXPECT_EQ(v.MarkedPixels(marks), marks.pixels.size()) << "every mark is drawn";
  // They follow the camera: turned a little, the window shows the marks of the new view.
  v.renderer->GetActiveCamera()->Azimuth(20.0);
  const QaMarks turned =
    QaFindingMarks(scene, report, views[1], CameraFromVtk(v.renderer->GetActiveCamera(), 400, 400));
  EXPECT_EQ(v.MarkedPixels(turned), turned.pixels.size());
  v.renderer->GetActiveCamera()->Azimuth(-20.0);
  // A camera the marks cannot use (an angle below the core's limit) draws none, and nothing
  // escapes the render's observer.
  const double angle = v.renderer->GetActiveCamera()->GetViewAngle();
  v.renderer->GetActiveCamera()->SetViewAngle(0.001);
  EXPECT_EQ(v.MarkedPixels(marks), 0u);
  v.renderer->GetActiveCamera()->SetViewAngle(angle);
  EXPECT_EQ(v.MarkedPixels(marks), marks.pixels.size());

  // n goes on to the next (wrapping round), o writes the kidney as the user sees it.
  v.Key('n');
  EXPECT_EQ(qa->GetSelected(), 0);
  v.Key('n');
  EXPECT_EQ(qa->GetSelected(), 1);
  v.Key('o');
  EXPECT_NE(v.panel->GetReadout().find("wrote "), std::string::npos) << v.panel->GetReadout();
  bool written = false;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    written = written || entry.path().filename().string().rfind("kidney-plus-", 0) == 0;
  EXPECT_TRUE(written);

  // g toggles gated deep rays, and the mode line says so.
  v.Key('g');
  EXPECT_EQ(v.Logic().Display().deepRays, DeepRays::Gated);
  EXPECT_NE(v.panel->GetModeText().find("deep gated"), std::string::npos) << v.panel->GetModeText();
  v.Key('v');
  EXPECT_FALSE(qa->GetListVisible());
  EXPECT_LT(v.MarkedPixels(marks), marks.pixels.size() / 4) << "hidden with the list";
}

// A load error quoting a name from the file reaches the host escaped: a segment name's "\n"
// (NRRD's newline) cannot start a forged "warning:" line on the viewer's terminal.
TEST(Interaction, ALoadErrorQuotingANameIsEscaped)
{
  Viewer v;
  const std::string dir = std::string(SEGRC_TEST_TMP_DIR) + "/forged-name";
  const StudyFiles phantom = WritePhantom(MakePhantom({ 24, 24, 16 }), dir);
  const std::string seg = dir + "/forged.seg.nrrd";
  std::ofstream(seg, std::ios::binary)
    << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
       "Segment0_Name:=a\\nwarning: forged\nSegment0_LabelValue:=1\nSegment0_Layer:=0\n"
       "Segment1_Name:=b\nSegment1_LabelValue:=1\nSegment1_Layer:=0\n\n"
    << std::string(8, '\1');
  std::string message;
  EXPECT_EQ(v.module->Load({ { "image", phantom.image }, { "labels", seg } }, message), 1);
  EXPECT_NE(message.find("a\\nwarning: forged"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

// t cycles the tint, full -> half -> grey -> full, and the mode line says which.
TEST(Interaction, TheTintKeyCyclesFullHalfGrey)
{
  Viewer v;
  EXPECT_EQ(v.Logic().Display().tint, 1.0);
  v.Key('t');
  EXPECT_EQ(v.Logic().Display().tint, 0.5);
  EXPECT_NE(v.panel->GetModeText().find("tint 0.5"), std::string::npos) << v.panel->GetModeText();
  v.Key('t');
  EXPECT_EQ(v.Logic().Display().tint, 0.0);
  EXPECT_NE(v.panel->GetModeText().find("MIP exact grey"), std::string::npos)
    << v.panel->GetModeText();
  v.Key('t');
  EXPECT_EQ(v.Logic().Display().tint, 1.0);
  EXPECT_EQ(v.panel->GetModeText().find("tint"), std::string::npos) << v.panel->GetModeText();
}

// m hatches the margin shell's pixels: the mode line says so, and the frame marks some pixels
// once the objects are dilated (none undilated).
TEST(Interaction, TheMarginKeyMarksTheShellsPixels)
{
  Viewer v;
  auto marked = [&]
  {
    const Frame& f = v.LastFrame();
    return f.margin.empty() ? -1L
                            : static_cast<long>(std::count(f.margin.begin(), f.margin.end(), 1));
  };
  EXPECT_EQ(marked(), -1L);
  v.Key('m');
  EXPECT_TRUE(v.Logic().Display().showMargin);
  EXPECT_NE(v.panel->GetModeText().find("hatched"), std::string::npos) << v.panel->GetModeText();
  EXPECT_EQ(marked(), 0L);
  v.Logic().SetLabelMargin(3.0);
  v.window->Render();
  EXPECT_GT(marked(), 100L);
  v.Key('m');
  EXPECT_FALSE(v.Logic().Display().showMargin);
  EXPECT_EQ(v.panel->GetModeText().find("hatched"), std::string::npos) << v.panel->GetModeText();
  EXPECT_EQ(marked(), -1L);
}

namespace
{
// A MetaImage of 32^3 voxels (1 mm) from a function of the voxel index; returns its path.
template<typename T, typename F>
std::string WriteMeta(const std::string& path, const char* type, F value)
{
  std::ofstream header(path);
  header << "ObjectType = Image\nNDims = 3\nDimSize = 32 32 32\nElementSpacing = 1 1 1\n"
         << "ElementType = " << type
         << "\nElementDataFile = " << std::filesystem::path(path).filename().string() << ".raw\n";
  std::ofstream raw(path + ".raw", std::ios::binary);
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i)
      {
        const T v = value(i, j, k);
        raw.write(reinterpret_cast<const char*>(&v), sizeof v);
      }
  return path;
}
} // namespace

// Over the background the readout says which labels the frame hides inside others.
TEST(Interaction, TheReadoutNamesNestedLabelsThatOwnNoPixel)
{
  Viewer v;
  const std::filesystem::path dir =
    std::filesystem::temp_directory_path() / ("segrc-nested-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string grey =
    WriteMeta<float>((dir / "grey.mhd").string(),
                     "MET_FLOAT",
                     [](int i, int, int) { return 100.0f + 10.0f * (i % 5); });
  const std::string labels = WriteMeta<unsigned short>(
    (dir / "labels.mhd").string(),
    "MET_USHORT",
    [](int i, int j, int k)
    {
      const int r = std::max({ std::abs(i - 16), std::abs(j - 16), std::abs(k - 16) });
      return static_cast<unsigned short>(r < 3 ? 3 : r < 6 ? 2 : r < 12 ? 1 : 0);
    });
  std::string message;
  ASSERT_EQ(v.module->Load({ { "image", grey }, { "labels", labels } }, message), 0) << message;
  v.Key('r'); // frame what is drawn
  v.window->Render();
  v.Send(vtkCommand::MouseMoveEvent, 2, 2);
  const std::string text = v.panel->GetReadout();
  EXPECT_NE(text.find("owns 0 of "), std::string::npos) << text;
  EXPECT_NE(text.find("hide label 1 to see it (and 1 more)"), std::string::npos) << text;
  std::filesystem::remove_all(dir);
}
