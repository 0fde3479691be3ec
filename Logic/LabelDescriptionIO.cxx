#include "LabelDescriptionIO.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "Error.h"
#include "FileChecks.h"

namespace segrc
{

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
    std::istringstream fields(line);
    long index = 0;
    double r = 0, g = 0, b = 0, a = 0;
    int visible = 0, mesh = 0;
    fields >> index >> r >> g >> b >> a >> visible >> mesh;
    const auto open = line.find('"');
    const auto close = open == std::string::npos ? open : line.find('"', open + 1);
    if (!fields || close == std::string::npos || index < 0 || index > 65535)
    {
      throw Error(path + ": line " + std::to_string(lineNumber) +
                  " is not an ITK-SNAP label description (IDX R G B A VIS MSH \"LABEL\")");
    }
    if (index == 0)
    {
      continue;
    }
    LabelObject object;
    object.label = static_cast<std::uint16_t>(index);
    object.name = line.substr(open + 1, close - open - 1);
    object.color = { static_cast<float>(std::clamp(r, 0.0, 255.0) / 255.0),
                     static_cast<float>(std::clamp(g, 0.0, 255.0) / 255.0),
                     static_cast<float>(std::clamp(b, 0.0, 255.0) / 255.0),
                     static_cast<float>(std::clamp(a, 0.0, 1.0)) };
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
