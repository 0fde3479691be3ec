// segrc_info: the report of a study (or of the built-in phantom): geometry, intensities,
// objects and their boundary voxels, vessel trees, and warnings.
#include <iostream>

#include "CommandLine.h"
#include "Error.h"
#include "InfoReport.h"
#include "Parallel.h"
#include "Study.h"

namespace
{
const char* const kUsage = R"(usage: segrc_info --image FILE [--labels FILE] [--label-names FILE] [--tubes FILE]
                  [--tube-frame LPS|RAS] [--tube-radius mm|voxel] [--voxel-size MM]
                  [--radius-array NAME] [--threads N]
       segrc_info --phantom DIR        (the files segrc_phantom wrote into DIR)

  --image        grey volume: .mha/.mhd, .nrrd/.nhdr, .nii/.nii.gz, .gipl, .vtk, or a DICOM folder
  --labels       label map (0 = background, 1..65535 = objects); resampled onto the image grid
                 if it lies on another grid
  --label-names  ITK-SNAP label description file (names, colours)
  --tubes        vessel tree: .tre (TubeTK/ITK), or .vtp/.vtk centrelines with a radius array
  --tube-frame   coordinates of the tube file: LPS (ITK, TubeTK; default) or RAS (Slicer, VMTK)
  --tube-radius  unit of the tube radii: mm (default) or voxel
  --voxel-size   mm per voxel for --tube-radius voxel (default: the image's smallest spacing)
  --radius-array point array with the radius in a .vtp/.vtk file (default: Radius, then
                 MaximumInscribedSphereRadius)
  --threads      worker threads (default: all cores)
)";
}

int main(int argc, char** argv)
{
  using namespace segrc;
  try
  {
    const cli::CommandLine args(argc, argv,
      { "image", "labels", "label-names", "tubes", "tube-frame", "tube-radius", "voxel-size",
        "radius-array", "threads", "phantom" },
      { "help" });
    if (args.Has("help"))
    {
      std::cout << kUsage;
      return 0;
    }
    SetThreadCount(static_cast<unsigned>(std::max(0, args.GetInt("threads", 0))));
    StudyFiles files;
    if (args.Has("phantom"))
    {
      files = PhantomFiles(args.Get("phantom"));
    }
    files.image = args.Get("image", files.image);
    files.labels = args.Get("labels", files.labels);
    files.labelDescriptions = args.Get("label-names", files.labelDescriptions);
    files.tubes = args.Get("tubes", files.tubes);
    const std::string frame = args.Get("tube-frame", "LPS");
    if (frame != "LPS" && frame != "RAS")
    {
      throw Error("--tube-frame must be LPS or RAS, not \"" + frame + "\"");
    }
    files.tubeOptions.frame = frame == "RAS" ? CoordinateFrame::RAS : CoordinateFrame::LPS;
    const std::string unit = args.Get("tube-radius", "mm");
    if (unit != "mm" && unit != "voxel")
    {
      throw Error("--tube-radius must be mm or voxel, not \"" + unit + "\"");
    }
    files.tubeOptions.radiusUnit = unit == "voxel" ? RadiusUnit::Voxel : RadiusUnit::Millimetre;
    files.tubeOptions.voxelSizeInMm = args.GetNumber("voxel-size", 0.0);
    files.tubeOptions.radiusArray = args.Get("radius-array");
    if (files.image.empty())
    {
      std::cerr << "segrc_info: give --image FILE (or --phantom DIR)\n" << kUsage;
      return 2;
    }
    const Study study = LoadStudy(files);
    WriteInfoReport(study, std::cout);
    return 0;
  }
  catch (const Error& e)
  {
    std::cerr << "segrc_info: error: " << e.what() << "\n";
    return 1;
  }
  catch (const std::exception& e)
  {
    std::cerr << "segrc_info: unexpected failure: " << e.what() << "\n";
    return 1;
  }
}
