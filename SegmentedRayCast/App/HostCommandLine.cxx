#include "HostCommandLine.h"

#include <cstdlib>
#include <iostream>
#include <new>

namespace segrc::host
{

int RunHost(const char* name, const std::function<int()>& body)
{
  try
  {
    return body();
  }
  catch (const UsageError& e)
  {
    std::cerr << name << ": error: " << e.what() << " (see --help)\n";
    return 2;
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

std::string FindOption(int argc, char** argv, const std::string& name)
{
  for (int a = 1; a + 1 < argc; ++a)
  {
    if (argv[a] == "--" + name)
    {
      return argv[a + 1];
    }
  }
  return "";
}

std::pair<int, int> ParseSize(const std::string& text, const std::string& option)
{
  char* end = nullptr;
  const long w = std::strtol(text.c_str(), &end, 10);
  const bool separator = *end == 'x' || *end == 'X';
  const char* rest = separator ? end + 1 : end;
  const long h = std::strtol(rest, &end, 10);
  if (!separator || *end != '\0' || end == rest || w <= 0 || h <= 0 || w > 1000000 || h > 1000000)
  {
    throw UsageError("--" + option + " needs a width and a height like 900x700, not \"" + text +
                     "\"");
  }
  return { static_cast<int>(w), static_cast<int>(h) };
}

CommandLine::CommandLine(int argc,
                         char** argv,
                         const std::set<std::string>& valued,
                         const std::set<std::string>& flags,
                         const std::vector<plugin::Module*>& modules)
{
  for (int a = 1; a < argc; ++a)
  {
    const std::string arg = argv[a];
    if (arg.rfind("--", 0) != 0 || arg.size() < 3)
    {
      throw UsageError("unexpected argument \"" + arg + "\" (options start with --)");
    }
    const std::string name = arg.substr(2);
    int kind = flags.count(name) ? 0 : valued.count(name) ? 1 : -1;
    const plugin::Module* owner = nullptr;
    for (const plugin::Module* m : modules)
    {
      if (kind < 0 && (kind = m->OptionKind(name.c_str())) >= 0)
      {
        owner = m;
      }
    }
    if (kind < 0)
    {
      throw UsageError("unknown option " + arg);
    }
    std::string value;
    if (kind == 1)
    {
      // "--labels --tubes t.tre": the next word is an option, not the value.
      const bool nextIsOption = a + 1 < argc && std::string(argv[a + 1]).rfind("--", 0) == 0 &&
                                std::string(argv[a + 1]).size() > 2;
      if (a + 1 >= argc || nextIsOption)
      {
        throw UsageError(
          "option --" + name + " needs a value" +
          (nextIsOption ? std::string(" (it is followed by ") + argv[a + 1] + ")" : ""));
      }
      value = argv[++a];
    }
    if (owner)
      moduleOptions_[owner].emplace_back(name, value);
    else if (kind == 1)
      values_[name] = value;
    else
      flags_.insert(name);
  }
}

std::string CommandLine::Get(const std::string& name, const std::string& fallback) const
{
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

plugin::Options CommandLine::ModuleOptions(const plugin::Module* module) const
{
  const auto it = moduleOptions_.find(module);
  return it == moduleOptions_.end() ? plugin::Options{} : it->second;
}

} // namespace segrc::host
