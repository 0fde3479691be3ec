#pragma once
/// @file SegmentedRayCastPluginAPI.h
/// @brief The versioned interface between a host viewer and a loadable module.
///
/// A module is a shared library that exports three C functions. The host calls
/// segrc_module_interface_version() first and refuses the module unless it returns the host's
/// own kInterfaceVersion; only then does it call segrc_module_create(). The C++ objects that
/// cross the boundary are the abstract Module below and VTK objects (the host and the modules
/// must use the same VTK and the same C++ standard library, as Slicer's loadable modules do).

#include <iosfwd>

class vtkObject;
class vtkRenderer;
class vtkRenderWindowInteractor;

namespace segrc
{
class SegmentedRayCastLogic;

namespace plugin
{

/// Bump on any change to Module or to the C entry points.
constexpr int kInterfaceVersion = 1;

/// @brief What a module offers a host, in the spirit of a Slicer loadable module: metadata, its
/// headless logic, what it adds to a viewer, and its self-tests.
class Module
{
public:
  virtual ~Module() = default;
  virtual const char* Name() const = 0;
  virtual const char* Title() const = 0;
  virtual const char* Version() const = 0;
  virtual const char* Help() const = 0;
  virtual const char* Acknowledgement() const = 0;

  /// The module's logic (owned by the module).
  virtual SegmentedRayCastLogic& Logic() = 0;

  /// Adds the module's props and widgets to a viewer's renderer and interactor; the host keeps
  /// both alive until RemoveFromViewer() or destruction.
  virtual void AddToViewer(vtkRenderer* renderer, vtkRenderWindowInteractor* interactor) = 0;
  virtual void RemoveFromViewer() = 0;
  /// The shortcuts and what they do, one per line (shown by the help overlay).
  virtual const char* Shortcuts() const = 0;
  /// The VTK objects the module put in the viewer, by role ("mapper", "panel", "margin-slider",
  /// "factor-slider"), for hosts that script them and for tests; nullptr for an unknown role.
  virtual vtkObject* ViewerObject(const char* role) = 0;

  /// Runs the module's self-tests, writing what each checks to `log`; returns the number that
  /// failed (0 = all passed).
  virtual int RunSelfTests(std::ostream& log) = 0;
};

} // namespace plugin
} // namespace segrc

/// The C entry points every module exports (declared here for the modules; the host looks them
/// up by name).
extern "C"
{
  typedef int (*segrc_module_interface_version_fn)();
  typedef segrc::plugin::Module* (*segrc_module_create_fn)();
  typedef void (*segrc_module_destroy_fn)(segrc::plugin::Module*);
}
