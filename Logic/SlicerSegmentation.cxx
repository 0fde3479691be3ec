#include "SlicerSegmentation.h"

#include <cstdint>
#include <limits>
#include <set>
#include <sstream>

#include "Error.h"
#include "FileChecks.h"

namespace segrc
{

namespace
{
// Object ids are 16-bit and 0 is the background: no file can name more segments than this.
constexpr std::int64_t kMaxSegments = 65534;

const std::string* Find(const std::map<std::string, std::string>& header, const std::string& key)
{
  const auto it = header.find(key);
  return it == header.end() ? nullptr : &it->second;
}

// The N of every "Segment<N>_..." key, in numerical order. Reading every entry that is there
// (rather than counting up from 0 until one is missing) keeps the segments after a gap.
std::set<std::int64_t> SegmentNumbers(const std::map<std::string, std::string>& header,
                                      const std::string& path)
{
  std::set<std::int64_t> numbers;
  for (const auto& [key, value] : header)
  {
    if (key.rfind("Segment", 0) != 0)
    {
      continue;
    }
    const std::size_t digits = key.find_first_not_of("0123456789", 7);
    if (digits == 7 || digits == std::string::npos || key[digits] != '_')
    {
      continue; // another key (Segmentation_MasterRepresentation, say)
    }
    numbers.insert(files::Integer(path, key, key.substr(7, digits - 7), 0, kMaxSegments - 1));
  }
  if (static_cast<std::int64_t>(numbers.size()) > kMaxSegments)
  {
    throw Error(path + ": the segment table has more than " + std::to_string(kMaxSegments) +
                " segments");
  }
  return numbers;
}

glm::vec4 SegmentColor(const std::string& path, const std::string& field, const std::string& text)
{
  std::istringstream in(text);
  float rgb[3] = { -1.0f, -1.0f, -1.0f };
  in >> rgb[0] >> rgb[1] >> rgb[2];
  for (float c : rgb)
  {
    if (!in || !(c >= 0.0f && c <= 1.0f))
    {
      throw Error(path + ": " + field + " is \"" + text + "\"; it needs three numbers from 0 to 1");
    }
  }
  return { rgb[0], rgb[1], rgb[2], 1.0f };
}

// A whole number, range-checked before it is narrowed (a value past 32 bits must not wrap).
std::int64_t WholeNumber(const std::string& path,
                         const std::string& field,
                         const std::string& text,
                         std::int64_t lo,
                         std::int64_t hi)
{
  return files::Integer(path, field, files::Trim(text), lo, hi);
}

SlicerSegment ReadSegment(const std::map<std::string, std::string>& header,
                          std::int64_t n,
                          unsigned layers,
                          const std::string& path)
{
  const std::string prefix = "Segment" + std::to_string(n) + "_";
  const std::string* id = Find(header, prefix + "ID");
  const std::string* name = Find(header, prefix + "Name");
  SlicerSegment s;
  s.id = id ? *id : prefix + "ID";
  s.name = name && !name->empty() ? *name : s.id;
  if (const std::string* color = Find(header, prefix + "Color"))
  {
    s.color = SegmentColor(path, prefix + "Color", *color);
  }
  const std::string* value = Find(header, prefix + "LabelValue");
  const std::string* layer = Find(header, prefix + "Layer");
  s.labelValue =
    value ? static_cast<int>(WholeNumber(path, prefix + "LabelValue", *value, 1, 65535)) : 1;
  // Before Slicer 4.11: one layer per segment, its number.
  const std::int64_t l =
    layer ? WholeNumber(path, prefix + "Layer", *layer, 0, std::numeric_limits<std::int64_t>::max())
          : (value ? 0 : n);
  if (l >= static_cast<std::int64_t>(layers))
  {
    throw Error(path + ": " + prefix + "Layer is " + std::to_string(l) + " but the file has " +
                std::to_string(layers) + " layer" + (layers == 1 ? "" : "s"));
  }
  s.layer = static_cast<int>(l);
  return s;
}

// One warning for all the numbers missing between the first and the last entry.
void WarnAboutGaps(const std::set<std::int64_t>& numbers,
                   const std::string& path,
                   std::vector<std::string>& warnings)
{
  std::vector<std::int64_t> missing;
  std::int64_t expected = 0;
  for (const std::int64_t n : numbers)
  {
    for (; expected < n && missing.size() < 5; ++expected)
    {
      missing.push_back(expected);
    }
    expected = n + 1;
  }
  const std::int64_t count = *numbers.rbegin() + 1 - static_cast<std::int64_t>(numbers.size());
  if (count == 0)
  {
    return;
  }
  std::string list;
  for (const std::int64_t n : missing)
  {
    list += (list.empty() ? "Segment" : ", Segment") + std::to_string(n);
  }
  const std::int64_t more = count - static_cast<std::int64_t>(missing.size());
  if (more > 0)
  {
    list += " and " + std::to_string(more) + " more";
  }
  warnings.push_back(path + ": the segment table has no entry for " + list +
                     " (Slicer numbers its segments without gaps); the " +
                     std::to_string(numbers.size()) + " entries there were all read");
}
} // namespace

std::vector<SlicerSegment> ParseSlicerSegments(const std::map<std::string, std::string>& header,
                                               unsigned layers,
                                               const std::string& path,
                                               std::vector<std::string>& warnings)
{
  const std::set<std::int64_t> numbers = SegmentNumbers(header, path);
  std::vector<SlicerSegment> segments;
  std::map<std::pair<int, int>, std::size_t> taken; // (layer, label value) -> segment
  for (const std::int64_t n : numbers)
  {
    SlicerSegment s = ReadSegment(header, n, layers, path);
    const auto [it, fresh] = taken.emplace(std::make_pair(s.layer, s.labelValue), segments.size());
    if (!fresh)
    {
      throw Error(path + ": segments \"" + segments[it->second].name + "\" and \"" + s.name +
                  "\" both have the label value " + std::to_string(s.labelValue) + " in layer " +
                  std::to_string(s.layer));
    }
    segments.push_back(std::move(s));
  }
  if (!numbers.empty())
  {
    WarnAboutGaps(numbers, path, warnings);
  }
  return segments;
}

} // namespace segrc
