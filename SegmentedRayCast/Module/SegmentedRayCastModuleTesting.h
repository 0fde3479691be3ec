#pragma once
/// @file SegmentedRayCastModuleTesting.h
/// @brief The SegmentedRayCast module's test interface: its study and its widgets, by their own
/// types, for the tests that drive the module in a real window and check what each event did.
///
/// This is not part of the plugin boundary (SegmentedRayCastPluginAPI.h), which hands out no
/// object, and no host includes it. A test that opened the module like any host asks the
/// module's library for it through the C entry point segrc_module_testing (ModuleLoader's
/// EntryPoint finds it), which answers only for a module that library made. The test must link
/// the same shared libraries as the module (the study, the mapper and the widgets), as the
/// interaction test does.

class vtkSegmentedRayCastDilationWidget;
class vtkSegmentedRayCastPanelWidget;
class vtkSegmentedRayCastQaListWidget;
class vtkSegmentedRayCastStudy;

namespace segrc
{
namespace plugin
{
class Module;
}

/// @brief What the module's tests see of it. Each object stays the module's: valid while the
/// module lives, and never to be deleted by the test.
class ModuleTesting
{
public:
  /// The study: its logic (state, observers, loading) and its mapper (the last frame drawn).
  virtual vtkSegmentedRayCastStudy* Study() = 0;
  /// The panel: the object list, the mode line, the readout and the help overlay.
  virtual vtkSegmentedRayCastPanelWidget* Panel() = 0;
  /// The sliders of the label margin (mm) and of the tube radius factor.
  virtual vtkSegmentedRayCastDilationWidget* MarginSlider() = 0;
  virtual vtkSegmentedRayCastDilationWidget* FactorSlider() = 0;
  /// The margin QA list.
  virtual vtkSegmentedRayCastQaListWidget* QaList() = 0;

protected:
  ~ModuleTesting() = default;
};

} // namespace segrc

extern "C"
{
  /// The test interface of `module`, or nullptr for a module this library did not make.
  typedef segrc::ModuleTesting* (*segrc_module_testing_fn)(segrc::plugin::Module* module);
}
