#pragma once
/// @file vtkSegmentedRayCastQaListWidget.h

#include <string>
#include <vector>

#include <vtkInteractorObserver.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "segrc_widgets_export.h"

class vtkTextActor;

/**
 * @class vtkSegmentedRayCastQaListWidget
 * @brief The margin QA list inside the render window: a title and one line per flag (object,
 * size, margin, reason), on the right of the view, the selected one highlighted.
 *
 * Like the panel, it only reports what the user did; the module fills it and acts:
 * - ToggleListEvent (key v): show or hide the list (the module makes the report when it is
 *   first shown);
 * - SelectEvent (int* line): a click on a line, or key n for the line after the selected one;
 * - ExportEvent (key o): write (output) the current dilated object.
 * Clicks on its lines are consumed; everything else goes on to the panel and the style.
 */
class SEGRC_WIDGETS_EXPORT vtkSegmentedRayCastQaListWidget : public vtkInteractorObserver
{
public:
  static vtkSegmentedRayCastQaListWidget* New();
  vtkTypeMacro(vtkSegmentedRayCastQaListWidget, vtkInteractorObserver);

  enum Events
  {
    ToggleListEvent = 1100 + 1,
    SelectEvent,
    ExportEvent
  };

  void SetTitle(const std::string& title);
  void SetLines(const std::vector<std::string>& lines);
  int GetNumberOfLines() const { return static_cast<int>(this->Lines.size()); }
  std::string GetLine(int line) const;
  /// The highlighted line (-1: none).
  void SetSelected(int line);
  int GetSelected() const { return this->Selected; }
  void SetListVisible(bool visible);
  bool GetListVisible() const { return this->Visible; }
  /// Display position (pixels) of a line's centre, for scripted interaction.
  bool GetLineDisplayPosition(int line, int position[2]);

  void SetEnabled(int enabling) override;

protected:
  vtkSegmentedRayCastQaListWidget();
  ~vtkSegmentedRayCastQaListWidget() override;

private:
  vtkSegmentedRayCastQaListWidget(const vtkSegmentedRayCastQaListWidget&) = delete;
  void operator=(const vtkSegmentedRayCastQaListWidget&) = delete;

  static void ProcessEvents(vtkObject* object,
                            unsigned long event,
                            void* clientData,
                            void* callData);
  void OnLeftPress();
  void OnKey();
  int LineAt(int x, int y);
  bool DisplayBox(vtkTextActor* actor, double box[4]);
  void Layout();
  void AddActors();
  void RemoveActors();

  vtkNew<vtkTextActor> Title;
  std::vector<vtkSmartPointer<vtkTextActor>> Lines;
  int Selected = -1;
  bool Visible = false;
};
