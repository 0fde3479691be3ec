// One libFuzzer target per reader (SEGRC_FUZZ_IMAGE, _LABELS, _DESCRIPTIONS or _TUBES, with the
// file extension the format has). The readers take paths, so each input is written to a file
// first. A reader may only answer bad bytes with segrc::Error: any other exception escapes and
// libFuzzer reports it, as it does crashes, hangs, leaks and runaway memory.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "Error.h"
#include "ImageIO.h"
#include "LabelDescriptionIO.h"
#include "TubeTreeIO.h"

namespace
{
const std::string& InputPath()
{
  static const std::string path = []
  {
    const auto folder =
      std::filesystem::temp_directory_path() / ("segrc-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(folder);
    return (folder / ("input" SEGRC_FUZZ_EXTENSION)).string();
  }();
  return path;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  {
    std::ofstream out(InputPath(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try
  {
#if defined(SEGRC_FUZZ_IMAGE)
    std::vector<std::string> warnings;
    segrc::ReadVolume(InputPath(), &warnings);
#elif defined(SEGRC_FUZZ_LABELS)
    std::vector<std::string> warnings;
    segrc::ReadLabelLayers(InputPath(), {}, warnings); // single or layered (.seg.nrrd)
#elif defined(SEGRC_FUZZ_DESCRIPTIONS)
    segrc::ReadLabelDescriptions(InputPath());
#elif defined(SEGRC_FUZZ_TUBES)
    segrc::ReadTubeTree(InputPath());
#endif
  }
  catch (const segrc::Error&)
  {
    // The answer to bad input: a message naming the file.
  }
  return 0;
}
