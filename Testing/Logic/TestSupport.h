#pragma once
// Shared by the Logic tests: scratch folders, the optional real data, and error capture.

#include <functional>
#include <string>

namespace segrc::test
{

/// A fresh, empty folder for one test (under the build tree, removed at the start of each run).
std::string ScratchDir(const std::string& name);

/// The folder of the real data sets, or "" when it is absent (tests then skip).
std::string SharedData(const std::string& relative);

/// Runs f and returns the segrc::Error message it threw ("" when it threw none).
std::string ErrorOf(const std::function<void()>& f);

/// Writes text to a file and returns its path.
std::string WriteText(const std::string& path, const std::string& text);

/// Runs a shell command; returns its exit code and its stdout + stderr.
int Run(const std::string& command, std::string& output);

} // namespace segrc::test

#define SEGRC_REQUIRE_SHARED(path)                                                                 \
  if ((path).empty())                                                                              \
  GTEST_SKIP() << "../shared/data is absent"
