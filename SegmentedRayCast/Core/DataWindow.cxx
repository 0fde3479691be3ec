#include "DataWindow.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace segrc
{

namespace
{
constexpr std::size_t kBins = kDataWindowBins;

class Histogram
{
public:
  explicit Histogram(Volume::Range range)
    : lo_(range.min)
    , scale_(range.max > range.min ? kBins / (double(range.max) - range.min) : 0.0)
    , counts_(kBins, 0)
  {
  }
  void Add(double v)
  {
    if (!std::isfinite(v))
    {
      return;
    }
    const double b = std::floor((v - lo_) * scale_);
    counts_[static_cast<std::size_t>(std::clamp(b, 0.0, static_cast<double>(kBins - 1)))] += 1;
  }
  std::vector<std::uint64_t>& Counts() { return counts_; }

private:
  double lo_;
  double scale_;
  std::vector<std::uint64_t> counts_;
};

// The lower edge of the bin where the cumulative count passes `percent` (the first bin's lower
// edge for 0, the last bin's upper edge for 100).
double Percentile(const std::vector<std::uint64_t>& counts,
                  std::uint64_t total,
                  Volume::Range range,
                  double percent)
{
  const double lo = range.min;
  const double scale = range.max > range.min ? kBins / (double(range.max) - range.min) : 0.0;
  const double want = percent / 100.0 * static_cast<double>(total);
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < counts.size(); ++b)
  {
    seen += counts[b];
    if (static_cast<double>(seen) >= want && seen > 0)
    {
      const double edge = static_cast<double>(b) + (percent >= 50.0 ? 1.0 : 0.0);
      return scale > 0.0 ? lo + edge / scale : lo;
    }
  }
  return scale > 0.0 ? lo + kBins / scale : lo;
}

// The window and level of the counts' lowPercent..highPercent span.
void SetSpan(const std::vector<std::uint64_t>& counts,
             Volume::Range range,
             double lowPercent,
             double highPercent,
             DataWindow& result)
{
  const std::uint64_t total = std::accumulate(counts.begin(), counts.end(), std::uint64_t{ 0 });
  result.samples = static_cast<std::size_t>(total);
  result.low = Percentile(counts, total, range, lowPercent);
  result.high = std::max(result.low, Percentile(counts, total, range, highPercent));
  result.window = std::max(DisplayLimits::kMinWindow, result.high - result.low);
  result.level = 0.5 * (result.low + result.high);
}

// A window of two bins or less is one intensity: every ray's maximum falls outside it and the
// picture is black or white. The whole image's width gives a picture the user can read.
bool ObjectsAlike(const DataWindow& span, Volume::Range range)
{
  const double bin = (range.max - range.min) / static_cast<double>(kBins);
  return range.max > range.min && span.high - span.low < 2.5 * bin;
}

// The drawn tubes' centreline points whose nearest slice is in [begin, end): each point of a
// split study is counted by exactly one rank (the one owning that slice).
void AddTubePoints(const Scene& scene, int begin, int end, std::size_t o, Histogram& histogram)
{
  const Volume& image = scene.Image();
  const Grid& grid = image.GetGrid();
  for (const TubePoint& p : scene.Tubes().FindTube(scene.Objects()[o].tubeId)->points)
  {
    if (!grid.ContainsWorld(p.positionInWorld))
    {
      continue;
    }
    int slice = static_cast<int>(std::floor(grid.IndexFromWorld(p.positionInWorld).z + 0.5));
    slice = std::min(slice, grid.dims.z - 1); // the last face belongs to the last slice
    if (slice >= begin && slice < end)
    {
      histogram.Add(image.SampleAtWorld(p.positionInWorld));
    }
  }
}

// Every voxel of slices [begin, end) for which `take(v)` holds.
template<typename Take>
void AddVoxels(const Volume& image, int begin, int end, Take take, Histogram& histogram)
{
  const std::size_t slice = image.GetGrid().LinearIndex(0, 0, 1);
  const std::size_t first = slice * static_cast<std::size_t>(std::max(begin, 0));
  const std::size_t last =
    slice * static_cast<std::size_t>(std::clamp(end, begin, image.GetGrid().dims.z));
  image.Visit(
    [&](const auto* data)
    {
      for (std::size_t v = first; v < last; ++v)
      {
        if (take(v))
        {
          histogram.Add(static_cast<double>(data[v]));
        }
      }
    });
}

} // namespace

std::vector<std::uint64_t> CountDataWindowSamples(const Scene& scene,
                                                  const std::vector<const LabelMap*>& labels,
                                                  Volume::Range range,
                                                  int begin,
                                                  int end,
                                                  bool objects)
{
  const Volume& image = scene.Image();
  Histogram histogram(range);
  if (!objects)
  {
    AddVoxels(
      image, begin, end, [](std::size_t) { return true; }, histogram);
    return std::move(histogram.Counts());
  }
  // Which label values are drawn, and which tubes.
  std::vector<char> drawnLabel(65536, 0);
  bool anyLabel = false;
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    const SceneObject& object = scene.Objects()[o];
    if (!scene.IsDrawn(o))
    {
      continue;
    }
    if (object.kind == ObjectKind::Label)
    {
      drawnLabel[object.label] = 1;
      anyLabel = true;
    }
    else
    {
      AddTubePoints(scene, begin, end, o, histogram);
    }
  }
  for (const LabelMap* layer : labels)
  {
    if (!anyLabel || !layer || layer->Empty() || !layer->GetGrid().SameGeometry(image.GetGrid()))
    {
      continue;
    }
    const std::uint16_t* l = layer->Voxels();
    AddVoxels(
      image, begin, end, [&](std::size_t v) { return drawnLabel[l[v]] != 0; }, histogram);
  }
  return std::move(histogram.Counts());
}

bool DataWindowNeedsImageCounts(const std::vector<std::uint64_t>& objects,
                                Volume::Range range,
                                double lowPercent,
                                double highPercent)
{
  DataWindow span;
  SetSpan(objects, range, lowPercent, highPercent, span);
  return span.samples == 0 || ObjectsAlike(span, range);
}

DataWindow DataWindowFromCounts(const std::vector<std::uint64_t>& objects,
                                const std::vector<std::uint64_t>& image,
                                Volume::Range range,
                                double lowPercent,
                                double highPercent)
{
  DataWindow result;
  SetSpan(objects, range, lowPercent, highPercent, result);
  result.fromObjects = result.samples > 0;
  if (result.fromObjects && ObjectsAlike(result, range))
  {
    result.objectsAlike = true;
    result.alikeSamples = result.samples;
    result.alikeValue = result.level;
    result.fromObjects = false;
  }
  if (!result.fromObjects)
  {
    SetSpan(image, range, lowPercent, highPercent, result);
    if (result.objectsAlike)
    {
      // Centred on the objects' intensity: the image's own span may not reach it (a point in
      // a bright organ), and the rays' maxima lie around it.
      result.level = result.alikeValue;
      result.low = result.level - 0.5 * result.window;
      result.high = result.level + 0.5 * result.window;
    }
  }
  return result;
}

std::vector<std::uint64_t> CountBlockRows(const Scene& scene,
                                          Compositing compositing,
                                          Volume::Range range,
                                          int begin,
                                          int end,
                                          std::vector<float>& columns)
{
  const Volume& image = scene.Image();
  const glm::ivec3 dims = image.GetGrid().dims;
  const bool minimum = compositing == Compositing::MinimumIntensity;
  const float none =
    minimum ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
  const auto keep = [minimum](float& ray, float value)
  { ray = minimum ? std::min(ray, value) : std::max(ray, value); };
  begin = std::max(begin, 0);
  end = std::clamp(end, begin, dims.z);
  columns.assign(static_cast<std::size_t>(dims.x) * dims.y, none);
  Histogram histogram(range);
  std::vector<float> alongX(static_cast<std::size_t>(dims.y));
  std::vector<float> alongY(static_cast<std::size_t>(dims.x));
  image.Visit(
    [&](const auto* data)
    {
      for (int k = begin; k < end; ++k)
      {
        std::fill(alongX.begin(), alongX.end(), none);
        std::fill(alongY.begin(), alongY.end(), none);
        std::size_t v = image.GetGrid().LinearIndex(0, 0, k);
        for (int j = 0; j < dims.y; ++j)
        {
          for (int i = 0; i < dims.x; ++i, ++v)
          {
            const float value = static_cast<float>(data[v]);
            if (std::isfinite(value))
            {
              keep(alongX[static_cast<std::size_t>(j)], value);
              keep(alongY[static_cast<std::size_t>(i)], value);
              keep(columns[static_cast<std::size_t>(j) * dims.x + i], value);
            }
          }
        }
        // A row of non-finite voxels only stays infinite, and Add skips it.
        for (const float r : alongX)
        {
          histogram.Add(static_cast<double>(r));
        }
        for (const float r : alongY)
        {
          histogram.Add(static_cast<double>(r));
        }
      }
    });
  return std::move(histogram.Counts());
}

void CountBlockColumns(const std::vector<float>& columns,
                       Volume::Range range,
                       std::vector<std::uint64_t>& counts)
{
  Histogram histogram(range);
  for (const float r : columns)
  {
    histogram.Add(static_cast<double>(r));
  }
  counts.resize(kBins, 0);
  for (std::size_t b = 0; b < kBins; ++b)
  {
    counts[b] += histogram.Counts()[b];
  }
}

DataWindow BlockWindowFromCounts(const std::vector<std::uint64_t>& counts,
                                 Volume::Range range,
                                 double lowPercent,
                                 double highPercent)
{
  DataWindow result;
  result.fromBlockRays = true;
  SetSpan(counts, range, lowPercent, highPercent, result);
  return result;
}

DataWindow ComputeBlockWindow(const Scene& scene,
                              Compositing compositing,
                              double lowPercent,
                              double highPercent)
{
  const Volume::Range range = scene.ImageRange();
  std::vector<float> columns;
  std::vector<std::uint64_t> counts =
    CountBlockRows(scene, compositing, range, 0, scene.Image().GetGrid().dims.z, columns);
  CountBlockColumns(columns, range, counts);
  return BlockWindowFromCounts(counts, range, lowPercent, highPercent);
}

DataWindow ComputeDataWindow(const Scene& scene,
                             const std::vector<const LabelMap*>& labels,
                             double lowPercent,
                             double highPercent)
{
  const Volume::Range range = scene.ImageRange();
  const int slices = scene.Image().GetGrid().dims.z;
  const std::vector<std::uint64_t> objects =
    CountDataWindowSamples(scene, labels, range, 0, slices, true);
  std::vector<std::uint64_t> image;
  if (DataWindowNeedsImageCounts(objects, range, lowPercent, highPercent))
  {
    image = CountDataWindowSamples(scene, labels, range, 0, slices, false);
  }
  return DataWindowFromCounts(objects, image, range, lowPercent, highPercent);
}

} // namespace segrc
