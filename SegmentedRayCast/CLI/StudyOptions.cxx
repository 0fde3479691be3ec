#include "StudyOptions.h"

#include "Error.h"

namespace segrc::cli
{

const char* const kStudyUsage =
  R"(  --image        grey volume: .mha/.mhd, .nrrd/.nhdr, .nii/.nii.gz, .gipl, .vtk, or a DICOM folder
  --phantom DIR  the files segrc_phantom wrote into DIR (other options override them)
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

std::set<std::string> StudyOptionNames()
{
  return { "image",       "labels",     "label-names",  "tubes",   "tube-frame",
           "tube-radius", "voxel-size", "radius-array", "threads", "phantom" };
}

StudyFiles StudyFromOptions(const CommandLine& args)
{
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
    throw UsageError("--tube-frame must be LPS or RAS, not \"" + frame + "\"");
  }
  files.tubeOptions.frame = frame == "RAS" ? CoordinateFrame::RAS : CoordinateFrame::LPS;
  const std::string unit = args.Get("tube-radius", "mm");
  if (unit != "mm" && unit != "voxel")
  {
    throw UsageError("--tube-radius must be mm or voxel, not \"" + unit + "\"");
  }
  files.tubeOptions.radiusUnit = unit == "voxel" ? RadiusUnit::Voxel : RadiusUnit::Millimetre;
  files.tubeOptions.voxelSizeInMm = args.GetNumber("voxel-size", 0.0);
  if (args.Has("voxel-size") &&
      !(files.tubeOptions.voxelSizeInMm > 0.0 && files.tubeOptions.voxelSizeInMm <= 1e6))
  {
    throw UsageError("--voxel-size must be a positive size in mm, not " + args.Get("voxel-size"));
  }
  files.tubeOptions.radiusArray = args.Get("radius-array");
  return files;
}

} // namespace segrc::cli
