#include "SegmentedRayCastModule.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>

#include "Camera.h"
#include "CoveredObjects.h"
#include "Error.h"
#include "OptionValues.h"
#include "Parallel.h"
#include "PrintableText.h"
#include "StandardViews.h"
#include "StudyOptions.h"
#include "vtkSegmentedRayCastConversions.h"
#include "vtkSegmentedRayCastDilationWidget.h"
#include "vtkSegmentedRayCastMapper.h"
#include "vtkSegmentedRayCastPanelWidget.h"
#include "vtkSegmentedRayCastQaListWidget.h"

namespace segrc
{

namespace
{
// --threads: 0 (all cores) to 1024 worker threads, as a decimal integer.
unsigned ThreadCountFrom(const std::string& text)
{
  const std::optional<long> threads = options::ParseInteger(text);
  if (!threads || *threads < 0 || *threads > 1024)
  {
    throw Error("--threads needs a whole number from 0 (all cores) to 1024, not \"" + text + "\"");
  }
  return static_cast<unsigned>(*threads);
}
} // namespace

SegmentedRayCastModule::SegmentedRayCastModule()
  : study_(vtkSmartPointer<vtkSegmentedRayCastStudy>::New())
  , logic_(study_->GetLogic())
  , mapper_(study_->GetMapper())
  , volume_(vtkSmartPointer<vtkVolume>::New())
  , margin_(vtkSmartPointer<vtkSegmentedRayCastDilationWidget>::New())
  , factor_(vtkSmartPointer<vtkSegmentedRayCastDilationWidget>::New())
  , panel_(vtkSmartPointer<vtkSegmentedRayCastPanelWidget>::New())
  , qa_(vtkSmartPointer<vtkSegmentedRayCastQaListWidget>::New())
  , callback_(vtkSmartPointer<vtkCallbackCommand>::New())
  , resetCallback_(vtkSmartPointer<vtkCallbackCommand>::New())
{
  resetCallback_->SetCallback(&SegmentedRayCastModule::OnResetCamera);
  resetCallback_->SetClientData(this);
  volume_->SetMapper(mapper_);
  factor_->SetQuantity(vtkSegmentedRayCastDilationWidget::TubeFactor);
  callback_->SetCallback(&SegmentedRayCastModule::OnWidgetEvent);
  callback_->SetClientData(this);
  for (const unsigned long e : { vtkSegmentedRayCastPanelWidget::ToggleObjectEvent,
                                 vtkSegmentedRayCastPanelWidget::ToggleModeEvent,
                                 vtkSegmentedRayCastPanelWidget::CycleCompositingEvent,
                                 vtkSegmentedRayCastPanelWidget::ShowAllEvent,
                                 vtkSegmentedRayCastPanelWidget::UndoEvent,
                                 vtkSegmentedRayCastPanelWidget::MarginStepEvent,
                                 vtkSegmentedRayCastPanelWidget::PickEvent,
                                 vtkSegmentedRayCastPanelWidget::HoverEvent,
                                 vtkSegmentedRayCastPanelWidget::FrameEvent,
                                 vtkSegmentedRayCastPanelWidget::ResetViewEvent,
                                 vtkSegmentedRayCastPanelWidget::ToggleSamplingEvent,
                                 vtkSegmentedRayCastPanelWidget::ToggleDeepRaysEvent,
                                 vtkSegmentedRayCastPanelWidget::ToggleDepthCueEvent,
                                 vtkSegmentedRayCastPanelWidget::CycleTintEvent,
                                 vtkSegmentedRayCastPanelWidget::ToggleShowMarginEvent })
  {
    panel_->AddObserver(e, callback_);
  }
  for (const unsigned long e : { vtkSegmentedRayCastQaListWidget::ToggleListEvent,
                                 vtkSegmentedRayCastQaListWidget::SelectEvent,
                                 vtkSegmentedRayCastQaListWidget::ExportEvent })
  {
    qa_->AddObserver(e, callback_);
  }
  margin_->AddObserver(vtkCommand::InteractionEvent, callback_);
  factor_->AddObserver(vtkCommand::InteractionEvent, callback_);
  panel_->SetShortcuts(Shortcuts());
  // After the study's own observer (which updates the mapper), so a render sees the new state.
  logicObserver_ =
    logic_.AddObserver([this](const SegmentedRayCastLogic::Change& c) { OnLogicChange(c); });
}

SegmentedRayCastModule::~SegmentedRayCastModule()
{
  RemoveFromViewer();
  logic_.RemoveObserver(logicObserver_);
}

const char* SegmentedRayCastModule::Version() const
{
  return "0.1.0";
}

const char* SegmentedRayCastModule::Help() const
{
  return "Volume-renders the grey image only through segmented objects: label map objects seen as "
         "the "
         "spheres of their boundary voxels, and vessel tubes seen as spheres along their "
         "centrelines. "
         "Turn objects off, click a vessel to hide its subtree, and dilate margins to see what the "
         "segmentation missed. Superficial mode samples a shell at each object's surface; deep "
         "mode "
         "casts through the whole object.";
}

const char* SegmentedRayCastModule::Acknowledgement() const
{
  return "The method of E. Bullitt and S. R. Aylward, \"Volume Rendering of Segmented Image "
         "Objects\", "
         "IEEE Transactions on Medical Imaging 21(8):998-1002, 2002.";
}

const char* SegmentedRayCastModule::Shortcuts() const
{
  return "  click a vessel    hide its subtree\n"
         "  click an object   hide it\n"
         "  click a name      show / hide that object or tree\n"
         "  d                 deep -> superficial -> block\n"
         "  c                 MIP -> MinIP -> alpha\n"
         "  x                 exact / stepped MIP and MinIP\n"
         "  g                 deep rays: span / gated (only inside the object)\n"
         "  z                 depth cue: MIP / MinIP dimmed with the depth of its sample\n"
         "  t                 tint: full -> half -> grey (the grey's lightness is kept)\n"
         "  m                 hatch the pixels whose MIP / MinIP sample lies in the margin\n"
         "                    shell, outside the object's own voxels (dilated objects)\n"
         "  + / -             label margin +/- 0.5 mm\n"
         "  a                 show all\n"
         "  u                 undo the last hide / show\n"
         "  f                 frame the object under the mouse\n"
         "  r                 frame everything drawn\n"
         "  [ / ]             previous / next page of the list\n"
         "  v                 margin QA list: likely misses (click one, or n for the next)\n"
         "  o                 write the finding's object, dilated, as a .seg.nrrd\n"
         "  h                 this help\n"
         "  drag              rotate\n";
}

const char* SegmentedRayCastModule::OptionsHelp() const
{
  return kStudyUsage;
}

int SegmentedRayCastModule::OptionKind(const char* name) const
{
  return name && StudyOptionNames().count(name) ? 1 : -1;
}

int SegmentedRayCastModule::Load(const plugin::Options& options, std::string& message)
{
  std::map<std::string, std::string> values;
  for (const auto& [name, value] : options)
  {
    if (OptionKind(name.c_str()) < 0)
    {
      message = "--" + name + " is not an option of " + std::string(Name());
      return 2;
    }
    values[name] = value;
  }
  StudyFiles files;
  try
  {
    files = StudyFromOptions(values);
    if (values.count("threads"))
    {
      SetThreadCount(ThreadCountFrom(values["threads"]));
    }
  }
  catch (const std::exception& e)
  {
    message = PrintableText(e.what()); // the host prints it on its terminal
    return 2;
  }
  if (files.image.empty())
  {
    if (!files.labels.empty() || !files.tubes.empty())
    {
      message = "labels and tubes need an image: give --image FILE or --phantom DIR";
      return 2;
    }
    return LoadExample(0, 0, 0, message);
  }
  try
  {
    logic_.LoadStudy(files);
  }
  catch (const std::exception& e)
  {
    message = PrintableText(e.what()); // the host prints it on its terminal
    return 1;
  }
  return 0;
}

int SegmentedRayCastModule::LoadExample(int nx, int ny, int nz, std::string& message)
{
  if (nx == 0 && ny == 0 && nz == 0)
  {
    logic_.LoadPhantom(); // the logic's default size
    return 0;
  }
  if (!study_->LoadPhantom(nx, ny, nz))
  {
    message = study_->GetErrorMessage();
    return 2;
  }
  return 0;
}

std::vector<std::string> SegmentedRayCastModule::Warnings() const
{
  // The host prints them on its terminal: names from the files, escaped.
  std::vector<std::string> shown;
  for (const std::string& w : logic_.HasStudy() ? logic_.Warnings() : std::vector<std::string>{})
  {
    shown.push_back(PrintableText(w));
  }
  return shown;
}

std::string SegmentedRayCastModule::CheckViewportSize(int width, int height) const
{
  Camera camera;
  camera.width = width;
  camera.height = height;
  try
  {
    camera.Validate();
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  return "";
}

vtkSegmentedRayCastStudy* SegmentedRayCastModule::Study()
{
  return study_;
}

vtkSegmentedRayCastPanelWidget* SegmentedRayCastModule::Panel()
{
  return panel_;
}

vtkSegmentedRayCastDilationWidget* SegmentedRayCastModule::MarginSlider()
{
  return margin_;
}

vtkSegmentedRayCastDilationWidget* SegmentedRayCastModule::FactorSlider()
{
  return factor_;
}

vtkSegmentedRayCastQaListWidget* SegmentedRayCastModule::QaList()
{
  return qa_;
}

void SegmentedRayCastModule::AddToViewer(vtkRenderer* renderer,
                                         vtkRenderWindowInteractor* interactor)
{
  RemoveFromViewer();
  renderer_ = renderer;
  interactor_ = interactor;
  renderer_->AddVolume(volume_);
  // Whoever resets the camera (the host, the style's r key) gets the objects framed, not the
  // image block.
  resetObserver_ = renderer_->AddObserver(vtkCommand::ResetCameraEvent, resetCallback_);
  for (vtkSegmentedRayCastDilationWidget* slider : { margin_.GetPointer(), factor_.GetPointer() })
  {
    slider->SetInteractor(interactor_);
    slider->SetCurrentRenderer(renderer_);
    slider->SetDefaultRenderer(renderer_);
    slider->EnabledOn();
  }
  panel_->SetInteractor(interactor_);
  panel_->SetCurrentRenderer(renderer_);
  panel_->SetDefaultRenderer(renderer_);
  panel_->SetEnabled(1);
  qa_->SetInteractor(interactor_);
  qa_->SetCurrentRenderer(renderer_);
  qa_->SetDefaultRenderer(renderer_);
  qa_->SetEnabled(1);
  AttachQaMarks();
  if (logic_.HasStudy())
  {
    OnLogicChange({ SegmentedRayCastLogic::kStudyChanged | 0xffffu });
  }
}

void SegmentedRayCastModule::RemoveFromViewer()
{
  if (!renderer_)
  {
    return;
  }
  margin_->EnabledOff();
  factor_->EnabledOff();
  panel_->SetEnabled(0);
  qa_->SetEnabled(0);
  DetachQaMarks();
  renderer_->RemoveObserver(resetObserver_);
  renderer_->RemoveVolume(volume_);
  renderer_ = nullptr;
  interactor_ = nullptr;
}

void SegmentedRayCastModule::OnWidgetEvent(vtkObject* caller,
                                           unsigned long event,
                                           void* clientData,
                                           void* callData)
{
  static_cast<SegmentedRayCastModule*>(clientData)->HandleWidgetEvent(caller, event, callData);
}

void SegmentedRayCastModule::HandleWidgetEvent(vtkObject* caller,
                                               unsigned long event,
                                               void* callData)
{
  if (!logic_.HasStudy())
  {
    return;
  }
  if (caller == qa_.GetPointer())
  {
    HandleQaListEvent(event, callData);
  }
  else if (event == vtkCommand::InteractionEvent)
  {
    FollowSlider(caller);
  }
  else if (!ChangeDisplay(event, callData) && !ChangeVisibility(event, callData))
  {
    HandleViewEvent(event, static_cast<const int*>(callData));
  }
}

void SegmentedRayCastModule::HandleQaListEvent(unsigned long event, void* callData)
{
  using QaList = vtkSegmentedRayCastQaListWidget;
  if (event == QaList::ToggleListEvent)
    ToggleQaList();
  else if (event == QaList::SelectEvent)
    SelectFinding(*static_cast<int*>(callData));
  else if (event == QaList::ExportEvent)
    ExportCurrentObject();
  Render();
}

void SegmentedRayCastModule::FollowSlider(vtkObject* slider)
{
  using Limits = DisplayLimits;
  sender_ = slider;
  if (slider == margin_.GetPointer())
    logic_.SetLabelMargin(std::clamp(margin_->GetValue(), 0.0, Limits::kSliderMarginMm));
  else
    logic_.SetTubeFactor(
      std::clamp(factor_->GetValue(), Limits::kSliderFactorLow, Limits::kSliderFactorHigh));
  sender_ = nullptr;
}

bool SegmentedRayCastModule::ChangeDisplay(unsigned long event, void* callData)
{
  using Panel = vtkSegmentedRayCastPanelWidget;
  switch (event)
  {
    case Panel::ToggleModeEvent:
      logic_.CycleMode();
      return true;
    case Panel::CycleCompositingEvent:
      logic_.CycleCompositing();
      return true;
    case Panel::ToggleSamplingEvent:
      logic_.ToggleSampling();
      return true;
    case Panel::ToggleDeepRaysEvent:
      logic_.ToggleDeepRays();
      return true;
    case Panel::ToggleDepthCueEvent:
      logic_.SetDepthCue(!logic_.Display().depthCue);
      return true;
    case Panel::CycleTintEvent:
      logic_.CycleTint();
      return true;
    case Panel::ToggleShowMarginEvent:
      logic_.SetShowMargin(!logic_.Display().showMargin);
      return true;
    case Panel::MarginStepEvent:
      logic_.SetLabelMargin(
        std::clamp(logic_.Display().labelMarginMm + *static_cast<double*>(callData),
                   0.0,
                   DisplayLimits::kMaxLabelMarginMm));
      return true;
    default:
      return false;
  }
}

bool SegmentedRayCastModule::ChangeVisibility(unsigned long event, void* callData)
{
  using Panel = vtkSegmentedRayCastPanelWidget;
  switch (event)
  {
    case Panel::ToggleObjectEvent:
    {
      const EntryTarget& t = entries_.at(static_cast<std::size_t>(*static_cast<int*>(callData)));
      if (t.rootTube >= 0)
        logic_.SetSubtreeVisible(t.rootTube,
                                 !logic_.GetScene().Tubes().IsSubtreeVisible(t.rootTube));
      else
        logic_.SetObjectVisible(static_cast<std::size_t>(t.object),
                                !logic_.IsObjectVisible(static_cast<std::size_t>(t.object)));
      return true;
    }
    case Panel::ShowAllEvent:
      logic_.ShowAll();
      return true;
    case Panel::UndoEvent:
      logic_.UndoVisibility();
      return true;
    case Panel::PickEvent:
    {
      const int* p = static_cast<int*>(callData);
      logic_.HidePicked(mapper_->PickDisplay(p[0], p[1]));
      return true;
    }
    default:
      return false;
  }
}

namespace
{
// What the readout says over the background: which shown labels the last frame hides inside
// others (the first, and how many more), so the user knows why one is missing; "" when none.
std::string CoveredReadout(const vtkSegmentedRayCastMapper& mapper,
                           const Scene& scene,
                           const DisplayState& display)
{
  const Frame& frame = mapper.GetLastFrame();
  if (display.mode == RenderMode::Block || frame.object.empty())
  {
    return "";
  }
  const std::vector<CoveredObject> covered =
    FindCoveredObjects(frame, scene, mapper.GetLastCamera());
  if (covered.empty())
  {
    return "";
  }
  const std::size_t drawn = static_cast<std::size_t>(
    std::count_if(frame.object.begin(), frame.object.end(), [](int o) { return o >= 0; }));
  std::string text = DescribeCoveredObject(covered.front(), scene, drawn);
  if (covered.size() > 1)
  {
    text += " (and " + std::to_string(covered.size() - 1) + " more)";
  }
  return text;
}
} // namespace

void SegmentedRayCastModule::HandleViewEvent(unsigned long event, const int* position)
{
  using Panel = vtkSegmentedRayCastPanelWidget;
  switch (event)
  {
    case Panel::FrameEvent:
    {
      const PickResult pick = mapper_->PickDisplay(position[0], position[1]);
      FrameObjects(pick.hit ? pick.object : -1);
      Render();
      break;
    }
    case Panel::ResetViewEvent:
      FrameObjects(-1);
      Render();
      break;
    case Panel::HoverEvent:
    {
      const PickResult pick = mapper_->PickDisplay(position[0], position[1]);
      const std::string text =
        PrintableText(pick.hit || !logic_.HasStudy()
                        ? logic_.Describe(pick)
                        : CoveredReadout(*mapper_, logic_.GetScene(), logic_.Display()));
      if (text != panel_->GetReadout())
      {
        panel_->SetReadout(text);
        Render();
      }
      break;
    }
    default:
      break;
  }
}

void SegmentedRayCastModule::OnLogicChange(const SegmentedRayCastLogic::Change& change)
{
  if (change.Study())
  {
    // The report was of the old study.
    qaReport_.reset();
    qaViews_.clear();
    qaLines_.clear();
    qa_->SetLines({});
    qa_->SetListVisible(false);
    ShowQaMarks(-1);
  }
  if (change.Study() && renderer_)
  {
    renderer_->ResetCamera();
  }
  if (change.Study() || change.Visibility())
  {
    ShowEntries();
  }
  if (change.Study())
  {
    // The load's warnings (block mode for an image alone, a resampled label map) in the panel
    // too, not only on the host's stderr; the readout shows them until the mouse moves.
    const std::vector<std::string>& warnings = logic_.Warnings();
    std::string first = warnings.empty() ? "" : PrintableText(warnings.front());
    // The panel is narrow: the file is named without its folder (stderr has the whole path).
    const std::size_t colon = first.find(": ");
    const std::size_t slash = first.rfind('/', colon);
    if (colon != std::string::npos && slash != std::string::npos)
      first = first.substr(slash + 1);
    std::string text = first.empty() ? "" : "warning: " + first;
    if (text.size() > 140)
      text = text.substr(0, 137) + "...";
    if (warnings.size() > 1)
      text += " (+" + std::to_string(warnings.size() - 1) + " more on stderr)";
    panel_->SetReadout(text);
  }
  if (change.Study() || (change.Display() & kModeField))
  {
    ShowControls();
  }
  ShowDisplay(change.Display());
  Render();
}

void SegmentedRayCastModule::ShowControls()
{
  if (!renderer_ || !logic_.HasStudy())
  {
    return;
  }
  bool labels = false;
  bool tubes = false;
  for (const SceneObject& o : logic_.GetScene().Objects())
  {
    (o.kind == ObjectKind::Label ? labels : tubes) = true;
  }
  const bool block = logic_.Display().mode == RenderMode::Block;
  margin_->SetEnabled(labels && !block ? 1 : 0);
  factor_->SetEnabled(tubes && !block ? 1 : 0);
}

void SegmentedRayCastModule::FrameObjects(int object)
{
  if (!renderer_ || !logic_.HasStudy() || !renderer_->GetRenderWindow())
  {
    return;
  }
  const int* size = renderer_->GetSize();
  if (size[0] <= 0 || size[1] <= 0)
  {
    return;
  }
  vtkCamera* camera = renderer_->GetActiveCamera();
  const Camera now = CameraFromVtk(camera, size[0], size[1]);
  const Camera framed = FrameBounds(now, logic_.FramingBounds(object));
  camera->SetFocalPoint(framed.focalPoint.x, framed.focalPoint.y, framed.focalPoint.z);
  camera->SetPosition(framed.position.x, framed.position.y, framed.position.z);
  camera->SetViewUp(framed.viewUp.x, framed.viewUp.y, framed.viewUp.z);
  camera->SetParallelScale(framed.parallelScale);
  renderer_->ResetCameraClippingRange();
}

void SegmentedRayCastModule::OnResetCamera(vtkObject*, unsigned long, void* clientData, void*)
{
  static_cast<SegmentedRayCastModule*>(clientData)->FrameObjects(-1);
}

void SegmentedRayCastModule::ShowEntries()
{
  // The list: label objects, then one entry per vessel tree (its root's subtree).
  const Scene& scene = logic_.GetScene();
  std::vector<vtkSegmentedRayCastPanelWidget::Entry> entries;
  entries_.clear();
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    const SceneObject& so = scene.Objects()[o];
    if (so.kind != ObjectKind::Label)
      continue;
    entries.push_back(
      { PrintableText(so.name), { so.color.r, so.color.g, so.color.b }, so.visible });
    entries_.push_back({ static_cast<int>(o), -1 });
  }
  for (const int root : scene.Tubes().Roots())
  {
    const SceneObject& so = scene.Object(static_cast<std::size_t>(scene.FindTubeObject(root)));
    const std::size_t size = scene.Tubes().Subtree(root).size();
    entries.push_back({ PrintableText(so.name) + " (tree, " + std::to_string(size) + " tubes)",
                        { so.color.r, so.color.g, so.color.b },
                        scene.Tubes().IsSubtreeVisible(root) });
    entries_.push_back({ -1, root });
  }
  panel_->SetEntries(entries);
}

void SegmentedRayCastModule::ShowDisplay(unsigned changed)
{
  const DisplayState& d = logic_.Display();
  // A slider shows the value it did not send itself.
  if ((changed & kMarginField) && sender_ != margin_.GetPointer())
    margin_->SetValue(d.labelMarginMm);
  if ((changed & kTubeFactorField) && sender_ != factor_.GetPointer())
    factor_->SetValue(d.tubeFactor);
  if (changed &
      (kModeField | kCompositingField | kSamplingField | kMarginField | kTubeFactorField |
       kWindowLevelField | kDeepRaysField | kDepthCueField | kTintField | kShowMarginField))
  {
    std::ostringstream wl;
    wl.precision(4);
    wl << " | W " << d.window << " L " << d.level << (logic_.WindowLevelIsUsers() ? "" : " (data)");
    panel_->SetModeText(FormatPanelLine(d) + wl.str() + "   (h: help)");
  }
}

void SegmentedRayCastModule::Render()
{
  if (renderer_ && renderer_->GetRenderWindow())
  {
    renderer_->GetRenderWindow()->Render();
  }
}

int SegmentedRayCastModule::RunSelfTests(std::ostream& log)
{
  int failures = 0;
  auto check = [&](bool ok, const char* what)
  {
    log << (ok ? "PASS " : "FAIL ") << what << "\n";
    failures += ok ? 0 : 1;
  };
  // Headless: a logic of its own, so the user's state is untouched.
  SegmentedRayCastLogic logic;
  auto render = [&](const Camera& camera) { return Frame(logic.Render(camera)); };
  logic.LoadPhantom({ 96, 96, 48 });
  const Scene& scene = logic.GetScene();
  check(scene.Objects().size() == 10, "the phantom has 3 label objects and 7 tubes");
  const Camera camera = MakeStandardView(scene.Image().GetGrid(), StandardView::Anterior, 160, 160);
  const Frame first = render(camera);
  const int trunk = scene.FindTubeObject(PhantomTube::Trunk);
  int x = -1;
  int y = -1;
  for (int py = 0; py < first.height && x < 0; ++py)
    for (int px = 0; px < first.width && x < 0; ++px)
      if (first.object[first.Index(px, py)] == trunk)
      {
        x = px;
        y = py;
      }
  check(x >= 0, "the trunk is drawn in the anterior view");
  check(logic.HidePicked(Pick(first, camera, x, y)), "picking the trunk");
  const Frame hidden = render(camera);
  bool anyTube = false;
  for (const std::int32_t o : hidden.object)
    anyTube =
      anyTube || (o >= 0 && scene.Object(static_cast<std::size_t>(o)).kind == ObjectKind::Tube);
  check(!anyTube, "clicking the trunk hides the whole vessel tree");
  logic.SetLabelMargin(3.0);
  const Frame dilated = render(camera);
  check(dilated.stats.markedPixels > hidden.stats.markedPixels, "a 3 mm margin covers more pixels");
  check(logic.UndoVisibility() && logic.IsObjectVisible(static_cast<std::size_t>(trunk)),
        "undo brings the tree back");
  return failures;
}

} // namespace segrc

extern "C"
{
  int segrc_module_interface_version()
  {
    return segrc::plugin::kInterfaceVersion;
  }
  segrc::plugin::Module* segrc_module_create()
  {
    return new segrc::SegmentedRayCastModule();
  }
  void segrc_module_destroy(segrc::plugin::Module* module)
  {
    delete module;
  }
  segrc::ModuleTesting* segrc_module_testing(segrc::plugin::Module* module)
  {
    return dynamic_cast<segrc::SegmentedRayCastModule*>(module);
  }
}
