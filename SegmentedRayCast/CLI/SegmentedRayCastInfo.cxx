// segrc_info: the report of a study (or of the built-in phantom): geometry, intensities,
// objects and their boundary voxels, vessel trees, and warnings.
#include <iostream>

#include "CommandLine.h"
#include "Error.h"
#include "InfoReport.h"
#include "Parallel.h"
#include "Study.h"
#include "StudyOptions.h"

namespace
{
const char* const kUsage =
  "usage: segrc_info --image FILE [--labels FILE] [--label-names FILE] [--tubes FILE]\n"
  "                  [--tube-frame LPS|RAS] [--tube-radius mm|voxel] [--voxel-size MM]\n"
  "                  [--radius-array NAME] [--threads N]\n"
  "       segrc_info --phantom DIR\n\n";
}

int main(int argc, char** argv)
{
  using namespace segrc;
  return cli::RunProgram(
    "segrc_info",
    [&]
    {
      const cli::CommandLine args(argc, argv, cli::StudyOptionNames(), { "help" });
      if (cli::AnsweredVersionOrHelp(args, "segrc_info", kUsage + std::string(cli::kStudyUsage)))
      {
        return 0;
      }
      SetThreadCount(static_cast<unsigned>(std::max(0, args.GetWholeNumber("threads", 0))));
      const StudyFiles files = cli::StudyFromOptions(args);
      if (files.image.empty())
      {
        std::cerr << "segrc_info: give --image FILE (or --phantom DIR)\n"
                  << kUsage << cli::kStudyUsage;
        return 2;
      }
      const Study study = LoadStudy(files);
      WriteInfoReport(study, std::cout);
      return 0;
    });
}
