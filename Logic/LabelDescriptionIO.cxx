#include "LabelDescriptionIO.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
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

float Unit(double value, double full)
{
  return static_cast<float>(std::clamp(value, 0.0, full) / full);
}

// ITK-SNAP: IDX R G B A VIS MSH "LABEL", colours 0..255 and opacity 0..1.
long ParseItkSnapLine(const std::string& path,
                      int lineNumber,
                      const std::string& line,
                      LabelObject& object)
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
  object.color = { Unit(r, 255.0), Unit(g, 255.0), Unit(b, 255.0), Unit(a, 1.0) };
  return index;
}

// 3D Slicer's colour tables (.ctbl, and the colour .txt files): IDX NAME R G B A, all colour
// values 0..255 (A may be left out: opaque).
long ParseSlicerLine(const std::string& path,
                     int lineNumber,
                     const std::string& line,
                     LabelObject& object)
{
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;)
  {
    words.push_back(w);
  }
  auto number = [&](const std::string& w, double& value)
  {
    char* end = nullptr;
    value = std::strtod(w.c_str(), &end);
    return !w.empty() && *end == '\0' && std::isfinite(value);
  };
  double index = 0;
  double rgba[4] = { 0, 0, 0, 255 };
  bool ok = words.size() >= 5 && number(words[0], index) && std::floor(index) == index &&
            index >= 0 && index <= 65535;
  // The colour is the last three or four words; the name is what lies between.
  std::size_t colours = 0;
  if (ok)
  {
    colours = words.size() >= 6 && number(words[words.size() - 4], rgba[0]) ? 4 : 3;
    for (std::size_t k = 0; k < colours && ok; ++k)
    {
      ok = number(words[words.size() - colours + k], rgba[k]);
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
  object.color = {
    Unit(rgba[0], 255.0), Unit(rgba[1], 255.0), Unit(rgba[2], 255.0), Unit(rgba[3], 255.0)
  };
  return static_cast<long>(index);
}
} // namespace

std::vector<LabelObject> ReadLabelDescriptions(const std::string& path)
{
  // A folder or a device opens as an empty stream; the size check says what it is instead.
  std::istringstream in(files::ReadSmallFile(path, 16u << 20));
  std::vector<LabelObject> objects;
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
                         ? ParseItkSnapLine(path, lineNumber, line, object)
                         : ParseSlicerLine(path, lineNumber, line, object);
    if (index == 0)
    {
      continue; // the background ("Clear Label", "Background")
    }
    objects.push_back(object);
  }
  return objects;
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
