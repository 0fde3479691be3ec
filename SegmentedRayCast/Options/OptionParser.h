#pragma once
/// @file OptionParser.h
/// @brief The one command-line parser of the programs, the viewer and its module: "--name
/// value", "--name=value" and "--flag", what it refuses and how a refusal ends a program, and
/// the typed getters of the values it read.

#include <cstddef>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "segrc_options_export.h"

namespace segrc::options
{

/// A request a program cannot take as given (an unknown option, a missing or malformed value, a
/// value out of its range): the program exits with kUsageErrorExit, where bad input exits 1.
class SEGRC_OPTIONS_EXPORT UsageError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The exit code of a usage error.
constexpr int kUsageErrorExit = 2;

/// How a usage error ends a program: prints "PROGRAM: error: MESSAGE (see --help)" on stderr
/// and returns kUsageErrorExit, for the program to return from main.
SEGRC_OPTIONS_EXPORT int ReportUsageError(const char* program, const UsageError& error);

/// What a name (without "--") is to the reader of a command line.
enum class Kind
{
  Unknown, ///< no option of this reader
  Flag,    ///< given alone: --verbose
  Valued   ///< takes a value: --size 512x512 or --size=512x512
};

/// One option as it was given: its name without "--", and its value ("" for a flag).
struct Given
{
  std::string name;
  std::string value;
  Kind kind = Kind::Flag;
};

/// How a reader words two of its refusals, which the programs and the viewer have always worded
/// differently (the rest are worded alike).
struct Wording
{
  /// Ends the refusal `unexpected argument "WORD"` of a word that is not an option.
  std::string notAnOption = " (options start with --)";
  /// Ends the refusal `unknown option --NAME`.
  std::string unknownOption;
  /// The shortest word that is an option: with 3, "--" alone is a word that is not one; with 2,
  /// it is an option with no name, which no one takes.
  std::size_t shortestOption = 3;
};

/// Reads argv[1] to argv[argc - 1] in order; `kindOf` says what each name is. A valued option
/// takes the next word ("--margin 3") or what follows its '=' ("--margin=3"); a flag takes
/// nothing. Throws UsageError for a word that does not start with "--", an unknown option, a
/// valued option with no value (the end of the line, an empty "--name=", or a next word that is
/// an option: "option --margin needs a value (it is followed by --output)"), and a flag given
/// a value.
SEGRC_OPTIONS_EXPORT std::vector<Given> ReadArguments(
  int argc,
  char** argv,
  const std::function<Kind(const std::string& name)>& kindOf,
  const Wording& wording = {});

/// The value of the first --name in argv, given as "--name value" or "--name=value", or "" when
/// there is none: for an option that must be read before the others can be known (the viewer's
/// --module-path says where the modules are whose options the rest may be).
SEGRC_OPTIONS_EXPORT std::string FindValue(int argc, char** argv, const std::string& name);

/// @brief The options a reader kept, with typed getters: each valued option's last value, and
/// the flags given.
class SEGRC_OPTIONS_EXPORT Values
{
public:
  Values() = default;
  explicit Values(const std::vector<Given>& given);

  bool Has(const std::string& name) const;
  std::string Get(const std::string& name, const std::string& fallback = "") const;
  /// --name as a number (ParseNumber), or `fallback` when it was not given; a UsageError
  /// ("option --NAME needs a number, not "TEXT"") when it is not one.
  double GetNumber(const std::string& name, double fallback) const;
  /// --name as a whole number: a number (as GetNumber reads it) with no fraction and at most 1e9
  /// either side of 0 ("2.0" and "1e3" are whole); a UsageError otherwise.
  int GetWholeNumber(const std::string& name, int fallback) const;
  /// Every option that took a value, by name.
  const std::map<std::string, std::string>& All() const { return values_; }

private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

} // namespace segrc::options
