#pragma once
/// @file vtkSegmentedRayCastPanelWidget.h

#include <string>
#include <vector>

#include <vtkInteractorObserver.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "segrc_widgets_export.h"

class vtkTextActor;

/**
 * @class vtkSegmentedRayCastPanelWidget
 * @brief The module's controls inside the render window, with no toolkit: an object list with
 * per-object visibility (name in its colour, dimmed when hidden), a mode line, a readout under
 * the mouse, and a help overlay with the keyboard shortcuts.
 *
 * The panel only reports what the user did, as events with call data; whoever owns the state
 * (the module's logic) acts on them and gives the panel its new entries and texts:
 * - ToggleObjectEvent (int* entry): a click on an object's name;
 * - ToggleModeEvent, CycleCompositingEvent: a click on the mode line, or the keys d and c;
 * - ToggleSamplingEvent (key x): exact or stepped MIP/MinIP;
 * - ToggleDeepRaysEvent (key g): span or gated deep rays;
 * - ToggleDepthCueEvent (key z): MIP/MinIP dimmed by the depth of the sample, or not;
 * - CycleTintEvent (key t): the tint of the grey, full -> half -> none;
 * - ToggleShowMarginEvent (key m): the margin shell's pixels hatched, or not;
 * - ShowAllEvent (key a), UndoEvent (key u), MarginStepEvent (double* step, keys + and -);
 * - PickEvent (int* display position [2]): a click (press and release without moving) on the
 *   picture, which the module turns into "hide that vessel's subtree / that object";
 * - HoverEvent (int* display position [2]) on every mouse move, for the readout.
 * - FrameEvent (int* display position [2], key f): frame the object under the mouse;
 * - ResetViewEvent (key r): frame everything drawn (the style's own reset is not used).
 * Key h shows and hides the help overlay. A list longer than a page (kEntriesPerPage) is shown a
 * page at a time, with a pager line under it (a click on it, or the keys [ and ], turn pages).
 * Names are drawn on a dark backdrop in their colour, lightened where it is too dark to read.
 * Clicks on the panel's own texts are consumed; other events go on to the interactor style, so
 * dragging still rotates the camera.
 * @sa vtkSegmentedRayCastDilationWidget
 */
class SEGRC_WIDGETS_EXPORT vtkSegmentedRayCastPanelWidget : public vtkInteractorObserver
{
public:
  static vtkSegmentedRayCastPanelWidget* New();
  vtkTypeMacro(vtkSegmentedRayCastPanelWidget, vtkInteractorObserver);

  enum Events
  {
    ToggleObjectEvent = 1000 + 1,
    ToggleModeEvent,
    CycleCompositingEvent,
    ShowAllEvent,
    UndoEvent,
    MarginStepEvent,
    PickEvent,
    HoverEvent,
    FrameEvent,
    ResetViewEvent,
    ToggleSamplingEvent,
    ToggleDeepRaysEvent,
    ToggleDepthCueEvent,
    CycleTintEvent,
    ToggleShowMarginEvent
  };
  static constexpr int kEntriesPerPage = 20;

  struct Entry
  {
    std::string name;
    double color[3] = { 1, 1, 1 };
    bool visible = true;
  };
  void SetEntries(const std::vector<Entry>& entries);
  void SetModeText(const std::string& text);
  void SetReadout(const std::string& text);
  void SetShortcuts(const std::string& text);
  bool GetHelpVisible() const;
  void SetHelpVisible(bool visible);
  /// Display position (pixels) of the centre of an entry's text, for scripted interaction.
  bool GetEntryDisplayPosition(int entry, int position[2]);
  bool GetModeDisplayPosition(int position[2]);
  bool GetPagerDisplayPosition(int position[2]);
  /// The page of the list shown (0-based), and how many there are.
  void SetPage(int page);
  int GetPage() const { return this->Page; }
  int GetNumberOfPages() const;
  int GetPageOfEntry(int entry) const;
  std::string GetReadout() const;
  std::string GetModeText() const;

  void SetEnabled(int enabling) override;

  /// The colour an entry's name is drawn in: the object's colour, mixed with white where it is
  /// darker than a middle grey (luminance 0.55), so that navy or black labels stay readable on
  /// the panel's dark backdrop; lighter colours are kept.
  static void LegibleColor(const double in[3], double out[3]);

protected:
  vtkSegmentedRayCastPanelWidget();
  ~vtkSegmentedRayCastPanelWidget() override;

private:
  vtkSegmentedRayCastPanelWidget(const vtkSegmentedRayCastPanelWidget&) = delete;
  void operator=(const vtkSegmentedRayCastPanelWidget&) = delete;

  static void ProcessEvents(vtkObject* object,
                            unsigned long event,
                            void* clientData,
                            void* callData);
  void OnLeftPress();
  void OnLeftRelease();
  void OnMouseMove();
  void OnKey();
  int EntryAt(int x, int y);
  bool DisplayBox(vtkTextActor* actor, double box[4]);
  bool Hits(vtkTextActor* actor, int x, int y);
  bool Centre(vtkTextActor* actor, int position[2]);
  void Layout();
  void AddActors();
  void RemoveActors();

  std::vector<vtkSmartPointer<vtkTextActor>> EntryActors;
  vtkNew<vtkTextActor> Mode;
  vtkNew<vtkTextActor> Readout;
  vtkNew<vtkTextActor> Help;
  vtkNew<vtkTextActor> Pager;
  int Page = 0;
  vtkSmartPointer<vtkInteractorObserver> InteractorStyle;
  int PressPosition[2] = { 0, 0 };
  bool Pressed = false;
  bool PressConsumed = false;
};
