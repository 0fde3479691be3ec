#pragma once
// The host's command line: its own options, and those its modules claim (Module::OptionKind),
// handed on to them unread. The host has no other parser: it does not know what a study is.

#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "SegmentedRayCastPluginAPI.h"

namespace segrc::host
{

/// A request the host cannot take (an unknown option, a missing or malformed value): exit 2.
class UsageError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Runs `body`; prints "NAME: error: MESSAGE" and returns 2 for a UsageError, 1 for any other
/// exception.
int RunHost(const char* name, const std::function<int()>& body);

/// The value of --name in argv, or "" (read before the modules are loaded: --module-path).
std::string FindOption(int argc, char** argv, const std::string& name);

/// Parses "WxH" into two positive sizes; the modules say whether they can draw that large.
std::pair<int, int> ParseSize(const std::string& text, const std::string& option);

class CommandLine
{
public:
  /// Throws UsageError for an option neither the host nor any module knows, or a missing value.
  CommandLine(int argc,
              char** argv,
              const std::set<std::string>& valued,
              const std::set<std::string>& flags,
              const std::vector<plugin::Module*>& modules);

  bool Has(const std::string& name) const { return values_.count(name) || flags_.count(name); }
  std::string Get(const std::string& name, const std::string& fallback = "") const;
  /// The options a module claimed, in the order given.
  plugin::Options ModuleOptions(const plugin::Module* module) const;

private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  std::map<const plugin::Module*, plugin::Options> moduleOptions_;
};

} // namespace segrc::host
