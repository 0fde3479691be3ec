#include "OptionValues.h"

#include <cmath>
#include <cstdlib>

namespace segrc::options
{

std::optional<double> ParseNumber(const std::string& text)
{
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(value))
  {
    return std::nullopt;
  }
  return value;
}

std::optional<long> ParseInteger(const std::string& text)
{
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0')
  {
    return std::nullopt;
  }
  return value;
}

namespace
{
// The parts of `text` between separators, every one kept (a leading, doubled or trailing
// separator gives an empty part), except a trailing empty one when the format allows it.
std::vector<std::string> SplitSizes(const std::string& text, const SizeFormat& format)
{
  char separator = format.separators.empty() ? '\0' : format.separators.back();
  for (const char c : format.separators)
  {
    if (text.find(c) != std::string::npos)
    {
      separator = c;
      break;
    }
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t at = text.find(separator); at != std::string::npos;
       at = text.find(separator, start))
  {
    parts.push_back(text.substr(start, at - start));
    start = at + 1;
  }
  parts.push_back(text.substr(start));
  if (format.trailingSeparator && parts.back().empty())
  {
    parts.pop_back();
  }
  return parts;
}
} // namespace

std::optional<std::vector<int>> ParseSizes(const std::string& text, const SizeFormat& format)
{
  std::vector<int> sizes;
  for (const std::string& part : SplitSizes(text, format))
  {
    const std::optional<long> size = ParseInteger(part);
    if (!size || *size <= 0 || *size > format.largest)
    {
      return std::nullopt;
    }
    sizes.push_back(static_cast<int>(*size));
  }
  return sizes;
}

bool IsWidthAndHeight(const std::vector<int>& size, long largestSide, long largestArea)
{
  return size.size() == 2 && size[0] <= largestSide && size[1] <= largestSide &&
         static_cast<long>(size[0]) * size[1] <= largestArea;
}

} // namespace segrc::options
