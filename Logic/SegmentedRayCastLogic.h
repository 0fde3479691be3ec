#pragma once
/// @file SegmentedRayCastLogic.h
/// @brief The module's logic: the loaded study and everything the user changes about its display.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "DataWindow.h"
#include "DisplayState.h"
#include "Renderer.h"
#include "Scene.h"
#include "StandardViews.h"
#include "Study.h"
#include "segrc_logic_export.h"

namespace segrc
{

/// @brief Scene state, headless (no VTK, no window), as Slicer keeps a module's logic: the study,
/// its objects' and tubes' visibility (with undo), and the one DisplayState that says how it is
/// drawn. The batch renderer, the module, its widgets and the mapper all read and change the
/// study through these calls; every change is announced once to the observers, with what
/// changed, which is how a view knows to render again and a panel what to update.
class SEGRC_LOGIC_EXPORT SegmentedRayCastLogic
{
public:
  /// What a change changed: DisplayField bits for the display state, and these two.
  enum ChangeBits : unsigned
  {
    kStudyChanged = 1u << 16,      ///< a new study was loaded (everything else may differ too)
    kVisibilityChanged = 1u << 17, ///< objects or tubes shown or hidden
  };
  struct Change
  {
    unsigned bits = 0;
    bool Study() const { return (bits & kStudyChanged) != 0; }
    bool Visibility() const { return (bits & kVisibilityChanged) != 0; }
    /// The DisplayField bits of the display state that changed.
    unsigned Display() const { return bits & 0xffffu; }
  };
  using Observer = std::function<void(const Change&)>;

  SegmentedRayCastLogic();
  ~SegmentedRayCastLogic();
  SegmentedRayCastLogic(const SegmentedRayCastLogic&) = delete;
  SegmentedRayCastLogic& operator=(const SegmentedRayCastLogic&) = delete;

  /// Loads a study (throws segrc::Error naming the bad file; the current study is kept then).
  /// The display state is kept too, except that the window/level comes from the new data (see
  /// DataWindow()), per-object overrides (which name objects of the old study) are dropped, and a
  /// study with no objects at all (an image alone) is drawn in block mode, with a warning.
  void LoadStudy(const StudyFiles& files);
  /// Makes the built-in phantom (in memory) the study.
  void LoadPhantom(const glm::ivec3& dims = { 256, 256, 100 });
  bool HasStudy() const;
  const Study& GetStudy() const;
  const Scene& GetScene() const;
  /// Warnings of the last load.
  const std::vector<std::string>& Warnings() const;

  /// The window/level the data suggests: percentiles of the drawn objects' intensities
  /// (ComputeDataWindow). It is the display's window/level until the user sets one (through
  /// SetWindowLevel or a SetDisplay that changes it), and follows objects being shown or hidden
  /// until then (while the user's window holds, it is not recomputed: it is the data's window as
  /// last followed). ResetWindowLevel recomputes it and goes back to following it.
  const DataWindow& GetDataWindow() const { return dataWindow_; }
  bool WindowLevelIsUsers() const { return userWindowLevel_; }
  void ResetWindowLevel();

  /// What a camera should frame: the drawn objects as they are drawn now (dilation included),
  /// or one object (`object` >= 0), in every mode; the whole image block when nothing is drawn.
  Bounds FramingBounds(int object = -1) const;
  /// A named view framing FramingBounds(object); with `turntableFrames` > 0, framed so that a
  /// turntable of that many frames about the view-up keeps it all in view.
  Camera FramedView(StandardView view,
                    int width,
                    int height,
                    bool parallel,
                    int object = -1,
                    int turntableFrames = 0) const;

  // Display: one state, set whole or by the shortcuts below (all of which go through
  // SetDisplay). SetDisplay validates first (DisplayState::Validate, with the image's grid) and
  // throws segrc::Error without changing anything when the state is out of its limits.
  const DisplayState& Display() const { return display_; }
  void SetDisplay(const DisplayState& display);
  void SetMode(RenderMode mode);
  void CycleMode();
  void SetCompositing(Compositing compositing);
  void CycleCompositing();
  void SetSampling(Sampling sampling);
  void ToggleSampling(); ///< exact <-> step
  void SetDeepRays(DeepRays rays);
  void ToggleDeepRays(); ///< span <-> gated
  void SetDepthCue(bool on);
  /// DisplayState::tint, 0 (grey) to 1; throws segrc::Error outside.
  void SetTint(double tint);
  /// The viewer's key: tint 1 -> 0.5 -> 0 (grey) -> 1.
  void CycleTint();
  /// DisplayState::showMargin: hatch the pixels whose sample lies in a dilated object's margin
  /// shell (MIP/MinIP).
  void SetShowMargin(bool on);
  void SetLabelMargin(double mm);
  void SetTubeFactor(double factor);
  void SetWindowLevel(double window, double level);
  void SetTransferPreset(const std::string& name);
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
  /// The object a user names: a label value ("2"), a label name ("kidney") or a tube as
  /// "tube:ID". Throws segrc::Error listing the names there are.
  std::size_t FindObject(const std::string& name) const;

  /// Renders the study through `camera` with the display state; the frame stays valid until the
  /// next call. The renderer's buffers are kept from call to call.
  const Frame& Render(const Camera& camera);
  /// A one-line description of what a pick found: object name, tube and point, intensity, and
  /// the world position in LPS and RAS; for MIP/MinIP also the value's sample: its intensity,
  /// how deep behind the object's front it lies (mm) and where.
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
  void Notify(unsigned bits);
  void AdoptStudy(std::unique_ptr<Study> study);
  // Recomputes the data's window; returns the display fields that changed with it.
  unsigned FollowDataWindow();

  std::unique_ptr<Study> study_;
  std::unique_ptr<Scene> scene_;
  DisplayState display_;
  DataWindow dataWindow_;
  bool userWindowLevel_ = false;
  FrameRenderer renderer_;
  std::vector<VisibilityState> undo_;
  std::map<int, Observer> observers_;
  int nextObserver_ = 1;
};

} // namespace segrc
