#pragma once
// The study options every program takes (--image, --labels, --tubes, ...), parsed one way.

#include <set>
#include <string>

#include "CommandLine.h"
#include "Study.h"

namespace segrc::cli
{

/// The option names, to merge into a program's own.
std::set<std::string> StudyOptionNames();

/// The usage text of those options.
extern const char* const kStudyUsage;

/// Study files from the options (--phantom DIR names the phantom's files; explicit options
/// override them). Throws segrc::Error for bad values.
StudyFiles StudyFromOptions(const CommandLine& args);

} // namespace segrc::cli
