// segrc_phantom: writes the built-in phantom as standard files that any ITK/VTK tool opens.
#include <iostream>

#include "CommandLine.h"
#include "Error.h"
#include "Phantom.h"
#include "Study.h"

namespace
{
const char* const kUsage =
  R"(usage: segrc_phantom --output DIR [--large | --size NXxNYxNZ] [--seed N]

Writes DIR/phantom-image.mha (int16), DIR/phantom-labels.nrrd (uint16), DIR/phantom-labels.txt
(ITK-SNAP label names), DIR/phantom-vessels.tre (TubeTK tubes) and DIR/phantom-contents.txt.
  --large   512x512x108 instead of the default 256x256x100 (same field of view)
  --size    any size of at least 16 voxels per axis
  --seed    noise seed (default 2002); the same seed gives the same files on any machine
)";
}

int main(int argc, char** argv)
{
  using namespace segrc;
  return cli::RunProgram(
    "segrc_phantom",
    [&]
    {
      const cli::CommandLine args(argc, argv, { "output", "size", "seed" }, { "large", "help" });
      if (cli::AnsweredVersionOrHelp(args, "segrc_phantom", kUsage))
      {
        return 0;
      }
      if (!args.Has("output"))
      {
        std::cerr << "segrc_phantom: give --output DIR\n" << kUsage;
        return 2;
      }
      glm::ivec3 dims(256, 256, 100);
      if (args.Has("large"))
      {
        dims = { 512, 512, 108 };
      }
      if (args.Has("size"))
      {
        const std::vector<int> size = cli::ParseSize(args.Get("size"), "size");
        if (size.size() != 3)
        {
          throw cli::UsageError("--size needs three sizes, like 256x256x100");
        }
        dims = { size[0], size[1], size[2] };
      }
      const int seed = args.GetWholeNumber("seed", 2002);
      const Phantom phantom = MakePhantom(dims, static_cast<unsigned>(seed));
      const StudyFiles files = WritePhantom(phantom, args.Get("output"));
      std::cout << "phantom " << dims.x << "x" << dims.y << "x" << dims.z << " written:\n  "
                << files.image << "\n  " << files.labels << "\n  " << files.labelDescriptions
                << "\n  " << files.tubes << "\n";
      for (const PhantomFeature& f : phantom.features)
      {
        std::cout << "  - " << f.name << ": " << f.shows << "\n";
      }
      return 0;
    });
}
