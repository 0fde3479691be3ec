#include "SegmentedRayCastModule.h"

#include <cmath>
#include <ostream>
#include <sstream>
#include <string>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>

#include "StandardViews.h"
#include "vtkSegmentedRayCastDilationWidget.h"
#include "vtkSegmentedRayCastMapper.h"
#include "vtkSegmentedRayCastPanelWidget.h"

namespace segrc
{

SegmentedRayCastModule::SegmentedRayCastModule()
  : mapper_(vtkSmartPointer<vtkSegmentedRayCastMapper>::New())
  , volume_(vtkSmartPointer<vtkVolume>::New())
  , margin_(vtkSmartPointer<vtkSegmentedRayCastDilationWidget>::New())
  , factor_(vtkSmartPointer<vtkSegmentedRayCastDilationWidget>::New())
  , panel_(vtkSmartPointer<vtkSegmentedRayCastPanelWidget>::New())
  , callback_(vtkSmartPointer<vtkCallbackCommand>::New())
{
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
                                 vtkSegmentedRayCastPanelWidget::HoverEvent })
  {
    panel_->AddObserver(e, callback_);
  }
  margin_->AddObserver(vtkCommand::InteractionEvent, callback_);
  factor_->AddObserver(vtkCommand::InteractionEvent, callback_);
  panel_->SetShortcuts(Shortcuts());
  logicObserver_ =
    logic_.AddObserver([this](SegmentedRayCastLogic::Change c) { OnLogicChange(c); });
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
         "  d                 superficial / deep\n"
         "  c                 MIP -> MinIP -> alpha\n"
         "  + / -             label margin +/- 0.5 mm\n"
         "  a                 show all\n"
         "  u                 undo the last hide / show\n"
         "  h                 this help\n"
         "  drag              rotate (r resets the camera)\n";
}

vtkObject* SegmentedRayCastModule::ViewerObject(const char* role)
{
  const std::string r = role ? role : "";
  if (r == "mapper")
    return mapper_;
  if (r == "panel")
    return panel_;
  if (r == "margin-slider")
    return margin_;
  if (r == "factor-slider")
    return factor_;
  return nullptr;
}

void SegmentedRayCastModule::AddToViewer(vtkRenderer* renderer,
                                         vtkRenderWindowInteractor* interactor)
{
  RemoveFromViewer();
  renderer_ = renderer;
  interactor_ = interactor;
  renderer_->AddVolume(volume_);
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
  if (logic_.HasStudy())
  {
    OnLogicChange(SegmentedRayCastLogic::Change::Study);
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
  if (!logic_.HasStudy() || syncing_)
  {
    return;
  }
  using Panel = vtkSegmentedRayCastPanelWidget;
  if (event == vtkCommand::InteractionEvent)
  {
    if (caller == margin_.GetPointer())
      logic_.SetLabelMargin(std::max(0.0, margin_->GetValue()));
    else
      logic_.SetTubeFactor(std::max(0.05, factor_->GetValue()));
    return;
  }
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
      break;
    }
    case Panel::ToggleModeEvent:
      logic_.ToggleMode();
      break;
    case Panel::CycleCompositingEvent:
      logic_.CycleCompositing();
      break;
    case Panel::ShowAllEvent:
      logic_.ShowAll();
      break;
    case Panel::UndoEvent:
      logic_.UndoVisibility();
      break;
    case Panel::MarginStepEvent:
      logic_.SetLabelMargin(
        std::clamp(logic_.GetLabelMargin() + *static_cast<double*>(callData), 0.0, 10.0));
      break;
    case Panel::PickEvent:
    {
      const int* p = static_cast<int*>(callData);
      logic_.HidePicked(mapper_->PickDisplay(p[0], p[1]));
      break;
    }
    case Panel::HoverEvent:
    {
      const int* p = static_cast<int*>(callData);
      const std::string text = logic_.Describe(mapper_->PickDisplay(p[0], p[1]));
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

void SegmentedRayCastModule::OnLogicChange(SegmentedRayCastLogic::Change change)
{
  if (change == SegmentedRayCastLogic::Change::Study)
  {
    mapper_->SetScene(&logic_.GetScene());
    if (renderer_)
    {
      renderer_->ResetCamera();
    }
  }
  Sync();
  Render();
}

void SegmentedRayCastModule::Sync()
{
  syncing_ = true;
  mapper_->SetRenderSettings(logic_.Settings(Camera()));
  mapper_->SetWindow(logic_.GetWindow());
  mapper_->SetLevel(logic_.GetLevel());
  margin_->SetValue(logic_.GetLabelMargin());
  factor_->SetValue(logic_.GetTubeFactor());
  // The list: label objects, then one entry per vessel tree (its root's subtree).
  const Scene& scene = logic_.GetScene();
  std::vector<vtkSegmentedRayCastPanelWidget::Entry> entries;
  entries_.clear();
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    const SceneObject& so = scene.Objects()[o];
    if (so.kind != ObjectKind::Label)
      continue;
    entries.push_back({ so.name, { so.color.r, so.color.g, so.color.b }, so.visible });
    entries_.push_back({ static_cast<int>(o), -1 });
  }
  for (const int root : scene.Tubes().Roots())
  {
    const SceneObject& so = scene.Object(static_cast<std::size_t>(scene.FindTubeObject(root)));
    const std::size_t size = scene.Tubes().Subtree(root).size();
    entries.push_back({ so.name + " (tree, " + std::to_string(size) + " tubes)",
                        { so.color.r, so.color.g, so.color.b },
                        scene.Tubes().IsSubtreeVisible(root) });
    entries_.push_back({ -1, root });
  }
  panel_->SetEntries(entries);
  std::ostringstream mode;
  mode.setf(std::ios::fixed);
  mode.precision(1);
  mode << (logic_.GetMode() == RenderMode::Deep ? "deep" : "superficial") << " | "
       << (logic_.GetCompositing() == Compositing::MaximumIntensity   ? "MIP"
           : logic_.GetCompositing() == Compositing::MinimumIntensity ? "MinIP"
                                                                      : "alpha")
       << " | margin " << logic_.GetLabelMargin() << " mm | tubes x" << logic_.GetTubeFactor()
       << "   (h: help)";
  panel_->SetModeText(mode.str());
  syncing_ = false;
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
  logic.LoadPhantom({ 96, 96, 48 });
  const Scene& scene = logic.GetScene();
  check(scene.Objects().size() == 10, "the phantom has 3 label objects and 7 tubes");
  const Camera camera = MakeStandardView(scene.Image().GetGrid(), StandardView::Anterior, 160, 160);
  const Frame first = segrc::Render(scene, logic.Settings(camera));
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
  const Frame hidden = segrc::Render(scene, logic.Settings(camera));
  bool anyTube = false;
  for (const std::int32_t o : hidden.object)
    anyTube =
      anyTube || (o >= 0 && scene.Object(static_cast<std::size_t>(o)).kind == ObjectKind::Tube);
  check(!anyTube, "clicking the trunk hides the whole vessel tree");
  logic.SetLabelMargin(3.0);
  const Frame dilated = segrc::Render(scene, logic.Settings(camera));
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
}
