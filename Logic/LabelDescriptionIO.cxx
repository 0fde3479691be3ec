#include "LabelDescriptionIO.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "Error.h"
#include "FileChecks.h"

namespace segrc
{

namespace
{
std::string LineError(const std::string& path, int lineNumber, const char* what)
{
  return path + ": line " + std::to_string(lineNumber) + " is not " + what;
}

// What a file's lines said that the reader let pass, each said once for the whole file.
struct Problems
{
  std::vector<int> outOfRange;            ///< lines with a colour clamped
  std::map<long, std::vector<int>> lines; ///< index -> the lines giving it
};

// A colour value as 0..1 of `full`. Slicer (and ITK-SNAP) clamp what lies outside; so does this
// reader, and the line is noted so that the user is told.
float Unit(double value, double full, int lineNumber, Problems& problems)
{
  if (!(value >= 0.0 && value <= full) &&
      (problems.outOfRange.empty() || problems.outOfRange.back() != lineNumber))
  {
    problems.outOfRange.push_back(lineNumber);
  }
  return static_cast<float>(std::clamp(value, 0.0, full) / full);
}

// "3, 7, 9 and 12 more": the first few of a list of numbers.
template<typename List>
std::string FirstFew(const List& numbers)
{
  std::string text;
  std::size_t shown = 0;
  for (const auto n : numbers)
  {
    if (shown == 5)
    {
      return text + " and " + std::to_string(numbers.size() - 5) + " more";
    }
    text += (shown++ ? ", " : "") + std::to_string(n);
  }
  return text;
}

// ITK-SNAP: IDX R G B A VIS MSH "LABEL", colours 0..255 and opacity 0..1.
long ParseItkSnapLine(const std::string& path,
                      int lineNumber,
                      const std::string& line,
                      LabelObject& object,
                      Problems& problems)
{
  std::istringstream fields(line);
  long index = 0;
  double r = 0, g = 0, b = 0, a = 0;
  int visible = 0, mesh = 0;
  fields >> index >> r >> g >> b >> a >> visible >> mesh;
  const auto open = line.find('"');
  const auto close = open == std::string::npos ? open : line.find('"', open + 1);
  if (!fields || close == std::string::npos || index < 0 || index > 65535)
  {
    throw Error(LineError(path,
                          lineNumber,
                          "an ITK-SNAP label description (IDX R G B A VIS MSH \"LABEL\") or a "
                          "Slicer colour table entry (IDX NAME R G B A)"));
  }
  object.label = static_cast<std::uint16_t>(index);
  object.name = line.substr(open + 1, close - open - 1);
  object.color = { Unit(r, 255.0, lineNumber, problems),
                   Unit(g, 255.0, lineNumber, problems),
                   Unit(b, 255.0, lineNumber, problems),
                   Unit(a, 1.0, lineNumber, problems) };
  return index;
}

constexpr const char* kChannel[4] = { "red", "green", "blue", "alpha" };

// 3D Slicer's colour tables (.ctbl, and the colour .txt files): IDX NAME R G B A, all colour
// values 0..255 (A may be left out: opaque).
long ParseSlicerLine(const std::string& path,
                     int lineNumber,
                     const std::string& line,
                     LabelObject& object,
                     Problems& problems)
{
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;)
  {
    words.push_back(w);
  }
  // A word strtod takes whole, NaN and infinity included (a colour field that is not a colour
  // must be an error, never a part of the name).
  auto numeric = [&](const std::string& w, double& value)
  {
    char* end = nullptr;
    value = std::strtod(w.c_str(), &end);
    return !w.empty() && *end == '\0';
  };
  auto number = [&](const std::string& w, double& value)
  { return numeric(w, value) && std::isfinite(value); };
  double index = 0;
  double rgba[4] = { 0, 0, 0, 255 };
  bool ok = words.size() >= 5 && number(words[0], index) && std::floor(index) == index &&
            index >= 0 && index <= 65535;
  // The colour is the last three or four words; the name is what lies between.
  std::size_t colours = 0;
  if (ok)
  {
    colours = words.size() >= 6 && numeric(words[words.size() - 4], rgba[0]) ? 4 : 3;
    for (std::size_t k = 0; k < colours; ++k)
    {
      const std::string& w = words[words.size() - colours + k];
      if (numeric(w, rgba[k]) && !std::isfinite(rgba[k]))
      {
        throw Error(path + ": line " + std::to_string(lineNumber) + ": the " + kChannel[k] +
                    " value \"" + w.substr(0, 40) + "\" is not a number from 0 to 255");
      }
      ok = ok && number(w, rgba[k]);
    }
    ok = ok && words.size() >= 2 + colours;
  }
  if (!ok)
  {
    throw Error(LineError(path,
                          lineNumber,
                          "a Slicer colour table entry (IDX NAME R G B A, colours 0..255) or an "
                          "ITK-SNAP label description (IDX R G B A VIS MSH \"LABEL\")"));
  }
  std::string name = words[1];
  for (std::size_t w = 2; w + colours < words.size(); ++w)
  {
    name += " " + words[w];
  }
  object.label = static_cast<std::uint16_t>(index);
  object.name = name;
  object.color = { Unit(rgba[0], 255.0, lineNumber, problems),
                   Unit(rgba[1], 255.0, lineNumber, problems),
                   Unit(rgba[2], 255.0, lineNumber, problems),
                   Unit(rgba[3], 255.0, lineNumber, problems) };
  return static_cast<long>(index);
}
} // namespace

namespace
{
// One warning per kind of problem, naming its lines (or indices).
void Warn(const std::string& path, const Problems& problems, std::vector<std::string>& warnings)
{
  if (!problems.outOfRange.empty())
  {
    warnings.push_back(path +
                       ": colour values outside 0..255 (alpha 0..1 in an ITK-SNAP file) on " +
                       (problems.outOfRange.size() == 1 ? "line " : "lines ") +
                       FirstFew(problems.outOfRange) + " were clamped to that range");
  }
  for (const auto& [index, lines] : problems.lines)
  {
    if (lines.size() > 1)
    {
      warnings.push_back(path + ": label " + std::to_string(index) + " is given " +
                         std::to_string(lines.size()) + " times (lines " + FirstFew(lines) +
                         "); the last one is used");
    }
  }
}

// The last entry for each label wins, as it did; the list keeps the order of first mention.
std::vector<LabelObject> LastOfEach(const std::vector<LabelObject>& read)
{
  std::map<std::uint16_t, std::size_t> at;
  std::vector<LabelObject> objects;
  for (const LabelObject& o : read)
  {
    const auto [it, fresh] = at.emplace(o.label, objects.size());
    if (fresh)
    {
      objects.push_back(o);
    }
    else
    {
      objects[it->second] = o;
    }
  }
  return objects;
}
} // namespace

std::vector<LabelObject> ReadLabelDescriptions(const std::string& path)
{
  std::vector<std::string> ignored;
  return ReadLabelDescriptions(path, ignored);
}

std::vector<LabelObject> ReadLabelDescriptions(const std::string& path,
                                               std::vector<std::string>& warnings)
{
  // A folder or a device opens as an empty stream; the size check says what it is instead.
  std::string text = files::ReadSmallFile(path, 16u << 20);
  if (text.rfind("\xEF\xBB\xBF", 0) == 0)
  {
    text.erase(0, 3); // a UTF-8 byte-order mark, as some editors write
  }
  std::istringstream in(text);
  std::vector<LabelObject> objects;
  Problems problems;
  std::string line;
  int lineNumber = 0;
  while (std::getline(in, line))
  {
    ++lineNumber;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#')
    {
      continue;
    }
    LabelObject object;
    const long index = line.find('"') != std::string::npos
                         ? ParseItkSnapLine(path, lineNumber, line, object, problems)
                         : ParseSlicerLine(path, lineNumber, line, object, problems);
    problems.lines[index].push_back(lineNumber);
    if (index == 0)
    {
      continue; // the background ("Clear Label", "Background")
    }
    objects.push_back(object);
  }
  Warn(path, problems, warnings);
  return LastOfEach(objects);
}

void WriteLabelDescriptions(const std::vector<LabelObject>& objects, const std::string& path)
{
  std::ofstream out(path);
  if (!out)
  {
    throw Error(path + ": cannot write the label description file");
  }
  out << "# ITK-SnAP Label Description File\n"
      << "# IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL\n"
      << "    0     0    0    0     0    0   0  \"Clear Label\"\n";
  for (const LabelObject& o : objects)
  {
    out << "  " << o.label << "  " << std::lround(o.color.r * 255) << "  "
        << std::lround(o.color.g * 255) << "  " << std::lround(o.color.b * 255) << "  " << o.color.a
        << "  1  1  \"" << o.name << "\"\n";
  }
  if (!out)
  {
    throw Error(path + ": writing the label description file failed");
  }
}

} // namespace segrc
