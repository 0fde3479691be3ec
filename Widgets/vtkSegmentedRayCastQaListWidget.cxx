#include "vtkSegmentedRayCastQaListWidget.h"

#include "TextBoxes.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

vtkStandardNewMacro(vtkSegmentedRayCastQaListWidget);

namespace
{
void Style(vtkTextActor* actor, int size)
{
  vtkTextProperty* p = actor->GetTextProperty();
  p->SetFontSize(size);
  p->SetFontFamilyToCourier();
  p->ShadowOff();
  p->SetJustificationToRight();
  p->SetBackgroundColor(0.0, 0.0, 0.0);
  p->SetBackgroundOpacity(0.6);
  actor->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
}
} // namespace

//----------------------------------------------------------------------------
vtkSegmentedRayCastQaListWidget::vtkSegmentedRayCastQaListWidget()
{
  this->EventCallbackCommand->SetCallback(vtkSegmentedRayCastQaListWidget::ProcessEvents);
  // Before the interactor style (and with the panel), so its keys and clicks can be consumed.
  this->Priority = 1.0f;
  Style(this->Title, 14);
  this->Title->GetTextProperty()->SetColor(1.0, 1.0, 0.6);
  this->Title->SetVisibility(0);
}

//----------------------------------------------------------------------------
vtkSegmentedRayCastQaListWidget::~vtkSegmentedRayCastQaListWidget() = default;

//----------------------------------------------------------------------------
void vtkSegmentedRayCastQaListWidget::SetTitle(const std::string& title)
{
  this->Title->SetInput(title.c_str());
  this->Modified();
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastQaListWidget::SetLines(const std::vector<std::string>& lines)
{
  this->RemoveActors();
  this->Lines.clear();
  for (const std::string& text : lines)
  {
    auto actor = vtkSmartPointer<vtkTextActor>::New();
    Style(actor, 13);
    actor->SetInput(text.c_str());
    this->Lines.push_back(actor);
  }
  this->Selected = -1;
  this->Layout();
  this->AddActors();
  this->Modified();
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastQaListWidget::GetLine(int line) const
{
  if (line < 0 || line >= this->GetNumberOfLines())
  {
    return "";
  }
  const char* text = this->Lines[static_cast<std::size_t>(line)]->GetInput();
  return text ? text : "";
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastQaListWidget::SetSelected(int line)
{
  this->Selected = line >= 0 && line < this->GetNumberOfLines() ? line : -1;
  this->Layout();
  this->Modified();
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastQaListWidget::SetListVisible(bool visible)
{
  this->Visible = visible;
  this->Layout();
  this->Modified();
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastQaListWidget::Layout()
{
  // Top-right column: the title, then the lines, the selected one in yellow on grey.
  this->Title->SetVisibility(this->Visible ? 1 : 0);
  this->Title->SetPosition(0.98, 0.95);
  for (std::size_t i = 0; i < this->Lines.size(); ++i)
  {
    vtkTextActor* a = this->Lines[i];
    a->SetVisibility(this->Visible ? 1 : 0);
    a->SetPosition(0.98, 0.91 - 0.035 * static_cast<double>(i));
    const bool selected = static_cast<int>(i) == this->Selected;
    a->GetTextProperty()->SetColor(
      selected ? 1.0 : 0.9, selected ? 0.9 : 0.9, selected ? 0.2 : 0.9);
    a->GetTextProperty()->SetBackgroundColor(
      selected ? 0.3 : 0.0, selected ? 0.3 : 0.0, selected ? 0.3 : 0.0);
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastQaListWidget::AddActors()
{
  if (!this->Enabled || !this->CurrentRenderer)
  {
    return;
  }
  this->CurrentRenderer->AddActor2D(this->Title);
  for (auto& actor : this->Lines)
  {
    this->CurrentRenderer->AddActor2D(actor);
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastQaListWidget::RemoveActors()
{
  if (!this->CurrentRenderer)
  {
    return;
  }
  this->CurrentRenderer->RemoveActor2D(this->Title);
  for (auto& actor : this->Lines)
  {
    this->CurrentRenderer->RemoveActor2D(actor);
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastQaListWidget::SetEnabled(int enabling)
{
  if (!this->Interactor)
  {
    return;
  }
  if (enabling && !this->Enabled)
  {
    if (!this->CurrentRenderer)
    {
      this->SetCurrentRenderer(this->Interactor->FindPokedRenderer(0, 0));
    }
    this->Enabled = 1;
    this->Interactor->AddObserver(
      vtkCommand::LeftButtonPressEvent, this->EventCallbackCommand, this->Priority);
    this->Interactor->AddObserver(
      vtkCommand::KeyPressEvent, this->EventCallbackCommand, this->Priority);
    this->AddActors();
    this->InvokeEvent(vtkCommand::EnableEvent, nullptr);
  }
  else if (!enabling && this->Enabled)
  {
    this->Enabled = 0;
    this->Interactor->RemoveObserver(this->EventCallbackCommand);
    this->RemoveActors();
    this->InvokeEvent(vtkCommand::DisableEvent, nullptr);
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastQaListWidget::ProcessEvents(vtkObject*,
                                                    unsigned long event,
                                                    void* clientData,
                                                    void*)
{
  auto* self = static_cast<vtkSegmentedRayCastQaListWidget*>(clientData);
  if (event == vtkCommand::LeftButtonPressEvent)
  {
    self->OnLeftPress();
  }
  else if (event == vtkCommand::KeyPressEvent)
  {
    self->OnKey();
  }
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastQaListWidget::DisplayBox(vtkTextActor* actor, double box[4])
{
  return actor->GetVisibility() &&
         segrc::widgets::TextDisplayBox(this->CurrentRenderer, actor, box);
}

//----------------------------------------------------------------------------
int vtkSegmentedRayCastQaListWidget::LineAt(int x, int y)
{
  for (std::size_t i = 0; i < this->Lines.size(); ++i)
  {
    double box[4];
    if (this->DisplayBox(this->Lines[i], box) && x >= box[0] && x <= box[1] && y >= box[2] &&
        y <= box[3])
    {
      return static_cast<int>(i);
    }
  }
  return -1;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastQaListWidget::GetLineDisplayPosition(int line, int position[2])
{
  double box[4];
  if (line < 0 || line >= this->GetNumberOfLines() ||
      !this->DisplayBox(this->Lines[static_cast<std::size_t>(line)], box))
  {
    return false;
  }
  position[0] = static_cast<int>(0.5 * (box[0] + box[1]));
  position[1] = static_cast<int>(0.5 * (box[2] + box[3]));
  return true;
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastQaListWidget::OnLeftPress()
{
  if (!this->Visible)
  {
    return;
  }
  int* p = this->Interactor->GetEventPosition();
  int line = this->LineAt(p[0], p[1]);
  if (line >= 0)
  {
    this->InvokeEvent(SelectEvent, &line);
    this->EventCallbackCommand->SetAbortFlag(1);
    this->Interactor->Render();
  }
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastQaListWidget::OnKey()
{
  switch (this->Interactor->GetKeyCode())
  {
    case 'v':
      this->InvokeEvent(ToggleListEvent, nullptr);
      break;
    case 'n':
    {
      if (!this->Visible || this->Lines.empty())
      {
        return;
      }
      int line = (this->Selected + 1) % this->GetNumberOfLines();
      this->InvokeEvent(SelectEvent, &line);
      break;
    }
    case 'o':
      this->InvokeEvent(ExportEvent, nullptr);
      break;
    default:
      return; // not ours
  }
  this->EventCallbackCommand->SetAbortFlag(1);
  this->Interactor->Render();
}
