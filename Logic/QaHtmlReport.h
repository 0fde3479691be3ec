#pragma once
/// @file QaHtmlReport.h
/// @brief The margin QA report as one self-contained HTML page: the tables, a plot per object,
/// each flag with its pictures, the passing structures and the command that made it, with the
/// pictures embedded, so that it opens in a browser from a file with nothing else.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "MarginQa.h"
#include "MarginQaReport.h"
#include "segrc_logic_export.h"

namespace segrc
{

/// One picture of a flagged structure as the page shows it: a PNG file (read when the page is
/// written) and the caption under it. A flag may have several (views from different sides).
struct QaHtmlPicture
{
  std::size_t object = 0;    ///< index in QaReport::objects
  std::size_t structure = 0; ///< index in ObjectQa::structures
  std::string png;
  std::string caption;
};

/// The rendered pictures (RenderQaPictures) with their captions: the view's margin, where the
/// camera looks from and the file's name. Pictures without a PNG are left out.
SEGRC_LOGIC_EXPORT std::vector<QaHtmlPicture> QaHtmlPictures(
  const std::vector<QaPicture>& pictures);

/// `text` safe inside HTML text and attribute values: control characters and bytes that are not
/// UTF-8 written out as PrintableText does, and & < > " ' as character references.
SEGRC_LOGIC_EXPORT std::string HtmlEscape(std::string_view text);

/// `bytes` in base64 (RFC 4648, with '=' padding, no line breaks).
SEGRC_LOGIC_EXPORT std::string Base64(const std::vector<std::uint8_t>& bytes);

/// The page: per object its statistics and a table of its shells, an inline SVG plot of the
/// shell's bright share and median against the margin, each flagged structure with its reason,
/// centroid (LPS and RAS) and every picture given for it (as data: URIs), the passing
/// structures, and `command` (the command line that made it). No external resource: no script,
/// font, style sheet or picture is fetched. A small inline script counts the pictures that
/// loaded (body's data-images and data-images-loaded) once the page has loaded. Throws
/// segrc::Error naming a picture that cannot be read or is over 64 MiB.
SEGRC_LOGIC_EXPORT std::string QaHtml(const QaReport& report,
                                      const std::vector<QaHtmlPicture>& pictures,
                                      const std::string& command);

/// QaHtml written to `path`. Throws segrc::Error naming the file when it cannot be written.
SEGRC_LOGIC_EXPORT void WriteQaHtml(const QaReport& report,
                                    const std::vector<QaHtmlPicture>& pictures,
                                    const std::string& command,
                                    const std::string& path);

} // namespace segrc
