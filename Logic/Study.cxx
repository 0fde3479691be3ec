#include "Study.h"

#include <filesystem>
#include <fstream>

#include "BoundaryVoxels.h"
#include "Error.h"
#include "ImageIO.h"
#include "LabelDescriptionIO.h"
#include "PieceRendering.h"

namespace segrc
{

namespace
{
void CheckVolumeDims(const std::string& image, const glm::ivec3& dims)
{
  if (dims.x < 2 || dims.y < 2 || dims.z < 2)
  {
    throw Error(image + ": the image is " + std::to_string(dims.x) + "x" + std::to_string(dims.y) +
                "x" + std::to_string(dims.z) +
                " voxels; ray casting needs at least 2 voxels along each axis (a volume, not a "
                "slice or a single voxel)");
  }
}

// The objects come from a label map or a threshold, not both; an image to threshold needs one.
void CheckObjectSource(const StudyFiles& files)
{
  if (files.threshold && !files.labels.empty())
  {
    throw Error("give a label map (" + files.labels + ") or --threshold, not both");
  }
  if (!files.thresholdImage.empty() && !files.threshold)
  {
    throw Error(files.thresholdImage + ": an image to threshold needs --threshold LO[:HI]");
  }
}

// A level set or probability map: thresholded on its own values, kept on the image's grid.
void ThresholdOtherImage(const StudyFiles& files, Study& study)
{
  const Volume source = ReadVolume(files.thresholdImage, &study.warnings);
  if (!source.GetGrid().SameGeometry(study.image.GetGrid()))
  {
    throw Error(files.thresholdImage + ": not on the grid of " + files.image +
                " (dimensions, spacing, origin and direction must match to threshold it)");
  }
  auto thresholded = std::make_shared<LabelMap>(ThresholdImage(source, *files.threshold));
  study.labels = LabelMap(study.image.GetGrid(), thresholded, thresholded->Voxels());
  study.labels.DiscoverObjects(thresholded->Objects());
}

// The label map file's layers (their `slices` of the image's grid `grid`).
void ReadLabels(const StudyFiles& files, SliceRange slices, const Grid& grid, Study& study)
{
  LabelMapReadOptions options;
  options.imageGrid = &grid;
  options.descriptionPath = files.labelDescriptions;
  options.slices = slices;
  std::vector<LabelMap> layers = ReadLabelLayers(files.labels, options, study.warnings);
  if (!layers.empty())
  {
    study.labels = std::move(layers.front());
    study.moreLayers.assign(std::make_move_iterator(layers.begin() + 1),
                            std::make_move_iterator(layers.end()));
  }
  std::error_code same;
  if (std::filesystem::equivalent(files.labels, files.image, same))
  {
    study.warnings.push_back(files.labels +
                             ": the label map is the image itself; every intensity becomes an "
                             "object (give a label map, or --threshold LO[:HI])");
  }
}

// The study's objects: a threshold of the image or of another image, a label map, or none.
void LoadObjects(const StudyFiles& files, SliceRange slices, const Grid& grid, Study& study)
{
  if (files.threshold && !files.thresholdImage.empty())
  {
    ThresholdOtherImage(files, study);
  }
  else if (files.threshold)
  {
    study.labels = ThresholdImage(study.image, *files.threshold);
  }
  else if (!files.labels.empty())
  {
    ReadLabels(files, slices, grid, study);
  }
  else if (!files.labelDescriptions.empty())
  {
    study.warnings.push_back(files.labelDescriptions +
                             ": label descriptions given without a label map; ignored");
  }
}

void LoadTubes(const StudyFiles& files, const Grid& grid, Study& study)
{
  TubeReadOptions options = files.tubeOptions;
  options.warnings = &study.warnings;
  if (options.radiusUnit == RadiusUnit::Voxel && options.voxelSizeInMm <= 0.0)
  {
    options.voxelSizeInMm = grid.SmallestSpacing();
  }
  study.tubes = ReadTubeTree(files.tubes, options);
  ColorTreesDistinctly(study.tubes); // one colour for all says nothing; a colour per tree does
  for (std::string& w : CheckTubesAgainstImage(study.tubes, grid, files.tubes))
  {
    study.warnings.push_back(std::move(w));
  }
}

// LoadStudy, or (slices not all) its slices of the image's grid `whole`.
Study Load(const StudyFiles& files, SliceRange slices, const Grid* whole)
{
  if (files.image.empty())
  {
    throw Error("no image given: a study needs a grey image (MRA, CT)");
  }
  Study study;
  study.files = files;
  study.image = ReadVolumeSlices(files.image, slices, &study.warnings);
  const Grid& grid = whole ? *whole : study.image.GetGrid();
  CheckVolumeDims(files.image, grid.dims);
  CheckObjectSource(files);
  LoadObjects(files, slices, grid, study);
  if (!files.tubes.empty())
  {
    LoadTubes(files, grid, study);
  }
  return study;
}
} // namespace

Study LoadStudy(const StudyFiles& files)
{
  return Load(files, {}, nullptr);
}

Study LoadStudySlices(const StudyFiles& files, int begin, int end, Grid& grid)
{
  if (files.image.empty())
  {
    throw Error("no image given: a study needs a grey image (MRA, CT)");
  }
  auto check = [&](const Grid& g)
  {
    if (begin < 0 || end > g.dims.z || begin >= end)
    {
      throw Error(files.image + ": slices " + std::to_string(begin) + ".." +
                  std::to_string(end - 1) + " are not slices of its " + std::to_string(g.dims.z));
    }
  };
  std::error_code ec;
  if (files.threshold || std::filesystem::is_directory(files.image, ec))
  {
    // A threshold (its largest component) and a DICOM series need the whole image.
    Study study = LoadStudy(files);
    grid = study.image.GetGrid();
    check(grid);
    const Slab slab = Slab::Slices(grid, begin, end);
    study.image = PieceOf(study.image, slab);
    if (!study.labels.Empty())
    {
      study.labels = PieceOf(study.labels, slab);
    }
    for (LabelMap& layer : study.moreLayers)
    {
      layer = PieceOf(layer, slab);
    }
    return study;
  }
  grid = ReadImageGrid(files.image);
  check(grid);
  return Load(files, { begin, end }, &grid);
}

std::vector<const LabelMap*> LabelLayers(const Study& study)
{
  std::vector<const LabelMap*> layers;
  if (!study.labels.Empty())
  {
    layers.push_back(&study.labels);
  }
  for (const LabelMap& layer : study.moreLayers)
  {
    layers.push_back(&layer);
  }
  return layers;
}

Scene MakeScene(const Study& study)
{
  Scene scene(study.image);
  if (!study.labels.Empty() && study.moreLayers.empty())
  {
    scene.SetLabels(study.labels, ExtractBoundaryVoxels(study.labels));
  }
  else if (!study.labels.Empty())
  {
    // Layers one after the other: each segment's boundary is found in its own layer, so
    // overlapping segments keep their whole surfaces.
    std::vector<LabelObject> objects;
    BoundaryVoxels merged;
    for (const LabelMap* layer : LabelLayers(study))
    {
      BoundaryVoxels b = ExtractBoundaryVoxels(*layer);
      const auto offset = static_cast<std::uint32_t>(merged.indices.size());
      merged.indices.insert(merged.indices.end(), b.indices.begin(), b.indices.end());
      for (BoundaryObject o : b.objects)
      {
        o.first += offset;
        merged.objects.push_back(o);
      }
      objects.insert(objects.end(), layer->Objects().begin(), layer->Objects().end());
    }
    scene.SetLabels(study.labels.GetGrid(), objects, std::move(merged));
    std::vector<LabelMap> layers;
    for (const LabelMap* layer : LabelLayers(study))
    {
      layers.push_back(*layer);
    }
    scene.SetLabelLayers(std::move(layers));
  }
  if (!study.tubes.Empty())
  {
    scene.SetTubes(study.tubes);
  }
  return scene;
}

StudyFiles PhantomFiles(const std::string& folder)
{
  const std::filesystem::path dir(folder);
  StudyFiles files;
  files.image = (dir / "phantom-image.mha").string();
  files.labels = (dir / "phantom-labels.nrrd").string();
  files.labelDescriptions = (dir / "phantom-labels.txt").string();
  files.tubes = (dir / "phantom-vessels.tre").string();
  return files;
}

StudyFiles WritePhantom(const Phantom& phantom, const std::string& folder)
{
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec)
  {
    throw Error(folder + ": cannot create the folder: " + ec.message());
  }
  const StudyFiles files = PhantomFiles(folder);
  WriteVolume(phantom.image, files.image);
  WriteLabelMap(phantom.labels, files.labels);
  WriteLabelDescriptions(phantom.labels.Objects(), files.labelDescriptions);
  WriteTubeTree(phantom.tubes, files.tubes);
  const std::string guide = (std::filesystem::path(folder) / "phantom-contents.txt").string();
  std::ofstream out(guide);
  out << "SegmentedRayCast built-in phantom: what each structure shows\n";
  for (const PhantomFeature& f : phantom.features)
  {
    out << "- " << f.name << ": " << f.shows << "\n";
  }
  if (!out)
  {
    throw Error(guide + ": writing failed");
  }
  return files;
}

} // namespace segrc
