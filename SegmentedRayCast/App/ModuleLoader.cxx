#include "ModuleLoader.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <dlfcn.h>

namespace segrc
{

ModuleLoader::~ModuleLoader()
{
  for (auto it = opened_.rbegin(); it != opened_.rend(); ++it)
  {
    if (it->module && it->destroy)
    {
      it->destroy(it->module);
    }
  }
  // The libraries stay mapped (RTLD_NODELETE): a module's static initialisers may have registered
  // VTK object factories whose code VTK still calls when the process exits.
}

plugin::Module* ModuleLoader::Load(const std::string& path, std::vector<std::string>& messages)
{
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!handle)
  {
    const char* why = dlerror();
    messages.push_back(path + ": cannot be opened as a module: " + (why ? why : "unknown error"));
    return nullptr;
  }
  auto version = reinterpret_cast<segrc_module_interface_version_fn>(
    dlsym(handle, "segrc_module_interface_version"));
  auto create = reinterpret_cast<segrc_module_create_fn>(dlsym(handle, "segrc_module_create"));
  auto destroy = reinterpret_cast<segrc_module_destroy_fn>(dlsym(handle, "segrc_module_destroy"));
  if (!version || !create || !destroy)
  {
    messages.push_back(
      path + ": not a SegmentedRayCast module (it lacks the segrc_module_* entry points)");
    dlclose(handle);
    return nullptr;
  }
  const int theirs = version();
  if (theirs != plugin::kInterfaceVersion)
  {
    messages.push_back(path + ": refused: the module was built for module interface version " +
                       std::to_string(theirs) + ", and this host speaks version " +
                       std::to_string(plugin::kInterfaceVersion) +
                       "; rebuild the module against this host");
    dlclose(handle);
    return nullptr;
  }
  plugin::Module* module = create();
  if (!module)
  {
    messages.push_back(path + ": the module's segrc_module_create returned nothing");
    dlclose(handle);
    return nullptr;
  }
  opened_.push_back({ handle, module, destroy });
  modules_.push_back(module);
  return module;
}

void* ModuleLoader::EntryPoint(const plugin::Module* module, const char* name) const
{
  for (const Opened& o : opened_)
  {
    if (o.module == module)
    {
      return dlsym(o.handle, name);
    }
  }
  return nullptr;
}

void ModuleLoader::LoadFrom(const std::vector<std::string>& folders,
                            std::vector<std::string>& messages)
{
  namespace fs = std::filesystem;
  for (const std::string& folder : folders)
  {
    std::error_code ec;
    if (!fs::is_directory(folder, ec))
    {
      continue;
    }
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(folder, ec))
    {
      if (entry.is_regular_file() && entry.path().extension() == ".so")
      {
        files.push_back(entry.path().string());
      }
    }
    std::sort(files.begin(), files.end());
    for (const std::string& file : files)
    {
      Load(file, messages);
    }
  }
}

std::vector<std::string> ModuleLoader::SearchPath(const std::string& explicitPath,
                                                  const std::string& programPath)
{
  std::vector<std::string> folders;
  auto split = [&](const std::string& list)
  {
    std::istringstream in(list);
    std::string folder;
    while (std::getline(in, folder, ':'))
    {
      if (!folder.empty())
      {
        folders.push_back(folder);
      }
    }
  };
  if (!explicitPath.empty())
  {
    split(explicitPath);
    return folders;
  }
  if (const char* env = std::getenv("SEGRC_MODULE_PATH"))
  {
    split(env);
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path program = fs::canonical(programPath, ec);
  if (!ec)
  {
    folders.push_back((program.parent_path().parent_path() / "lib" / "segrc-modules").string());
  }
  return folders;
}

} // namespace segrc
