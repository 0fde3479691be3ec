#pragma once
/// @file SegmentedRayCastModule.h
/// @brief The loadable module: its logic, its render delegate and widgets, wired together.

#include <memory>
#include <vector>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "SegmentedRayCastLogic.h"
#include "SegmentedRayCastPluginAPI.h"

class vtkCallbackCommand;
class vtkObject;
class vtkRenderer;
class vtkRenderWindowInteractor;
class vtkSegmentedRayCastDilationWidget;
class vtkSegmentedRayCastMapper;
class vtkSegmentedRayCastPanelWidget;
class vtkVolume;

namespace segrc
{

/// @brief The SegmentedRayCast module. The only place where logic, render delegate and widgets
/// meet: widget events become logic calls, and logic changes become mapper settings, panel texts
/// and a new render.
class SegmentedRayCastModule : public plugin::Module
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
  SegmentedRayCastLogic& Logic() override { return logic_; }
  void AddToViewer(vtkRenderer* renderer, vtkRenderWindowInteractor* interactor) override;
  void RemoveFromViewer() override;
  int RunSelfTests(std::ostream& log) override;

  vtkObject* ViewerObject(const char* role) override;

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
  void OnLogicChange(SegmentedRayCastLogic::Change change);
  void Sync();
  void Render();

  SegmentedRayCastLogic logic_;
  vtkSmartPointer<vtkSegmentedRayCastMapper> mapper_;
  vtkSmartPointer<vtkVolume> volume_;
  vtkSmartPointer<vtkSegmentedRayCastDilationWidget> margin_;
  vtkSmartPointer<vtkSegmentedRayCastDilationWidget> factor_;
  vtkSmartPointer<vtkSegmentedRayCastPanelWidget> panel_;
  vtkSmartPointer<vtkCallbackCommand> callback_;
  vtkRenderer* renderer_ = nullptr;
  vtkRenderWindowInteractor* interactor_ = nullptr;
  std::vector<EntryTarget> entries_;
  int logicObserver_ = 0;
  bool syncing_ = false;
};

} // namespace segrc
