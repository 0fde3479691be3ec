#include "StudyOptions.h"

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

#include "Error.h"
#include "FileChecks.h"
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

namespace
{
constexpr std::uint64_t kMaxStudyBytes = 64 * 1024;

// The options given, by name.
struct OptionMap
{
  const std::map<std::string, std::string>& options;

  bool Has(const std::string& name) const { return options.count(name) != 0; }
  std::string Get(const std::string& name, const std::string& fallback = "") const
  {
    const auto it = options.find(name);
    return it == options.end() ? fallback : it->second;
  }
};

// --phantom DIR's files, and the files named one by one over them.
StudyFiles FilesFrom(const OptionMap& given)
{
  StudyFiles files;
  if (given.Has("phantom"))
  {
    files = PhantomFiles(given.Get("phantom"));
  }
  files.image = given.Get("image", files.image);
  files.labels = given.Get("labels", files.labels);
  files.labelDescriptions = given.Get("label-names", files.labelDescriptions);
  files.tubes = given.Get("tubes", files.tubes);
  return files;
}

// How the tube file is read: its frame, its radii's unit and the voxel size, the radius array
// and the radius of curves without one.
void SetTubeOptions(const OptionMap& given, TubeReadOptions& tubes)
{
  const std::string frame = given.Get("tube-frame", "LPS");
  if (frame != "LPS" && frame != "RAS")
  {
    throw Error("--tube-frame must be LPS or RAS, not \"" + frame + "\"");
  }
  tubes.frame = frame == "RAS" ? CoordinateFrame::RAS : CoordinateFrame::LPS;
  const std::string unit = given.Get("tube-radius", "mm");
  if (unit != "mm" && unit != "voxel")
  {
    throw Error("--tube-radius must be mm or voxel, not \"" + unit + "\"");
  }
  tubes.radiusUnit = unit == "voxel" ? RadiusUnit::Voxel : RadiusUnit::Millimetre;
  tubes.voxelSizeInMm = 0.0;
  if (given.Has("voxel-size"))
  {
    tubes.voxelSizeInMm = options::ParseNumber(given.Get("voxel-size")).value_or(-1.0);
    if (!(tubes.voxelSizeInMm > 0.0 && tubes.voxelSizeInMm <= 1e6))
    {
      throw Error("--voxel-size must be a positive size in mm, not " + given.Get("voxel-size"));
    }
  }
  tubes.radiusArray = given.Get("radius-array");
  if (given.Has("curve-radius"))
  {
    const std::string text = given.Get("curve-radius");
    const double r = options::ParseNumber(text).value_or(-1.0);
    if (!(r > 0.0 && r <= 1000.0))
    {
      throw Error("--curve-radius must be a radius in mm above 0 and at most 1000, not \"" + text +
                  "\"");
    }
    tubes.curveRadiusMm = r;
  }
}

// --threshold (and --threshold-keep, --threshold-of) in place of a label map.
void SetThreshold(const OptionMap& given, StudyFiles& files)
{
  if (given.Has("threshold"))
  {
    files.threshold = ParseThreshold(given.Get("threshold"), "--threshold");
    if (given.Has("phantom") && !given.Has("labels"))
    {
      files.labels.clear(); // the threshold stands in for the phantom's label map
      files.labelDescriptions.clear();
    }
  }
  const std::string keep = given.Get("threshold-keep", "all");
  if (keep != "all" && keep != "largest")
  {
    throw Error("--threshold-keep must be all or largest, not \"" + keep + "\"");
  }
  files.thresholdImage = given.Get("threshold-of");
  if (given.Has("threshold-of") && !files.threshold)
  {
    throw Error("--threshold-of needs --threshold");
  }
  if (given.Has("threshold-keep") && !files.threshold)
  {
    throw Error("--threshold-keep needs --threshold");
  }
  if (files.threshold)
  {
    files.threshold->largestComponent = keep == "largest";
  }
}

// The whole text of a study file, which names a few files: refused when it is missing, not a
// regular file (a named pipe would block), over 64 KiB or unreadable.
std::string ReadStudyText(const std::string& path)
{
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
  {
    throw Error(path + ": no such study file");
  }
  files::CheckRegularFile(path, "study file"); // before opening: a named pipe would block
  const std::uint64_t bytes = files::FileSize(path);
  if (bytes > kMaxStudyBytes)
  {
    throw Error(path + ": a study file names a few files; this one is " + std::to_string(bytes) +
                " bytes (at most 65536)");
  }
  return files::ReadSmallFile(path, kMaxStudyBytes);
}

// The line without its comment: '#' starts one at the start of the line or after a blank, so
// that a path like scan#1.mha keeps its '#'.
std::string WithoutComment(const std::string& line)
{
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    if (line[i] == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t'))
    {
      return line.substr(0, i);
    }
  }
  return line;
}

// One line of the study file `path` as its option's name and value, or nothing for a blank or
// comment line; `where` names the file and the line in a refusal.
std::optional<std::pair<std::string, std::string>> ReadStudyLine(std::string line,
                                                                 const std::string& path,
                                                                 const std::string& where)
{
  if (line.find('\0') != std::string::npos)
  {
    throw Error(path + ": not a text file");
  }
  line = WithoutComment(line);
  const auto first = line.find_first_not_of(" \t\r");
  if (first == std::string::npos)
  {
    return std::nullopt;
  }
  const auto nameEnd = line.find_first_of(" \t\r", first);
  std::string name = line.substr(first, nameEnd - first);
  if (name.rfind("--", 0) == 0)
  {
    name = name.substr(2);
  }
  const auto valueStart =
    nameEnd == std::string::npos ? std::string::npos : line.find_first_not_of(" \t\r", nameEnd);
  if (name == "threads")
  {
    // A study file describes data; how many threads a program uses is the program's choice.
    throw Error(where + "\"threads\" is not an option of a study file (it would be ignored): "
                        "give --threads to the program instead");
  }
  if (StudyOptionNames().count(name) == 0)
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
  return std::make_pair(name, value);
}
// A path named in a study file, taken relative to the file's folder. A study file is a
// document others send: a path that is absolute or leaves the folder (through "..") could make
// the reader open any file on this machine, so it is refused unless the user allows it.
std::string StudyPath(const std::filesystem::path& folder,
                      const std::string& name,
                      const std::string& value,
                      const std::string& where,
                      const StudyReadOptions& options)
{
  const std::filesystem::path given(value);
  const std::filesystem::path inside = given.lexically_normal();
  const bool leaves = !inside.empty() && *inside.begin() == "..";
  if (!options.allowOutsidePaths && (given.is_absolute() || leaves))
  {
    throw Error(where + name + " \"" + value + "\" " +
                (given.is_absolute() ? "is an absolute path" : "leaves the study file's folder") +
                "; a study file may name only files in its folder and below (allow others with "
                "--allow-outside-paths, or the reader's AllowOutsidePaths)");
  }
  return given.is_absolute() ? value : (folder / given).lexically_normal().string();
}
} // namespace

StudyFiles StudyFromOptions(const std::map<std::string, std::string>& options)
{
  const OptionMap given{ options };
  StudyFiles files = FilesFrom(given);
  SetTubeOptions(given, files.tubeOptions);
  SetThreshold(given, files);
  return files;
}

StudyFiles ReadStudyFile(const std::string& path, const StudyReadOptions& options)
{
  std::istringstream text(ReadStudyText(path));
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  // The options whose values are files or folders, taken relative to the study file.
  const std::set<std::string> paths = { "image", "labels",  "label-names",
                                        "tubes", "phantom", "threshold-of" };
  std::map<std::string, std::string> given;
  std::string line;
  int number = 0;
  while (std::getline(text, line))
  {
    ++number;
    const std::string where = path + " line " + std::to_string(number) + ": ";
    std::optional<std::pair<std::string, std::string>> option = ReadStudyLine(line, path, where);
    if (!option)
    {
      continue;
    }
    auto& [name, value] = *option;
    if (paths.count(name) != 0)
    {
      value = StudyPath(folder, name, value, where, options);
    }
    if (!given.emplace(name, value).second)
    {
      throw Error(where + name + " is given twice");
    }
  }
  if (given.empty())
  {
    throw Error(path + ": the study file names no files");
  }
  return StudyFromOptions(given);
}

} // namespace segrc
