#include "PieceRendering.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>

#include <glm/geometric.hpp>

#include "BoundaryVoxels.h"
#include "Error.h"
#include "Parallel.h"
#include "RayCasting.h"

namespace segrc
{

Slab Slab::Split(const Grid& whole, int rank, int ranks)
{
  const int slices = whole.dims.z;
  if (ranks < 1 || rank < 0 || rank >= ranks)
  {
    throw Error("pieces: rank " + std::to_string(rank) + " of " + std::to_string(ranks) +
                " is not a rank");
  }
  if (ranks > slices)
  {
    throw Error("pieces: " + std::to_string(ranks) + " ranks cannot split " +
                std::to_string(slices) + " slices (at most one rank per slice)");
  }
  Slab slab;
  slab.whole = whole;
  slab.ownedBegin = static_cast<int>(static_cast<long>(slices) * rank / ranks);
  slab.ownedEnd = static_cast<int>(static_cast<long>(slices) * (rank + 1) / ranks);
  slab.pieceBegin = std::max(0, slab.ownedBegin - 1);
  slab.pieceEnd = std::min(slices, slab.ownedEnd + 1);
  return slab;
}

Slab Slab::Slices(const Grid& whole, int begin, int end)
{
  Slab slab;
  slab.whole = whole;
  slab.ownedBegin = slab.pieceBegin = begin;
  slab.ownedEnd = slab.pieceEnd = end;
  return slab;
}

Grid Slab::PieceGrid() const
{
  Grid grid = whole;
  grid.dims.z = pieceEnd - pieceBegin;
  grid.origin = whole.WorldFromIndex(glm::dvec3(0.0, 0.0, pieceBegin));
  return grid;
}

std::size_t Slab::PieceOffset() const
{
  return static_cast<std::size_t>(whole.dims.x) * static_cast<std::size_t>(whole.dims.y) *
         static_cast<std::size_t>(pieceBegin);
}

Volume PieceOf(const Volume& whole, const Slab& slab)
{
  if (whole.Empty() || whole.GetGrid().dims != slab.whole.dims)
  {
    throw Error("pieces: the image does not lie on the slab's grid");
  }
  const std::size_t begin = slab.PieceOffset();
  const std::size_t count = slab.PieceGrid().VoxelCount();
  return whole.Visit(
    [&](const auto* data)
    {
      using T = std::remove_const_t<std::remove_pointer_t<decltype(data)>>;
      auto values = std::make_shared<std::vector<T>>(data + begin, data + begin + count);
      return Volume::FromVector(slab.PieceGrid(), std::move(values));
    });
}

LabelMap PieceOf(const LabelMap& whole, const Slab& slab)
{
  if (whole.Empty() || whole.GetGrid().dims != slab.whole.dims)
  {
    throw Error("pieces: the label map does not lie on the slab's grid");
  }
  const std::size_t begin = slab.PieceOffset();
  const std::size_t count = slab.PieceGrid().VoxelCount();
  const std::uint16_t* voxels = whole.Voxels();
  LabelMap piece = LabelMap::FromVector(
    slab.PieceGrid(),
    std::make_shared<std::vector<std::uint16_t>>(voxels + begin, voxels + begin + count));
  piece.DiscoverObjects(whole.Objects());
  return piece;
}

Scene MakePieceScene(const Slab& slab,
                     Volume pieceImage,
                     const LabelMap& pieceLabels,
                     const std::vector<LabelObject>& objects,
                     VesselTree tree)
{
  const Grid grid = slab.PieceGrid();
  if (pieceImage.Empty() || pieceImage.GetGrid().dims != grid.dims)
  {
    throw Error("pieces: the image piece does not match its slab's slices");
  }
  Scene scene(std::move(pieceImage));
  if (!pieceLabels.Empty())
  {
    if (pieceLabels.GetGrid().dims != grid.dims)
    {
      throw Error("pieces: the label piece does not match its slab's slices");
    }
    LabelMap labels = pieceLabels;
    labels.DiscoverObjects(objects);
    const BoundaryVoxels found = ExtractBoundaryVoxels(labels);
    // Only the owned slices' boundary voxels: a ghost slice's are another rank's (and those on
    // the piece's outer face are no boundary at all).
    const std::size_t sliceSize =
      static_cast<std::size_t>(grid.dims.x) * static_cast<std::size_t>(grid.dims.y);
    const std::size_t ownedLo =
      sliceSize * static_cast<std::size_t>(slab.ownedBegin - slab.pieceBegin);
    const std::size_t ownedHi =
      sliceSize * static_cast<std::size_t>(slab.ownedEnd - slab.pieceBegin);
    BoundaryVoxels owned;
    for (const LabelObject& object : objects)
    {
      BoundaryObject entry;
      entry.label = object.label;
      entry.first = static_cast<std::uint32_t>(owned.indices.size());
      if (const BoundaryObject* local = found.FindObject(object.label))
      {
        for (std::uint32_t i = local->first; i < local->first + local->count; ++i)
        {
          const std::uint32_t v = found.indices[i];
          if (v >= ownedLo && v < ownedHi)
          {
            owned.indices.push_back(v);
          }
        }
        entry.voxelCount = local->voxelCount;
        entry.boundsMin = local->boundsMin;
        entry.boundsMax = local->boundsMax;
      }
      entry.count = static_cast<std::uint32_t>(owned.indices.size()) - entry.first;
      owned.objects.push_back(entry);
    }
    for (const LabelObject& present : labels.Objects())
    {
      if (owned.FindObject(present.label) == nullptr)
      {
        throw Error("pieces: label " + std::to_string(present.label) +
                    " occurs in a piece but not in the study's list of objects");
      }
    }
    scene.SetLabels(grid, objects, std::move(owned));
    scene.SetLabelLayers({ labels });
  }
  scene.SetTubes(std::move(tree));
  return scene;
}

namespace
{
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

constexpr std::uint64_t kNoKey = std::numeric_limits<std::uint64_t>::max();

std::uint64_t Key(std::int32_t object, std::uint32_t point)
{
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(object)) << 32) | point;
}

// The slices a rank samples, as a range of the whole grid's continuous k: its owned slices up
// to the next rank's first (the cells between two slabs are the lower rank's; a sample on the
// plane between them is taken by both, which changes no maximum or minimum).
struct OwnedRange
{
  double lo = 0.0;
  double hi = 0.0;
  bool last = false;

  bool Holds(double k) const { return k >= lo && (k < hi || (last && k <= hi)); }

  // The part of a span (ray t) whose whole-grid k lies in the range. The planes' t are found by
  // the same expression on every rank, so a sample lies in one rank's part or the next's.
  std::optional<Interval> Part(double o, double d, const Interval& span) const
  {
    if (std::abs(d) < 1e-15)
    {
      return Holds(o) ? std::optional<Interval>(span) : std::nullopt;
    }
    double t0 = (lo - o) / d;
    double t1 = (hi - o) / d;
    if (t0 > t1)
    {
      std::swap(t0, t1);
    }
    const Interval part{ std::max(span.lo, t0), std::min(span.hi, t1) };
    if (part.lo > part.hi)
    {
      return std::nullopt;
    }
    return part;
  }
};

bool HoldsSample(const Interval& span, double step)
{
  return std::ceil(span.lo / step) <= std::floor(span.hi / step);
}

// This rank's own spheres, in the whole grid's terms: label spheres (all owned: the piece's
// scene keeps only its owned boundary voxels) get whole-grid point ids and centres computed
// from them exactly as one process computes them; tube spheres are kept by the rank whose
// slices hold their centre's nearest slice.
void OwnSpheres(const Scene& piece, const Slab& slab, std::vector<Sphere>& spheres)
{
  const std::size_t offset = slab.PieceOffset();
  const int top = slab.whole.dims.z - 1;
  std::size_t kept = 0;
  for (std::size_t s = 0; s < spheres.size(); ++s)
  {
    Sphere sphere = spheres[s];
    if (piece.Object(sphere.object).kind == ObjectKind::Label)
    {
      sphere.point = static_cast<std::uint32_t>(sphere.point + offset);
      sphere.center =
        slab.whole.WorldFromIndex(glm::dvec3(slab.whole.IndexFromLinear(sphere.point)));
    }
    else
    {
      const double k = std::round(slab.whole.IndexFromWorld(sphere.center).z);
      const int slice = static_cast<int>(std::min(std::max(k, 0.0), static_cast<double>(top)));
      if (slice < slab.ownedBegin || slice >= slab.ownedEnd)
      {
        continue;
      }
    }
    spheres[kept++] = sphere;
  }
  spheres.resize(kept);
}
} // namespace

const Frame& PieceRenderer::Render(const Scene& piece,
                                   const Slab& slab,
                                   const Camera& camera,
                                   const DisplayState& display,
                                   PixelExchange& exchange,
                                   const std::vector<float>* opaqueDepth)
{
  camera.Validate();
  display.Validate();
  if (display.compositing == Compositing::Alpha)
  {
    throw Error("pieces: alpha compositing is not available across ranks (use MIP or MinIP)");
  }
  if (display.mode == RenderMode::Deep && display.deepRays == DeepRays::Gated)
  {
    throw Error("pieces: gated deep rays are not available across ranks (use span)");
  }
  if (piece.Image().Empty() || piece.Image().GetGrid().dims != slab.PieceGrid().dims)
  {
    throw Error("pieces: the scene does not hold this slab's piece");
  }
  // The sample step is held to the piece's spacing, the whole study's, as one process holds it.
  display.Validate(&piece.Image().GetGrid());
  const double step =
    display.sampleStepMm > 0.0 ? display.sampleStepMm : DefaultSampleStep(piece.Image());
  const std::size_t pixels =
    static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height);
  if (opaqueDepth && opaqueDepth->size() != pixels)
  {
    throw Error("pieces: the opaque depth image does not match the viewport");
  }
  const float* opaque = opaqueDepth ? opaqueDepth->data() : nullptr;
  Frame& frame = frame_;
  frame.stats = FrameStats();
  frame.width = camera.width;
  frame.height = camera.height;
  frame.rgba.clear();
  frame.depthCued = false;
  frame.cueRange.clear();
  frame.cueSlot.clear();

  // Passes 1 and 2: the owners, fronts and backs of all ranks.
  auto start = Clock::now();
  if (display.mode == RenderMode::Block)
  {
    spheres_.clear();
    FillBlockBuffers(camera, slab.whole, opaque, buffers_);
  }
  else
  {
    piece.GatherSpheres(display, spheres_);
    OwnSpheres(piece, slab, spheres_);
    frame.stats.spheres = spheres_.size();
    frame.stats.gatherMs = MsSince(start);
    start = Clock::now();
    RasterizeSpheres(camera, piece, spheres_, false, opaque, buffers_);
    frame.stats.footprintPixels = buffers_.footprintPixels;
    const double inf = std::numeric_limits<double>::infinity();
    reduceT_.resize(pixels);
    for (std::size_t p = 0; p < pixels; ++p)
    {
      reduceT_[p] = buffers_.object[p] >= 0 ? buffers_.frontT[p] : inf;
    }
    exchange.AllMin(reduceT_);
    reduceKey_.resize(pixels);
    for (std::size_t p = 0; p < pixels; ++p)
    {
      const bool nearest = buffers_.object[p] >= 0 && buffers_.frontT[p] == reduceT_[p];
      reduceKey_[p] = nearest ? Key(buffers_.object[p], buffers_.point[p]) : kNoKey;
    }
    exchange.AllMin(reduceKey_);
    // The winner's exit: its own back (superficial), where a deep back starts.
    std::vector<double>& back = buffers_.backT;
    for (std::size_t p = 0; p < pixels; ++p)
    {
      const bool winner = buffers_.object[p] >= 0 && buffers_.frontT[p] == reduceT_[p] &&
                          Key(buffers_.object[p], buffers_.point[p]) == reduceKey_[p];
      if (!winner)
      {
        back[p] = -inf;
      }
    }
    exchange.AllMax(back);
    for (std::size_t p = 0; p < pixels; ++p)
    {
      if (reduceKey_[p] == kNoKey)
      {
        buffers_.object[p] = kNoObject;
        buffers_.point[p] = 0;
        continue;
      }
      buffers_.object[p] = static_cast<std::int32_t>(reduceKey_[p] >> 32);
      buffers_.point[p] = static_cast<std::uint32_t>(reduceKey_[p] & 0xffffffffu);
      buffers_.frontT[p] = reduceT_[p];
    }
    if (display.mode == RenderMode::Deep)
    {
      ExtendDeepBacks(camera, piece, spheres_, opaque, buffers_);
      for (std::size_t p = 0; p < pixels; ++p)
      {
        if (buffers_.object[p] < 0)
        {
          back[p] = -inf;
        }
      }
      exchange.AllMax(back);
    }
  }
  frame.stats.rasterMs = MsSince(start);

  // Pass 3: each rank's samples in its own slices, then the extreme over all ranks.
  start = Clock::now();
  const bool maximum = display.compositing == Compositing::MaximumIntensity;
  const float none =
    maximum ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
  frame.value.assign(pixels, none);
  frame.viewDepth.assign(pixels, std::numeric_limits<float>::infinity());
  // Per pixel, view depth per unit of ray t, kept from the cast for the sample depths below.
  depthPerT_.resize(pixels);
  frame.sampleDepth.resize(pixels);
  reduceT_.assign(pixels, std::numeric_limits<double>::infinity());
  const ViewFrame view(camera);
  const raycast::Block wholeBlock(slab.whole);
  const raycast::Block localBlock(piece.Image().GetGrid());
  const OwnedRange owned{ static_cast<double>(slab.ownedBegin),
                          static_cast<double>(std::min(slab.ownedEnd, slab.whole.dims.z - 1)),
                          slab.ownedEnd == slab.whole.dims.z };
  const BrickExtremes* bricks = piece.Bricks().Empty() ? nullptr : &piece.Bricks();
  const int bandCount = std::min(camera.height, 64);
  std::vector<std::size_t> samples(static_cast<std::size_t>(bandCount), 0);
  ParallelFor(
    samples.size(),
    [&](std::size_t b)
    {
      const int y0 = static_cast<int>(static_cast<long>(b) * camera.height / bandCount);
      const int y1 = static_cast<int>(static_cast<long>(b + 1) * camera.height / bandCount);
      std::vector<raycast::BrickRun> runs;
      samples[b] = piece.Image().Visit(
        [&](const auto* data)
        {
          std::size_t taken = 0;
          for (int y = y0; y < y1; ++y)
          {
            for (int x = 0; x < camera.width; ++x)
            {
              const std::size_t p = frame.Index(x, y);
              if (buffers_.object[p] == kNoObject)
              {
                continue;
              }
              const Ray ray = view.RayThrough(x + 0.5, y + 0.5);
              const glm::dvec3 oW = wholeBlock.IndexOrigin(ray);
              const glm::dvec3 dW = wholeBlock.IndexDirection(ray);
              const std::optional<Interval> span =
                wholeBlock.Clip(oW, dW, { buffers_.frontT[p], buffers_.backT[p] });
              if (!span)
              {
                // As in one process: a span wholly outside the block of voxel centres draws
                // nothing (every rank finds the same).
                buffers_.object[p] = kNoObject;
                buffers_.point[p] = 0;
                continue;
              }
              const double depthPerT = glm::dot(ray.direction, view.forward);
              depthPerT_[p] = depthPerT;
              frame.viewDepth[p] = static_cast<float>(buffers_.frontT[p] * depthPerT);
              const glm::dvec3 oL = localBlock.IndexOrigin(ray);
              const glm::dvec3 dL = localBlock.IndexDirection(ray);
              const std::optional<Interval> part = owned.Part(oW.z, dW.z, *span);
              auto extreme = [&](auto policy)
              {
                constexpr bool isMax = std::is_same_v<decltype(policy), raycast::MaximumPolicy>;
                if (display.sampling == Sampling::Exact)
                {
                  if (part)
                  {
                    taken += raycast::MarchExact<isMax>(
                      data, localBlock.dims, oL, dL, *part, policy.value, policy.at);
                  }
                }
                else if (!HoldsSample(*span, step))
                {
                  // One process samples such a span once, at its middle: so does the rank
                  // that holds the middle.
                  const double middle = 0.5 * (span->lo + span->hi);
                  if (owned.Holds(oW.z + middle * dW.z))
                  {
                    policy.Add(raycast::SampleInside(data, localBlock.dims, oL + middle * dL),
                               middle);
                    ++taken;
                  }
                }
                else if (part && HoldsSample(*part, step))
                {
                  taken += bricks
                             ? raycast::MarchBricks(
                                 data, localBlock.dims, *bricks, oL, dL, *part, step, policy, runs)
                             : raycast::March(data, localBlock.dims, oL, dL, *part, step, policy);
                }
                frame.value[p] = policy.value;
                reduceT_[p] = policy.at;
              };
              if (maximum)
              {
                extreme(raycast::MaximumPolicy{});
              }
              else
              {
                extreme(raycast::MinimumPolicy{});
              }
            }
          }
          return taken;
        });
    });
  for (const std::size_t s : samples)
  {
    frame.stats.samples += s;
  }
  reduceValue_.assign(frame.value.begin(), frame.value.end()); // this rank's own
  if (maximum)
  {
    exchange.AllMax(frame.value);
  }
  else
  {
    exchange.AllMin(frame.value);
  }
  // Where the extreme lies: the nearest t among the ranks that found it.
  for (std::size_t p = 0; p < pixels; ++p)
  {
    if (!(reduceValue_[p] == frame.value[p]))
    {
      reduceT_[p] = std::numeric_limits<double>::infinity();
    }
  }
  exchange.AllMin(reduceT_);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    if (buffers_.object[p] == kNoObject)
    {
      frame.value[p] = 0.0f;
      frame.viewDepth[p] = std::numeric_limits<float>::infinity();
      frame.sampleDepth[p] = std::numeric_limits<float>::infinity();
      continue;
    }
    frame.sampleDepth[p] = static_cast<float>(reduceT_[p] * depthPerT_[p]);
  }
  frame.object.assign(buffers_.object.begin(), buffers_.object.end());
  frame.point.assign(buffers_.point.begin(), buffers_.point.end());
  frame.stats.castMs = MsSince(start);
  frame.stats.markedPixels = static_cast<std::size_t>(std::count_if(
    frame.object.begin(), frame.object.end(), [](std::int32_t o) { return o != kNoObject; }));
  frame.stats.bufferBytes = MemoryBytes() + pixels * (3 * sizeof(float) + 8);
  if (display.depthCue)
  {
    FindDepthCueRanges(piece, frame);
  }
  return frame;
}

std::size_t PieceRenderer::MemoryBytes() const
{
  return buffers_.MemoryBytes() + reduceT_.capacity() * sizeof(double) +
         reduceKey_.capacity() * sizeof(std::uint64_t) + reduceValue_.capacity() * sizeof(float) +
         depthPerT_.capacity() * sizeof(double) + spheres_.capacity() * sizeof(Sphere);
}

} // namespace segrc
