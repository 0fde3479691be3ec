// The body of every libFuzzer target (FuzzTarget.cxx.in names the reader and the extension).
// The readers take paths, so each input is written to a file first.
#include "FuzzReader.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "Error.h"
#include "ImageIO.h"
#include "LabelDescriptionIO.h"
#include "StudyOptions.h"
#include "TubeTreeIO.h"

namespace segrc::fuzz
{

namespace
{
const std::string& InputPath(const char* extension)
{
  static const std::string path = [extension]
  {
    const auto folder =
      std::filesystem::temp_directory_path() / ("segrc-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(folder);
    return (folder / (std::string("input") + extension)).string();
  }();
  return path;
}
} // namespace

int ReadInput(Reader reader, const char* extension, const std::uint8_t* data, std::size_t size)
{
  const std::string& path = InputPath(extension);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try
  {
    std::vector<std::string> warnings;
    switch (reader)
    {
      case Reader::Image:
        ReadVolume(path, &warnings);
        break;
      case Reader::Labels:
        ReadLabelLayers(path, {}, warnings);
        break;
      case Reader::Descriptions:
        ReadLabelDescriptions(path);
        break;
      case Reader::Tubes:
        ReadTubeTree(path);
        break;
      case Reader::Study:
        ReadStudyFile(path);
        break;
    }
  }
  catch (const Error&)
  {
    // The answer to bad input: a message naming the file.
  }
  return 0;
}

} // namespace segrc::fuzz
