#pragma once
/// @file vtkSegmentedRayCastRepresentation.h

#include <memory>

#include "SegmentedRayCastParaViewModule.h" // for the export macro
#include <vtkPVDataRepresentation.h>

class vtkMultiProcessController;

/**
 * @class vtkSegmentedRayCastRepresentation
 * @brief ParaView's representation of a SegmentedRayCast study: ray casting only through the
 * segmented objects of the study reader's image output, with this project's renderer.
 *
 * On each rank it renders that rank's piece (its slab of slices) and composes the frame with
 * the other ranks' through MPI (segrc::PieceRenderer over the global controller), so every rank
 * holds the frame one process would render; the render view then composites the ranks' windows
 * (IceT), which agree. The data never move to the client: the representation asks for
 * distributed rendering. One process (the builtin session) renders its whole study the same way.
 *
 * Interactive and still renders: ParaView's render view asks every rank for 5 frames a second
 * while the user moves (vtkPVRenderView::InteractiveRender) and for 0.002 at rest (StillRender).
 * The volume's allocated render time follows, so the mapper's frame budget casts a coarser grid
 * while the user moves and the full frame at rest, every rank the same grid (the ranks agree on
 * the image sample distance through the same exchange as the frame's pixels; see
 * vtkSegmentedRayCastMapper).
 *
 * Properties, as segrc_render's options: Mode (0 superficial, 1 deep, 2 block), Compositing
 * (0 MIP, 1 MinIP, 2 alpha), Sampling (0 stepped, 1 exact), DeepRays (0 span, 1 gated),
 * LabelMargin (mm),
 * TubeFactor, Window and Level, DepthCue, and the hidden label values and vessel subtrees.
 *
 * Window and level: while Window is 0 or less (the default), the data's window and level, as
 * the programs compute them (segrc::ComputeDataWindow: the 1st..99th percentile of the
 * intensities inside the drawn objects), over every rank's slices: each rank counts its owned
 * slices' samples, the counts are summed over the ranks, so every rank gets the window one
 * process would. A Window above 0 overrides it, with Level.
 */
class SEGMENTEDRAYCASTPARAVIEW_EXPORT vtkSegmentedRayCastRepresentation
  : public vtkPVDataRepresentation
{
public:
  static vtkSegmentedRayCastRepresentation* New();
  vtkTypeMacro(vtkSegmentedRayCastRepresentation, vtkPVDataRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request,
                         vtkInformation* inInfo,
                         vtkInformation* outInfo) override;
  void SetVisibility(bool visible) override;

  void SetMode(int mode);
  void SetCompositing(int compositing);
  void SetSampling(int sampling);
  /// Deep mode's rays: 0 span, 1 gated (DisplayState::deepRays).
  void SetDeepRays(int rays);
  void SetLabelMargin(double mm);
  void SetTubeFactor(double factor);
  void SetWindow(double window);
  void SetLevel(double level);
  void SetDepthCue(int on);
  /// DisplayState::tint (0 grey .. 1).
  void SetTint(double tint);
  ///@{
  /// Label values whose objects are hidden, and tube ids whose subtrees are hidden.
  void AddHiddenLabel(int label);
  void ClearHiddenLabels();
  void AddHiddenSubtree(int tubeId);
  void ClearHiddenSubtrees();
  ///@}
  ///@{
  /// The data's window and level (reduced over the ranks) when the data last arrived; 0 and 0
  /// before that or when this rank has no piece.
  double GetDataWindow();
  double GetDataLevel();
  ///@}
  /// Objects drawn in the last frame's pixels (for tests): marked pixels, or -1 before a frame.
  vtkIdType GetLastMarkedPixels();
  ///@{
  /// The mapper's frame budget (vtkSegmentedRayCastMapper's properties of these names): on by
  /// default, from 1 to 10 viewport pixels a ray.
  void SetAutoAdjustSampleDistances(int on);
  void SetMinimumImageSampleDistance(double k);
  void SetMaximumImageSampleDistance(double k);
  /// Viewport pixels a ray in the last frame (for tests): 1 after a still render, 0 before any.
  double GetLastImageSampleDistance();
  ///@}

protected:
  vtkSegmentedRayCastRepresentation();
  ~vtkSegmentedRayCastRepresentation() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;

private:
  vtkSegmentedRayCastRepresentation(const vtkSegmentedRayCastRepresentation&) = delete;
  void operator=(const vtkSegmentedRayCastRepresentation&) = delete;
  void ApplyVisibility();
  void ApplyDisplay();
  void ComputeDataWindow(vtkMultiProcessController* controller);

  struct Internals;
  std::unique_ptr<Internals> Internal;
};
