// The one option parser (SegmentedRayCast/Options): how the programs, the viewer and its module
// read a command line and its values, with no display and no file; and one program run with
// "--name=value".
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "OptionParser.h"
#include "OptionValues.h"
#include "TestSupport.h"

using namespace segrc::options;

namespace
{
// argv as main gets it, from words (the program's name first).
struct Argv
{
  std::vector<std::string> words;
  std::vector<char*> pointers;
  explicit Argv(std::vector<std::string> w)
    : words(std::move(w))
  {
    words.insert(words.begin(), "program");
    for (std::string& word : words)
      pointers.push_back(word.data());
  }
  int Count() const { return static_cast<int>(pointers.size()); }
  char** Data() { return pointers.data(); }
};

// A reader that takes --size and --margin with a value and --verbose alone.
Kind ProgramKind(const std::string& name)
{
  if (name == "verbose")
    return Kind::Flag;
  return name == "size" || name == "margin" ? Kind::Valued : Kind::Unknown;
}

std::vector<Given> Read(const std::vector<std::string>& words, const Wording& wording = {})
{
  Argv argv(words);
  return ReadArguments(argv.Count(), argv.Data(), ProgramKind, wording);
}

// The UsageError message of reading `words`, or "" when they are read.
std::string Refusal(const std::vector<std::string>& words, const Wording& wording = {})
{
  try
  {
    Read(words, wording);
  }
  catch (const UsageError& e)
  {
    return e.what();
  }
  return "";
}

// A report without its one time ("extracted in 0.5 ms"), which varies from run to run.
std::string WithoutTime(std::string report)
{
  const std::size_t at = report.find(" extracted in ");
  if (at != std::string::npos)
    report.erase(at, report.find('\n', at) - at);
  return report;
}
} // namespace

TEST(Options, ReadsBothSpellingsOfAValueAndFlags)
{
  const std::vector<Given> given = Read({ "--size", "5x5", "--margin=3", "--verbose" });
  ASSERT_EQ(given.size(), 3u);
  EXPECT_EQ(given[0].name, "size");
  EXPECT_EQ(given[0].value, "5x5");
  EXPECT_EQ(given[1].name, "margin");
  EXPECT_EQ(given[1].value, "3");
  EXPECT_EQ(given[1].kind, Kind::Valued);
  EXPECT_EQ(given[2].name, "verbose");
  EXPECT_EQ(given[2].value, "");
  EXPECT_EQ(given[2].kind, Kind::Flag);
  const Values values(given);
  EXPECT_TRUE(values.Has("verbose"));
  EXPECT_EQ(values.Get("size"), "5x5");
  EXPECT_DOUBLE_EQ(values.GetNumber("margin", 0.0), 3.0);
  EXPECT_EQ(values.Get("nothing", "fallback"), "fallback");
}

TEST(Options, AValueAfterItsEqualsSignIsTakenWhole)
{
  // Split at the first '=': the rest, dashes and '=' included, is the value.
  EXPECT_EQ(Read({ "--margin=-2" })[0].value, "-2");
  EXPECT_EQ(Read({ "--size=--x" })[0].value, "--x");
  EXPECT_EQ(Read({ "--size=a=b" })[0].value, "a=b");
  // The last of an option given twice is its value; the order given is kept.
  const std::vector<Given> twice = Read({ "--margin", "1", "--margin=2" });
  ASSERT_EQ(twice.size(), 2u);
  EXPECT_EQ(Values(twice).Get("margin"), "2");
}

TEST(Options, RefusesWhatItCannotTakeInTheWordsItAlwaysUsed)
{
  EXPECT_EQ(Refusal({ "--margin" }), "option --margin needs a value");
  EXPECT_EQ(Refusal({ "--margin", "--size", "5x5" }),
            "option --margin needs a value (it is followed by --size)");
  EXPECT_EQ(Refusal({ "--margin", "-1" }), ""); // a negative number is a value, not an option
  EXPECT_EQ(Refusal({ "--margin=" }), "option --margin needs a value");
  EXPECT_EQ(Refusal({ "--verbose=yes" }), "option --verbose takes no value");
  // The viewer's words (the default) and the programs'.
  EXPECT_EQ(Refusal({ "5x5" }), "unexpected argument \"5x5\" (options start with --)");
  EXPECT_EQ(Refusal({ "--frob" }), "unknown option --frob");
  EXPECT_EQ(Refusal({ "--frob=3" }), "unknown option --frob");
  EXPECT_EQ(Refusal({ "--" }), "unexpected argument \"--\" (options start with --)");
  // The programs' (ReportUsageError adds "(see --help)" once, after the refusal).
  const Wording programs{ " (options start with --)", "", 2 };
  EXPECT_EQ(Refusal({ "-x" }, programs), "unexpected argument \"-x\" (options start with --)");
  EXPECT_EQ(Refusal({ "--frob" }, programs), "unknown option --frob");
  EXPECT_EQ(Refusal({ "--" }, programs), "unknown option --");
}

TEST(Options, FindsAValueBeforeTheRestCanBeRead)
{
  Argv spaced({ "--image", "x", "--module-path", "a:b", "--module-path=c" });
  EXPECT_EQ(FindValue(spaced.Count(), spaced.Data(), "module-path"), "a:b"); // the first
  Argv joined({ "--module-path=/m", "--frob" });
  EXPECT_EQ(FindValue(joined.Count(), joined.Data(), "module-path"), "/m");
  Argv last({ "--image", "x", "--module-path" });
  EXPECT_EQ(FindValue(last.Count(), last.Data(), "module-path"), "");
  Argv prefix({ "--module-pathx=/m" });
  EXPECT_EQ(FindValue(prefix.Count(), prefix.Data(), "module-path"), "");
}

TEST(Options, TypedGettersSayWhatTheyNeed)
{
  const Values values(Read({ "--margin", "2.0", "--size", "many" }));
  EXPECT_EQ(values.GetWholeNumber("margin", 0), 2);
  EXPECT_EQ(values.GetWholeNumber("nothing", 7), 7);
  EXPECT_THROW(values.GetNumber("size", 0.0), UsageError);
  try
  {
    values.GetNumber("size", 0.0);
  }
  catch (const UsageError& e)
  {
    EXPECT_STREQ(e.what(), "option --size needs a number, not \"many\"");
  }
  const Values fraction(Read({ "--margin=2.5" }));
  try
  {
    fraction.GetWholeNumber("margin", 0);
    ADD_FAILURE() << "2.5 is not whole";
  }
  catch (const UsageError& e)
  {
    EXPECT_STREQ(e.what(), "option --margin needs a whole number");
  }
}

TEST(Options, NumbersAndIntegers)
{
  EXPECT_EQ(ParseNumber("3"), 3.0);
  EXPECT_EQ(ParseNumber(" 3"), 3.0);
  EXPECT_EQ(ParseNumber("1e-3"), 1e-3);
  for (const char* bad : { "", "3x", "3 ", "inf", "nan", "1e400", "x" })
    EXPECT_FALSE(ParseNumber(bad)) << bad;
  EXPECT_EQ(ParseInteger("12"), 12);
  EXPECT_EQ(ParseInteger("+5"), 5);
  EXPECT_EQ(ParseInteger(" -7"), -7);
  EXPECT_EQ(ParseInteger("99999999999999999999"), std::numeric_limits<long>::max());
  for (const char* bad : { "", "2.0", "1e3", "0x10", "+", " ", "7 " })
    EXPECT_FALSE(ParseInteger(bad)) << bad;
}

TEST(Options, SizesAsTheProgramsAndTheViewerWriteThem)
{
  using Sizes = std::vector<int>;
  // The programs' sizes (the default format): x or, when the text has one, comma.
  EXPECT_EQ(ParseSizes("256x256x100"), (Sizes{ 256, 256, 100 }));
  EXPECT_EQ(ParseSizes("256,256,100"), (Sizes{ 256, 256, 100 }));
  EXPECT_EQ(ParseSizes("256x256x"), (Sizes{ 256, 256 })); // a trailing x ends the list
  EXPECT_EQ(ParseSizes(""), Sizes{});
  for (const char* bad : { "256,256x100", "0x5", "100001x5", "x5", "5xx5", "5X5", "5x5 " })
    EXPECT_FALSE(ParseSizes(bad)) << bad;
  // The viewer's: x or X, no trailing separator, sides up to 1000000.
  const SizeFormat viewer{ "xX", false, 1000000 };
  EXPECT_EQ(ParseSizes("900x700", viewer), (Sizes{ 900, 700 }));
  EXPECT_EQ(ParseSizes("9X7", viewer), (Sizes{ 9, 7 }));
  EXPECT_EQ(ParseSizes("1000000x5", viewer), (Sizes{ 1000000, 5 }));
  for (const char* bad : { "9x", "9x7x", "", "9,7", "1000001x5", "9x-7" })
    EXPECT_FALSE(ParseSizes(bad, viewer)) << bad;
  // Width and height within each caller's limits.
  EXPECT_TRUE(IsWidthAndHeight({ 8192, 2048 }, 8192, 4096L * 4096L));
  EXPECT_FALSE(IsWidthAndHeight({ 8192, 8192 }, 8192, 4096L * 4096L));
  EXPECT_FALSE(IsWidthAndHeight({ 8193, 10 }, 8192, 4096L * 4096L));
  EXPECT_FALSE(IsWidthAndHeight({ 5, 5, 5 }, 8192, 4096L * 4096L));
}

TEST(Options, AUsageErrorEndsAProgramWithExitCode2)
{
  testing::internal::CaptureStderr();
  const int code = ReportUsageError("segrc_x", UsageError("option --y needs a value"));
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "segrc_x: error: option --y needs a value (see --help)\n");
  EXPECT_EQ(code, 2);
  EXPECT_EQ(kUsageErrorExit, 2);
}

// A program run: --name=value reads as --name value, and the refusals of the new spelling.
TEST(Options, ProgramsTakeNameEqualsValue)
{
  const std::string info = SEGRC_INFO_PROGRAM;
  const std::string phantom = SEGRC_PHANTOM_PROGRAM;
  const std::string dir = segrc::test::ScratchDir("options-equals");
  std::string out;
  ASSERT_EQ(segrc::test::Run(phantom + " --output=" + dir + " --size=32x32x16 --seed=3", out), 0)
    << out;
  EXPECT_NE(out.find("phantom 32x32x16 written"), std::string::npos) << out;
  std::string spaced;
  ASSERT_EQ(segrc::test::Run(info + " --phantom " + dir + " --threads 1", spaced), 0) << spaced;
  ASSERT_EQ(segrc::test::Run(info + " --phantom=" + dir + " --threads=1", out), 0) << out;
  EXPECT_EQ(WithoutTime(out), WithoutTime(spaced));
  EXPECT_NE(out.find("32 x 32 x 16"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(info + " --phantom=", out), 2);
  EXPECT_EQ(out, "segrc_info: error: option --phantom needs a value (see --help)\n");
  EXPECT_EQ(segrc::test::Run(info + " --help=yes", out), 2);
  EXPECT_EQ(out, "segrc_info: error: option --help takes no value (see --help)\n");
  EXPECT_EQ(segrc::test::Run(info + " --phantom=" + dir + " --tube-frame=XYZ", out), 2);
  EXPECT_NE(out.find("--tube-frame must be LPS or RAS"), std::string::npos) << out;
}
