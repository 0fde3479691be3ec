#include "DataWindow.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace segrc
{

namespace
{
constexpr std::size_t kBins = 4096;

class Histogram
{
public:
  Histogram(double lo, double hi)
    : lo_(lo)
    , scale_(hi > lo ? kBins / (hi - lo) : 0.0)
  {
    counts_.fill(0);
  }
  void Add(double v)
  {
    if (!std::isfinite(v))
    {
      return;
    }
    const double b = std::floor((v - lo_) * scale_);
    counts_[static_cast<std::size_t>(std::clamp(b, 0.0, static_cast<double>(kBins - 1)))] += 1;
    ++total_;
  }
  std::size_t Total() const { return total_; }
  // The lower edge of the bin where the cumulative count passes `percent` (the first bin's lower
  // edge for 0, the last bin's upper edge for 100).
  double Percentile(double percent) const
  {
    const double want = percent / 100.0 * static_cast<double>(total_);
    std::size_t seen = 0;
    for (std::size_t b = 0; b < kBins; ++b)
    {
      seen += counts_[b];
      if (static_cast<double>(seen) >= want && seen > 0)
      {
        const double edge = static_cast<double>(b) + (percent >= 50.0 ? 1.0 : 0.0);
        return scale_ > 0.0 ? lo_ + edge / scale_ : lo_;
      }
    }
    return scale_ > 0.0 ? lo_ + kBins / scale_ : lo_;
  }

private:
  double lo_;
  double scale_;
  std::array<std::size_t, kBins> counts_;
  std::size_t total_ = 0;
};

// The extreme along each axis-aligned row of the block: the values the block's rays from the
// six standard views show (NaN for a row of non-finite voxels only).
class AxisRays
{
public:
  AxisRays(const glm::ivec3& dims, bool minimum)
    : dims_(dims)
    , minimum_(minimum)
    , alongX_(static_cast<std::size_t>(dims.y) * dims.z, kNan)
    , alongY_(static_cast<std::size_t>(dims.x) * dims.z, kNan)
    , alongZ_(static_cast<std::size_t>(dims.x) * dims.y, kNan)
  {
  }
  template<typename T>
  void Visit(const T* data)
  {
    std::size_t v = 0;
    for (int k = 0; k < dims_.z; ++k)
      for (int j = 0; j < dims_.y; ++j)
        for (int i = 0; i < dims_.x; ++i, ++v)
        {
          const float value = static_cast<float>(data[v]);
          if (!std::isfinite(value))
          {
            continue;
          }
          Keep(alongX_[static_cast<std::size_t>(k) * dims_.y + j], value);
          Keep(alongY_[static_cast<std::size_t>(k) * dims_.x + i], value);
          Keep(alongZ_[static_cast<std::size_t>(j) * dims_.x + i], value);
        }
  }
  void AddTo(Histogram& histogram) const
  {
    for (const std::vector<float>* rays : { &alongX_, &alongY_, &alongZ_ })
    {
      for (float r : *rays)
      {
        histogram.Add(static_cast<double>(r)); // NaN rows are skipped there
      }
    }
  }

private:
  static constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
  void Keep(float& ray, float value) const
  {
    // A NaN ray (nothing yet) takes the first value: the comparisons are false for NaN.
    if (minimum_ ? !(ray <= value) : !(ray >= value))
    {
      ray = value;
    }
  }
  glm::ivec3 dims_;
  bool minimum_;
  std::vector<float> alongX_;
  std::vector<float> alongY_;
  std::vector<float> alongZ_;
};

// The window and level of the histogram's lowPercent..highPercent span.
void SetSpan(const Histogram& histogram, double lowPercent, double highPercent, DataWindow& result)
{
  result.samples = histogram.Total();
  result.low = histogram.Percentile(lowPercent);
  result.high = std::max(result.low, histogram.Percentile(highPercent));
  result.window = std::max(DisplayLimits::kMinWindow, result.high - result.low);
  result.level = 0.5 * (result.low + result.high);
}
} // namespace

DataWindow ComputeBlockWindow(const Scene& scene,
                              Compositing compositing,
                              double lowPercent,
                              double highPercent)
{
  const Volume& image = scene.Image();
  const Volume::Range range = scene.ImageRange();
  Histogram histogram(range.min, range.max);
  AxisRays rays(image.GetGrid().dims, compositing == Compositing::MinimumIntensity);
  image.Visit([&](const auto* data) { rays.Visit(data); });
  rays.AddTo(histogram);
  DataWindow result;
  result.fromBlockRays = true;
  SetSpan(histogram, lowPercent, highPercent, result);
  return result;
}

DataWindow ComputeDataWindow(const Scene& scene,
                             const std::vector<const LabelMap*>& labels,
                             double lowPercent,
                             double highPercent)
{
  const Volume& image = scene.Image();
  const Volume::Range range = scene.ImageRange();
  Histogram histogram(range.min, range.max);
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
      for (const TubePoint& p : scene.Tubes().FindTube(object.tubeId)->points)
      {
        if (image.GetGrid().ContainsWorld(p.positionInWorld))
        {
          histogram.Add(image.SampleAtWorld(p.positionInWorld));
        }
      }
    }
  }
  const std::size_t count = image.GetGrid().VoxelCount();
  for (const LabelMap* layer : labels)
  {
    if (!anyLabel || !layer || layer->Empty() || !layer->GetGrid().SameGeometry(image.GetGrid()))
    {
      continue;
    }
    const std::uint16_t* l = layer->Voxels();
    image.Visit(
      [&](const auto* data)
      {
        for (std::size_t v = 0; v < count; ++v)
        {
          if (drawnLabel[l[v]])
          {
            histogram.Add(static_cast<double>(data[v]));
          }
        }
      });
  }
  DataWindow result;
  result.fromObjects = histogram.Total() > 0;
  if (result.fromObjects)
  {
    SetSpan(histogram, lowPercent, highPercent, result);
    // A window of two bins or less is one intensity: every ray's maximum falls outside it and
    // the picture is black or white. The whole image's width gives a picture the user can read.
    const double bin = (range.max - range.min) / static_cast<double>(kBins);
    if (range.max > range.min && result.high - result.low < 2.5 * bin)
    {
      result.objectsAlike = true;
      result.alikeSamples = result.samples;
      result.alikeValue = result.level;
      result.fromObjects = false;
    }
  }
  if (!result.fromObjects)
  {
    Histogram whole(range.min, range.max);
    image.Visit(
      [&](const auto* data)
      {
        for (std::size_t v = 0; v < count; ++v)
        {
          whole.Add(static_cast<double>(data[v]));
        }
      });
    SetSpan(whole, lowPercent, highPercent, result);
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

} // namespace segrc
