#pragma once
// Private to the widgets: where a text actor lies on the screen, for clicks on texts.

#include <vtkCoordinate.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>

namespace segrc::widgets
{

/// The display box (pixels: x0, x1, y0, y1) of a text actor that shows text in `renderer`; false
/// when there is no renderer or nothing to show. The actor's own box is relative to its
/// position, so it is made absolute here.
inline bool TextDisplayBox(vtkRenderer* renderer, vtkTextActor* actor, double box[4])
{
  if (!renderer || !actor->GetInput() || !*actor->GetInput())
  {
    return false;
  }
  actor->GetBoundingBox(renderer, box);
  const double* origin = actor->GetPositionCoordinate()->GetComputedDoubleDisplayValue(renderer);
  box[0] += origin[0];
  box[1] += origin[0];
  box[2] += origin[1];
  box[3] += origin[1];
  return true;
}

} // namespace segrc::widgets
