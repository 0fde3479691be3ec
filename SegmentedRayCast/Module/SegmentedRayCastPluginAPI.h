#pragma once
/// @file SegmentedRayCastPluginAPI.h
/// @brief The versioned interface between a host viewer and a loadable module.
///
/// A module is a shared library that exports three C functions. The host calls
/// segrc_module_interface_version() first and refuses the module unless it returns the host's
/// own kInterfaceVersion; only then does it call segrc_module_create(). The C++ objects that
/// cross the boundary are the abstract Module below and the host's VTK renderer and interactor
/// (the host and the modules must use the same VTK and the same C++ standard library, as
/// Slicer's loadable modules do). A module hands out none of its own objects: what a host learns
/// of it, it learns through Module's calls, and what a host does to it, it does through them or
/// through the events of the window it gave the module.

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

class vtkRenderer;
class vtkRenderWindowInteractor;

namespace segrc
{
namespace plugin
{

/// Bump on any change to Module or to the C entry points (3: Module no longer hands out its VTK
/// objects by role).
constexpr int kInterfaceVersion = 3;

/// Options from the host's command line, in order: name without "--", and value ("" for a flag).
using Options = std::vector<std::pair<std::string, std::string>>;

/// @brief What a module offers a host, in the spirit of a Slicer loadable module: metadata, its
/// options and data loading, what it adds to a viewer, and its self-tests. The host sees only
/// this interface and VTK's classes, never the module's own (its logic stays inside).
class Module
{
public:
  virtual ~Module() = default;
  virtual const char* Name() const = 0;
  virtual const char* Title() const = 0;
  virtual const char* Version() const = 0;
  virtual const char* Help() const = 0;
  virtual const char* Acknowledgement() const = 0;

  // Data. The host knows nothing of what a study is: it passes on the options the module says
  // are its own and shows what the module answers.

  /// The module's command-line options and what each does, for the host's --help.
  virtual const char* OptionsHelp() const = 0;
  /// 1 when `name` (without "--") is an option of the module that takes a value, 0 for a flag,
  /// -1 when it is not the module's.
  virtual int OptionKind(const char* name) const = 0;
  /// Loads the data the options name (the module's own options only). Returns 0 when loaded, 1
  /// when a file is bad (nothing the user had is lost) and 2 when an option's value is; `message`
  /// says what, naming the file or the option. With no data options the module loads its
  /// built-in example, as LoadExample() does.
  virtual int Load(const Options& options, std::string& message) = 0;
  /// Loads the module's built-in example data (a phantom), with sizes 0 for its default.
  virtual int LoadExample(int nx, int ny, int nz, std::string& message) = 0;
  /// Warnings of the last load, for the host to show.
  virtual std::vector<std::string> Warnings() const = 0;
  /// Empty when the module can draw into a viewport of this size, else why not (the host
  /// refuses the size with this message).
  virtual std::string CheckViewportSize(int width, int height) const = 0;

  /// Adds the module's props and widgets to a viewer's renderer and interactor; the host keeps
  /// both alive until RemoveFromViewer() or destruction.
  virtual void AddToViewer(vtkRenderer* renderer, vtkRenderWindowInteractor* interactor) = 0;
  virtual void RemoveFromViewer() = 0;
  /// The shortcuts and what they do, one per line (shown by the help overlay).
  virtual const char* Shortcuts() const = 0;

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
