#include "OptionParser.h"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>

#include "OptionValues.h"

namespace segrc::options
{

int ReportUsageError(const char* program, const UsageError& error)
{
  std::cerr << program << ": error: " << error.what() << " (see --help)\n";
  return kUsageErrorExit;
}

namespace
{
bool IsOption(const std::string& word, std::size_t shortest)
{
  return word.size() >= shortest && word.rfind("--", 0) == 0;
}

// The value of a valued option given as "--name" alone: the next word, unless there is none or
// it is an option itself ("--margin --output x.png": the margin was forgotten).
std::string NextWordValue(int argc, char** argv, int& a, const std::string& name)
{
  const bool nextIsOption = a + 1 < argc && IsOption(argv[a + 1], 3);
  if (a + 1 >= argc || nextIsOption)
  {
    throw UsageError("option --" + name + " needs a value" +
                     (nextIsOption ? std::string(" (it is followed by ") + argv[a + 1] + ")" : ""));
  }
  return argv[++a];
}

// One option from argv[a] (and the next word, which `a` then passes, for "--name value").
Given ReadOption(int argc,
                 char** argv,
                 int& a,
                 const std::function<Kind(const std::string&)>& kindOf,
                 const Wording& wording)
{
  const std::string word = argv[a];
  if (!IsOption(word, wording.shortestOption))
  {
    throw UsageError("unexpected argument \"" + word + "\"" + wording.notAnOption);
  }
  const std::size_t equals = word.find('=', 2);
  Given given;
  given.name = word.substr(2, equals == std::string::npos ? std::string::npos : equals - 2);
  given.kind = kindOf(given.name);
  if (given.kind == Kind::Unknown)
  {
    throw UsageError("unknown option --" + given.name + wording.unknownOption);
  }
  if (equals != std::string::npos)
  {
    given.value = word.substr(equals + 1);
    if (given.kind == Kind::Flag)
    {
      throw UsageError("option --" + given.name + " takes no value");
    }
    if (given.value.empty())
    {
      throw UsageError("option --" + given.name + " needs a value");
    }
  }
  else if (given.kind == Kind::Valued)
  {
    given.value = NextWordValue(argc, argv, a, given.name);
  }
  return given;
}
} // namespace

std::vector<Given> ReadArguments(int argc,
                                 char** argv,
                                 const std::function<Kind(const std::string& name)>& kindOf,
                                 const Wording& wording)
{
  std::vector<Given> given;
  for (int a = 1; a < argc; ++a)
  {
    given.push_back(ReadOption(argc, argv, a, kindOf, wording));
  }
  return given;
}

std::string FindValue(int argc, char** argv, const std::string& name)
{
  const std::string option = "--" + name;
  for (int a = 1; a < argc; ++a)
  {
    const std::string word = argv[a];
    if (word == option && a + 1 < argc)
    {
      return argv[a + 1];
    }
    if (word.rfind(option + "=", 0) == 0)
    {
      return word.substr(option.size() + 1);
    }
  }
  return "";
}

Values::Values(const std::vector<Given>& given)
{
  for (const Given& g : given)
  {
    if (g.kind == Kind::Valued)
    {
      values_[g.name] = g.value;
    }
    else
    {
      flags_.insert(g.name);
    }
  }
}

bool Values::Has(const std::string& name) const
{
  return values_.count(name) != 0 || flags_.count(name) != 0;
}

std::string Values::Get(const std::string& name, const std::string& fallback) const
{
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double Values::GetNumber(const std::string& name, double fallback) const
{
  const auto it = values_.find(name);
  if (it == values_.end())
  {
    return fallback;
  }
  const std::optional<double> value = ParseNumber(it->second);
  if (!value)
  {
    throw UsageError("option --" + name + " needs a number, not \"" + it->second + "\"");
  }
  return *value;
}

int Values::GetWholeNumber(const std::string& name, int fallback) const
{
  const double value = GetNumber(name, fallback);
  if (value != std::floor(value) || std::abs(value) > 1e9)
  {
    throw UsageError("option --" + name + " needs a whole number");
  }
  return static_cast<int>(value);
}

} // namespace segrc::options
