#pragma once
/// @file ModuleLoader.h
/// @brief How a host finds and opens loadable modules (like Slicer's additional module paths).

#include <memory>
#include <string>
#include <vector>

#include "SegmentedRayCastPluginAPI.h"

namespace segrc
{

/// @brief Opens every module in a set of folders. A module is a shared library exporting the
/// C entry points of SegmentedRayCastPluginAPI.h; one built for another interface version is
/// refused with a message that says so, and never has its code run beyond the version query.
class ModuleLoader
{
public:
  ModuleLoader() = default;
  ~ModuleLoader();
  ModuleLoader(const ModuleLoader&) = delete;
  ModuleLoader& operator=(const ModuleLoader&) = delete;

  /// Loads the modules of each folder (files ending in .so), in name order. Refusals and
  /// failures are appended to `messages`, each naming the file.
  void LoadFrom(const std::vector<std::string>& folders, std::vector<std::string>& messages);
  /// Loads one module file; returns nullptr and appends a message on refusal.
  plugin::Module* Load(const std::string& path, std::vector<std::string>& messages);

  const std::vector<plugin::Module*>& Modules() const { return modules_; }

  /// A C entry point `name` of the library that made `module`, beside the plugin interface's
  /// three (a module's test interface, SegmentedRayCastModuleTesting.h); nullptr when that
  /// library has none of that name or `module` is not one this loader opened.
  void* EntryPoint(const plugin::Module* module, const char* name) const;

  /// The folders to search: `explicitPath` (colon-separated) if given, else $SEGRC_MODULE_PATH,
  /// then the segrc-modules folder next to the host's own lib folder.
  static std::vector<std::string> SearchPath(const std::string& explicitPath,
                                             const std::string& programPath);

private:
  struct Opened
  {
    void* handle = nullptr;
    plugin::Module* module = nullptr;
    segrc_module_destroy_fn destroy = nullptr;
  };
  std::vector<Opened> opened_;
  std::vector<plugin::Module*> modules_;
};

} // namespace segrc
