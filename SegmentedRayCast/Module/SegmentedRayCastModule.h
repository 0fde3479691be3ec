#pragma once
/// @file SegmentedRayCastModule.h
/// @brief The loadable module: its logic, its render delegate and widgets, wired together.

#include <memory>
#include <vector>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "MarginQaReport.h"
#include "SegmentedRayCastLogic.h"
#include "SegmentedRayCastModuleTesting.h"
#include "SegmentedRayCastPluginAPI.h"
#include "vtkSegmentedRayCastStudy.h"

class vtkActor2D;
class vtkCallbackCommand;
class vtkObject;
class vtkPolyData;
class vtkRenderer;
class vtkRenderWindowInteractor;
class vtkSegmentedRayCastDilationWidget;
class vtkSegmentedRayCastMapper;
class vtkSegmentedRayCastPanelWidget;
class vtkSegmentedRayCastQaListWidget;
class vtkVolume;

namespace segrc
{

/// @brief The SegmentedRayCast module. The only place where the study (logic and mapper) and the
/// widgets meet: widget events become logic calls, and each logic change updates what it changed
/// (the panel's list, its mode line, a slider) and renders once. Its tests reach its parts through
/// ModuleTesting, beside the plugin interface.
class SegmentedRayCastModule
  : public plugin::Module
  , public ModuleTesting
{
public:
  SegmentedRayCastModule();
  ~SegmentedRayCastModule() override;

  const char* Name() const override { return "SegmentedRayCast"; }
  const char* Title() const override { return "Segmented Ray Cast"; }
  const char* Version() const override;
  const char* Help() const override;
  const char* Acknowledgement() const override;
  const char* Shortcuts() const override;
  const char* OptionsHelp() const override;
  int OptionKind(const char* name) const override;
  int Load(const plugin::Options& options, std::string& message) override;
  int LoadExample(int nx, int ny, int nz, std::string& message) override;
  std::vector<std::string> Warnings() const override;
  std::string CheckViewportSize(int width, int height) const override;
  void AddToViewer(vtkRenderer* renderer, vtkRenderWindowInteractor* interactor) override;
  void RemoveFromViewer() override;
  int RunSelfTests(std::ostream& log) override;

  vtkSegmentedRayCastStudy* Study() override;
  vtkSegmentedRayCastPanelWidget* Panel() override;
  vtkSegmentedRayCastDilationWidget* MarginSlider() override;
  vtkSegmentedRayCastDilationWidget* FactorSlider() override;
  vtkSegmentedRayCastQaListWidget* QaList() override;

private:
  // What an entry of the panel's list stands for: a label object, or a whole vessel tree.
  struct EntryTarget
  {
    int object = -1;
    int rootTube = -1;
  };

  static void OnWidgetEvent(vtkObject* caller,
                            unsigned long event,
                            void* clientData,
                            void* callData);
  void HandleWidgetEvent(vtkObject* caller, unsigned long event, void* callData);
  // The phases of a widget event: the QA list's, a slider dragged, then the panel's display
  // changes (mode, compositing, sampling, deep rays, depth cue, a margin step), its visibility
  // changes (a name, show all, undo, a pick) and its view events (frame, reset, hover). The
  // panel's pick, frame and hover events carry the mouse's display position.
  void HandleQaListEvent(unsigned long event, void* callData);
  void FollowSlider(vtkObject* slider);
  bool ChangeDisplay(unsigned long event, void* callData);
  bool ChangeVisibility(unsigned long event, void* callData);
  void HandleViewEvent(unsigned long event, const int* position);
  void OnLogicChange(const SegmentedRayCastLogic::Change& change);
  void ShowEntries();
  void ShowDisplay(unsigned changed);
  // Shows the sliders that apply: the margin when there are label objects, the factor when
  // there are tubes, neither in block mode.
  void ShowControls();
  // Moves the active camera (keeping its direction) to frame the drawn objects, or one object.
  void FrameObjects(int object);
  static void OnResetCamera(vtkObject*, unsigned long, void* clientData, void*);
  void Render();
  // The margin QA list (SegmentedRayCastModuleQa.cxx): made when first shown, dropped with the
  // study; a finding shows its object alone at its margin from its suggested camera.
  struct QaLine
  {
    int view = -1; ///< index in qaViews_, or -1 for an object whose edge lies outside its label
    std::size_t object = 0; ///< index in qaReport_.objects
  };
  void ToggleQaList();
  void SelectFinding(int line);
  // The selected finding's marks (MarginQaReport's QaFindingMarks, as segrc_qa draws them) over
  // the view: an overlay remade from the camera at each render while a finding is selected.
  void AttachQaMarks();
  void DetachQaMarks();
  void ShowQaMarks(int view);
  void UpdateQaMarks();
  static void OnRenderStart(vtkObject*, unsigned long, void* clientData, void*);
  void ExportCurrentObject();
  std::string ExportPath(std::size_t object, double marginMm) const;

  vtkSmartPointer<vtkSegmentedRayCastStudy> study_;
  SegmentedRayCastLogic& logic_;      // the study's
  vtkSegmentedRayCastMapper* mapper_; // the study's
  vtkSmartPointer<vtkVolume> volume_;
  vtkSmartPointer<vtkSegmentedRayCastDilationWidget> margin_;
  vtkSmartPointer<vtkSegmentedRayCastDilationWidget> factor_;
  vtkSmartPointer<vtkSegmentedRayCastPanelWidget> panel_;
  vtkSmartPointer<vtkSegmentedRayCastQaListWidget> qa_;
  std::unique_ptr<QaReport> qaReport_;
  std::vector<QaPicture> qaViews_;
  std::vector<QaLine> qaLines_;
  int qaMarked_ = -1; ///< index in qaViews_ of the finding whose marks are shown, or -1
  vtkSmartPointer<vtkPolyData> qaMarkPoints_;
  vtkSmartPointer<vtkActor2D> qaMarks_;
  vtkSmartPointer<vtkCallbackCommand> marksCallback_;
  unsigned long marksObserver_ = 0;
  vtkSmartPointer<vtkCallbackCommand> callback_;
  vtkSmartPointer<vtkCallbackCommand> resetCallback_;
  unsigned long resetObserver_ = 0;
  vtkRenderer* renderer_ = nullptr;
  vtkRenderWindowInteractor* interactor_ = nullptr;
  std::vector<EntryTarget> entries_;
  int logicObserver_ = 0;
  // The slider being dragged: its own value is not echoed back to it.
  vtkObject* sender_ = nullptr;
};

} // namespace segrc
