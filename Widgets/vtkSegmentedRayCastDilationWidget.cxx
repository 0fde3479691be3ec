#include "vtkSegmentedRayCastDilationWidget.h"

#include <cmath>

#include <vtkCoordinate.h>
#include <vtkObjectFactory.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkSliderRepresentation2D.h>
#include <vtkTextProperty.h>

#include "DisplayState.h"

vtkStandardNewMacro(vtkSegmentedRayCastDilationWidget);

//----------------------------------------------------------------------------
vtkSegmentedRayCastDilationWidget::vtkSegmentedRayCastDilationWidget()
{
  vtkSliderRepresentation2D* rep = vtkSliderRepresentation2D::New();
  rep->GetPoint1Coordinate()->SetCoordinateSystemToNormalizedViewport();
  rep->GetPoint2Coordinate()->SetCoordinateSystemToNormalizedViewport();
  rep->SetSliderLength(0.02);
  rep->SetSliderWidth(0.03);
  rep->SetEndCapLength(0.01);
  rep->SetTubeWidth(0.006);
  rep->GetTitleProperty()->SetFontSize(14);
  rep->GetTitleProperty()->ShadowOff();
  rep->GetTitleProperty()->BoldOff();
  rep->GetLabelProperty()->ShadowOff();
  rep->SetLabelFormat("%.1f");
  this->SetRepresentation(rep);
  rep->Delete();
  // Jump to a clicked point of the track rather than stepping towards it.
  this->SetAnimationModeToJump();
  this->SetQuantity(LabelMargin);
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastDilationWidget::SetQuantity(Quantity quantity)
{
  this->Which = quantity;
  auto* rep = vtkSliderRepresentation2D::SafeDownCast(this->WidgetRep);
  const double y = quantity == LabelMargin ? 0.10 : 0.21;
  rep->GetPoint1Coordinate()->SetValue(0.55, y);
  rep->GetPoint2Coordinate()->SetValue(0.95, y);
  if (quantity == LabelMargin)
  {
    rep->SetTitleText("label margin (mm)");
    // The track spans the useful part of the allowed range (segrc::DisplayLimits); the keys and
    // scripts reach the rest.
    rep->SetMinimumValue(0.0);
    rep->SetMaximumValue(segrc::DisplayLimits::kSliderMarginMm);
    rep->SetValue(0.0);
  }
  else
  {
    rep->SetTitleText("tube radius factor");
    rep->SetMinimumValue(segrc::DisplayLimits::kSliderFactorLow);
    rep->SetMaximumValue(segrc::DisplayLimits::kSliderFactorHigh);
    rep->SetValue(1.0);
  }
  this->Modified();
}

//----------------------------------------------------------------------------
double vtkSegmentedRayCastDilationWidget::GetValue()
{
  return vtkSliderRepresentation2D::SafeDownCast(this->WidgetRep)->GetValue();
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastDilationWidget::SetValue(double value)
{
  vtkSliderRepresentation2D::SafeDownCast(this->WidgetRep)->SetValue(value);
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastDilationWidget::GetTrackDisplayPosition(double value, int position[2])
{
  // The representation's own geometry (vtkSliderRepresentation2D): along the line from Point1 to
  // Point2, in units of the viewport width, the knob's centre for t in [0, 1] lies at
  // -X + cap + knob/2 + t (2X - 2 cap - knob) from the middle, with X half the line's length.
  auto* rep = vtkSliderRepresentation2D::SafeDownCast(this->WidgetRep);
  vtkRenderer* renderer = this->CurrentRenderer ? this->CurrentRenderer : this->DefaultRenderer;
  const int* p1 = rep->GetPoint1Coordinate()->GetComputedDisplayValue(renderer);
  const double a[2] = { static_cast<double>(p1[0]), static_cast<double>(p1[1]) };
  const int* p2 = rep->GetPoint2Coordinate()->GetComputedDisplayValue(renderer);
  const double b[2] = { static_cast<double>(p2[0]), static_cast<double>(p2[1]) };
  const double width = renderer->GetSize()[0];
  const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
  const double halfX = 0.5 * length / width;
  const double cap = rep->GetEndCapLength();
  const double knob = rep->GetSliderLength();
  const double t =
    (value - rep->GetMinimumValue()) / (rep->GetMaximumValue() - rep->GetMinimumValue());
  const double along = (-halfX + cap + 0.5 * knob + t * (2.0 * halfX - 2.0 * cap - knob)) * width;
  const double ux = (b[0] - a[0]) / length;
  const double uy = (b[1] - a[1]) / length;
  position[0] = static_cast<int>(std::lround(0.5 * (a[0] + b[0]) + along * ux));
  position[1] = static_cast<int>(std::lround(0.5 * (a[1] + b[1]) + along * uy));
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastDilationWidget::GetHandleDisplayPosition(int position[2])
{
  this->GetTrackDisplayPosition(this->GetValue(), position);
}
