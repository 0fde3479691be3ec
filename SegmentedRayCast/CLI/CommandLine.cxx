#include "CommandLine.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "Error.h"

namespace segrc::cli
{

CommandLine::CommandLine(int argc,
                         char** argv,
                         const std::set<std::string>& valued,
                         const std::set<std::string>& flags)
{
  for (int a = 1; a < argc; ++a)
  {
    const std::string arg = argv[a];
    if (arg.rfind("--", 0) != 0)
    {
      throw Error("unexpected argument \"" + arg + "\" (options start with --; see --help)");
    }
    const std::string name = arg.substr(2);
    if (flags.count(name))
    {
      flags_.insert(name);
    }
    else if (valued.count(name))
    {
      if (a + 1 >= argc)
      {
        throw Error("option --" + name + " needs a value");
      }
      values_[name] = argv[++a];
    }
    else
    {
      throw Error("unknown option --" + name + " (see --help)");
    }
  }
}

std::string CommandLine::Get(const std::string& name, const std::string& fallback) const
{
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double CommandLine::GetNumber(const std::string& name, double fallback) const
{
  const auto it = values_.find(name);
  if (it == values_.end())
  {
    return fallback;
  }
  char* end = nullptr;
  const double value = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0' || !std::isfinite(value))
  {
    throw Error("option --" + name + " needs a number, not \"" + it->second + "\"");
  }
  return value;
}

int CommandLine::GetInt(const std::string& name, int fallback) const
{
  const double value = GetNumber(name, fallback);
  if (value != std::floor(value) || std::abs(value) > 1e9)
  {
    throw Error("option --" + name + " needs a whole number");
  }
  return static_cast<int>(value);
}

std::vector<int> ParseSize(const std::string& text, const std::string& option)
{
  std::vector<int> size;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, text.find(',') != std::string::npos ? ',' : 'x'))
  {
    char* end = nullptr;
    const long value = std::strtol(part.c_str(), &end, 10);
    if (part.empty() || *end != '\0' || value <= 0 || value > 100000)
    {
      throw Error("option --" + option + " needs sizes like 256x256x100, not \"" + text + "\"");
    }
    size.push_back(static_cast<int>(value));
  }
  return size;
}

} // namespace segrc::cli
