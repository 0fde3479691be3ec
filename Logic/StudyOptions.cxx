#include "StudyOptions.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "Error.h"
#include "OptionValues.h"

namespace segrc
{

const char* const kStudyUsage =
  R"(  --image        grey volume: .mha/.mhd, .nrrd/.nhdr, .nii/.nii.gz, .gipl, .vtk, or a DICOM folder
  --phantom DIR  the files segrc_phantom wrote into DIR (other options override them)
  --labels       label map (0 = background, 1..65535 = objects), or a 3D Slicer segmentation
                 (.seg.nrrd, layered or not); resampled onto the image grid if it lies on another
  --label-names  names and colours of the labels: an ITK-SNAP label description file, or a
                 3D Slicer colour table (.ctbl, colour .txt); a .seg.nrrd names its own
  --tubes        vessel tree: .tre (TubeTK/ITK), .vtp/.vtk centrelines with a radius array, or
                 3D Slicer Markups curves (.mrk.json; LPS or RAS as the file says)
  --curve-radius radius (mm) of Markups curves without a Radius measurement (default 1)
  --tube-frame   coordinates of the tube file: LPS (ITK, TubeTK; default) or RAS (Slicer, VMTK)
  --tube-radius  unit of the tube radii: mm (default) or voxel
  --voxel-size   mm per voxel for --tube-radius voxel (default: the image's smallest spacing)
  --radius-array point array with the radius in a .vtp/.vtk file (default: Radius, then
                 MaximumInscribedSphereRadius)
  --threshold LO[:HI]  instead of a label map: one object of the voxels from LO (to HI)
  --threshold-keep all | largest   keep every voxel in range (default) or only the largest
                 6-connected component
  --threshold-of FILE  threshold this image (a level set, a probability map; on the image's
                 grid) instead of the image: --threshold-of levelset.mha --threshold -1e9:0
  --threads      worker threads (default: all cores)
)";

std::set<std::string> StudyOptionNames()
{
  return { "image",       "labels",         "label-names",  "tubes",       "tube-frame",
           "tube-radius", "voxel-size",     "radius-array", "threads",     "phantom",
           "threshold",   "threshold-keep", "curve-radius", "threshold-of" };
}

StudyFiles StudyFromOptions(const std::map<std::string, std::string>& options)
{
  auto get = [&](const std::string& name, const std::string& fallback = "")
  {
    const auto it = options.find(name);
    return it == options.end() ? fallback : it->second;
  };
  auto has = [&](const std::string& name) { return options.count(name) != 0; };
  StudyFiles files;
  if (has("phantom"))
  {
    files = PhantomFiles(get("phantom"));
  }
  files.image = get("image", files.image);
  files.labels = get("labels", files.labels);
  files.labelDescriptions = get("label-names", files.labelDescriptions);
  files.tubes = get("tubes", files.tubes);
  const std::string frame = get("tube-frame", "LPS");
  if (frame != "LPS" && frame != "RAS")
  {
    throw Error("--tube-frame must be LPS or RAS, not \"" + frame + "\"");
  }
  files.tubeOptions.frame = frame == "RAS" ? CoordinateFrame::RAS : CoordinateFrame::LPS;
  const std::string unit = get("tube-radius", "mm");
  if (unit != "mm" && unit != "voxel")
  {
    throw Error("--tube-radius must be mm or voxel, not \"" + unit + "\"");
  }
  files.tubeOptions.radiusUnit = unit == "voxel" ? RadiusUnit::Voxel : RadiusUnit::Millimetre;
  files.tubeOptions.voxelSizeInMm = 0.0;
  if (has("voxel-size"))
  {
    // Not a number: refused below.
    files.tubeOptions.voxelSizeInMm = options::ParseNumber(get("voxel-size")).value_or(-1.0);
  }
  if (has("voxel-size") &&
      !(files.tubeOptions.voxelSizeInMm > 0.0 && files.tubeOptions.voxelSizeInMm <= 1e6))
  {
    throw Error("--voxel-size must be a positive size in mm, not " + get("voxel-size"));
  }
  files.tubeOptions.radiusArray = get("radius-array");
  if (has("curve-radius"))
  {
    const std::string text = get("curve-radius");
    const double r = options::ParseNumber(text).value_or(-1.0);
    if (!(r > 0.0 && r <= 1000.0))
    {
      throw Error("--curve-radius must be a radius in mm above 0 and at most 1000, not \"" + text +
                  "\"");
    }
    files.tubeOptions.curveRadiusMm = r;
  }
  if (has("threshold"))
  {
    files.threshold = ParseThreshold(get("threshold"), "--threshold");
    if (has("phantom") && !has("labels"))
    {
      files.labels.clear(); // the threshold stands in for the phantom's label map
      files.labelDescriptions.clear();
    }
  }
  const std::string keep = get("threshold-keep", "all");
  if (keep != "all" && keep != "largest")
  {
    throw Error("--threshold-keep must be all or largest, not \"" + keep + "\"");
  }
  files.thresholdImage = get("threshold-of");
  if (has("threshold-of") && !files.threshold)
  {
    throw Error("--threshold-of needs --threshold");
  }
  if (has("threshold-keep") && !files.threshold)
  {
    throw Error("--threshold-keep needs --threshold");
  }
  if (files.threshold)
  {
    files.threshold->largestComponent = keep == "largest";
  }
  return files;
}

StudyFiles ReadStudyFile(const std::string& path)
{
  constexpr std::uintmax_t kMaxBytes = 64 * 1024;
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec)
  {
    throw Error(path + ": no such study file");
  }
  if (bytes > kMaxBytes)
  {
    throw Error(path + ": a study file names a few files; this one is " + std::to_string(bytes) +
                " bytes (at most 65536)");
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in)
  {
    throw Error(path + ": could not be read");
  }
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  // The options whose values are files or folders, taken relative to the study file.
  const std::set<std::string> paths = { "image", "labels",  "label-names",
                                        "tubes", "phantom", "threshold-of" };
  const std::set<std::string> names = StudyOptionNames();
  std::map<std::string, std::string> options;
  std::string line;
  int number = 0;
  while (std::getline(text, line))
  {
    ++number;
    const std::string where = path + " line " + std::to_string(number) + ": ";
    if (line.find('\0') != std::string::npos)
    {
      throw Error(path + ": not a text file");
    }
    line = line.substr(0, line.find('#'));
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos)
    {
      continue;
    }
    const auto nameEnd = line.find_first_of(" \t\r", first);
    std::string name = line.substr(first, nameEnd - first);
    if (name.rfind("--", 0) == 0)
    {
      name = name.substr(2);
    }
    const auto valueStart =
      nameEnd == std::string::npos ? std::string::npos : line.find_first_not_of(" \t\r", nameEnd);
    if (names.count(name) == 0)
    {
      throw Error(where + "\"" + name +
                  "\" is not a study option (image, labels, label-names, "
                  "tubes, phantom, ...)");
    }
    if (valueStart == std::string::npos)
    {
      throw Error(where + name + " has no value");
    }
    std::string value = line.substr(valueStart);
    value = value.substr(0, value.find_last_not_of(" \t\r") + 1);
    if (paths.count(name) != 0 && std::filesystem::path(value).is_relative())
    {
      value = (folder / value).lexically_normal().string();
    }
    if (!options.emplace(name, value).second)
    {
      throw Error(where + name + " is given twice");
    }
  }
  if (options.empty())
  {
    throw Error(path + ": the study file names no files");
  }
  return StudyFromOptions(options);
}

} // namespace segrc
