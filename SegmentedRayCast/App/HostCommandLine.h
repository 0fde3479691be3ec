#pragma once
// The host's command line: its own options, and those its modules claim (Module::OptionKind),
// handed on to them unread. It is read by the project's one option parser (OptionParser.h), the
// programs' own: `--name value`, `--name=value` and `--flag`. The host does not know what a
// study is.

#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "OptionParser.h"
#include "SegmentedRayCastPluginAPI.h"

namespace segrc::host
{

/// Runs `body`; prints "NAME: error: MESSAGE" and returns 2 for a UsageError (the parser's
/// options::UsageError), 1 for any other exception.
int RunHost(const char* name, const std::function<int()>& body);

/// Parses "WxH" (or "WXH") into two sizes from 1 to 1000000; the modules say whether they can
/// draw that large.
std::pair<int, int> ParseSize(const std::string& text, const std::string& option);

class CommandLine
{
public:
  /// Throws options::UsageError for an option neither the host nor any module knows, or a
  /// missing value.
  CommandLine(int argc,
              char** argv,
              const std::set<std::string>& valued,
              const std::set<std::string>& flags,
              const std::vector<plugin::Module*>& modules);

  bool Has(const std::string& name) const { return own_.Has(name); }
  std::string Get(const std::string& name, const std::string& fallback = "") const
  {
    return own_.Get(name, fallback);
  }
  /// The options a module claimed, in the order given.
  plugin::Options ModuleOptions(const plugin::Module* module) const;

private:
  options::Values own_;
  std::map<const plugin::Module*, plugin::Options> moduleOptions_;
};

} // namespace segrc::host
