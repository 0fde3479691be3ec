#include "vtkSegmentedRayCastPanelWidget.h"

#include "TextBoxes.h"

#include <algorithm>
#include <cstdlib>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

vtkStandardNewMacro(vtkSegmentedRayCastPanelWidget);

namespace
{
void Style(vtkTextActor* actor, int size)
{
  vtkTextProperty* p = actor->GetTextProperty();
  p->SetFontSize(size);
  p->SetFontFamilyToCourier();
  p->ShadowOff();
  actor->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
}

} // namespace

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::LegibleColor(const double in[3], double out[3])
{
  const double luminance = 0.299 * in[0] + 0.587 * in[1] + 0.114 * in[2];
  const double target = 0.55;
  const double t = luminance < target ? (target - luminance) / (1.0 - luminance) : 0.0;
  for (int k = 0; k < 3; ++k)
  {
    out[k] = in[k] + (1.0 - in[k]) * t;
  }
}

namespace
{

// An entry's text: its name in its (legible) colour on a dark backdrop, faded when hidden.
void ShowEntry(vtkTextActor* actor, const vtkSegmentedRayCastPanelWidget::Entry& e)
{
  const std::string text = (e.visible ? "[x] " : "[ ] ") + e.name;
  const char* now = actor->GetInput();
  if (!now || text != now)
  {
    actor->SetInput(text.c_str());
  }
  double color[3];
  vtkSegmentedRayCastPanelWidget::LegibleColor(e.color, color);
  vtkTextProperty* p = actor->GetTextProperty();
  p->SetColor(color);
  p->SetOpacity(e.visible ? 1.0 : 0.5);
  p->SetBackgroundColor(0.0, 0.0, 0.0);
  p->SetBackgroundOpacity(0.6);
}
} // namespace

//----------------------------------------------------------------------------
vtkSegmentedRayCastPanelWidget::vtkSegmentedRayCastPanelWidget()
{
  this->EventCallbackCommand->SetCallback(vtkSegmentedRayCastPanelWidget::ProcessEvents);
  // Before the interactor style, so clicks on the panel can be consumed.
  this->Priority = 1.0f;
  Style(this->Mode, 14);
  Style(this->Readout, 13);
  Style(this->Help, 15);
  this->Mode->GetTextProperty()->SetColor(1.0, 1.0, 0.6);
  this->Mode->SetPosition(0.02, 0.95);
  this->Readout->SetPosition(0.02, 0.02);
  this->Help->SetPosition(0.25, 0.35);
  this->Help->GetTextProperty()->SetBackgroundColor(0.1, 0.1, 0.1);
  this->Help->GetTextProperty()->SetBackgroundOpacity(0.85);
  this->Help->SetVisibility(0);
  Style(this->Pager, 13);
  this->Pager->GetTextProperty()->SetColor(0.8, 0.8, 0.8);
  this->Pager->GetTextProperty()->SetBackgroundColor(0.0, 0.0, 0.0);
  this->Pager->GetTextProperty()->SetBackgroundOpacity(0.6);
}

//----------------------------------------------------------------------------
vtkSegmentedRayCastPanelWidget::~vtkSegmentedRayCastPanelWidget() = default;

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::SetEntries(const std::vector<Entry>& entries)
{
  if (entries.size() == this->EntryActors.size())
  {
    // The same list with other states (a hide, a show): update the texts in place.
    for (std::size_t i = 0; i < entries.size(); ++i)
    {
      ShowEntry(this->EntryActors[i], entries[i]);
    }
    this->Modified();
    return;
  }
  this->RemoveActors();
  this->EntryActors.clear();
  for (const Entry& e : entries)
  {
    auto actor = vtkSmartPointer<vtkTextActor>::New();
    Style(actor, 13);
    ShowEntry(actor, e);
    this->EntryActors.push_back(actor);
  }
  this->Layout();
  this->AddActors();
  this->Modified();
}

//----------------------------------------------------------------------------
int vtkSegmentedRayCastPanelWidget::GetNumberOfPages() const
{
  const int n = static_cast<int>(this->EntryActors.size());
  return std::max(1, (n + kEntriesPerPage - 1) / kEntriesPerPage);
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::SetPage(int page)
{
  const int clamped = std::clamp(page, 0, this->GetNumberOfPages() - 1);
  if (clamped != this->Page)
  {
    this->Page = clamped;
    this->Layout();
    this->Modified();
  }
}

//----------------------------------------------------------------------------
int vtkSegmentedRayCastPanelWidget::GetPageOfEntry(int entry) const
{
  return entry / kEntriesPerPage;
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::Layout()
{
  // Top-left column under the mode line, one page of entries at a fixed spacing (a list of
  // hundreds stays readable); a pager line under it when there is more than one page.
  const int pages = this->GetNumberOfPages();
  this->Page = std::clamp(this->Page, 0, pages - 1);
  const std::size_t first = static_cast<std::size_t>(this->Page * kEntriesPerPage);
  int row = 0;
  for (std::size_t i = 0; i < this->EntryActors.size(); ++i)
  {
    const bool shown = i >= first && i < first + kEntriesPerPage;
    this->EntryActors[i]->SetVisibility(shown ? 1 : 0);
    if (shown)
    {
      this->EntryActors[i]->SetPosition(0.02, 0.90 - 0.035 * row++);
    }
  }
  if (pages > 1)
  {
    const std::string text =
      "page " + std::to_string(this->Page + 1) + "/" + std::to_string(pages) + " of " +
      std::to_string(this->EntryActors.size()) + " entries: click or [ ] to turn";
    this->Pager->SetInput(text.c_str());
    this->Pager->SetPosition(0.02, 0.90 - 0.035 * row);
    this->Pager->SetVisibility(1);
  }
  else
  {
    this->Pager->SetInput("");
    this->Pager->SetVisibility(0);
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::SetModeText(const std::string& text)
{
  const char* now = this->Mode->GetInput();
  if (!now || text != now)
  {
    this->Mode->SetInput(text.c_str());
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::SetReadout(const std::string& text)
{
  this->Readout->SetInput(text.c_str());
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastPanelWidget::GetModeText() const
{
  const char* text = const_cast<vtkTextActor*>(this->Mode.GetPointer())->GetInput();
  return text ? text : "";
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastPanelWidget::GetReadout() const
{
  const char* text = const_cast<vtkTextActor*>(this->Readout.GetPointer())->GetInput();
  return text ? text : "";
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::SetShortcuts(const std::string& text)
{
  this->Help->SetInput(text.c_str());
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastPanelWidget::GetHelpVisible() const
{
  return const_cast<vtkTextActor*>(this->Help.GetPointer())->GetVisibility() != 0;
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::SetHelpVisible(bool visible)
{
  this->Help->SetVisibility(visible ? 1 : 0);
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::AddActors()
{
  if (!this->Enabled || !this->CurrentRenderer)
  {
    return;
  }
  for (auto& actor : this->EntryActors)
  {
    this->CurrentRenderer->AddActor2D(actor);
  }
  this->CurrentRenderer->AddActor2D(this->Mode);
  this->CurrentRenderer->AddActor2D(this->Readout);
  this->CurrentRenderer->AddActor2D(this->Pager);
  this->CurrentRenderer->AddActor2D(this->Help);
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::RemoveActors()
{
  if (!this->CurrentRenderer)
  {
    return;
  }
  for (auto& actor : this->EntryActors)
  {
    this->CurrentRenderer->RemoveActor2D(actor);
  }
  this->CurrentRenderer->RemoveActor2D(this->Mode);
  this->CurrentRenderer->RemoveActor2D(this->Readout);
  this->CurrentRenderer->RemoveActor2D(this->Pager);
  this->CurrentRenderer->RemoveActor2D(this->Help);
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::SetEnabled(int enabling)
{
  if (!this->Interactor)
  {
    vtkErrorMacro(<< "the panel needs an interactor before it is enabled");
    return;
  }
  if (enabling && !this->Enabled)
  {
    if (!this->CurrentRenderer)
    {
      this->SetCurrentRenderer(this->Interactor->FindPokedRenderer(0, 0));
    }
    this->Enabled = 1;
    for (const unsigned long event : { vtkCommand::LeftButtonPressEvent,
                                       vtkCommand::LeftButtonReleaseEvent,
                                       vtkCommand::MouseMoveEvent,
                                       vtkCommand::KeyPressEvent })
    {
      this->Interactor->AddObserver(event, this->EventCallbackCommand, this->Priority);
    }
    // Interactor styles grab the mouse focus when a button goes down, so the release may never
    // reach us; the style's end of interaction marks it instead.
    this->InteractorStyle = this->Interactor->GetInteractorStyle();
    if (this->InteractorStyle)
    {
      this->InteractorStyle->AddObserver(
        vtkCommand::EndInteractionEvent, this->EventCallbackCommand, this->Priority);
    }
    this->AddActors();
    this->InvokeEvent(vtkCommand::EnableEvent, nullptr);
  }
  else if (!enabling && this->Enabled)
  {
    this->Enabled = 0;
    this->Interactor->RemoveObserver(this->EventCallbackCommand);
    if (this->InteractorStyle)
    {
      this->InteractorStyle->RemoveObserver(this->EventCallbackCommand);
      this->InteractorStyle = nullptr;
    }
    this->RemoveActors();
    this->InvokeEvent(vtkCommand::DisableEvent, nullptr);
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::ProcessEvents(vtkObject*,
                                                   unsigned long event,
                                                   void* clientData,
                                                   void*)
{
  auto* self = static_cast<vtkSegmentedRayCastPanelWidget*>(clientData);
  switch (event)
  {
    case vtkCommand::LeftButtonPressEvent:
      self->OnLeftPress();
      break;
    case vtkCommand::LeftButtonReleaseEvent:
    case vtkCommand::EndInteractionEvent:
      self->OnLeftRelease();
      break;
    case vtkCommand::MouseMoveEvent:
      self->OnMouseMove();
      break;
    case vtkCommand::KeyPressEvent:
      self->OnKey();
      break;
    default:
      break;
  }
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastPanelWidget::DisplayBox(vtkTextActor* actor, double box[4])
{
  return segrc::widgets::TextDisplayBox(this->CurrentRenderer, actor, box);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastPanelWidget::Hits(vtkTextActor* actor, int x, int y)
{
  double box[4];
  return this->DisplayBox(actor, box) && x >= box[0] && x <= box[1] && y >= box[2] && y <= box[3];
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastPanelWidget::Centre(vtkTextActor* actor, int position[2])
{
  double box[4];
  if (!this->DisplayBox(actor, box))
  {
    return false;
  }
  position[0] = static_cast<int>(0.5 * (box[0] + box[1]));
  position[1] = static_cast<int>(0.5 * (box[2] + box[3]));
  return true;
}

//----------------------------------------------------------------------------
int vtkSegmentedRayCastPanelWidget::EntryAt(int x, int y)
{
  for (std::size_t i = 0; i < this->EntryActors.size(); ++i)
  {
    if (this->EntryActors[i]->GetVisibility() && this->Hits(this->EntryActors[i], x, y))
    {
      return static_cast<int>(i);
    }
  }
  return -1;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastPanelWidget::GetEntryDisplayPosition(int entry, int position[2])
{
  return entry >= 0 && entry < static_cast<int>(this->EntryActors.size()) &&
         this->EntryActors[static_cast<std::size_t>(entry)]->GetVisibility() &&
         this->Centre(this->EntryActors[static_cast<std::size_t>(entry)], position);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastPanelWidget::GetPagerDisplayPosition(int position[2])
{
  return this->Pager->GetVisibility() && this->Centre(this->Pager, position);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastPanelWidget::GetModeDisplayPosition(int position[2])
{
  return this->Centre(this->Mode, position);
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::OnLeftPress()
{
  int* p = this->Interactor->GetEventPosition();
  this->PressPosition[0] = p[0];
  this->PressPosition[1] = p[1];
  this->Pressed = true;
  this->PressConsumed = false;
  int entry = this->EntryAt(p[0], p[1]);
  if (entry >= 0)
  {
    this->PressConsumed = true;
    this->InvokeEvent(ToggleObjectEvent, &entry);
  }
  else if (this->Hits(this->Mode, p[0], p[1]))
  {
    this->PressConsumed = true;
    this->InvokeEvent(ToggleModeEvent, nullptr);
  }
  else if (this->Pager->GetVisibility() && this->Hits(this->Pager, p[0], p[1]))
  {
    this->PressConsumed = true;
    this->SetPage((this->Page + 1) % this->GetNumberOfPages());
  }
  if (this->PressConsumed)
  {
    this->EventCallbackCommand->SetAbortFlag(1);
    this->Interactor->Render();
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::OnLeftRelease()
{
  if (!this->Pressed)
  {
    return;
  }
  this->Pressed = false;
  int* p = this->Interactor->GetEventPosition();
  // A click, not the end of a drag: the picture under it is picked.
  if (!this->PressConsumed && std::abs(p[0] - this->PressPosition[0]) <= 2 &&
      std::abs(p[1] - this->PressPosition[1]) <= 2)
  {
    int position[2] = { p[0], p[1] };
    this->InvokeEvent(PickEvent, position);
    this->Interactor->Render();
  }
  if (this->PressConsumed)
  {
    this->EventCallbackCommand->SetAbortFlag(1);
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::OnMouseMove()
{
  int* p = this->Interactor->GetEventPosition();
  int position[2] = { p[0], p[1] };
  this->InvokeEvent(HoverEvent, position);
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastPanelWidget::OnKey()
{
  const char key = this->Interactor->GetKeyCode();
  double step = 0.0;
  switch (key)
  {
    case 'd':
      this->InvokeEvent(ToggleModeEvent, nullptr);
      break;
    case 'c':
      this->InvokeEvent(CycleCompositingEvent, nullptr);
      break;
    case 'x':
      this->InvokeEvent(ToggleSamplingEvent, nullptr);
      break;
    case 'g':
      this->InvokeEvent(ToggleDeepRaysEvent, nullptr);
      break;
    case 'z':
      this->InvokeEvent(ToggleDepthCueEvent, nullptr);
      break;
    case 't':
      this->InvokeEvent(CycleTintEvent, nullptr);
      break;
    case 'm':
      this->InvokeEvent(ToggleShowMarginEvent, nullptr);
      break;
    case 'a':
      this->InvokeEvent(ShowAllEvent, nullptr);
      break;
    case 'u':
      this->InvokeEvent(UndoEvent, nullptr);
      break;
    case '+':
    case '=':
      step = 0.5;
      this->InvokeEvent(MarginStepEvent, &step);
      break;
    case '-':
      step = -0.5;
      this->InvokeEvent(MarginStepEvent, &step);
      break;
    case 'h':
      this->SetHelpVisible(!this->GetHelpVisible());
      break;
    case '[':
      this->SetPage(this->Page - 1);
      break;
    case ']':
      this->SetPage(this->Page + 1);
      break;
    case 'f':
    {
      int* p = this->Interactor->GetEventPosition();
      int position[2] = { p[0], p[1] };
      this->InvokeEvent(FrameEvent, position);
      break;
    }
    case 'r':
      this->InvokeEvent(ResetViewEvent, nullptr);
      break;
    default:
      return; // not ours: let the style have it
  }
  this->EventCallbackCommand->SetAbortFlag(1);
  this->Interactor->Render();
}
