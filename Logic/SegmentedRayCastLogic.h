#pragma once
/// @file SegmentedRayCastLogic.h
/// @brief The module's logic: the loaded study and everything the user changes about its display.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "Renderer.h"
#include "Scene.h"
#include "Study.h"
#include "segrc_logic_export.h"

namespace segrc
{

/// @brief Scene state, headless (no VTK, no window), as Slicer keeps a module's logic: the study,
/// its objects' and tubes' visibility, dilation, render mode, compositing and transfer functions.
/// Views and widgets read it and change it through these calls; every change is announced to the
/// observers, which is how a view knows to render again.
///
/// Visibility changes (hiding an object or a subtree, showing all) can be undone one at a time.
class SEGRC_LOGIC_EXPORT SegmentedRayCastLogic
{
public:
  enum class Change
  {
    Study,      ///< a new study was loaded
    Visibility, ///< objects or tubes shown or hidden
    Display     ///< mode, compositing, dilation, window/level or a transfer function
  };
  using Observer = std::function<void(Change)>;

  SegmentedRayCastLogic();
  ~SegmentedRayCastLogic();
  SegmentedRayCastLogic(const SegmentedRayCastLogic&) = delete;
  SegmentedRayCastLogic& operator=(const SegmentedRayCastLogic&) = delete;

  /// Loads a study (throws segrc::Error naming the bad file; the current study is kept then).
  void LoadStudy(const StudyFiles& files);
  /// Makes the built-in phantom (in memory) the study.
  void LoadPhantom(const glm::ivec3& dims = { 256, 256, 100 });
  bool HasStudy() const;
  const Study& GetStudy() const;
  const Scene& GetScene() const;
  /// Warnings of the last load.
  const std::vector<std::string>& Warnings() const;

  // Display
  void SetMode(RenderMode mode);
  RenderMode GetMode() const { return mode_; }
  void ToggleMode();
  void SetCompositing(Compositing compositing);
  Compositing GetCompositing() const { return compositing_; }
  void CycleCompositing();
  void SetLabelMargin(double mm);
  double GetLabelMargin() const { return labelMargin_; }
  void SetTubeFactor(double factor);
  double GetTubeFactor() const { return tubeFactor_; }
  void SetWindowLevel(double window, double level);
  double GetWindow() const { return window_; }
  double GetLevel() const { return level_; }
  void SetTransferFunction(std::size_t object, TransferFunction transfer);

  // Visibility
  void SetObjectVisible(std::size_t object, bool visible);
  bool IsObjectVisible(std::size_t object) const;
  void SetSubtreeVisible(int tubeId, bool visible);
  /// What a click on a picked object does: a tube hides its whole subtree, a label object hides
  /// itself. Returns false (and changes nothing) when nothing was picked.
  bool HidePicked(const PickResult& pick);
  void ShowAll();
  /// Undoes the last visibility change; false when there is none.
  bool UndoVisibility();

  /// Render settings for a camera from the current display state.
  RenderSettings Settings(const Camera& camera) const;
  /// A one-line description of what a pick found: object name, tube and point, intensity, and
  /// the world position in LPS and RAS.
  std::string Describe(const PickResult& pick) const;

  int AddObserver(Observer observer);
  void RemoveObserver(int id);

private:
  struct VisibilityState
  {
    std::vector<char> objects;
    std::vector<char> tubes;
  };
  Scene& MutableScene(); // throws segrc::Error when no study is loaded
  VisibilityState Snapshot() const;
  void Restore(const VisibilityState& state);
  void Remember();
  void Notify(Change change);
  void AdoptStudy(std::unique_ptr<Study> study);

  std::unique_ptr<Study> study_;
  std::unique_ptr<Scene> scene_;
  RenderMode mode_ = RenderMode::Deep;
  Compositing compositing_ = Compositing::MaximumIntensity;
  double labelMargin_ = 0.0;
  double tubeFactor_ = 1.0;
  double window_ = 1.0;
  double level_ = 0.5;
  std::vector<VisibilityState> undo_;
  std::map<int, Observer> observers_;
  int nextObserver_ = 1;
};

} // namespace segrc
