#include "CommandLine.h"

#include <iostream>
#include <new>
#include <optional>

#include "Camera.h"
#include "Error.h"
#include "OptionValues.h"
#include "PrintableText.h"

namespace segrc::cli
{

namespace
{
// The programs' words: "--" alone is an option no one takes. The pointer to --help is added
// once, by ReportUsageError, to every usage error.
const options::Wording kProgramWording{ " (options start with --)", "", 2 };

options::Values ReadProgramOptions(int argc,
                                   char** argv,
                                   const std::set<std::string>& valued,
                                   const std::set<std::string>& flags)
{
  auto kindOf = [&](const std::string& name)
  {
    if (flags.count(name) || name == "version" || name == "quiet" || name == "verbose")
    {
      return options::Kind::Flag;
    }
    return valued.count(name) ? options::Kind::Valued : options::Kind::Unknown;
  };
  return options::Values(options::ReadArguments(argc, argv, kindOf, kProgramWording));
}
} // namespace

CommandLine::CommandLine(int argc,
                         char** argv,
                         const std::set<std::string>& valued,
                         const std::set<std::string>& flags)
  : options::Values(ReadProgramOptions(argc, argv, valued, flags))
{
  if (Quiet() && Verbose())
  {
    throw UsageError("give --quiet or --verbose, not both");
  }
}

std::string VersionLine(const char* program)
{
  return std::string(program) + " " + SEGRC_VERSION;
}

bool AnsweredVersionOrHelp(const CommandLine& args, const char* program, const std::string& usage)
{
  if (args.Has("version"))
  {
    std::cout << VersionLine(program) << "\n";
    return true;
  }
  if (args.Has("help"))
  {
    std::cout << usage;
    return true;
  }
  return false;
}

void CommandLine::Note(const char* program, const std::string& text) const
{
  if (!Quiet())
  {
    std::cerr << program << ": " << PrintableText(text) << "\n";
  }
}

void CommandLine::Detail(const char* program, const std::string& text) const
{
  if (Verbose())
  {
    std::cerr << program << ": " << PrintableText(text) << "\n";
  }
}

std::vector<int> ParseSize(const std::string& text, const std::string& option)
{
  const std::optional<std::vector<int>> size = options::ParseSizes(text);
  if (!size)
  {
    throw UsageError("option --" + option + " needs sizes like 256x256x100, not \"" + text + "\"");
  }
  return *size;
}

std::pair<int, int> ParseViewportSize(const std::string& text, const std::string& option)
{
  const std::vector<int> size = ParseSize(text, option);
  using L = CameraLimits;
  if (!options::IsWidthAndHeight(size, L::kMaxSide, L::kMaxPixels))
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
    return options::ReportUsageError(name, e);
  }
  catch (const Error& e)
  {
    std::cerr << name << ": error: " << PrintableText(e.what()) << "\n";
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
    return segrc::StudyFromOptions(args.All());
  }
  catch (const Error& e)
  {
    throw UsageError(e.what()); // only the options' values are read here, no file
  }
}

} // namespace segrc::cli
