#pragma once
/// @file OptionValues.h
/// @brief How an option's value is read: numbers, integers and lists of sizes. The programs, the
/// viewer and its module read them one way, so that "3", "1e-2" or "256x256x100" mean the same
/// wherever they are given; each caller keeps its own ranges and words its own refusals.

#include <optional>
#include <string>
#include <vector>

#include "segrc_options_export.h"

namespace segrc::options
{

/// A finite number as C's strtod reads it ("3", "-0.5", "1e-3"; leading blanks are skipped),
/// taking the whole text; nothing for an empty text, trailing characters, inf or nan.
SEGRC_OPTIONS_EXPORT std::optional<double> ParseNumber(const std::string& text);

/// A decimal integer (an optional sign and digits, leading blanks skipped: not "2.0" nor "1e3"),
/// taking the whole text; nothing otherwise. One beyond the range of long reads as that end,
/// which every caller's own range then refuses.
SEGRC_OPTIONS_EXPORT std::optional<long> ParseInteger(const std::string& text);

/// How a list of sizes ("256x256x100", "900x700") is written; the defaults are the programs'
/// sizes (the viewer's --size has its own).
struct SizeFormat
{
  /// The sizes are separated by the first of these characters that the text holds, so that
  /// ",x" reads "256,256,100" and "256x256x100" (but not "256,256x100").
  std::string separators = ",x";
  /// Whether a separator may end the list: "256x256x" then reads as 256x256 and an empty text
  /// as no size at all, as the programs have always read their sizes.
  bool trailingSeparator = true;
  /// Each size is a decimal integer (ParseInteger) from 1 to this.
  long largest = 100000;
};

/// The sizes in `text`, or nothing when one of them is not an integer from 1 to
/// format.largest. How many there must be is the caller's to say.
SEGRC_OPTIONS_EXPORT std::optional<std::vector<int>> ParseSizes(const std::string& text,
                                                                const SizeFormat& format = {});

/// Whether `size` is a width and a height (two sizes), each at most `largestSide` and together
/// at most `largestArea` pixels.
SEGRC_OPTIONS_EXPORT bool IsWidthAndHeight(const std::vector<int>& size,
                                           long largestSide,
                                           long largestArea);

} // namespace segrc::options
