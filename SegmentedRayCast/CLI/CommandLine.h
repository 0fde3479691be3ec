#pragma once
// The command-line programs' options: the study options and each program's own, read by the
// project's one parser (OptionParser.h): `--name value`, `--name=value` and `--flag`.

#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "OptionParser.h"
#include "Study.h"
#include "StudyOptions.h"

namespace segrc::cli
{

/// A request the program cannot take as given (an unknown option, a missing or malformed value,
/// a value out of its range): the programs exit 2 for these, and 1 for bad input files. The
/// parser's own type: every program, the viewer and its module throw this one.
using UsageError = options::UsageError;

/// The one error path of the programs: runs `body` and returns its exit code, or prints
/// "NAME: error: MESSAGE" on stderr and returns 2 for a UsageError, 1 for any other error
/// (bad input, a failed write, memory exhausted).
int RunProgram(const char* name, const std::function<int()>& body);

/// "segrc_render 0.1.0": what --version prints.
std::string VersionLine(const char* program);

class CommandLine;
/// What every program does first: prints the version line for --version, or `usage` for
/// --help, on stdout. Returns whether it did (the program then exits 0).
bool AnsweredVersionOrHelp(const CommandLine& args, const char* program, const std::string& usage);

class CommandLine : public options::Values
{
public:
  /// `valued` options take a value, `flags` do not; every program also takes --version, --quiet
  /// (errors only) and --verbose (what was chosen and what it cost). Throws UsageError for an
  /// unknown option or a missing value, and for --quiet with --verbose.
  CommandLine(int argc,
              char** argv,
              const std::set<std::string>& valued,
              const std::set<std::string>& flags);

  /// Notes (warnings, the chosen window and framing) go to stderr unless --quiet; details
  /// (timings, buffer sizes) only with --verbose. Results go to stdout either way.
  bool Quiet() const { return Has("quiet"); }
  bool Verbose() const { return Has("verbose"); }
  /// Prints "PROGRAM: TEXT" on stderr unless --quiet.
  void Note(const char* program, const std::string& text) const;
  /// Prints "PROGRAM: TEXT" on stderr with --verbose only.
  void Detail(const char* program, const std::string& text) const;
};

/// Parses "256x256x100" (or "256,256,100") into positive sizes of at most 100000, as many as
/// are given (the caller says how many it needs).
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
