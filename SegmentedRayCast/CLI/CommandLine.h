#pragma once
// A small option parser shared by the command-line programs: `--name value` and `--flag`.

#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "Error.h"
#include "Study.h"
#include "StudyOptions.h"

namespace segrc::cli
{

/// A request the program cannot take as given (an unknown option, a missing or malformed value,
/// a value out of its range): the programs exit 2 for these, and 1 for bad input files.
class UsageError : public Error
{
public:
  using Error::Error;
};

/// The one error path of the programs: runs `body` and returns its exit code, or prints
/// "NAME: error: MESSAGE" on stderr and returns 2 for a UsageError, 1 for any other error
/// (bad input, a failed write, memory exhausted).
int RunProgram(const char* name, const std::function<int()>& body);

/// "segrc_render 0.1.0": what --version prints.
std::string VersionLine(const char* program);

class CommandLine
{
public:
  /// `valued` options take a value, `flags` do not; every program also takes --version, --quiet
  /// (errors only) and --verbose (what was chosen and what it cost). Throws segrc::Error for an
  /// unknown option or a missing value, and for --quiet with --verbose.
  CommandLine(int argc,
              char** argv,
              const std::set<std::string>& valued,
              const std::set<std::string>& flags);

  bool Has(const std::string& name) const { return values_.count(name) || flags_.count(name); }
  std::string Get(const std::string& name, const std::string& fallback = "") const;
  double GetNumber(const std::string& name, double fallback) const;
  int GetInt(const std::string& name, int fallback) const;
  /// Every option that took a value, by name.
  const std::map<std::string, std::string>& Values() const { return values_; }

  /// Notes (warnings, the chosen window and framing) go to stderr unless --quiet; details
  /// (timings, buffer sizes) only with --verbose. Results go to stdout either way.
  bool Quiet() const { return flags_.count("quiet") != 0; }
  bool Verbose() const { return flags_.count("verbose") != 0; }
  /// Prints "PROGRAM: TEXT" on stderr unless --quiet.
  void Note(const char* program, const std::string& text) const;
  /// Prints "PROGRAM: TEXT" on stderr with --verbose only.
  void Detail(const char* program, const std::string& text) const;

private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

/// Parses "256x256x100" (or "256,256,100") into three positive sizes.
std::vector<int> ParseSize(const std::string& text, const std::string& option);

/// Parses a viewport or window size "WxH" within the limits every camera has (CameraLimits);
/// throws a UsageError naming the option and the limits otherwise.
std::pair<int, int> ParseViewportSize(const std::string& text, const std::string& option);

using segrc::kStudyUsage;
using segrc::StudyOptionNames;

/// The logic's segrc::StudyFromOptions on the command line's values; a bad value is a
/// UsageError.
StudyFiles StudyFromOptions(const CommandLine& args);

} // namespace segrc::cli
