#include "ImageIO.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <type_traits>

#include <itkIdentityTransform.h>
#include <itkNearestNeighborInterpolateImageFunction.h>
#include <itkResampleImageFilter.h>

#include "Error.h"
#include "ItkSupport.h"
#include "LabelDescriptionIO.h"
#include "Parallel.h"
#include "PieceRendering.h"
#include "SlicerSegmentation.h"

namespace segrc
{

namespace
{
using itkbridge::OpenedImage;

template<typename T>
constexpr bool kKeptAsIs = std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::int16_t> ||
                           std::is_same_v<T, std::uint16_t> || std::is_same_v<T, float>;

// The policy for NaN and infinite voxels of a grey image: they become NaN, which no MIP, MinIP
// or alpha sample takes and the intensity range leaves out; the user is told how many there
// are. An image with no finite voxel at all is an error.
void MarkNonFinite(float* data,
                   std::size_t n,
                   const std::string& path,
                   std::vector<std::string>* warnings)
{
  std::size_t count = 0;
  for (std::size_t v = 0; v < n; ++v)
  {
    if (!std::isfinite(data[v]))
    {
      data[v] = std::numeric_limits<float>::quiet_NaN();
      ++count;
    }
  }
  if (count == n)
  {
    throw Error(path + ": every voxel is NaN or infinite; the image holds no intensities");
  }
  if (count > 0 && warnings)
  {
    warnings->push_back(path + ": " + std::to_string(count) + " of " + std::to_string(n) +
                        " voxels are NaN or infinite; they are left out of every picture and "
                        "of the intensity range");
  }
}

// Other pixel types become float32, in one parallel pass; the file's buffer is freed afterwards.
template<typename T>
Volume ToFloatVolume(const itkbridge::Pixels<T>& pixels,
                     const std::string& path,
                     std::vector<std::string>* warnings)
{
  const std::size_t n = pixels.grid.VoxelCount();
  auto out = std::make_shared<std::vector<float>>(n);
  const std::size_t chunks = std::max<std::size_t>(1, std::min<std::size_t>(n / 65536 + 1, 64));
  ParallelFor(chunks,
              [&](std::size_t c)
              {
                for (std::size_t v = n * c / chunks; v < n * (c + 1) / chunks; ++v)
                {
                  (*out)[v] = static_cast<float>(pixels.data[v]);
                }
              });
  if constexpr (std::is_floating_point_v<T>)
  {
    MarkNonFinite(out->data(), n, path, warnings); // doubles beyond float range became inf
  }
  return Volume::FromVector(pixels.grid, std::move(out));
}

LabelMap AdoptLabels(itk::Image<std::uint16_t, 3>::Pointer image)
{
  const Grid grid = itkbridge::GridOf(image.GetPointer());
  const std::uint16_t* data = image->GetBufferPointer();
  auto owner = std::make_shared<itk::Image<std::uint16_t, 3>::Pointer>(image);
  return LabelMap(grid, std::move(owner), data);
}

std::string Describe(const Grid& g)
{
  std::ostringstream s;
  s << g.dims.x << "x" << g.dims.y << "x" << g.dims.z << " voxels of " << g.spacing.x << " x "
    << g.spacing.y << " x " << g.spacing.z << " mm at (" << g.origin.x << ", " << g.origin.y << ", "
    << g.origin.z << ")";
  return s.str();
}

// Converts label values to uint16, rejecting negative, too large or fractional values. The first
// offending voxel in memory order is reported, whatever the thread count.
template<typename T>
LabelMap ToLabels(const itkbridge::Pixels<T>& pixels, const std::string& path)
{
  if constexpr (std::is_same_v<T, std::uint16_t>)
  {
    return LabelMap(pixels.grid, pixels.owner, pixels.data); // already labels: adopt, no copy
  }
  else
  {
    const Grid& grid = pixels.grid;
    const std::size_t n = grid.VoxelCount();
    const T* in = pixels.data;
    auto out = std::make_shared<std::vector<std::uint16_t>>(n);
    const std::size_t chunks = std::max<std::size_t>(1, std::min<std::size_t>(n / 65536 + 1, 64));
    std::vector<std::size_t> firstBad(chunks, n);
    ParallelFor(chunks,
                [&](std::size_t c)
                {
                  for (std::size_t v = n * c / chunks; v < n * (c + 1) / chunks; ++v)
                  {
                    const auto value = static_cast<double>(in[v]);
                    if (!(value >= 0.0 && value <= 65535.0) || std::floor(value) != value)
                    {
                      firstBad[c] = v;
                      return;
                    }
                    (*out)[v] = static_cast<std::uint16_t>(value);
                  }
                });
    const std::size_t bad = *std::min_element(firstBad.begin(), firstBad.end());
    if (bad < n)
    {
      const glm::ivec3 at = grid.IndexFromLinear(bad);
      std::ostringstream message;
      message << path << ": voxel (" << at.x << ", " << at.y << ", " << at.z << ") holds "
              << static_cast<double>(in[bad])
              << "; label values must be whole numbers from 0 to 65535";
      throw Error(message.str());
    }
    return LabelMap::FromVector(grid, std::move(out));
  }
}

LabelMap ReadLabelVoxels(const OpenedImage& opened, itkbridge::SliceRange slices = {})
{
  return itkbridge::DispatchComponent(
    opened.io->GetComponentType(),
    [&](auto tag)
    { return ToLabels(itkbridge::ReadPixels<decltype(tag)>(opened, slices), opened.path); });
}

itkbridge::SliceRange Bridge(SliceRange slices)
{
  return { slices.begin, slices.end };
}

// The slices' part of a whole-grid label map.
LabelMap CutSlices(const LabelMap& whole, SliceRange slices)
{
  return PieceOf(whole, Slab::Slices(whole.GetGrid(), slices.begin, slices.end));
}

// Conservative test: the image block's corners, taken into the label map's index space, span a
// box that must meet the label map's block.
bool Overlaps(const Grid& labels, const Grid& image)
{
  glm::dvec3 lo(std::numeric_limits<double>::infinity());
  glm::dvec3 hi(-std::numeric_limits<double>::infinity());
  for (int corner = 0; corner < 8; ++corner)
  {
    const glm::dvec3 index((corner & 1) ? image.dims.x - 0.5 : -0.5,
                           (corner & 2) ? image.dims.y - 0.5 : -0.5,
                           (corner & 4) ? image.dims.z - 0.5 : -0.5);
    const glm::dvec3 inLabels = labels.IndexFromWorld(image.WorldFromIndex(index));
    lo = glm::min(lo, inLabels);
    hi = glm::max(hi, inLabels);
  }
  for (int a = 0; a < 3; ++a)
  {
    if (hi[a] < -0.5 || lo[a] > labels.dims[a] - 0.5)
    {
      return false;
    }
  }
  return true;
}

LabelMap ResampleOnto(const LabelMap& labels, const Grid& target)
{
  using ImageType = itk::Image<std::uint16_t, 3>;
  auto resample = itk::ResampleImageFilter<ImageType, ImageType>::New();
  resample->SetInput(itkbridge::Wrap(labels.GetGrid(), labels.Voxels()));
  resample->SetTransform(itk::IdentityTransform<double, 3>::New());
  resample->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<ImageType, double>::New());
  resample->SetDefaultPixelValue(0);
  // The target grid as an (unallocated) reference image: the filter copies its geometry.
  auto reference = ImageType::New();
  ImageType::RegionType region;
  for (unsigned a = 0; a < 3; ++a)
  {
    region.SetSize(a, static_cast<itk::SizeValueType>(target.dims[static_cast<int>(a)]));
  }
  reference->SetRegions(region);
  itkbridge::SetGeometry(reference.GetPointer(), target);
  resample->SetOutputParametersFromImage(reference);
  resample->Update();
  ImageType::Pointer out = resample->GetOutput();
  out->DisconnectPipeline();
  return AdoptLabels(out);
}
// The file's layout as ITK opened it.
itkbridge::PixelLayout LayoutOf(const OpenedImage& opened)
{
  const itk::ImageIOBase& io = *opened.io;
  itkbridge::PixelLayout layout;
  for (unsigned a = 0; a < io.GetNumberOfDimensions(); ++a)
  {
    layout.grid.push_back(static_cast<std::int64_t>(io.GetDimensions(a)));
  }
  layout.components = std::max(1u, io.GetNumberOfComponents());
  layout.typeSize = io.GetComponentSize();
  layout.uint16 = io.GetComponentType() == itk::IOComponentEnum::USHORT;
  return layout;
}

// The pixels in the file's type, as the core keeps them (some types become float).
Volume ReadVolumePixels(const OpenedImage& opened,
                        SliceRange slices,
                        std::vector<std::string>* warnings)
{
  const std::string& path = opened.path;
  return itkbridge::DispatchComponent(
    opened.io->GetComponentType(),
    [&](auto tag) -> Volume
    {
      using T = decltype(tag);
      const itkbridge::Pixels<T> pixels = itkbridge::ReadPixels<T>(opened, Bridge(slices));
      if constexpr (kKeptAsIs<T>)
      {
        if constexpr (std::is_same_v<T, float>)
        {
          // The buffer is the one this read allocated: marking it in place copies nothing.
          MarkNonFinite(const_cast<float*>(pixels.data), pixels.grid.VoxelCount(), path, warnings);
        }
        return Volume(pixels.grid, ScalarTypeOf<T>::value, pixels.owner, pixels.data);
      }
      else
      {
        return ToFloatVolume(pixels, path, warnings);
      }
    });
}
} // namespace

void RegisterImageFormats()
{
  itkbridge::RegisterImageFormats();
}

Volume ReadVolume(const std::string& path, std::vector<std::string>* warnings)
{
  return ReadVolumeSlices(path, {}, warnings);
}

Grid ReadImageGrid(const std::string& path)
{
  const OpenedImage opened = itkbridge::OpenScalarImage(path, "image");
  if (!opened.dicomFiles.empty())
  {
    return ReadVolume(path).GetGrid();
  }
  return itkbridge::HeaderGrid(opened);
}

Volume ReadVolumeSlices(const std::string& path,
                        SliceRange slices,
                        std::vector<std::string>* warnings)
{
  const OpenedImage opened = itkbridge::OpenScalarImage(path, "image");
  if (warnings)
  {
    warnings->insert(warnings->end(), opened.warnings.begin(), opened.warnings.end());
  }
  try
  {
    return ReadVolumePixels(opened, slices, warnings);
  }
  catch (const std::bad_alloc&)
  {
    // Only a real failure comes here: the header check refused what exceeds the limit.
    const itkbridge::PixelLayout layout = LayoutOf(opened);
    throw Error(path + ": out of memory while reading the image (" +
                std::to_string(layout.Voxels()) + " voxels, " +
                itkbridge::ReadableBytes(layout.FileBytes()) + " in the file)");
  }
}

namespace
{
// More distinct labels than any segmentation tool's colour table holds by default.
constexpr std::size_t kManyLabels = 255;

// Puts one layer on the image grid (resampled, with a warning, when it lies on another) and
// names its objects; warns about what would otherwise surprise: no labels left, or so many that
// the file is likely a grey image.
void PlaceLayer(LabelMap& labels,
                const std::string& path,
                const LabelMapReadOptions& options,
                const std::vector<LabelObject>& described,
                std::vector<std::string>& warnings)
{
  labels.GetGrid().Validate(path.c_str());
  std::size_t labelledBefore = 0;
  bool resampled = false;
  if (options.imageGrid && !labels.GetGrid().SameGeometry(*options.imageGrid))
  {
    resampled = true;
    labelledBefore =
      static_cast<std::size_t>(std::count_if(labels.Voxels(),
                                             labels.Voxels() + labels.GetGrid().VoxelCount(),
                                             [](std::uint16_t l) { return l != 0; }));
    if (!Overlaps(labels.GetGrid(), *options.imageGrid))
    {
      throw Error(path + ": the label map does not overlap the image at all (label map: " +
                  Describe(labels.GetGrid()) + "; image: " + Describe(*options.imageGrid) + ")");
    }
    warnings.push_back(
      path + ": the label map's grid (" + Describe(labels.GetGrid()) +
      ") differs from the image's (" + Describe(*options.imageGrid) +
      "); it was resampled onto the image grid (nearest neighbour, physical space)");
    try
    {
      labels = ResampleOnto(labels, *options.imageGrid);
    }
    catch (const itk::ExceptionObject&)
    {
      throw Error(path + ": resampling the label map onto the image grid failed");
    }
  }
  labels.DiscoverObjects(described);
  if (labels.Objects().empty() && resampled && labelledBefore > 0)
  {
    warnings.push_back(path + ": none of the label map's " + std::to_string(labelledBefore) +
                       " labelled voxels lies on the image after resampling (image: " +
                       Describe(*options.imageGrid) +
                       "): the two files place the scan differently in space (origin or "
                       "direction); check that they belong together");
  }
  else if (labels.Objects().empty() && options.slices.All())
  {
    // (Some slices of a map may well hold no label.)
    warnings.push_back(path + ": the label map is empty (every voxel is 0)");
  }
  // A grey image given as the label map makes one "object" per intensity.
  if (labels.Objects().size() > kManyLabels)
  {
    warnings.push_back(path + ": " + std::to_string(labels.Objects().size()) +
                       " distinct label values: is this a grey image rather than a label map? "
                       "(each value is drawn as its own object)");
  }
}

// A layered Slicer segmentation as uint16 maps, each segment's voxels carrying its number in the
// table plus one, so that labels are unique across layers. A layer goes whole into the first of
// the last few maps where none of its voxels is taken yet, so layers that do not overlap share one
// map; overlapping segments stay whole in maps of their own. Values no segment names, and layers
// no segment is in, are left out with a warning.
constexpr std::size_t kMergeTries = 4; // bounds the work at a few passes a layer

template<typename T>
class LayerSplitter
{
public:
  LayerSplitter(const itkbridge::Pixels<T>& pixels, const std::vector<SlicerSegment>& segments)
    : pixels_(pixels)
    , segments_(segments)
    , n_(pixels.grid.VoxelCount())
  {
  }

  void Add(unsigned layer)
  {
    if (!Table(layer))
    {
      OrphanLayer(layer);
      return;
    }
    std::vector<std::uint16_t>* map = FreeMap(layer);
    for (std::size_t v = 0; v < n_; ++v)
    {
      const std::uint16_t object = ObjectAt(v, layer);
      if (object == kUnnamed)
      {
        ++unnamed_;
      }
      else if (object != 0)
      {
        if (!map)
        {
          maps_.push_back(std::make_shared<std::vector<std::uint16_t>>(n_, 0));
          map = maps_.back().get();
        }
        (*map)[v] = object;
      }
    }
  }

  std::vector<LabelMap> Finish(const std::string& path, std::vector<std::string>& warnings)
  {
    if (unnamed_ > 0)
    {
      warnings.push_back(path + ": " + std::to_string(unnamed_) +
                         " voxels hold values that no segment of the file names; they were left "
                         "out");
    }
    if (!orphans_.empty())
    {
      warnings.push_back(path + ": " + OrphanText() + " " + std::to_string(orphanVoxels_) +
                         " labelled voxels, but no entry of the segment table is in " +
                         (orphans_.size() == 1 ? "it" : "them") + "; they were left out");
    }
    std::vector<LabelMap> layers;
    if (maps_.empty()) // every layer empty: one empty map says so
    {
      maps_.push_back(std::make_shared<std::vector<std::uint16_t>>(n_, 0));
    }
    for (auto& map : maps_)
    {
      layers.push_back(LabelMap::FromVector(pixels_.grid, std::move(map)));
    }
    return layers;
  }

private:
  static constexpr std::uint16_t kUnnamed = 0xffff; // segment numbers stop at 65534

  // The layer's value -> the segment's number + 1 (0: no segment); false when no segment is in it.
  bool Table(unsigned layer)
  {
    scene_.assign(65536, kUnnamed);
    scene_[0] = 0;
    bool any = false;
    for (std::size_t i = 0; i < segments_.size(); ++i)
    {
      if (static_cast<unsigned>(segments_[i].layer) == layer)
      {
        scene_[static_cast<std::size_t>(segments_[i].labelValue)] =
          static_cast<std::uint16_t>(i + 1);
        any = true;
      }
    }
    return any;
  }

  // Voxel v of the layer as a segment number + 1, 0 for background, kUnnamed for a value no
  // segment names. Range-checked before the cast: a float layer may hold anything, NaN included.
  std::uint16_t ObjectAt(std::size_t v, unsigned layer) const
  {
    const auto value = static_cast<double>(pixels_.data[v * pixels_.components + layer]);
    if (value == 0.0)
    {
      return 0;
    }
    const bool whole = value >= 1.0 && value <= 65535.0 && std::floor(value) == value;
    return whole ? scene_[static_cast<std::size_t>(value)] : kUnnamed;
  }

  // The newest of the last few maps that none of the layer's labelled voxels is taken in, if any.
  std::vector<std::uint16_t>* FreeMap(unsigned layer) const
  {
    for (std::size_t tried = 0; tried < std::min(kMergeTries, maps_.size()); ++tried)
    {
      std::vector<std::uint16_t>& map = *maps_[maps_.size() - 1 - tried];
      bool free = true;
      for (std::size_t v = 0; v < n_ && free; ++v)
      {
        const std::uint16_t object = ObjectAt(v, layer);
        free = object == 0 || object == kUnnamed || map[v] == 0;
      }
      if (free)
      {
        return &map;
      }
    }
    return nullptr;
  }

  void OrphanLayer(unsigned layer)
  {
    std::size_t labelled = 0;
    for (std::size_t v = 0; v < n_; ++v)
    {
      labelled += pixels_.data[v * pixels_.components + layer] != T(0) ? 1 : 0;
    }
    if (labelled > 0)
    {
      orphans_.push_back(layer);
      orphanVoxels_ += labelled;
    }
  }

  std::string OrphanText() const
  {
    std::string text = orphans_.size() == 1 ? "layer " : "layers ";
    for (std::size_t i = 0; i < std::min<std::size_t>(orphans_.size(), 5); ++i)
    {
      text += (i ? ", " : "") + std::to_string(orphans_[i]);
    }
    if (orphans_.size() > 5)
    {
      text += " and " + std::to_string(orphans_.size() - 5) + " more";
    }
    return text + (orphans_.size() == 1 ? " holds" : " hold");
  }

  const itkbridge::Pixels<T>& pixels_;
  const std::vector<SlicerSegment>& segments_;
  const std::size_t n_;
  std::vector<std::uint16_t> scene_;
  std::vector<std::shared_ptr<std::vector<std::uint16_t>>> maps_;
  std::size_t unnamed_ = 0;
  std::vector<unsigned> orphans_;
  std::size_t orphanVoxels_ = 0;
};

template<typename T>
std::vector<LabelMap> SplitLayers(const OpenedImage& opened,
                                  const std::vector<SlicerSegment>& segments,
                                  std::vector<std::string>& warnings)
{
  const itkbridge::Pixels<T> pixels = itkbridge::ReadPixels<T>(opened);
  LayerSplitter<T> splitter(pixels, segments);
  for (unsigned layer = 0; layer < pixels.components; ++layer)
  {
    splitter.Add(layer);
  }
  return splitter.Finish(opened.path, warnings);
}

// What placing the maps costs once the segment table is known: 2 bytes a voxel for each layer
// that holds a segment (at most one map each), and as much again on the image grid when the
// maps are resampled onto it. Checked before the pixels are read.
void CheckLayersFit(const OpenedImage& opened,
                    const std::vector<SlicerSegment>& segments,
                    const Grid* imageGrid)
{
  const itkbridge::PixelLayout layout = LayoutOf(opened);
  std::uint64_t maps = 1;
  if (layout.components > 1)
  {
    std::vector<bool> used(layout.components, false);
    for (const SlicerSegment& s : segments)
    {
      used[static_cast<std::size_t>(s.layer)] = true;
    }
    maps = static_cast<std::uint64_t>(std::count(used.begin(), used.end(), true));
  }
  std::uint64_t extra = layout.components == 1 && layout.uint16 ? 0 : maps * 2 * layout.Voxels();
  std::string why = "to decode them";
  if (imageGrid && !itkbridge::HeaderGrid(opened).SameGeometry(*imageGrid))
  {
    extra += maps * 2 * imageGrid->VoxelCount();
    const glm::ivec3 d = imageGrid->dims;
    why += " and resample them onto the image's " + std::to_string(d.x) + "x" +
           std::to_string(d.y) + "x" + std::to_string(d.z) + " grid";
  }
  itkbridge::CheckDecodingFits(opened.path, layout, extra, why);
}

// The pixels as maps, one layer or several; an allocation that fails names the file.
std::vector<LabelMap> ReadMaps(const OpenedImage& opened,
                               const std::vector<SlicerSegment>& segments,
                               SliceRange slices,
                               std::vector<std::string>& warnings)
{
  const itkbridge::PixelLayout layout = LayoutOf(opened);
  try
  {
    std::vector<LabelMap> layers;
    if (layout.components == 1)
    {
      layers.push_back(ReadLabelVoxels(opened, Bridge(slices)));
      return layers;
    }
    return itkbridge::DispatchComponent(
      opened.io->GetComponentType(),
      [&](auto tag) { return SplitLayers<decltype(tag)>(opened, segments, warnings); });
  }
  catch (const std::bad_alloc&)
  {
    throw Error(opened.path + ": out of memory while decoding the label map (" +
                std::to_string(layout.components) + " layer" + (layout.components == 1 ? "" : "s") +
                " of " + std::to_string(layout.Voxels()) +
                " voxels; the file's voxels alone take " +
                itkbridge::ReadableBytes(layout.FileBytes()) + ")");
  }
}

// Puts every map on the image grid; a warning that each layer would repeat (the resampling) is
// given once.
void PlaceLayers(std::vector<LabelMap>& layers,
                 const std::string& path,
                 const LabelMapReadOptions& placed,
                 const LabelMapReadOptions& options,
                 bool sliced,
                 const std::vector<LabelObject>& described,
                 std::vector<std::string>& warnings)
{
  for (LabelMap& layer : layers)
  {
    std::vector<std::string> said;
    PlaceLayer(layer, path, placed, described, said);
    for (std::string& w : said)
    {
      if (std::find(warnings.begin(), warnings.end(), w) == warnings.end())
      {
        warnings.push_back(std::move(w));
      }
    }
    if (!options.slices.All() && !sliced)
    {
      layer = CutSlices(layer, options.slices);
    }
  }
}
} // namespace

std::vector<LabelMap> ReadLabelLayers(const std::string& path,
                                      const LabelMapReadOptions& options,
                                      std::vector<std::string>& warnings)
{
  // Read the descriptions first: a bad description file should fail before the big read.
  std::vector<LabelObject> described;
  if (!options.descriptionPath.empty())
  {
    described = ReadLabelDescriptions(options.descriptionPath, warnings);
  }
  const OpenedImage opened =
    itkbridge::OpenScalarImage(path, "label map", true, itkbridge::LabelDecodingBytes);
  warnings.insert(warnings.end(), opened.warnings.begin(), opened.warnings.end());
  const unsigned components = std::max(1u, opened.io->GetNumberOfComponents());
  const std::vector<SlicerSegment> segments =
    ParseSlicerSegments(itkbridge::HeaderKeyValues(opened), components, path, warnings);
  if (components > 1 && segments.empty())
  {
    throw Error(path + ": the label map has " + std::to_string(components) +
                " components per voxel (" +
                itk::ImageIOBase::GetPixelTypeAsString(opened.io->GetPixelType()) +
                "); a scalar label map is needed, or a layered 3D Slicer segmentation (.seg.nrrd "
                "with its Segment0_... fields)");
  }
  if (!options.slices.All() && options.imageGrid == nullptr)
  {
    throw Error(path + ": reading some slices of a label map needs the image grid");
  }
  // Some slices of a single-layer map on the image grid: read those alone. Otherwise the whole,
  // placed on the image grid, is cut below.
  const bool sliced = !options.slices.All() && components == 1 &&
                      itkbridge::HeaderGrid(opened).SameGeometry(*options.imageGrid);
  if (!sliced)
  {
    CheckLayersFit(opened, segments, options.imageGrid);
  }
  std::vector<LabelMap> layers =
    ReadMaps(opened, segments, sliced ? options.slices : SliceRange{}, warnings);
  // The segment table names and colours the objects, unless a description file was given.
  if (described.empty())
  {
    for (std::size_t i = 0; i < segments.size(); ++i)
    {
      const std::uint16_t label = components == 1
                                    ? static_cast<std::uint16_t>(segments[i].labelValue)
                                    : static_cast<std::uint16_t>(i + 1);
      described.push_back({ label, segments[i].name, segments[i].color });
    }
  }
  Grid sliceGrid;
  LabelMapReadOptions placed = options;
  if (sliced)
  {
    // The slices lie on the image grid's part that holds them.
    sliceGrid = *options.imageGrid;
    sliceGrid.dims.z = options.slices.end - options.slices.begin;
    sliceGrid.origin =
      options.imageGrid->WorldFromIndex(glm::dvec3(0.0, 0.0, options.slices.begin));
    placed.imageGrid = &sliceGrid;
  }
  PlaceLayers(layers, path, placed, options, sliced, described, warnings);
  return layers;
}

LabelMap ReadLabelMap(const std::string& path,
                      const LabelMapReadOptions& options,
                      std::vector<std::string>& warnings)
{
  std::vector<LabelMap> layers = ReadLabelLayers(path, options, warnings);
  if (layers.size() != 1)
  {
    throw Error(path + ": a layered segmentation (" + std::to_string(layers.size()) +
                " layers of overlapping segments) where one label map was expected");
  }
  return std::move(layers.front());
}

void WriteVolume(const Volume& volume, const std::string& path)
{
  volume.Visit(
    [&](const auto* data)
    {
      using T = std::remove_const_t<std::remove_pointer_t<decltype(data)>>;
      itkbridge::Write(itkbridge::Wrap<T>(volume.GetGrid(), data).GetPointer(), path);
    });
}

void WriteLabelMap(const LabelMap& labels, const std::string& path)
{
  itkbridge::Write(itkbridge::Wrap(labels.GetGrid(), labels.Voxels()).GetPointer(), path);
}

} // namespace segrc
