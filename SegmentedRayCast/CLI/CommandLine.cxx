#include "CommandLine.h"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <new>
#include <sstream>

#include "Camera.h"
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
      throw UsageError("unexpected argument \"" + arg + "\" (options start with --; see --help)");
    }
    const std::string name = arg.substr(2);
    if (flags.count(name) || name == "version" || name == "quiet" || name == "verbose")
    {
      flags_.insert(name);
    }
    else if (valued.count(name))
    {
      // "--margin --output x.png": the next word is an option, not the margin.
      const bool nextIsOption = a + 1 < argc && std::string(argv[a + 1]).rfind("--", 0) == 0 &&
                                std::string(argv[a + 1]).size() > 2;
      if (a + 1 >= argc || nextIsOption)
      {
        throw UsageError(
          "option --" + name + " needs a value" +
          (nextIsOption ? std::string(" (it is followed by ") + argv[a + 1] + ")" : ""));
      }
      values_[name] = argv[++a];
    }
    else
    {
      throw UsageError("unknown option --" + name + " (see --help)");
    }
  }
  if (Quiet() && Verbose())
  {
    throw UsageError("give --quiet or --verbose, not both");
  }
}

std::string VersionLine(const char* program)
{
  return std::string(program) + " " + SEGRC_VERSION;
}

void CommandLine::Note(const char* program, const std::string& text) const
{
  if (!Quiet())
  {
    std::cerr << program << ": " << text << "\n";
  }
}

void CommandLine::Detail(const char* program, const std::string& text) const
{
  if (Verbose())
  {
    std::cerr << program << ": " << text << "\n";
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
    throw UsageError("option --" + name + " needs a number, not \"" + it->second + "\"");
  }
  return value;
}

int CommandLine::GetInt(const std::string& name, int fallback) const
{
  const double value = GetNumber(name, fallback);
  if (value != std::floor(value) || std::abs(value) > 1e9)
  {
    throw UsageError("option --" + name + " needs a whole number");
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
      throw UsageError("option --" + option + " needs sizes like 256x256x100, not \"" + text +
                       "\"");
    }
    size.push_back(static_cast<int>(value));
  }
  return size;
}

std::pair<int, int> ParseViewportSize(const std::string& text, const std::string& option)
{
  const std::vector<int> size = ParseSize(text, option);
  using L = CameraLimits;
  if (size.size() != 2 || size[0] > L::kMaxSide || size[1] > L::kMaxSide ||
      static_cast<long>(size[0]) * size[1] > L::kMaxPixels)
  {
    throw UsageError("--" + option + " needs a width and a height, like 512x512, each at most " +
                     std::to_string(L::kMaxSide) + " and together at most " +
                     std::to_string(L::kMaxPixels) + " pixels (4096x4096: about 740 MB)");
  }
  return { size[0], size[1] };
}

int RunProgram(const char* name, const std::function<int()>& body)
{
  try
  {
    return body();
  }
  catch (const UsageError& e)
  {
    std::cerr << name << ": error: " << e.what() << " (see --help)\n";
    return 2;
  }
  catch (const Error& e)
  {
    std::cerr << name << ": error: " << e.what() << "\n";
    return 1;
  }
  catch (const std::bad_alloc&)
  {
    std::cerr << name
              << ": error: out of memory: the request needs more memory than this "
                 "machine has free (a smaller --size or a smaller image helps)\n";
    return 1;
  }
  catch (const std::exception& e)
  {
    std::cerr << name
              << ": error: an unexpected failure stopped the program (please report "
                 "it): "
              << e.what() << "\n";
    return 1;
  }
}

StudyFiles StudyFromOptions(const CommandLine& args)
{
  try
  {
    return segrc::StudyFromOptions(args.Values());
  }
  catch (const UsageError&)
  {
    throw;
  }
  catch (const Error& e)
  {
    throw UsageError(e.what()); // only the options' values are read here, no file
  }
}

} // namespace segrc::cli
