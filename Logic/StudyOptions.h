#pragma once
/// @file StudyOptions.h
/// @brief The study options every program and host takes (--image, --labels, --tubes, ...),
/// parsed one way from name/value pairs, so the batch programs and the module agree.

#include <map>
#include <set>
#include <string>

#include "Study.h"
#include "segrc_logic_export.h"

namespace segrc
{

/// The option names (without "--"), all of which take a value.
SEGRC_LOGIC_EXPORT std::set<std::string> StudyOptionNames();

/// The usage text of those options.
SEGRC_LOGIC_EXPORT extern const char* const kStudyUsage;

/// Study files from the options given (name -> value; --phantom DIR names the phantom's files,
/// explicit options override them). Names that are not study options are ignored. Throws
/// segrc::Error naming the option for a bad value.
SEGRC_LOGIC_EXPORT StudyFiles StudyFromOptions(const std::map<std::string, std::string>& options);

/// How a study file is read.
struct StudyReadOptions
{
  /// Follow absolute paths and paths that leave the study file's folder ("..").
  bool allowOutsidePaths = false;
};

/// A study file (.segrc): the same options, one per line as "name value" ("--name value" too),
/// '#' starting a comment at the start of a line or after a blank, blank lines ignored; paths
/// relative to the file's folder, and refused when absolute or outside it unless
/// `options.allowOutsidePaths`. What a host that opens one file (ParaView) reads a whole study
/// from: "phantom ." names the phantom's files in that folder. Throws segrc::Error naming the
/// file and line for an unknown option ("threads" too: it is the program's), one without a
/// value or given twice, a path outside the folder, and the file for one that is missing, not a
/// regular file, not text or over 64 KiB.
SEGRC_LOGIC_EXPORT StudyFiles ReadStudyFile(const std::string& path,
                                            const StudyReadOptions& options = {});

} // namespace segrc
