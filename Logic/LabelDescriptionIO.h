#pragma once
/// @file LabelDescriptionIO.h
/// @brief Label names and colours: ITK-SNAP label descriptions and 3D Slicer colour tables.

#include <string>
#include <vector>

#include "LabelMap.h"
#include "segrc_logic_export.h"

namespace segrc
{

/// Reads the labels a description file names: an ITK-SNAP label description file
/// (IDX R G B A VIS MSH "LABEL"), or a 3D Slicer colour table (.ctbl or colour .txt:
/// IDX NAME R G B A with colours 0..255), told apart line by line by the quoted name. Label 0
/// (the background) is skipped. Throws segrc::Error naming the file and line for a line that
/// does not parse or a colour field that is not a number (NaN, inf). A UTF-8 byte-order mark is
/// skipped.
SEGRC_LOGIC_EXPORT std::vector<LabelObject> ReadLabelDescriptions(const std::string& path);

/// As above, with what the file says that the reader lets pass, each once in `warnings`: colour
/// values outside 0..255 (clamped, as Slicer does) and a label given on several lines (the last
/// one is used).
SEGRC_LOGIC_EXPORT std::vector<LabelObject> ReadLabelDescriptions(
  const std::string& path,
  std::vector<std::string>& warnings);

/// Writes objects as an ITK-SNAP description file that ITK-SNAP and this reader both accept.
SEGRC_LOGIC_EXPORT void WriteLabelDescriptions(const std::vector<LabelObject>& objects,
                                               const std::string& path);

} // namespace segrc
