#pragma once
/// @file vtkSegmentedRayCastDilationWidget.h

#include <string>

#include <vtkSliderWidget.h>

#include "segrc_widgets_export.h"

/**
 * @class vtkSegmentedRayCastDilationWidget
 * @brief A slider in the render window for a dilation: the label margin in mm or the tube
 * radius factor. It fires vtkCommand::InteractionEvent while it is dragged (live) and
 * EndInteractionEvent when released; GetValue() is the value. As every vtkSliderWidget, it puts
 * the render window at the interactor's DesiredUpdateRate when grabbed and back at its
 * StillUpdateRate when released, and renders then: the frames of a drag are the mapper's
 * interactive ones (vtkSegmentedRayCastMapper's frame budget) and the release renders the still,
 * full frame.
 *
 * Built on vtkSliderWidget with a 2-D representation placed along the bottom (margin) or just
 * above it (factor), in normalized viewport coordinates.
 * @sa vtkSliderWidget, vtkSliderRepresentation2D
 */
class SEGRC_WIDGETS_EXPORT vtkSegmentedRayCastDilationWidget : public vtkSliderWidget
{
public:
  static vtkSegmentedRayCastDilationWidget* New();
  vtkTypeMacro(vtkSegmentedRayCastDilationWidget, vtkSliderWidget);

  enum Quantity
  {
    LabelMargin, ///< 0 .. DisplayLimits::kSliderMarginMm
    TubeFactor   ///< DisplayLimits::kSliderFactorLow .. kSliderFactorHigh
  };
  /// Sets the title, range and place of the slider for the quantity.
  void SetQuantity(Quantity quantity);
  Quantity GetQuantity() const { return this->Which; }

  double GetValue();
  void SetValue(double value);
  /// Display position (pixels) of the slider's handle, for scripted interaction.
  void GetHandleDisplayPosition(int position[2]);
  /// Display position of the point on the track for a value.
  void GetTrackDisplayPosition(double value, int position[2]);

protected:
  vtkSegmentedRayCastDilationWidget();
  ~vtkSegmentedRayCastDilationWidget() override = default;

private:
  vtkSegmentedRayCastDilationWidget(const vtkSegmentedRayCastDilationWidget&) = delete;
  void operator=(const vtkSegmentedRayCastDilationWidget&) = delete;
  Quantity Which = LabelMargin;
};
