#include "vtkSegmentedRayCastRepresentation.h"

#include <algorithm>
#include <set>
#include <sstream>

#include <vtkCommunicator.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkObjectFactory.h>
#include <vtkPVRenderView.h>
#include <vtkPVView.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>

#include <segrc/DataWindow.h>

#include "vtkSegmentedRayCastMapper.h"
#include "vtkSegmentedRayCastPieces.h"

namespace
{
// segrc::ComputeBlockWindow over every rank's slices [begin, end) of `scene`: the rows along z
// cross the slabs, so their extremes are reduced over the ranks and counted once (rank 0); the
// rows along x and y are each rank's own. Collective when `controller` has several processes.
segrc::DataWindow BlockWindowOverRanks(const segrc::Scene& scene,
                                       segrc::Compositing compositing,
                                       segrc::Volume::Range range,
                                       int begin,
                                       int end,
                                       vtkMultiProcessController* controller)
{
  std::vector<float> columns;
  std::vector<std::uint64_t> rows =
    segrc::CountBlockRows(scene, compositing, range, begin, end, columns);
  const bool split = controller && controller->GetNumberOfProcesses() > 1;
  if (split)
  {
    const bool minimum = compositing == segrc::Compositing::MinimumIntensity;
    std::vector<float> all(columns.size(), 0.0f);
    controller->AllReduce(columns.data(),
                          all.data(),
                          static_cast<vtkIdType>(columns.size()),
                          minimum ? vtkCommunicator::MIN_OP : vtkCommunicator::MAX_OP);
    columns.swap(all);
  }
  if (!split || controller->GetLocalProcessId() == 0)
  {
    segrc::CountBlockColumns(columns, range, rows);
  }
  if (split)
  {
    std::vector<std::uint64_t> total(rows.size(), 0);
    controller->AllReduce(
      rows.data(), total.data(), static_cast<vtkIdType>(rows.size()), vtkCommunicator::SUM_OP);
    rows.swap(total);
  }
  return segrc::BlockWindowFromCounts(rows, range);
}
} // namespace

vtkStandardNewMacro(vtkSegmentedRayCastRepresentation);

struct vtkSegmentedRayCastRepresentation::Internals
{
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkSegmentedRayCastMapper> Mapper;
  std::unique_ptr<segrc::pv::Piece> Piece;
  std::unique_ptr<segrc::pv::ControllerExchange> Exchange;
  segrc::DisplayState Display;
  std::set<int> HiddenLabels;
  std::set<int> HiddenSubtrees;
  double UserWindow = 0.0; // above 0: the user's window (with UserLevel) over the data's
  double UserLevel = 0.0;
  segrc::DataWindow Data;
  bool HasData = false;
  double Bounds[6] = { 0, -1, 0, -1, 0, -1 };
  double OwnedBounds[6] = { 0, -1, 0, -1, 0, -1 }; // this rank's slices' box
};

vtkSegmentedRayCastRepresentation::vtkSegmentedRayCastRepresentation()
  : Internal(new Internals)
{
  this->Internal->Volume->SetMapper(this->Internal->Mapper);
}

vtkSegmentedRayCastRepresentation::~vtkSegmentedRayCastRepresentation() = default;

void vtkSegmentedRayCastRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Display: " << segrc::FormatPanelLine(this->Internal->Display) << "\n";
}

int vtkSegmentedRayCastRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkSegmentedRayCastRepresentation::RequestData(vtkInformation* request,
                                                   vtkInformationVector** inputs,
                                                   vtkInformationVector* outputs)
{
  Internals& in = *this->Internal;
  in.Mapper->SetScene(nullptr);
  in.Mapper->SetPieces(nullptr, nullptr);
  in.Piece.reset();
  in.Exchange.reset();
  in.HasData = false;
  vtkImageData* image =
    inputs[0]->GetNumberOfInformationObjects() > 0 ? vtkImageData::GetData(inputs[0], 0) : nullptr;
  // The client of a pvserver holds no data; neither does a rank whose reader failed. Every rank
  // renders, and exchanges, only if every rank has its piece: one that could not read its slab
  // (a file another node cannot see) would leave the others waiting in the frame's reductions.
  // So the ranks first agree on the label objects of all their slices (the same list, so the
  // same object indices, everywhere), then on whether every piece was built.
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  std::vector<segrc::LabelObject> local;
  bool mine = image && image->GetPointData()->GetArray("Image");
  if (mine)
  {
    try
    {
      local = segrc::pv::ObjectsFromReader(image);
    }
    catch (const std::exception& e)
    {
      vtkErrorMacro("SegmentedRayCast: " << e.what());
      mine = false;
    }
  }
  const segrc::pv::Agreement agreed = segrc::pv::Agree(local, mine, controller);
  if (mine && agreed.everyRankHasItsPiece)
  {
    try
    {
      in.Piece = std::make_unique<segrc::pv::Piece>(
        segrc::pv::PieceFromReader(image, nullptr, &agreed.objects));
    }
    catch (const std::exception& e)
    {
      vtkErrorMacro("SegmentedRayCast: " << e.what());
    }
  }
  else if (mine)
  {
    vtkErrorMacro("SegmentedRayCast: a rank has no piece of the study; nothing is drawn");
  }
  if (mine && agreed.everyRankHasItsPiece && controller && controller->GetNumberOfProcesses() > 1)
  {
    const int built = in.Piece ? 1 : 0;
    int all = 0;
    controller->AllReduce(&built, &all, 1, vtkCommunicator::MIN_OP);
    if (all == 0)
    {
      vtkErrorMacro("SegmentedRayCast: a rank could not build its piece; nothing is drawn");
      in.Piece.reset();
    }
  }
  if (in.Piece)
  {
    const segrc::Slab& slab = in.Piece->slab;
    in.Mapper->SetScene(&in.Piece->scene);
    if (slab.ownedBegin > 0 || slab.ownedEnd < slab.whole.dims.z)
    {
      in.Exchange = std::make_unique<segrc::pv::ControllerExchange>(controller);
      in.Mapper->SetPieces(&in.Piece->slab, in.Exchange.get());
    }
    in.Mapper->GetBounds(in.Bounds);
    image->GetBounds(in.OwnedBounds);
    this->ApplyVisibility();
    // Collective: every rank has its piece here (the reductions above agreed on it).
    this->ComputeDataWindow(controller);
    this->ApplyDisplay();
  }
  return this->Superclass::RequestData(request, inputs, outputs);
}

int vtkSegmentedRayCastRepresentation::ProcessViewRequest(vtkInformationRequestKey* request,
                                                          vtkInformation* inInfo,
                                                          vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request, inInfo, outInfo))
  {
    return 0;
  }
  if (request == vtkPVView::REQUEST_UPDATE())
  {
    // The pieces stay where they are; every rank renders (and composes) its own.
    if (this->Internal->Piece)
    {
      vtkPVRenderView::SetGeometryBounds(inInfo, this, this->Internal->Bounds);
    }
    vtkPVRenderView::SetRequiresDistributedRendering(inInfo, this, true);
    // Every rank holds the whole frame and shows its own band of rows: the view composites
    // the ranks' windows in order (IceT's blend), not by a depth buffer this mapper does not
    // write. The order follows the slabs' bounds.
    // Only where the study is split (then on every rank: RequestData agreed on it), so that
    // every rank builds the order the same way.
    if (this->Internal->Piece && this->Internal->Exchange)
    {
      outInfo->Set(vtkPVRenderView::NEED_ORDERED_COMPOSITING(), 1);
      vtkPVRenderView::SetOrderedCompositingConfiguration(
        inInfo, this, vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION, this->Internal->OwnedBounds);
    }
  }
  else if (request == vtkPVView::REQUEST_UPDATE_LOD())
  {
    vtkPVRenderView::SetRequiresDistributedRenderingLOD(inInfo, this, true);
  }
  return 1;
}

bool vtkSegmentedRayCastRepresentation::AddToView(vtkView* view)
{
  if (auto* render = vtkPVRenderView::SafeDownCast(view))
  {
    render->GetRenderer()->AddVolume(this->Internal->Volume);
    return this->Superclass::AddToView(view);
  }
  return false;
}

bool vtkSegmentedRayCastRepresentation::RemoveFromView(vtkView* view)
{
  if (auto* render = vtkPVRenderView::SafeDownCast(view))
  {
    render->GetRenderer()->RemoveVolume(this->Internal->Volume);
    return this->Superclass::RemoveFromView(view);
  }
  return false;
}

void vtkSegmentedRayCastRepresentation::SetVisibility(bool visible)
{
  this->Superclass::SetVisibility(visible);
  this->Internal->Volume->SetVisibility(visible);
}

void vtkSegmentedRayCastRepresentation::ComputeDataWindow(vtkMultiProcessController* controller)
{
  Internals& in = *this->Internal;
  const segrc::Scene& scene = in.Piece->scene;
  const segrc::Slab& slab = in.Piece->slab;
  std::vector<const segrc::LabelMap*> layers;
  for (const segrc::LabelMap& layer : scene.LabelLayers())
  {
    layers.push_back(&layer);
  }
  // The whole image's range: the histogram's bins must be the same on every rank.
  segrc::Volume::Range range = scene.ImageRange();
  const bool split = controller && controller->GetNumberOfProcesses() > 1;
  if (split)
  {
    float mine[2] = { -range.min, range.max };
    float all[2] = { 0.0f, 0.0f };
    controller->AllReduce(mine, all, 2, vtkCommunicator::MAX_OP);
    range = { -all[0], all[1] };
  }
  // Each rank counts its owned slices only (the ghost slices are another rank's).
  const int begin = slab.ownedBegin - slab.pieceBegin;
  const int end = slab.ownedEnd - slab.pieceBegin;
  const auto sum = [&](std::vector<std::uint64_t> counts)
  {
    std::vector<std::uint64_t> total(counts.size(), 0);
    if (!split)
    {
      return counts;
    }
    controller->AllReduce(
      counts.data(), total.data(), static_cast<vtkIdType>(counts.size()), vtkCommunicator::SUM_OP);
    return total;
  };
  if (in.Display.mode == segrc::RenderMode::Block)
  {
    // As the programs do: the block picture's window comes from what its rays show.
    in.Data = BlockWindowOverRanks(scene, in.Display.compositing, range, begin, end, controller);
    in.HasData = true;
    return;
  }
  const std::vector<std::uint64_t> objects =
    sum(segrc::CountDataWindowSamples(scene, layers, range, begin, end, true));
  // The same sums on every rank, so every rank takes the same branch (a collective inside).
  std::vector<std::uint64_t> image;
  if (segrc::DataWindowNeedsImageCounts(objects, range))
  {
    image = sum(segrc::CountDataWindowSamples(scene, layers, range, begin, end, false));
  }
  in.Data = segrc::DataWindowFromCounts(objects, image, range);
  in.HasData = true;
}

void vtkSegmentedRayCastRepresentation::ApplyVisibility()
{
  Internals& in = *this->Internal;
  if (in.Piece)
  {
    segrc::Scene& scene = in.Piece->scene;
    for (std::size_t o = 0; o < scene.Objects().size(); ++o)
    {
      segrc::SceneObject& object = scene.Object(o);
      if (object.kind == segrc::ObjectKind::Label)
      {
        object.visible = in.HiddenLabels.count(object.label) == 0;
      }
    }
    scene.Tubes().ShowAll();
    for (const int id : in.HiddenSubtrees)
    {
      if (scene.Tubes().FindTube(id))
      {
        scene.Tubes().SetSubtreeVisible(id, false);
      }
    }
  }
}

namespace
{
// A rank holds the tubes that reach its slices at the reader's TubeReach: a tube's gate at a
// larger factor would miss the points beyond, so such a frame casts span rays. Returns why, or
// nothing when the display is left as it is.
std::string HoldGatesToTheTubesHeld(const segrc::pv::Piece* piece, segrc::DisplayState& display)
{
  if (!piece || display.mode != segrc::RenderMode::Deep ||
      display.deepRays != segrc::DeepRays::Gated)
  {
    return {};
  }
  double largest = 0.0;
  for (std::size_t o = 0; o < piece->scene.Objects().size(); ++o)
  {
    if (piece->scene.Object(o).kind == segrc::ObjectKind::Tube)
    {
      largest = std::max(largest, display.TubeFactorOf(o));
    }
  }
  if (!(largest > piece->tubeReach))
  {
    return {};
  }
  display.deepRays = segrc::DeepRays::Span;
  std::ostringstream why;
  why << "gated deep rays at tube factor " << largest
      << " need the reader's TubeReach at least as large (this rank holds the tubes that reach "
         "its slices at "
      << piece->tubeReach << "); drawing span rays";
  return why.str();
}
} // namespace

void vtkSegmentedRayCastRepresentation::ApplyDisplay()
{
  Internals& in = *this->Internal;
  this->ApplyVisibility();
  segrc::DisplayState display = in.Display;
  if (in.UserWindow > 0.0)
  {
    display.window = in.UserWindow;
    display.level = in.UserLevel;
  }
  else if (in.HasData)
  {
    display.window = in.Data.window;
    display.level = in.Data.level;
  }
  const std::string held = HoldGatesToTheTubesHeld(in.Piece.get(), display);
  if (!held.empty())
  {
    vtkErrorMacro("SegmentedRayCast: " << held);
  }
  try
  {
    in.Mapper->SetDisplayState(display);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("SegmentedRayCast: " << e.what());
  }
  in.Mapper->Modified();
  this->MarkModified();
}

void vtkSegmentedRayCastRepresentation::SetMode(int mode)
{
  this->Internal->Display.mode = static_cast<segrc::RenderMode>(std::clamp(mode, 0, 2));
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::SetCompositing(int compositing)
{
  this->Internal->Display.compositing =
    static_cast<segrc::Compositing>(std::clamp(compositing, 0, 2));
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::SetSampling(int sampling)
{
  this->Internal->Display.sampling = sampling ? segrc::Sampling::Exact : segrc::Sampling::Step;
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::SetDeepRays(int rays)
{
  this->Internal->Display.deepRays = rays ? segrc::DeepRays::Gated : segrc::DeepRays::Span;
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::SetLabelMargin(double mm)
{
  this->Internal->Display.labelMarginMm = mm;
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::SetTubeFactor(double factor)
{
  this->Internal->Display.tubeFactor = factor;
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::SetWindow(double window)
{
  this->Internal->UserWindow = window;
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::SetLevel(double level)
{
  this->Internal->UserLevel = level;
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::SetDepthCue(int on)
{
  this->Internal->Display.depthCue = on != 0;
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::SetTint(double tint)
{
  this->Internal->Display.tint = std::clamp(tint, 0.0, 1.0);
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::AddHiddenLabel(int label)
{
  this->Internal->HiddenLabels.insert(label);
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::ClearHiddenLabels()
{
  this->Internal->HiddenLabels.clear();
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::AddHiddenSubtree(int tubeId)
{
  this->Internal->HiddenSubtrees.insert(tubeId);
  this->ApplyDisplay();
}
void vtkSegmentedRayCastRepresentation::ClearHiddenSubtrees()
{
  this->Internal->HiddenSubtrees.clear();
  this->ApplyDisplay();
}

double vtkSegmentedRayCastRepresentation::GetDataWindow()
{
  return this->Internal->HasData ? this->Internal->Data.window : 0.0;
}
double vtkSegmentedRayCastRepresentation::GetDataLevel()
{
  return this->Internal->HasData ? this->Internal->Data.level : 0.0;
}

vtkIdType vtkSegmentedRayCastRepresentation::GetLastMarkedPixels()
{
  const segrc::Frame& frame = this->Internal->Mapper->GetLastFrame();
  return frame.width > 0 ? static_cast<vtkIdType>(frame.stats.markedPixels) : -1;
}

void vtkSegmentedRayCastRepresentation::SetAutoAdjustSampleDistances(int on)
{
  // Read by the mapper at the next render; the data are not touched.
  this->Internal->Mapper->SetAutoAdjustSampleDistances(on != 0);
}
void vtkSegmentedRayCastRepresentation::SetMinimumImageSampleDistance(double k)
{
  this->Internal->Mapper->SetMinimumImageSampleDistance(static_cast<float>(k));
}
void vtkSegmentedRayCastRepresentation::SetMaximumImageSampleDistance(double k)
{
  this->Internal->Mapper->SetMaximumImageSampleDistance(static_cast<float>(k));
}

double vtkSegmentedRayCastRepresentation::GetLastImageSampleDistance()
{
  vtkSegmentedRayCastMapper* mapper = this->Internal->Mapper;
  const int* grid = mapper->GetLastGridSize();
  return grid[0] > 0 ? static_cast<double>(mapper->GetLastViewportCamera().width) / grid[0] : 0.0;
}
