#include "SegmentedRayCastLogic.h"

#include <climits>
#include <cstdint>
#include <cstdlib>
#include <iomanip>
#include <sstream>

#include "BoundaryVoxels.h"
#include "Error.h"

namespace segrc
{

namespace
{
// Why a study has no object to draw, in words that agree with the warnings of its files: none
// was given, or those given (a label map placed elsewhere, an empty threshold) hold none.
std::string NoObjectsWarning(const StudyFiles& files)
{
  const std::string block = "drawing the whole image block (block mode)";
  if (files.labels.empty() && files.tubes.empty() && !files.threshold)
  {
    return files.image + ": no label map, threshold or tubes given: " + block +
           "; give --labels, --tubes or --threshold LO[:HI] to render through objects";
  }
  return files.image + ": what was given (" +
         (files.labels.empty() ? std::string() : "the label map " + files.labels + ", ") +
         (files.tubes.empty() ? std::string() : "the tubes " + files.tubes + ", ") +
         (files.threshold ? "the threshold, " : "") + "see the warnings above) holds no object " +
         "on the image: " + block;
}

// The window the data suggests for what the display draws: in block mode, from the block's
// rays (what the picture shows, and what the objects left out too); otherwise from the drawn
// objects' intensities.
DataWindow WindowOfTheData(const Scene& scene, const Study& study, const DisplayState& display)
{
  if (display.mode == RenderMode::Block)
  {
    return ComputeBlockWindow(scene, display.compositing);
  }
  return ComputeDataWindow(scene, LabelLayers(study));
}
} // namespace

SegmentedRayCastLogic::SegmentedRayCastLogic() = default;
SegmentedRayCastLogic::~SegmentedRayCastLogic() = default;

void SegmentedRayCastLogic::AdoptStudy(std::unique_ptr<Study> study)
{
  auto scene = std::make_unique<Scene>(MakeScene(*study));
  DisplayState display = display_;
  display.objects.clear();
  if (scene->Objects().empty())
  {
    // An image alone would draw nothing at all; the whole block is what the user can see.
    display.mode = RenderMode::Block;
    study->warnings.push_back(NoObjectsWarning(study->files));
  }
  const DataWindow data = WindowOfTheData(*scene, *study, display);
  display.window = data.window;
  display.level = data.level;
  if (display.sampleStepMm > 0.0)
  {
    try
    {
      display.Validate(&study->image.GetGrid());
    }
    catch (const Error&)
    {
      display.sampleStepMm = 0.0; // too fine for the new image: back to automatic
    }
  }
  study_ = std::move(study);
  scene_ = std::move(scene);
  display_ = display;
  dataWindow_ = data;
  userWindowLevel_ = false;
  undo_.clear();
  Notify(kStudyChanged | 0xffffu);
}

void SegmentedRayCastLogic::LoadStudy(const StudyFiles& files)
{
  // Everything is read before anything is replaced: a bad file loses nothing the user had.
  AdoptStudy(std::make_unique<Study>(segrc::LoadStudy(files)));
}

void SegmentedRayCastLogic::LoadPhantom(const glm::ivec3& dims)
{
  const Phantom phantom = MakePhantom(dims);
  auto study = std::make_unique<Study>();
  study->files.image = "(built-in phantom)";
  study->files.labels = "(built-in phantom)";
  study->files.tubes = "(built-in phantom)";
  study->image = phantom.image;
  study->labels = phantom.labels;
  study->tubes = phantom.tubes;
  AdoptStudy(std::move(study));
}

bool SegmentedRayCastLogic::HasStudy() const
{
  return study_ != nullptr;
}

const Study& SegmentedRayCastLogic::GetStudy() const
{
  if (!study_)
  {
    throw Error("no study is loaded");
  }
  return *study_;
}

const Scene& SegmentedRayCastLogic::GetScene() const
{
  if (!scene_)
  {
    throw Error("no study is loaded");
  }
  return *scene_;
}

Scene& SegmentedRayCastLogic::MutableScene()
{
  if (!scene_)
  {
    throw Error("no study is loaded");
  }
  return *scene_;
}

const std::vector<std::string>& SegmentedRayCastLogic::Warnings() const
{
  return GetStudy().warnings;
}

void SegmentedRayCastLogic::SetDisplay(const DisplayState& display)
{
  display.Validate(scene_ ? &scene_->Image().GetGrid() : nullptr);
  for (const auto& [object, own] : display.objects)
  {
    if (!scene_ || object >= scene_->Objects().size())
    {
      throw Error("display state: there is no object " + std::to_string(object));
    }
  }
  const unsigned changed = display_.Changes(display);
  if (changed != 0)
  {
    display_ = display;
    userWindowLevel_ = userWindowLevel_ || (changed & kWindowLevelField) != 0;
    Notify(changed);
  }
}

unsigned SegmentedRayCastLogic::FollowDataWindow()
{
  // Once the user has set a window nothing follows the data, so the pass over the label map
  // (tens of ms on a large study) is not paid on every show or hide; ResetWindowLevel pays it.
  if (!scene_ || userWindowLevel_)
  {
    return 0;
  }
  dataWindow_ = WindowOfTheData(*scene_, *study_, display_);
  if (display_.window == dataWindow_.window && display_.level == dataWindow_.level)
  {
    return 0;
  }
  display_.window = dataWindow_.window;
  display_.level = dataWindow_.level;
  return kWindowLevelField;
}

void SegmentedRayCastLogic::ResetWindowLevel()
{
  userWindowLevel_ = false;
  const unsigned changed = FollowDataWindow();
  if (changed)
  {
    Notify(changed);
  }
}

Bounds SegmentedRayCastLogic::FramingBounds(int object) const
{
  const Scene& scene = GetScene();
  if (object >= static_cast<int>(scene.Objects().size()))
  {
    throw Error("framing: there is no object " + std::to_string(object));
  }
  // Block mode frames the objects too, so that a block view and a segmented view of the same
  // options are taken by the same camera (the paper's side-by-side comparison).
  const Bounds bounds = scene.DrawnBounds(display_, object);
  return bounds.Empty() ? GridBounds(scene.Image().GetGrid()) : bounds;
}

Camera SegmentedRayCastLogic::FramedView(StandardView view,
                                         int width,
                                         int height,
                                         bool parallel,
                                         int object,
                                         int turntableFrames) const
{
  const Bounds bounds = FramingBounds(object);
  const Camera camera = MakeStandardView(bounds, view, width, height, parallel);
  return turntableFrames > 0 ? FrameTurntable(camera, bounds, turntableFrames) : camera;
}

void SegmentedRayCastLogic::SetMode(RenderMode mode)
{
  DisplayState d = display_;
  d.mode = mode;
  SetDisplay(d);
}

void SegmentedRayCastLogic::CycleMode()
{
  SetMode(NextMode(display_.mode));
}

void SegmentedRayCastLogic::SetCompositing(Compositing compositing)
{
  DisplayState d = display_;
  d.compositing = compositing;
  SetDisplay(d);
}

void SegmentedRayCastLogic::CycleCompositing()
{
  SetCompositing(NextCompositing(display_.compositing));
}

void SegmentedRayCastLogic::SetSampling(Sampling sampling)
{
  DisplayState d = display_;
  d.sampling = sampling;
  SetDisplay(d);
}

void SegmentedRayCastLogic::ToggleSampling()
{
  SetSampling(display_.sampling == Sampling::Exact ? Sampling::Step : Sampling::Exact);
}

void SegmentedRayCastLogic::SetDeepRays(DeepRays rays)
{
  DisplayState d = display_;
  d.deepRays = rays;
  SetDisplay(d);
}

void SegmentedRayCastLogic::SetDepthCue(bool on)
{
  DisplayState d = display_;
  d.depthCue = on;
  SetDisplay(d);
}

void SegmentedRayCastLogic::SetTint(double tint)
{
  DisplayState d = display_;
  d.tint = tint;
  SetDisplay(d);
}

void SegmentedRayCastLogic::CycleTint()
{
  SetTint(display_.tint > 0.75 ? 0.5 : display_.tint > 0.25 ? 0.0 : 1.0);
}

void SegmentedRayCastLogic::SetShowMargin(bool on)
{
  DisplayState d = display_;
  d.showMargin = on;
  SetDisplay(d);
}

void SegmentedRayCastLogic::ToggleDeepRays()
{
  SetDeepRays(display_.deepRays == DeepRays::Gated ? DeepRays::Span : DeepRays::Gated);
}

void SegmentedRayCastLogic::SetLabelMargin(double mm)
{
  DisplayState d = display_;
  d.labelMarginMm = mm;
  SetDisplay(d);
}

void SegmentedRayCastLogic::SetTubeFactor(double factor)
{
  DisplayState d = display_;
  d.tubeFactor = factor;
  SetDisplay(d);
}

void SegmentedRayCastLogic::SetWindowLevel(double window, double level)
{
  DisplayState d = display_;
  d.window = window;
  d.level = level;
  SetDisplay(d);
}

void SegmentedRayCastLogic::SetTransferPreset(const std::string& name)
{
  DisplayState d = display_;
  d.transferPreset = name;
  SetDisplay(d);
}

void SegmentedRayCastLogic::SetTransferFunction(std::size_t object, TransferFunction transfer)
{
  DisplayState d = display_;
  d.objects[object].transfer = std::move(transfer);
  SetDisplay(d);
}

SegmentedRayCastLogic::VisibilityState SegmentedRayCastLogic::Snapshot() const
{
  VisibilityState state;
  for (const SceneObject& o : scene_->Objects())
  {
    state.objects.push_back(o.visible ? 1 : 0);
  }
  for (const Tube& t : scene_->Tubes().Tubes())
  {
    state.tubes.push_back(scene_->Tubes().IsTubeVisible(t.id) ? 1 : 0);
  }
  return state;
}

void SegmentedRayCastLogic::Restore(const VisibilityState& state)
{
  for (std::size_t o = 0; o < state.objects.size(); ++o)
  {
    scene_->Object(o).visible = state.objects[o] != 0;
  }
  const auto& tubes = scene_->Tubes().Tubes();
  for (std::size_t t = 0; t < state.tubes.size(); ++t)
  {
    scene_->Tubes().SetTubeVisible(tubes[t].id, state.tubes[t] != 0);
  }
}

void SegmentedRayCastLogic::Remember()
{
  undo_.push_back(Snapshot());
  if (undo_.size() > 100)
  {
    undo_.erase(undo_.begin());
  }
}

void SegmentedRayCastLogic::SetObjectVisible(std::size_t object, bool visible)
{
  if (MutableScene().Object(object).visible == visible)
  {
    return;
  }
  Remember();
  scene_->Object(object).visible = visible;
  Notify(kVisibilityChanged);
}

bool SegmentedRayCastLogic::IsObjectVisible(std::size_t object) const
{
  return GetScene().IsDrawn(object);
}

void SegmentedRayCastLogic::SetSubtreeVisible(int tubeId, bool visible)
{
  MutableScene().Tubes().Subtree(tubeId); // throws for an unknown tube before anything changes
  Remember();
  scene_->Tubes().SetSubtreeVisible(tubeId, visible);
  Notify(kVisibilityChanged);
}

bool SegmentedRayCastLogic::HidePicked(const PickResult& pick)
{
  if (!pick.hit || !scene_)
  {
    return false;
  }
  const SceneObject& o = scene_->Object(static_cast<std::size_t>(pick.object));
  if (o.kind == ObjectKind::Tube)
  {
    SetSubtreeVisible(o.tubeId, false);
  }
  else
  {
    SetObjectVisible(static_cast<std::size_t>(pick.object), false);
  }
  return true;
}

void SegmentedRayCastLogic::ShowAll()
{
  MutableScene();
  Remember();
  for (std::size_t o = 0; o < scene_->Objects().size(); ++o)
  {
    scene_->Object(o).visible = true;
  }
  scene_->Tubes().ShowAll();
  Notify(kVisibilityChanged);
}

bool SegmentedRayCastLogic::UndoVisibility()
{
  if (undo_.empty())
  {
    return false;
  }
  Restore(undo_.back());
  undo_.pop_back();
  Notify(kVisibilityChanged);
  return true;
}

std::size_t SegmentedRayCastLogic::FindObject(const std::string& name) const
{
  const Scene& scene = GetScene();
  int object = -1;
  if (name.rfind("tube:", 0) == 0)
  {
    char* end = nullptr;
    const std::string id = name.substr(5);
    const long value = std::strtol(id.c_str(), &end, 10);
    if (!id.empty() && *end == '\0' && value >= INT32_MIN && value <= INT32_MAX)
    {
      object = scene.FindTubeObject(static_cast<int>(value));
    }
  }
  else
  {
    for (std::size_t o = 0; o < scene.Objects().size() && object < 0; ++o)
    {
      const SceneObject& so = scene.Objects()[o];
      if (so.kind == ObjectKind::Label && (so.name == name || std::to_string(so.label) == name))
      {
        object = static_cast<int>(o);
      }
    }
  }
  if (object < 0)
  {
    std::string known;
    for (const SceneObject& so : scene.Objects())
    {
      if (so.kind == ObjectKind::Label)
      {
        known += (known.empty() ? "" : ", ") + std::to_string(so.label) + " \"" + so.name + "\"";
      }
    }
    throw Error("no object \"" + name + "\" (labels: " + (known.empty() ? "none" : known) +
                "; tubes as tube:ID)");
  }
  return static_cast<std::size_t>(object);
}

const Frame& SegmentedRayCastLogic::Render(const Camera& camera)
{
  return renderer_.Render(GetScene(), camera, display_);
}

std::string SegmentedRayCastLogic::Describe(const PickResult& pick) const
{
  if (!pick.hit || !scene_)
  {
    return "";
  }
  const SceneObject& o = scene_->Object(static_cast<std::size_t>(pick.object));
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << o.name;
  if (o.kind == ObjectKind::Tube)
  {
    s << " (tube " << o.tubeId << ", point " << pick.point << ")";
  }
  else
  {
    s << " (label " << o.label << ")";
  }
  s << "  intensity " << scene_->Image().SampleAtWorld(pick.world) << "  LPS (" << pick.world.x
    << ", " << pick.world.y << ", " << pick.world.z << ")  RAS (" << -pick.world.x << ", "
    << -pick.world.y << ", " << pick.world.z << ")";
  if (pick.hasSample)
  {
    // Where the MIP/MinIP value lies: how deep inside the object, and where.
    const char* what = display_.compositing == Compositing::MinimumIntensity ? "MinIP" : "MIP";
    s << "  " << what << " " << scene_->Image().SampleAtWorld(pick.sampleWorld) << " at "
      << pick.sampleDepth - pick.viewDepth << " mm deep, LPS (" << pick.sampleWorld.x << ", "
      << pick.sampleWorld.y << ", " << pick.sampleWorld.z << ")";
  }
  return s.str();
}

int SegmentedRayCastLogic::AddObserver(Observer observer)
{
  observers_[nextObserver_] = std::move(observer);
  return nextObserver_++;
}

void SegmentedRayCastLogic::RemoveObserver(int id)
{
  observers_.erase(id);
}

void SegmentedRayCastLogic::Notify(unsigned bits)
{
  if ((bits & kVisibilityChanged) || (bits & (kModeField | kCompositingField)))
  {
    bits |= FollowDataWindow(); // the data's window follows what is drawn, and how
  }
  // Copy first: an observer may add or remove observers.
  const auto observers = observers_;
  const Change change{ bits };
  for (const auto& [id, observer] : observers)
  {
    observer(change);
  }
}

} // namespace segrc
