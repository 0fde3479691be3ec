// The host side: finding, checking and running modules; no display needed.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <utility>
#include <vector>

#include "HostCommandLine.h"
#include "ModuleLoader.h"
#include "SegmentedRayCastModuleTesting.h"

namespace
{
int RunCommand(const std::string& command, std::string& output)
{
  output.clear();
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::array<char, 4096> buffer{};
  while (pipe && std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe))
    output += buffer.data();
  const int status = pipe ? pclose(pipe) : -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
} // namespace

TEST(Host, LoadsTheModuleFromItsPathAndRunsItsSelfTests)
{
  segrc::ModuleLoader loader;
  std::vector<std::string> messages;
  loader.LoadFrom({ SEGRC_MODULE_DIR }, messages);
  ASSERT_EQ(loader.Modules().size(), 1u) << (messages.empty() ? "" : messages[0]);
  segrc::plugin::Module& m = *loader.Modules()[0];
  EXPECT_STREQ(m.Name(), "SegmentedRayCast");
  EXPECT_NE(std::string(m.Acknowledgement()).find("Bullitt"), std::string::npos);
  EXPECT_NE(std::string(m.Shortcuts()).find("subtree"), std::string::npos);
  std::ostringstream log;
  EXPECT_EQ(m.RunSelfTests(log), 0) << log.str();
  EXPECT_NE(log.str().find("PASS"), std::string::npos);
  // The host loads data through the interface alone: the example, a study by its options, and
  // refusals that name the option or the file.
  std::string message;
  EXPECT_EQ(m.LoadExample(32, 32, 16, message), 0) << message;
  EXPECT_EQ(m.OptionKind("image"), 1);
  EXPECT_EQ(m.OptionKind("size"), -1); // the host's, not the module's
  EXPECT_NE(std::string(m.OptionsHelp()).find("--labels"), std::string::npos);
  EXPECT_EQ(m.Load({ { "image", "/nowhere/mra.nrrd" } }, message), 1);
  EXPECT_NE(message.find("/nowhere/mra.nrrd"), std::string::npos) << message;
  EXPECT_EQ(m.Load({ { "image", "x.nrrd" }, { "tube-frame", "XYZ" } }, message), 2);
  EXPECT_NE(message.find("--tube-frame"), std::string::npos) << message;
  EXPECT_EQ(m.Load({ { "colour", "red" } }, message), 2);
  EXPECT_EQ(m.Load({ { "threads", "many" } }, message), 2);
  EXPECT_NE(message.find("--threads needs a whole number"), std::string::npos) << message;
  EXPECT_EQ(m.Load({}, message), 0) << message; // no data options: the example
  EXPECT_TRUE(m.Warnings().empty());
  EXPECT_EQ(m.CheckViewportSize(900, 700), "");
  EXPECT_NE(m.CheckViewportSize(9000, 100), "");
  // The plugin interface hands out no object; the module's test interface lies beside it, in
  // its library, and answers only for a module that library made.
  const auto testing =
    reinterpret_cast<segrc_module_testing_fn>(loader.EntryPoint(&m, "segrc_module_testing"));
  ASSERT_NE(testing, nullptr);
  EXPECT_NE(testing(&m), nullptr);
  EXPECT_EQ(testing(nullptr), nullptr);
  EXPECT_EQ(loader.EntryPoint(&m, "segrc_no_such_entry_point"), nullptr);
  EXPECT_EQ(loader.EntryPoint(nullptr, "segrc_module_testing"), nullptr);
}

TEST(Host, RefusesAModuleBuiltForAnotherInterfaceVersion)
{
  segrc::ModuleLoader loader;
  std::vector<std::string> messages;
  loader.LoadFrom({ SEGRC_BAD_MODULE_DIR }, messages);
  EXPECT_TRUE(loader.Modules().empty());
  ASSERT_EQ(messages.size(), 2u);
  const std::string all = messages[0] + "\n" + messages[1];
  EXPECT_NE(all.find("libsegrc_test_bad_module.so: refused: the module was built for module "
                     "interface version 999, and "
                     "this host speaks version 3"),
            std::string::npos)
    << all;
  EXPECT_NE(all.find("libsegrc_test_not_a_module.so: not a SegmentedRayCast module"),
            std::string::npos)
    << all;
}

TEST(Host, ViewerSelfTestsAndErrors)
{
  const std::string viewer = SEGRC_VIEWER_PROGRAM;
  std::string out;
  EXPECT_EQ(RunCommand(viewer + " --module-path " + SEGRC_MODULE_DIR + " --self-test", out), 0)
    << out;
  EXPECT_NE(out.find("all self-tests passed"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(viewer + " --module-path " + SEGRC_BAD_MODULE_DIR + " --self-test", out), 1)
    << out;
  EXPECT_NE(out.find("interface version 999"), std::string::npos) << out;
  EXPECT_NE(out.find("no module could be loaded"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(viewer + " --module-path /nowhere --list-modules", out), 1) << out;
  EXPECT_EQ(RunCommand(viewer + " --module-path " + SEGRC_MODULE_DIR + " --list-modules", out), 0)
    << out;
  EXPECT_NE(out.find("SegmentedRayCast 0.1.0"), std::string::npos) << out;
}

// What the viewer cannot do it refuses with a message: a window too large to allocate, a
// screenshot into a folder that does not exist, a window with no display to open it on.
TEST(Host, ViewerRefusesWhatItCannotDo)
{
  const std::string viewer =
    std::string(SEGRC_VIEWER_PROGRAM) + " --module-path " + SEGRC_MODULE_DIR;
  std::string out;
  EXPECT_EQ(RunCommand(viewer + " --size 100000x100000", out), 2) << out;
  EXPECT_NE(out.find("--size"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(viewer + " --size 8193x100", out), 2) << out;
  EXPECT_EQ(RunCommand(viewer + " --screenshot /nowhere/shot.png", out), 1) << out;
  EXPECT_NE(out.find("/nowhere"), std::string::npos) << out;
  EXPECT_EQ(out.find("wrote"), std::string::npos) << out;
  EXPECT_EQ(RunCommand("env -u DISPLAY " + viewer, out), 1) << out;
  EXPECT_NE(out.find("no display"), std::string::npos) << out;
}

// The host reads its own options and the module's as the programs do, "--name=value" included,
// and hands the module its own in the order given.
TEST(Host, CommandLineTakesNameEqualsValueForItselfAndTheModule)
{
  segrc::ModuleLoader loader;
  std::vector<std::string> messages;
  loader.LoadFrom({ SEGRC_MODULE_DIR }, messages);
  ASSERT_EQ(loader.Modules().size(), 1u) << (messages.empty() ? "" : messages[0]);
  std::vector<std::string> words = { "segrc_viewer", "--image=a.mha", "--size=9x7",  "--tube-frame",
                                     "RAS",          "--self-test",   "--labels=--b" };
  std::vector<char*> argv;
  for (std::string& w : words)
    argv.push_back(w.data());
  const segrc::host::CommandLine args(
    static_cast<int>(argv.size()), argv.data(), { "size" }, { "self-test" }, loader.Modules());
  EXPECT_EQ(args.Get("size"), "9x7");
  EXPECT_TRUE(args.Has("self-test"));
  EXPECT_FALSE(args.Has("image")); // the module's, handed on unread
  const segrc::plugin::Options expected = { { "image", "a.mha" },
                                            { "tube-frame", "RAS" },
                                            { "labels", "--b" } };
  EXPECT_EQ(args.ModuleOptions(loader.Modules()[0]), expected);
  EXPECT_EQ(segrc::host::ParseSize("900X700", "size"), std::make_pair(900, 700));
  EXPECT_THROW(segrc::host::ParseSize("900x700x", "size"), segrc::options::UsageError);
}

TEST(Host, ViewerTakesNameEqualsValue)
{
  const std::string viewer = SEGRC_VIEWER_PROGRAM;
  std::string out;
  EXPECT_EQ(RunCommand(viewer + " --module-path=" + SEGRC_MODULE_DIR + " --self-test", out), 0)
    << out;
  EXPECT_NE(out.find("all self-tests passed"), std::string::npos) << out;
  const std::string host = viewer + " --module-path " + SEGRC_MODULE_DIR;
  std::string spaced;
  EXPECT_EQ(RunCommand(host + " --size 100000x100000", spaced), 2) << spaced;
  EXPECT_EQ(RunCommand(host + " --size=100000x100000", out), 2) << out;
  EXPECT_EQ(out, spaced);
  EXPECT_EQ(RunCommand(host + " --size=", out), 2) << out;
  EXPECT_EQ(out, "segrc_viewer: error: option --size needs a value (see --help)\n");
  EXPECT_EQ(RunCommand(host + " --self-test=yes", out), 2) << out;
  EXPECT_EQ(out, "segrc_viewer: error: option --self-test takes no value (see --help)\n");
  EXPECT_EQ(RunCommand(host + " --frobnicate=3", out), 2) << out;
  EXPECT_EQ(out, "segrc_viewer: error: unknown option --frobnicate (see --help)\n");
}
