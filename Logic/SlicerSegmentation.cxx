#include "SlicerSegmentation.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "Error.h"

namespace segrc
{

namespace
{
const std::string* Find(const std::map<std::string, std::string>& header, const std::string& key)
{
  const auto it = header.find(key);
  return it == header.end() ? nullptr : &it->second;
}

long WholeNumber(const std::string& path, const std::string& key, const std::string& text)
{
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  while (end && *end == ' ')
  {
    ++end;
  }
  if (text.empty() || *end != '\0')
  {
    throw Error(path + ": the segmentation's " + key + " is \"" + text + "\", not a whole number");
  }
  return value;
}
} // namespace

std::vector<SlicerSegment> ParseSlicerSegments(const std::map<std::string, std::string>& header,
                                               unsigned layers,
                                               const std::string& path)
{
  std::vector<SlicerSegment> segments;
  // Slicer numbers the segments 0, 1, 2, ... without gaps; a bound keeps a hostile header from
  // making the loop long.
  for (int n = 0; n < 65535; ++n)
  {
    const std::string prefix = "Segment" + std::to_string(n) + "_";
    const std::string* id = Find(header, prefix + "ID");
    const std::string* name = Find(header, prefix + "Name");
    if (!id && !name)
    {
      break;
    }
    SlicerSegment s;
    s.id = id ? *id : prefix + "ID";
    s.name = name && !name->empty() ? *name : s.id;
    if (const std::string* color = Find(header, prefix + "Color"))
    {
      std::istringstream in(*color);
      float rgb[3] = { -1.0f, -1.0f, -1.0f };
      in >> rgb[0] >> rgb[1] >> rgb[2];
      for (float c : rgb)
      {
        if (!in || !(c >= 0.0f && c <= 1.0f))
        {
          throw Error(path + ": " + prefix + "Color is \"" + *color +
                      "\"; it needs three numbers from 0 to 1");
        }
      }
      s.color = { rgb[0], rgb[1], rgb[2], 1.0f };
    }
    const std::string* value = Find(header, prefix + "LabelValue");
    const std::string* layer = Find(header, prefix + "Layer");
    s.labelValue = value ? static_cast<int>(WholeNumber(path, prefix + "LabelValue", *value)) : 1;
    s.layer = layer ? static_cast<int>(WholeNumber(path, prefix + "Layer", *layer))
                    : (value ? 0 : n); // before Slicer 4.11: one layer per segment
    if (s.labelValue < 1 || s.labelValue > 65535)
    {
      throw Error(path + ": " + prefix + "LabelValue is " + std::to_string(s.labelValue) +
                  "; label values are 1 to 65535");
    }
    if (s.layer < 0 || static_cast<unsigned>(s.layer) >= layers)
    {
      throw Error(path + ": " + prefix + "Layer is " + std::to_string(s.layer) +
                  " but the file has " + std::to_string(layers) + " layer" +
                  (layers == 1 ? "" : "s"));
    }
    for (const SlicerSegment& other : segments)
    {
      if (other.layer == s.layer && other.labelValue == s.labelValue)
      {
        throw Error(path + ": segments \"" + other.name + "\" and \"" + s.name +
                    "\" both have the label value " + std::to_string(s.labelValue) + " in layer " +
                    std::to_string(s.layer));
      }
    }
    segments.push_back(s);
  }
  return segments;
}

} // namespace segrc
