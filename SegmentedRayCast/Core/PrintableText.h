#pragma once
/// @file PrintableText.h
/// @brief Text that came from a file (a segment name, a colour table's label, a curve's name, a
/// message quoting them), made safe to show on a terminal or in a list.

#include <string>
#include <string_view>

#include "segrc_core_export.h"

namespace segrc
{

/// `text` with its control characters written out, so that a name can neither start a new line
/// (and forge a "warning:" line in a report) nor send an escape sequence to the terminal:
/// newline, carriage return and tab as \n, \r and \t, other C0 control bytes and DEL as \x1b
/// and the like, the C1 controls (U+0080..U+009F) as \u009b, and bytes that are not UTF-8 as
/// \xNN. Printable ASCII and valid UTF-8 are kept as they are. JSON output does not need it:
/// its writer escapes these characters its own way.
SEGRC_CORE_EXPORT std::string PrintableText(std::string_view text);

} // namespace segrc
