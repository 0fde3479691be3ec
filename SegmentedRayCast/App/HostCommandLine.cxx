#include "HostCommandLine.h"

#include <iostream>
#include <limits>
#include <new>
#include <optional>

#include "OptionValues.h"

namespace segrc::host
{

int RunHost(const char* name, const std::function<int()>& body)
{
  try
  {
    return body();
  }
  catch (const options::UsageError& e)
  {
    return options::ReportUsageError(name, e);
  }
  catch (const std::bad_alloc&)
  {
    std::cerr << name << ": error: out of memory\n";
    return 1;
  }
  catch (const std::exception& e)
  {
    std::cerr << name << ": error: " << e.what() << "\n";
    return 1;
  }
}

std::pair<int, int> ParseSize(const std::string& text, const std::string& option)
{
  constexpr long kLargest = 1000000;
  const std::optional<std::vector<int>> size = options::ParseSizes(text, { "xX", false, kLargest });
  if (!size || !options::IsWidthAndHeight(*size, kLargest, std::numeric_limits<long>::max()))
  {
    throw options::UsageError("--" + option + " needs a width and a height like 900x700, not \"" +
                              text + "\"");
  }
  return { (*size)[0], (*size)[1] };
}

CommandLine::CommandLine(int argc,
                         char** argv,
                         const std::set<std::string>& valued,
                         const std::set<std::string>& flags,
                         const std::vector<plugin::Module*>& modules)
{
  // The host's own options first; any other belongs to the first module that claims it.
  std::map<std::string, const plugin::Module*> owners;
  auto kindOf = [&](const std::string& name)
  {
    if (flags.count(name))
      return options::Kind::Flag;
    if (valued.count(name))
      return options::Kind::Valued;
    for (const plugin::Module* m : modules)
    {
      const int kind = m->OptionKind(name.c_str());
      if (kind >= 0)
      {
        owners[name] = m;
        return kind == 1 ? options::Kind::Valued : options::Kind::Flag;
      }
    }
    return options::Kind::Unknown;
  };
  std::vector<options::Given> own;
  for (const options::Given& given : options::ReadArguments(argc, argv, kindOf))
  {
    const auto owner = owners.find(given.name);
    if (owner != owners.end())
      moduleOptions_[owner->second].emplace_back(given.name, given.value);
    else
      own.push_back(given);
  }
  own_ = options::Values(own);
}

plugin::Options CommandLine::ModuleOptions(const plugin::Module* module) const
{
  const auto it = moduleOptions_.find(module);
  return it == moduleOptions_.end() ? plugin::Options{} : it->second;
}

} // namespace segrc::host
