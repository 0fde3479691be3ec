#include "TestSupport.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include "Error.h"
#include "ImageIO.h"

namespace segrc::test
{

namespace
{
// The tests also write files with ITK directly, which needs the formats registered first.
struct RegisterFormats : ::testing::Environment
{
  void SetUp() override { segrc::RegisterImageFormats(); }
};
[[maybe_unused]] const auto* const registerFormats =
  ::testing::AddGlobalTestEnvironment(new RegisterFormats);
} // namespace

std::string ScratchDir(const std::string& name)
{
  const std::filesystem::path dir = std::filesystem::path(SEGRC_TEST_TMP_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string SharedData(const std::string& relative)
{
  const std::filesystem::path path = std::filesystem::path(SEGRC_SHARED_DATA_DIR) / relative;
  return std::filesystem::exists(path) ? path.string() : std::string();
}

std::string ErrorOf(const std::function<void()>& f)
{
  try
  {
    f();
  }
  catch (const segrc::Error& e)
  {
    return e.what();
  }
  return "";
}

std::string WriteText(const std::string& path, const std::string& text)
{
  std::ofstream(path) << text;
  return path;
}

int Run(const std::string& command, std::string& output)
{
  output.clear();
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe)
  {
    return -1;
  }
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe))
  {
    output += buffer.data();
  }
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace segrc::test
