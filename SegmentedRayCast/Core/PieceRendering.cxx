#include "PieceRendering.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include <glm/geometric.hpp>

#include "BoundaryVoxels.h"
#include "DeepGate.h"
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

namespace
{
// The boundary voxels of `found` whose index lies in [lo, hi), object by object in the order of
// `objects` (each with its voxel count and bounds as found), so that object indices agree with
// the study's list.
BoundaryVoxels OrderedBoundary(const BoundaryVoxels& found,
                               const std::vector<LabelObject>& objects,
                               std::size_t lo,
                               std::size_t hi)
{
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
        if (v >= lo && v < hi)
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
  return owned;
}
} // namespace

namespace
{
// Whether spheres reach a slab's piece: slices [begin, end) of the grid, with half a slice each
// side (the trilinear cells and the voxel spheres' reach).
struct PieceReach
{
  explicit PieceReach(const Slab& slab)
    : grid(slab.whole)
    , begin(slab.pieceBegin)
    , end(slab.pieceEnd)
  {
    // How far the third index moves per mm: the length of its row of the world-to-index map,
    // the same everywhere on the grid.
    const glm::dvec3 at = grid.IndexFromWorld(glm::dvec3(0.0));
    glm::dvec3 row;
    for (int a = 0; a < 3; ++a)
    {
      glm::dvec3 step(0.0);
      step[a] = 1.0;
      row[a] = grid.IndexFromWorld(step).z - at.z;
    }
    slicesPerMm = glm::length(row);
  }
  bool Reaches(const glm::dvec3& centre, double radius) const
  {
    const double k = grid.IndexFromWorld(centre).z;
    // A point off the grid's ends belongs to its nearest slice (OwnSpheres' rule).
    const double top = grid.dims.z - 1;
    const int slice = static_cast<int>(std::min(std::max(std::round(k), 0.0), top));
    if (slice >= begin && slice < end)
    {
      return true;
    }
    const double reach = radius * slicesPerMm;
    return k + reach >= begin - 0.5 && k - reach <= end - 0.5;
  }

  const Grid& grid;
  int begin;
  int end;
  double slicesPerMm = 0.0;
};
} // namespace

VesselTree TubesOfPiece(const VesselTree& whole, const Slab& slab, double factor)
{
  // Every tube's structure; points copied only for the tubes that reach the piece.
  const PieceReach slabReach(slab);
  std::vector<Tube> tubes;
  tubes.reserve(whole.Tubes().size());
  for (const Tube& tube : whole.Tubes())
  {
    const bool reaches =
      std::any_of(tube.points.begin(),
                  tube.points.end(),
                  [&](const TubePoint& p)
                  { return slabReach.Reaches(p.positionInWorld, factor * p.radiusInMm); });
    tubes.push_back({ tube.id,
                      tube.name,
                      tube.parentId,
                      tube.parentPoint,
                      tube.color,
                      reaches ? tube.points : std::vector<TubePoint>{} });
  }
  TreeValidation partial;
  partial.partial = true;
  partial.requirePositiveRadii = false; // the whole tree was checked when it was read
  VesselTree piece = VesselTree::Build(std::move(tubes), "the piece's tubes", partial);
  for (const Tube& tube : whole.Tubes())
  {
    piece.SetTubeVisible(tube.id, whole.IsTubeVisible(tube.id));
  }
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
    BoundaryVoxels owned = OrderedBoundary(found, objects, ownedLo, ownedHi);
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

// Alpha compositing adds every sample once, so the slabs' samples must not overlap: a sample is
// a rank's when its whole-grid k lies in [its first slice, the next rank's first), the plane
// between two slabs going to the upper one. The first and last slabs reach past the grid's
// faces, where a sample on the block's face may round to just outside it.
struct OwnedSamples
{
  double lo = 0.0;
  double hi = 0.0;
  bool first = false;
  bool last = false;

  bool Mine(double k) const { return (first || k >= lo) && (last || k < hi); }
};

// The ray t bounds of the planes that close a slab (infinite on an open side).
Interval SlabPlanes(const OwnedSamples& own, double k0, double dk)
{
  const double inf = std::numeric_limits<double>::infinity();
  const double tLo = own.first ? (dk > 0.0 ? -inf : inf) : (own.lo - k0) / dk;
  const double tHi = own.last ? (dk > 0.0 ? inf : -inf) : (own.hi - k0) / dk;
  return { std::min(tLo, tHi), std::max(tLo, tHi) };
}

// The rank's samples of a span that holds a multiple of the step, as step numbers [a, b]
// (a > b: none): the span's samples near the slab's planes, a step wider each way, then each
// end decided by Mine on the same k every rank computes, so each sample is exactly one rank's.
// The samples in a slab are one run: a slab is convex.
std::pair<double, double> AlphaRun(const OwnedSamples& own,
                                   double k0,
                                   double dk,
                                   const Interval& span,
                                   double step)
{
  double a = std::ceil(span.lo / step);
  double b = std::floor(span.hi / step);
  if (std::abs(dk) < 1e-15)
  {
    return own.Mine(k0) ? std::make_pair(a, b) : std::make_pair(1.0, 0.0);
  }
  const Interval planes = SlabPlanes(own, k0, dk);
  if (std::isfinite(planes.lo))
  {
    a = std::max(a, std::floor(planes.lo / step) - 1.0);
  }
  if (std::isfinite(planes.hi))
  {
    b = std::min(b, std::ceil(planes.hi / step) + 1.0);
  }
  while (a <= b && !own.Mine(k0 + (a * step) * dk))
  {
    a += 1.0;
  }
  while (b >= a && !own.Mine(k0 + (b * step) * dk))
  {
    b -= 1.0;
  }
  return { a, b };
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

// What a rank's cast needs, the same for every band: the view; the whole grid's block (a span
// is clipped as one process clips it) and the piece's (its samples); the slices the rank
// samples; the bricks (nullptr: none); the sampling and the step (mm); the z-buffers (each band
// takes the owner from those of its pixels whose span misses the block); and per pixel, written
// by the band that holds it, the view depth per unit of ray t and the ray t of the extreme.
struct SlabCast
{
  const ViewFrame& view;
  const raycast::Block& whole;
  const raycast::Block& local;
  const OwnedRange& owned;
  const BrickExtremes* bricks;
  Sampling sampling;
  double step;
  DepthBuffers& buffers;
  std::vector<double>& depthPerT;
  std::vector<double>& extremeT;
  const OwnedSamples& samples;
  const std::vector<TransferFunction>& transfer;
  const DeepGates* gates;
  int gateOffset;
  std::vector<double>& fallbackT;
  std::vector<float>& fallback;
};

// Gated deep rays count only the samples inside the owner: its gate, whose scene starts
// `offset` slices before the piece.
struct SlabGate
{
  const GateMap* gate = nullptr;
  double threshold = 0.0;
  int offset = 0;
  bool operator()(glm::ivec3 cell) const
  {
    cell.z += offset;
    return gate->Inside(cell, threshold);
  }
};

inline SlabGate GateOf(const SlabCast& cast, std::int32_t owner)
{
  if (cast.gates == nullptr || owner < 0)
  {
    return {};
  }
  const auto object = static_cast<std::size_t>(owner);
  return { &cast.gates->Gate(object), cast.gates->Threshold(object), cast.gateOffset };
}

// The samples at t = k * step, k = a .. b, whose nearest voxel is inside the gate, in order;
// `first` gets the first one's t. Returns how many were taken.
template<typename T, typename Policy>
inline std::size_t GatedSteps(const T* data,
                              const glm::ivec3& dims,
                              const glm::dvec3& o,
                              const glm::dvec3& d,
                              double a,
                              double b,
                              double step,
                              const SlabGate& in,
                              Policy& policy,
                              double& first)
{
  std::size_t taken = 0;
  for (double k = a; k <= b; k += 1.0)
  {
    const glm::dvec3 p = o + (k * step) * d;
    if (!in(raycast::NearestCell(dims, p)))
    {
      continue;
    }
    policy.Add(raycast::SampleInside(data, dims, p), k * step);
    first = taken++ == 0 ? k * step : first;
    if (policy.Done())
    {
      break;
    }
  }
  return taken;
}

// A drawn pixel's ray: its origin and direction in the piece's index space, the whole grid's
// k where it starts and its k per unit of t, the owner's span inside the block (ray t), and the
// part of that span in the rank's own slices.
struct SlabRay
{
  glm::dvec3 o{ 0.0 };
  glm::dvec3 d{ 0.0 };
  double k0 = 0.0;
  double dk = 0.0;
  Interval span;
  std::optional<Interval> part;
};

// The rank's samples of one pixel's span: those in its own slices, on the samples one process
// takes; returns how many.
template<typename Policy, typename T>
inline std::size_t SampleSlab(const T* data,
                              const SlabCast& cast,
                              const SlabRay& ray,
                              Policy& policy,
                              std::vector<raycast::BrickRun>& runs)
{
  constexpr bool maximum = std::is_same_v<Policy, raycast::MaximumPolicy>;
  const glm::ivec3& dims = cast.local.dims;
  if (cast.sampling == Sampling::Exact)
  {
    return ray.part ? raycast::MarchExact<maximum>(
                        data, dims, ray.o, ray.d, *ray.part, policy.value, policy.at)
                    : 0;
  }
  if (!HoldsSample(ray.span, cast.step))
  {
    // One process samples such a span once, at its middle: so does the rank that holds the
    // middle.
    const double middle = 0.5 * (ray.span.lo + ray.span.hi);
    if (!cast.owned.Holds(ray.k0 + middle * ray.dk))
    {
      return 0;
    }
    policy.Add(raycast::SampleInside(data, dims, ray.o + middle * ray.d), middle);
    return 1;
  }
  if (!ray.part || !HoldsSample(*ray.part, cast.step))
  {
    return 0;
  }
  return cast.bricks ? raycast::MarchBricks(
                         data, dims, *cast.bricks, ray.o, ray.d, *ray.part, cast.step, policy, runs)
                     : raycast::March(data, dims, ray.o, ray.d, *ray.part, cast.step, policy);
}

// The rank's gated MIP or MinIP over its part of the span: the exact extreme over each part
// inside the owner, or its stepped samples there. No sample at the span's start here: that one
// process takes only when no rank took any (ExchangeFallbacks).
template<typename Policy, typename T>
inline std::size_t SampleGatedSlab(const T* data,
                                   const SlabCast& cast,
                                   const SlabRay& ray,
                                   const SlabGate& in,
                                   Policy& policy,
                                   std::vector<Interval>& inside)
{
  constexpr bool maximum = std::is_same_v<Policy, raycast::MaximumPolicy>;
  const glm::ivec3& dims = cast.local.dims;
  if (!ray.part)
  {
    return 0;
  }
  if (cast.sampling == Sampling::Exact)
  {
    std::size_t visited = 0;
    raycast::GateIntervals(dims, ray.o, ray.d, *ray.part, in, inside);
    for (const Interval& part : inside)
    {
      float v = policy.value;
      double t = policy.at;
      visited += raycast::MarchExact<maximum>(data, dims, ray.o, ray.d, part, v, t);
      policy.Add(v, t);
    }
    return visited;
  }
  double first = 0.0;
  return GatedSteps(data,
                    dims,
                    ray.o,
                    ray.d,
                    std::ceil(ray.part->lo / cast.step),
                    std::floor(ray.part->hi / cast.step),
                    cast.step,
                    in,
                    policy,
                    first);
}

// A gated ray's sample at its span's start, by the rank whose samples hold it (none elsewhere):
// what the ray shows when no rank took a sample inside the owner.
template<typename T>
inline void GatedFallback(const T* data,
                          const SlabCast& cast,
                          const SlabRay& ray,
                          std::size_t p,
                          float none)
{
  cast.fallbackT[p] = ray.span.lo;
  cast.fallback[p] = cast.samples.Mine(ray.k0 + ray.span.lo * ray.dk)
                       ? raycast::SampleInside(data, cast.local.dims, ray.o + ray.span.lo * ray.d)
                       : none;
}

// A marked pixel's ray, its front's view depth and its span; false (the pixel loses its owner)
// when the span lies wholly outside the block of voxel centres, as in one process (every rank
// finds the same).
inline bool StartSlabPixel(const SlabCast& cast, int x, int y, Frame& frame, SlabRay& slabRay)
{
  const std::size_t p = frame.Index(x, y);
  const Ray ray = cast.view.RayThrough(x + 0.5, y + 0.5);
  const glm::dvec3 oW = cast.whole.IndexOrigin(ray);
  const glm::dvec3 dW = cast.whole.IndexDirection(ray);
  const std::optional<Interval> span =
    cast.whole.Clip(oW, dW, { cast.buffers.frontT[p], cast.buffers.backT[p] });
  if (!span)
  {
    cast.buffers.object[p] = kNoObject;
    cast.buffers.point[p] = 0;
    return false;
  }
  const double depthPerT = glm::dot(ray.direction, cast.view.forward);
  cast.depthPerT[p] = depthPerT;
  frame.viewDepth[p] = static_cast<float>(cast.buffers.frontT[p] * depthPerT);
  slabRay.o = cast.local.IndexOrigin(ray);
  slabRay.d = cast.local.IndexDirection(ray);
  slabRay.k0 = oW.z;
  slabRay.dk = dW.z;
  slabRay.span = *span;
  slabRay.part = cast.owned.Part(oW.z, dW.z, *span);
  return true;
}

// One marked pixel's MIP or MinIP (Policy) over the rank's slices; returns the samples taken.
template<typename Policy, typename T>
inline std::size_t CastSlabPixel(const T* data,
                                 const SlabCast& cast,
                                 int x,
                                 int y,
                                 std::vector<raycast::BrickRun>& runs,
                                 std::vector<Interval>& inside,
                                 Frame& frame)
{
  SlabRay slabRay;
  if (!StartSlabPixel(cast, x, y, frame, slabRay))
  {
    return 0;
  }
  const std::size_t p = frame.Index(x, y);
  Policy policy;
  const SlabGate in = GateOf(cast, cast.buffers.object[p]);
  std::size_t taken = 0;
  if (in.gate != nullptr)
  {
    taken = SampleGatedSlab(data, cast, slabRay, in, policy, inside);
    GatedFallback(data, cast, slabRay, p, Policy().value);
  }
  else
  {
    taken = SampleSlab(data, cast, slabRay, policy, runs);
  }
  frame.value[p] = policy.value;
  cast.extremeT[p] = policy.at;
  return taken;
}

// The rank's run of a span for alpha compositing (the samples that are its own, in order);
// returns the samples taken and sets `first` to the t of the first (untouched when none).
template<typename T>
inline std::size_t AlphaSlab(const T* data,
                             const SlabCast& cast,
                             const SlabRay& ray,
                             const SlabGate& in,
                             raycast::AlphaPolicy& alpha,
                             double& first)
{
  const glm::ivec3& dims = cast.local.dims;
  if (!HoldsSample(ray.span, cast.step))
  {
    // One process samples such a span once, at its middle (ungated; a gated ray takes its
    // start instead): so does the rank that holds it.
    const double middle = 0.5 * (ray.span.lo + ray.span.hi);
    if (in.gate != nullptr || !cast.samples.Mine(ray.k0 + middle * ray.dk))
    {
      return 0;
    }
    alpha.Add(raycast::SampleInside(data, dims, ray.o + middle * ray.d), middle);
    first = middle;
    return 1;
  }
  const auto [a, b] = AlphaRun(cast.samples, ray.k0, ray.dk, ray.span, cast.step);
  if (a > b)
  {
    return 0;
  }
  if (in.gate != nullptr)
  {
    return GatedSteps(data, dims, ray.o, ray.d, a, b, cast.step, in, alpha, first);
  }
  first = a * cast.step;
  return raycast::SampleSteps(data, dims, ray.o, ray.d, a, b, cast.step, alpha);
}

// One marked pixel's alpha compositing, front to back, of the rank's own samples through its
// owner's transfer function: premultiplied RGBA and the ray t of its first sample (infinite when
// it has none). A gated ray's rank that holds the span's start and took no sample sends that
// sample instead, marked by a t of minus infinity: it counts only when no rank took any.
// Returns the samples taken.
template<typename T>
inline std::size_t CastSlabAlphaPixel(const T* data,
                                      const SlabCast& cast,
                                      int x,
                                      int y,
                                      Frame& frame)
{
  SlabRay ray;
  if (!StartSlabPixel(cast, x, y, frame, ray))
  {
    return 0;
  }
  const std::size_t p = frame.Index(x, y);
  const std::int32_t owner = cast.buffers.object[p];
  const std::size_t tf =
    owner == kBlockObject ? cast.transfer.size() - 1 : static_cast<std::size_t>(owner);
  raycast::AlphaPolicy alpha(cast.transfer[tf], cast.step);
  const SlabGate in = GateOf(cast, owner);
  double first = std::numeric_limits<double>::infinity();
  std::size_t taken = AlphaSlab(data, cast, ray, in, alpha, first);
  if (in.gate != nullptr && taken == 0 && cast.samples.Mine(ray.k0 + ray.span.lo * ray.dk))
  {
    alpha.Add(raycast::SampleInside(data, cast.local.dims, ray.o + ray.span.lo * ray.d),
              ray.span.lo);
    first = -std::numeric_limits<double>::infinity();
    taken = 1;
  }
  frame.rgba[p] = alpha.color;
  cast.extremeT[p] = first;
  return taken;
}

// Casts the rank's rays of one band of rows through its marked pixels; returns the samples
// taken. Unmarked pixels keep the values the cast phase started them with.
template<typename Policy, typename T>
std::size_t CastSlabBand(const T* data,
                         const SlabCast& cast,
                         const phase::RowBand& band,
                         Frame& frame)
{
  std::vector<raycast::BrickRun> runs;
  std::vector<Interval> inside;
  std::size_t taken = 0;
  for (int y = band.y0; y < band.y1; ++y)
  {
    for (int x = 0; x < frame.width; ++x)
    {
      if (cast.buffers.object[frame.Index(x, y)] == kNoObject)
      {
        continue;
      }
      if constexpr (std::is_same_v<Policy, raycast::AlphaPolicy>)
      {
        taken += CastSlabAlphaPixel(data, cast, x, y, frame);
      }
      else
      {
        taken += CastSlabPixel<Policy>(data, cast, x, y, runs, inside, frame);
      }
    }
  }
  return taken;
}

bool GatedRays(const DisplayState& display)
{
  return display.mode == RenderMode::Deep && display.deepRays == DeepRays::Gated;
}

// The slices a rank samples for MIP and MinIP (OwnedRange) and for alpha (OwnedSamples).
OwnedRange OwnedRangeOf(const Slab& slab)
{
  return { static_cast<double>(slab.ownedBegin),
           static_cast<double>(std::min(slab.ownedEnd, slab.whole.dims.z - 1)),
           slab.ownedEnd == slab.whole.dims.z };
}

OwnedSamples OwnedSamplesOf(const Slab& slab)
{
  return { static_cast<double>(slab.ownedBegin),
           static_cast<double>(slab.ownedEnd),
           slab.ownedBegin == 0,
           slab.ownedEnd == slab.whole.dims.z };
}

// Every band of the rank's rays, compositing as the display asks; returns the samples taken.
std::size_t CastSlabBands(const Scene& piece,
                          const SlabCast& cast,
                          Compositing compositing,
                          const std::vector<phase::RowBand>& bands,
                          Frame& frame)
{
  return phase::CastBands(
    bands,
    [&](const phase::RowBand& band)
    {
      return piece.Image().Visit(
        [&](const auto* data)
        {
          switch (compositing)
          {
            case Compositing::Alpha:
              return CastSlabBand<raycast::AlphaPolicy>(data, cast, band, frame);
            case Compositing::MaximumIntensity:
              return CastSlabBand<raycast::MaximumPolicy>(data, cast, band, frame);
            default:
              return CastSlabBand<raycast::MinimumPolicy>(data, cast, band, frame);
          }
        });
    });
}

// What a split study cannot draw, refused before anything else.
void CheckPiece(const Scene& piece, const Slab& slab)
{
  if (piece.Image().Empty() || piece.Image().GetGrid().dims != slab.PieceGrid().dims)
  {
    throw Error("pieces: the scene does not hold this slab's piece");
  }
}
} // namespace

const Frame& PieceRenderer::Render(const Scene& piece,
                                   const Slab& slab,
                                   const Camera& camera,
                                   const DisplayState& display,
                                   PixelExchange& exchange,
                                   const std::vector<float>* opaqueDepth)
{
  CheckPiece(piece, slab);
  const double step = phase::CheckInputs("pieces", piece.Image(), camera, display, opaqueDepth);
  phase::Reset(camera, display.compositing, frame_);
  ZBuffer(piece, slab, camera, display, opaqueDepth ? opaqueDepth->data() : nullptr, exchange);
  Cast(piece, slab, camera, display, step, phase::Bands(frame_.height), exchange);
  Finish(piece, display);
  return frame_;
}

void PieceRenderer::ZBuffer(const Scene& piece,
                            const Slab& slab,
                            const Camera& camera,
                            const DisplayState& display,
                            const float* opaqueDepth,
                            PixelExchange& exchange)
{
  // Passes 1 and 2: the owners, fronts and backs of all ranks.
  auto start = Clock::now();
  if (display.mode == RenderMode::Block)
  {
    spheres_.clear();
    FillBlockBuffers(camera, slab.whole, opaqueDepth, buffers_);
  }
  else
  {
    piece.GatherSpheres(display, spheres_);
    OwnSpheres(piece, slab, spheres_);
    frame_.stats.spheres = spheres_.size();
    frame_.stats.gatherMs = MsSince(start);
    start = Clock::now();
    RasterizeSpheres(camera, piece, spheres_, false, opaqueDepth, buffers_);
    frame_.stats.footprintPixels = buffers_.footprintPixels;
    ExchangeFronts(exchange);
    if (display.mode == RenderMode::Deep)
    {
      ExchangeDeepBacks(camera, piece, opaqueDepth, exchange);
    }
  }
  frame_.stats.rasterMs = MsSince(start);
}

void PieceRenderer::ExchangeFronts(PixelExchange& exchange)
{
  // Each pixel's nearest front over all ranks, then among the ranks at that front the smallest
  // (object, point): the single process's tie rule.
  const std::size_t pixels = buffers_.object.size();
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
}

void PieceRenderer::ExchangeDeepBacks(const Camera& camera,
                                      const Scene& piece,
                                      const float* opaqueDepth,
                                      PixelExchange& exchange)
{
  // Each rank extends the global owner's back over its own spheres of that object.
  ExtendDeepBacks(camera, piece, spheres_, opaqueDepth, buffers_);
  std::vector<double>& back = buffers_.backT;
  for (std::size_t p = 0; p < back.size(); ++p)
  {
    if (buffers_.object[p] < 0)
    {
      back[p] = -std::numeric_limits<double>::infinity();
    }
  }
  exchange.AllMax(back);
}

void PieceRenderer::Cast(const Scene& piece,
                         const Slab& slab,
                         const Camera& camera,
                         const DisplayState& display,
                         double step,
                         const std::vector<phase::RowBand>& bands,
                         PixelExchange& exchange)
{
  // Pass 3: each rank's samples in its own slices, then the extreme over all ranks (alpha: the
  // ranks' runs composed in ray order).
  const auto start = Clock::now();
  const Compositing compositing = display.compositing;
  const bool maximum = compositing == Compositing::MaximumIntensity;
  StartSamples(compositing);
  const ViewFrame view(camera);
  const raycast::Block wholeBlock(slab.whole);
  const raycast::Block localBlock(piece.Image().GetGrid());
  const OwnedRange owned = OwnedRangeOf(slab);
  const OwnedSamples samples = OwnedSamplesOf(slab);
  const bool gated = GatedRays(display);
  if (gated)
  {
    PrepareGates(piece, slab, display, exchange);
  }
  const std::vector<TransferFunction> transfer = compositing == Compositing::Alpha
                                                   ? phase::TransferFunctions(piece, display)
                                                   : std::vector<TransferFunction>{};
  const SlabCast cast{ view,
                       wholeBlock,
                       localBlock,
                       owned,
                       piece.Bricks().Empty() ? nullptr : &piece.Bricks(),
                       display.sampling,
                       step,
                       buffers_,
                       depthPerT_,
                       reduceT_,
                       samples,
                       transfer,
                       gated ? &gates_ : nullptr,
                       slab.pieceBegin - gateBegin_,
                       fallbackT_,
                       fallback_ };
  frame_.stats.samples = CastSlabBands(piece, cast, compositing, bands, frame_);
  if (compositing == Compositing::Alpha)
  {
    ComposeAlpha(exchange);
  }
  else
  {
    ExchangeSamples(maximum, exchange);
    if (gated)
    {
      ExchangeFallbacks(maximum, exchange);
    }
  }
  TakeSamples(compositing == Compositing::Alpha);
  frame_.stats.castMs = MsSince(start);
}

void PieceRenderer::StartSamples(Compositing compositing)
{
  // Every pixel starts with no sample (so that another rank's extreme always wins over it, and
  // alpha adds nothing), infinite view depth and no ray t.
  const std::size_t pixels = frame_.value.size();
  const float none = compositing == Compositing::Alpha ? 0.0f
                     : compositing == Compositing::MaximumIntensity
                       ? -std::numeric_limits<float>::infinity()
                       : std::numeric_limits<float>::infinity();
  frame_.value.assign(pixels, none);
  fallback_.assign(pixels, none); // gated rays: no start sample until a rank sets one
  fallbackT_.assign(pixels, 0.0);
  frame_.viewDepth.assign(pixels, std::numeric_limits<float>::infinity());
  if (compositing == Compositing::Alpha)
  {
    frame_.rgba.assign(pixels, glm::vec4(0.0f));
  }
  // Per pixel, view depth per unit of ray t, kept from the cast for the sample depths.
  depthPerT_.resize(pixels);
  reduceT_.assign(pixels, std::numeric_limits<double>::infinity());
}

void PieceRenderer::ExchangeSamples(bool maximum, PixelExchange& exchange)
{
  Frame& frame = frame_;
  const std::size_t pixels = frame.value.size();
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
}

namespace
{
// One pixel's runs, each at order[r] in `gathered` (its t, then its premultiplied RGBA), front
// to back (slabs never share a sample, so their first t differ), each behind what is in front
// of it: "over". One process stops a ray at its policy's opacity: so does the composition, run
// by run. A gated ray's start sample (t of minus infinity) counts only when no rank took one.
glm::vec4 ComposeRuns(const std::vector<float>& gathered, std::vector<std::size_t>& order)
{
  std::sort(order.begin(),
            order.end(),
            [&](std::size_t i, std::size_t j) { return gathered[i] < gathered[j]; });
  const bool taken = std::any_of(
    order.begin(), order.end(), [&](std::size_t i) { return std::isfinite(gathered[i]); });
  glm::vec4 color(0.0f);
  for (const std::size_t i : order)
  {
    if (color.a >= raycast::AlphaPolicy::kOpaque)
    {
      break;
    }
    if (taken && gathered[i] < -std::numeric_limits<float>::max())
    {
      continue;
    }
    const glm::vec4 run(gathered[i + 1], gathered[i + 2], gathered[i + 3], gathered[i + 4]);
    color += (1.0f - color.a) * run;
  }
  return color;
}
} // namespace

void PieceRenderer::ComposeAlpha(PixelExchange& exchange)
{
  // Every rank has the same drawn pixels (their fronts and backs were exchanged), so each sends
  // only those, in pixel order: its first sample's t, then its premultiplied RGBA.
  constexpr std::size_t kRun = 5;
  const std::vector<std::int32_t>& object = buffers_.object;
  runs_.clear();
  for (std::size_t p = 0; p < object.size(); ++p)
  {
    if (object[p] != kNoObject)
    {
      const glm::vec4& c = frame_.rgba[p];
      runs_.insert(runs_.end(), { static_cast<float>(reduceT_[p]), c.r, c.g, c.b, c.a });
    }
  }
  exchange.AllGather(runs_, gathered_);
  const std::size_t ranks = static_cast<std::size_t>(exchange.Ranks());
  const std::size_t stride = runs_.size();
  if (gathered_.size() != ranks * stride)
  {
    throw Error("pieces: the exchange gathered " + std::to_string(gathered_.size()) +
                " values for alpha compositing, not " + std::to_string(ranks * stride));
  }
  std::vector<std::size_t> order(ranks);
  for (std::size_t p = 0, at = 0; p < object.size(); ++p)
  {
    if (object[p] == kNoObject)
    {
      continue;
    }
    for (std::size_t r = 0; r < ranks; ++r)
    {
      order[r] = r * stride + at;
    }
    const glm::vec4 color = ComposeRuns(gathered_, order);
    frame_.rgba[p] = color;
    at += kRun;
  }
}

void PieceRenderer::ExchangeFallbacks(bool maximum, PixelExchange& exchange)
{
  // A gated ray that no rank sampled inside its owner shows the sample at its span's start, as
  // one process's: the one rank that holds that sample gives it.
  const float none =
    maximum ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
  if (maximum)
  {
    exchange.AllMax(fallback_);
  }
  else
  {
    exchange.AllMin(fallback_);
  }
  for (std::size_t p = 0; p < frame_.value.size(); ++p)
  {
    if (buffers_.object[p] >= 0 && frame_.value[p] == none && fallback_[p] != none)
    {
      frame_.value[p] = fallback_[p];
      reduceT_[p] = fallbackT_[p];
    }
  }
}

void PieceRenderer::TakeSamples(bool alpha)
{
  // The sample depths from the ray t where each pixel's extreme lies (alpha has none); undrawn
  // pixels cleared.
  Frame& frame = frame_;
  const std::size_t pixels = frame.value.size();
  for (std::size_t p = 0; p < pixels; ++p)
  {
    if (buffers_.object[p] == kNoObject)
    {
      frame.value[p] = 0.0f;
      frame.viewDepth[p] = std::numeric_limits<float>::infinity();
      if (alpha)
      {
        frame.rgba[p] = glm::vec4(0.0f);
      }
      else
      {
        frame.sampleDepth[p] = std::numeric_limits<float>::infinity();
      }
      continue;
    }
    if (!alpha)
    {
      frame.sampleDepth[p] = static_cast<float>(reduceT_[p] * depthPerT_[p]);
    }
  }
  frame.object.assign(buffers_.object.begin(), buffers_.object.end());
  frame.point.assign(buffers_.point.begin(), buffers_.point.end());
}

namespace
{
// Slices of labels a rank's gates need past its slab on each side: the sphere radius plus the
// largest label margin, with the headroom the gates are built with (DeepGates), and one more;
// 0 when there are no label objects.
int GateSlices(const Scene& piece, const Slab& slab, const DisplayState& display)
{
  double margin = -1.0;
  for (std::size_t o = 0; o < piece.Objects().size(); ++o)
  {
    if (piece.Object(o).kind == ObjectKind::Label)
    {
      margin = std::max(margin, display.LabelMarginOf(o));
    }
  }
  if (margin < 0.0 || piece.LabelLayers().empty())
  {
    return 0;
  }
  const double reach = piece.VoxelSphereRadius() + std::max(margin + 2.0, 1.5 * margin);
  return static_cast<int>(std::ceil(reach / slab.whole.spacing.z)) + 1;
}

// The slots of a rank's face slices: its first `g` owned slices, then its last `g`.
void PackFaces(const std::uint16_t* piece, const Slab& slab, int g, std::vector<float>& out)
{
  const std::size_t slice =
    static_cast<std::size_t>(slab.whole.dims.x) * static_cast<std::size_t>(slab.whole.dims.y);
  out.assign(2 * static_cast<std::size_t>(g) * slice, 0.0f);
  for (int s = 0; s < 2 * g; ++s)
  {
    const int k = s < g ? slab.ownedBegin + s : slab.ownedEnd - 2 * g + s;
    if (k < slab.ownedBegin || k >= slab.ownedEnd)
    {
      continue;
    }
    const std::uint16_t* from = piece + static_cast<std::size_t>(k - slab.pieceBegin) * slice;
    std::copy(from, from + slice, out.begin() + static_cast<std::ptrdiff_t>(s * slice));
  }
}

// Where slice k lies among the gathered face slices: in its owner's first `g` or last `g`
// (a slice within `g` of a slab is within `g` of its owner's face toward that slab).
std::size_t FaceSlot(const Grid& whole, int ranks, int k, int g)
{
  for (int q = 0; q < ranks; ++q)
  {
    const Slab owner = Slab::Split(whole, q, ranks);
    if (k >= owner.ownedBegin && k < owner.ownedEnd)
    {
      const int s = k - owner.ownedBegin < g ? k - owner.ownedBegin : k - owner.ownedEnd + 2 * g;
      return static_cast<std::size_t>(q) * 2 * static_cast<std::size_t>(g) +
             static_cast<std::size_t>(s);
    }
  }
  throw Error("pieces: no rank owns slice " + std::to_string(k));
}
} // namespace

void PieceRenderer::GatherGateLabels(const Scene& piece,
                                     const Slab& slab,
                                     int g,
                                     PixelExchange& exchange)
{
  const std::uint16_t* mine = piece.LabelLayers().front().Voxels();
  PackFaces(mine, slab, g, runs_);
  exchange.AllGather(runs_, gathered_);
  const int ranks = exchange.Ranks();
  if (gathered_.size() != static_cast<std::size_t>(ranks) * runs_.size())
  {
    throw Error("pieces: the exchange gathered the wrong number of label slices");
  }
  const std::size_t slice =
    static_cast<std::size_t>(slab.whole.dims.x) * static_cast<std::size_t>(slab.whole.dims.y);
  const int begin = std::max(0, slab.ownedBegin - g);
  const int end = std::min(slab.whole.dims.z, slab.ownedEnd + g);
  auto voxels =
    std::make_shared<std::vector<std::uint16_t>>(static_cast<std::size_t>(end - begin) * slice);
  for (int k = begin; k < end; ++k)
  {
    auto to = voxels->begin() + static_cast<std::ptrdiff_t>((k - begin) * slice);
    if (k >= slab.pieceBegin && k < slab.pieceEnd)
    {
      const std::uint16_t* from = mine + static_cast<std::size_t>(k - slab.pieceBegin) * slice;
      std::copy(from, from + slice, to);
      continue;
    }
    const auto from =
      gathered_.begin() + static_cast<std::ptrdiff_t>(FaceSlot(slab.whole, ranks, k, g) * slice);
    std::transform(from,
                   from + static_cast<std::ptrdiff_t>(slice),
                   to,
                   [](float v) { return static_cast<std::uint16_t>(v); });
  }
  const Slab wide = Slab::Slices(slab.whole, begin, end);
  std::vector<LabelObject> objects;
  for (const SceneObject& o : piece.Objects())
  {
    if (o.kind == ObjectKind::Label)
    {
      objects.push_back({ o.label, o.name, o.color });
    }
  }
  LabelMap labels = LabelMap::FromVector(wide.PieceGrid(), voxels);
  labels.DiscoverObjects(objects);
  // The gates' scene needs an image on its grid; it reads none of it (one byte a voxel).
  auto scene = std::make_unique<Scene>(Volume::FromVector(
    wide.PieceGrid(), std::make_shared<std::vector<std::uint8_t>>(voxels->size(), 0)));
  scene->SetLabels(wide.PieceGrid(),
                   objects,
                   OrderedBoundary(ExtractBoundaryVoxels(labels), objects, 0, voxels->size()));
  scene->SetLabelLayers({ labels });
  scene->SetTubes(piece.Tubes());
  gateScene_ = std::move(scene);
  gateBegin_ = begin;
}

void PieceRenderer::PrepareGates(const Scene& piece,
                                 const Slab& slab,
                                 const DisplayState& display,
                                 PixelExchange& exchange)
{
  // The labels around the slab are gathered again only when some rank's piece changed or needs
  // more slices: every rank takes part in the gather, or none.
  const int g = GateSlices(piece, slab, display);
  const void* source = g > 0 ? piece.LabelLayers().front().Voxels() : nullptr;
  std::vector<double> stale{ source != gateSource_ || g > gateSlices_ ? 1.0 : 0.0 };
  exchange.AllMax(stale);
  if (stale[0] > 0.0)
  {
    gateScene_.reset();
    gateBegin_ = slab.pieceBegin;
    if (g > 0)
    {
      GatherGateLabels(piece, slab, g, exchange);
    }
    gateSource_ = source;
    gateSlices_ = g;
  }
  if (gateScene_ == nullptr)
  {
    gates_.Prepare(piece, display); // tubes alone: the whole tree is on every rank
    return;
  }
  // What is drawn, as this frame's piece has it.
  for (std::size_t o = 0; o < piece.Objects().size(); ++o)
  {
    gateScene_->Object(o).visible = piece.Object(o).visible;
  }
  gateScene_->Tubes() = piece.Tubes();
  gates_.Prepare(*gateScene_, display);
}

void PieceRenderer::Finish(const Scene& piece, const DisplayState& display)
{
  const std::size_t pixels = frame_.value.size();
  const std::size_t outputs = display.compositing == Compositing::Alpha
                                ? 2 * sizeof(float) + sizeof(glm::vec4)
                                : 3 * sizeof(float);
  frame_.stats.bufferBytes = MemoryBytes() + pixels * (outputs + 8);
  frame_.stats.gateBytes =
    GatedRays(display)
      ? gates_.MemoryBytes() +
          (gateScene_ ? gateScene_->Image().GetGrid().VoxelCount() * (1 + sizeof(std::uint16_t))
                      : 0)
      : 0;
  phase::Finish(piece, display, frame_);
}

std::size_t PieceRenderer::MemoryBytes() const
{
  return buffers_.MemoryBytes() + reduceT_.capacity() * sizeof(double) +
         reduceKey_.capacity() * sizeof(std::uint64_t) + reduceValue_.capacity() * sizeof(float) +
         (runs_.capacity() + gathered_.capacity() + fallback_.capacity()) * sizeof(float) +
         fallbackT_.capacity() * sizeof(double) + depthPerT_.capacity() * sizeof(double) +
         spheres_.capacity() * sizeof(Sphere);
}

} // namespace segrc
