#pragma once
/// @file LabelDescriptionIO.h
/// @brief ITK-SNAP label description files (IDX R G B A VIS MSH "LABEL").

#include <string>
#include <vector>

#include "LabelMap.h"
#include "segrc_logic_export.h"

namespace segrc
{

/// Reads the labels an ITK-SNAP description file names (label 0, "Clear Label", is skipped).
/// Throws segrc::Error naming the file and line for a line that does not parse.
SEGRC_LOGIC_EXPORT std::vector<LabelObject> ReadLabelDescriptions(const std::string& path);

/// Writes objects as an ITK-SNAP description file that ITK-SNAP and this reader both accept.
SEGRC_LOGIC_EXPORT void WriteLabelDescriptions(const std::vector<LabelObject>& objects,
                                               const std::string& path);

} // namespace segrc
