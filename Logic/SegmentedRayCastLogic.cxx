#include "SegmentedRayCastLogic.h"

#include <iomanip>
#include <sstream>

#include "BoundaryVoxels.h"
#include "Error.h"

namespace segrc
{

SegmentedRayCastLogic::SegmentedRayCastLogic() = default;
SegmentedRayCastLogic::~SegmentedRayCastLogic() = default;

void SegmentedRayCastLogic::AdoptStudy(std::unique_ptr<Study> study)
{
  auto scene = std::make_unique<Scene>(MakeScene(*study));
  study_ = std::move(study);
  scene_ = std::move(scene);
  const Volume::Range range = scene_->ImageRange();
  window_ = std::max(1e-6, static_cast<double>(range.max - range.min));
  level_ = 0.5 * (range.min + range.max);
  undo_.clear();
  Notify(Change::Study);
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

void SegmentedRayCastLogic::SetMode(RenderMode mode)
{
  if (mode != mode_)
  {
    mode_ = mode;
    Notify(Change::Display);
  }
}

void SegmentedRayCastLogic::ToggleMode()
{
  SetMode(mode_ == RenderMode::Deep ? RenderMode::Superficial : RenderMode::Deep);
}

void SegmentedRayCastLogic::SetCompositing(Compositing compositing)
{
  if (compositing != compositing_)
  {
    compositing_ = compositing;
    Notify(Change::Display);
  }
}

void SegmentedRayCastLogic::CycleCompositing()
{
  switch (compositing_)
  {
    case Compositing::MaximumIntensity:
      SetCompositing(Compositing::MinimumIntensity);
      break;
    case Compositing::MinimumIntensity:
      SetCompositing(Compositing::Alpha);
      break;
    case Compositing::Alpha:
      SetCompositing(Compositing::MaximumIntensity);
      break;
  }
}

void SegmentedRayCastLogic::SetLabelMargin(double mm)
{
  if (!(mm >= 0.0) || mm > 1000.0)
  {
    throw Error("the label margin must be 0 to 1000 mm");
  }
  if (mm != labelMargin_)
  {
    labelMargin_ = mm;
    Notify(Change::Display);
  }
}

void SegmentedRayCastLogic::SetTubeFactor(double factor)
{
  if (!(factor > 0.0) || factor > 100.0)
  {
    throw Error("the tube factor must be above 0 and at most 100");
  }
  if (factor != tubeFactor_)
  {
    tubeFactor_ = factor;
    Notify(Change::Display);
  }
}

void SegmentedRayCastLogic::SetWindowLevel(double window, double level)
{
  window_ = std::max(1e-6, window);
  level_ = level;
  Notify(Change::Display);
}

void SegmentedRayCastLogic::SetTransferFunction(std::size_t object, TransferFunction transfer)
{
  MutableScene().Object(object).transfer = std::move(transfer);
  Notify(Change::Display);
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
  Notify(Change::Visibility);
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
  Notify(Change::Visibility);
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
  Notify(Change::Visibility);
}

bool SegmentedRayCastLogic::UndoVisibility()
{
  if (undo_.empty())
  {
    return false;
  }
  Restore(undo_.back());
  undo_.pop_back();
  Notify(Change::Visibility);
  return true;
}

RenderSettings SegmentedRayCastLogic::Settings(const Camera& camera) const
{
  RenderSettings s;
  s.camera = camera;
  s.mode = mode_;
  s.compositing = compositing_;
  s.labelMarginMm = labelMargin_;
  s.tubeFactor = tubeFactor_;
  return s;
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

void SegmentedRayCastLogic::Notify(Change change)
{
  // Copy first: an observer may add or remove observers.
  const auto observers = observers_;
  for (const auto& [id, observer] : observers)
  {
    observer(change);
  }
}

} // namespace segrc
