#include "Renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include <glm/geometric.hpp>

#include "DepthBuffers.h"
#include "Error.h"
#include "MarginPixels.h"
#include "Parallel.h"
#include "RayCasting.h"
#include "TransferFunctionPresets.h"

namespace segrc
{

double DefaultSampleStep(const Volume& image)
{
  return 0.5 * image.GetGrid().SmallestSpacing();
}

namespace
{
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The frame's pixel rays, and their origins and directions in index space, from terms computed
// once a frame per column and per row: each ray is ViewFrame::RayThrough's, bit for bit (the
// same terms, added in the same order, then normalized), and a perspective ray's index-space
// origin, the eye's, is found once.
class PixelRays
{
public:
  PixelRays(const ViewFrame& view, const raycast::Block& block)
    : view_(view)
    , block_(block)
    , across_(static_cast<std::size_t>(view.width))
    , upward_(static_cast<std::size_t>(view.height))
    , eye_(block.IndexOrigin(Ray{ view.position, view.forward }))
  {
    for (int x = 0; x < view.width; ++x)
    {
      const double nx = 2.0 * (x + 0.5) / view.width - 1.0;
      across_[static_cast<std::size_t>(x)] = (nx * view.halfWidth) * view.right;
    }
    for (int y = 0; y < view.height; ++y)
    {
      const double ny = 2.0 * (y + 0.5) / view.height - 1.0;
      upward_[static_cast<std::size_t>(y)] = (ny * view.halfHeight) * view.up;
    }
  }

  // Pixel (x, y): its world ray, and that ray's origin and direction in index space.
  void At(int x, int y, Ray& ray, glm::dvec3& indexOrigin, glm::dvec3& indexDirection) const
  {
    const glm::dvec3& a = across_[static_cast<std::size_t>(x)];
    const glm::dvec3& b = upward_[static_cast<std::size_t>(y)];
    if (view_.parallel)
    {
      ray.origin = view_.position + a + b;
      ray.direction = view_.forward;
      indexOrigin = block_.IndexOrigin(ray);
    }
    else
    {
      ray.origin = view_.position;
      ray.direction = glm::normalize(view_.forward + a + b);
      indexOrigin = eye_;
    }
    indexDirection = block_.IndexDirection(ray);
  }

private:
  const ViewFrame& view_;
  const raycast::Block& block_;
  std::vector<glm::dvec3> across_;
  std::vector<glm::dvec3> upward_;
  glm::dvec3 eye_;
};

// What a frame's cast needs, the same for every band: where the image lies, the view and its
// pixel rays, the z-buffers (each band takes the owner from those of its pixels whose span
// misses the block), how samples combine, the transfer functions (alpha compositing; the
// block's last), the step (mm), and the bricks (stepped MIP and MinIP step over them) and the
// gates (gated deep rays), each nullptr when not used.
struct FrameCast
{
  const raycast::Block& block;
  const ViewFrame& view;
  const PixelRays& rays;
  DepthBuffers& buffers;
  Compositing compositing;
  Sampling sampling;
  const std::vector<TransferFunction>& transfer;
  double step;
  const BrickExtremes* bricks;
  const DeepGates* gates;
  // Whether every row walks the bricks, or only every kProbeRows-th (BricksOfRow).
  bool bricksEverywhere = true;
};

// The rows that walk the bricks when walking them did not pay on the last frame: enough to
// measure whether it pays on this one (FrameRenderer::JudgeBricks).
constexpr int kProbeRows = 16;
// About what walking one brick costs, in samples (FrameRenderer::JudgeBricks).
constexpr double kBrickSamples = 4.0;

// Whether the cast's rays may walk the bricks: stepped MIP and MinIP, with bricks to walk.
inline bool MayWalkBricks(const FrameCast& cast)
{
  return cast.bricks && cast.sampling == Sampling::Step && cast.compositing != Compositing::Alpha;
}

inline const BrickExtremes* BricksOfRow(const FrameCast& cast, int y)
{
  return cast.bricksEverywhere || y % kProbeRows == 0 ? cast.bricks : nullptr;
}

// What a band keeps from one ray to the next: scratch space, the samples it took, and what
// walking the bricks did.
struct BandScratch
{
  std::vector<raycast::BrickRun> runs;
  std::vector<Interval> inside;
  std::size_t samples = 0;
  raycast::BrickYield yield;
};

// Gated deep rays count only the samples inside the owner: its gate at this frame's margin or
// factor. `gate` is nullptr for ungated rays and for the block, which has no gate.
struct InsideGate
{
  const GateMap* gate = nullptr;
  double threshold = 0.0;
  bool operator()(const glm::ivec3& cell) const { return gate->Inside(cell, threshold); }
};

// One drawn pixel's ray: its owner, its origin and direction in index space, the part of the
// owner's span inside the block of voxel centres (ray t), and the view depth per unit of t.
struct PixelRay
{
  std::size_t p = 0;
  std::int32_t owner = kNoObject;
  glm::dvec3 o{ 0.0 };
  glm::dvec3 d{ 0.0 };
  Interval span;
  double depthPerT = 0.0;
  InsideGate in;
  // Stepped MIP and MinIP walk these: the row's (BricksOfRow, set by VisitBand for each row).
  const BrickExtremes* bricks = nullptr;
};

// The frame's outputs are cleared pixel by pixel as the bands are cast, in parallel, not by a
// pass of their own: an undrawn pixel has value 0, infinite depth and no colour.
inline void ClearPixel(Compositing compositing, std::size_t p, Frame& frame)
{
  frame.value[p] = 0.0f;
  frame.viewDepth[p] = std::numeric_limits<float>::infinity();
  if (compositing == Compositing::Alpha)
  {
    frame.rgba[p] = glm::vec4(0.0f);
  }
  else
  {
    frame.sampleDepth[p] = std::numeric_limits<float>::infinity();
  }
}

// Pixel (x, y)'s ray through its owner's span; false when it has no owner, or when the span
// lies wholly outside the block of voxel centres (a sphere reaching past the volume's face):
// there is no image data to show, so the pixel loses its owner and is not drawn. Each band
// writes only its own rows of the buffers.
inline bool FindPixelRay(const FrameCast& cast, int x, int y, std::size_t p, PixelRay& pixel)
{
  DepthBuffers& buffers = cast.buffers;
  pixel.owner = buffers.object[p];
  if (pixel.owner == kNoObject)
  {
    return false;
  }
  Ray ray;
  cast.rays.At(x, y, ray, pixel.o, pixel.d);
  const std::optional<Interval> span =
    cast.block.Clip(pixel.o, pixel.d, { buffers.frontT[p], buffers.backT[p] });
  if (!span)
  {
    buffers.object[p] = kNoObject;
    buffers.point[p] = 0;
    return false;
  }
  pixel.p = p;
  pixel.span = *span;
  pixel.depthPerT = glm::dot(ray.direction, cast.view.forward);
  pixel.in = InsideGate{};
  if (cast.gates != nullptr && pixel.owner >= 0)
  {
    const auto object = static_cast<std::size_t>(pixel.owner);
    pixel.in = { &cast.gates->Gate(object), cast.gates->Threshold(object) };
  }
  return true;
}

// Stepped MIP or MinIP over `span` of the pixel's ray: over the bricks when its row walks them.
// Returns the samples taken.
template<typename T, typename Policy>
inline std::size_t MarchStepped(const T* data,
                                const FrameCast& cast,
                                const PixelRay& pixel,
                                const Interval& span,
                                Policy& policy,
                                BandScratch& scratch)
{
  const glm::ivec3& dims = cast.block.dims;
  return pixel.bricks ? raycast::MarchBricks(data,
                                             dims,
                                             *pixel.bricks,
                                             pixel.o,
                                             pixel.d,
                                             span,
                                             cast.step,
                                             policy,
                                             scratch.runs,
                                             &scratch.yield)
                      : raycast::March(data, dims, pixel.o, pixel.d, span, cast.step, policy);
}

// Gated exact MIP or MinIP: the exact extreme over each part of the span inside the owner, or
// when there is none, one sample at the span's start (inside the owner's nearest sphere).
template<bool Maximum, typename T, typename Policy>
inline std::size_t MarchExactGated(const T* data,
                                   const glm::ivec3& dims,
                                   const PixelRay& pixel,
                                   std::vector<Interval>& inside,
                                   Policy& policy)
{
  std::size_t visited = 0;
  raycast::GateIntervals(dims, pixel.o, pixel.d, pixel.span, pixel.in, inside);
  for (const Interval& part : inside)
  {
    float v = policy.value;
    double t = policy.at;
    visited += raycast::MarchExact<Maximum>(data, dims, pixel.o, pixel.d, part, v, t);
    policy.Add(v, t);
  }
  if (inside.empty())
  {
    policy.Add(raycast::SampleInside(data, dims, pixel.o + pixel.span.lo * pixel.d), pixel.span.lo);
    ++visited;
  }
  return visited;
}

// MIP or MinIP (Policy) of one pixel, stepped or exact, gated or not: one value, since March
// takes at least one sample of a span and MarchExact visits at least one cell.
template<typename Policy, typename T>
inline void CastExtreme(const T* data,
                        const FrameCast& cast,
                        const PixelRay& pixel,
                        BandScratch& scratch,
                        Frame& frame)
{
  constexpr bool maximum = std::is_same_v<Policy, raycast::MaximumPolicy>;
  const glm::ivec3& dims = cast.block.dims;
  const glm::dvec3& o = pixel.o;
  const glm::dvec3& d = pixel.d;
  Policy policy;
  if (pixel.in.gate != nullptr && cast.sampling == Sampling::Exact)
  {
    scratch.samples += MarchExactGated<maximum>(data, dims, pixel, scratch.inside, policy);
  }
  else if (pixel.in.gate != nullptr)
  {
    scratch.samples +=
      raycast::MarchGated(data, dims, o, d, pixel.span, cast.step, policy, pixel.in);
  }
  else if (cast.sampling == Sampling::Exact)
  {
    scratch.samples +=
      raycast::MarchExact<maximum>(data, dims, o, d, pixel.span, policy.value, policy.at);
  }
  else
  {
    scratch.samples += MarchStepped(data, cast, pixel, pixel.span, policy, scratch);
  }
  frame.value[pixel.p] = policy.value;
  // The view depth of the sample that gave the value (the nearest of equal ones).
  frame.sampleDepth[pixel.p] = static_cast<float>(policy.at * pixel.depthPerT);
}

// Alpha compositing of one pixel through its owner's transfer function (the block's is last).
template<typename T>
inline void CastAlpha(const T* data,
                      const FrameCast& cast,
                      const PixelRay& pixel,
                      BandScratch& scratch,
                      Frame& frame)
{
  const std::size_t owner =
    pixel.owner == kBlockObject ? cast.transfer.size() - 1 : static_cast<std::size_t>(pixel.owner);
  raycast::AlphaPolicy alpha(cast.transfer[owner], cast.step);
  const glm::ivec3& dims = cast.block.dims;
  scratch.samples +=
    pixel.in.gate != nullptr
      ? raycast::MarchGated(data, dims, pixel.o, pixel.d, pixel.span, cast.step, alpha, pixel.in)
      : raycast::March(data, dims, pixel.o, pixel.d, pixel.span, cast.step, alpha);
  frame.rgba[pixel.p] = alpha.color; // premultiplied, as accumulated
  frame.value[pixel.p] = 0.0f;       // MIP/MinIP only
}

// The one walk over a band of rows that every cast takes: a marked pixel gets its ray, its front's
// view depth and `castPixel(pixel, scratch)`; the others are cleared. Returns the samples taken,
// and what walking the bricks did in `yield`.
template<typename CastPixel>
SEGRC_ALWAYS_INLINE std::size_t VisitBand(const FrameCast& cast,
                                          const phase::RowBand& band,
                                          Frame& frame,
                                          raycast::BrickYield& yield,
                                          CastPixel&& castPixel)
{
  BandScratch scratch;
  PixelRay pixel;
  for (int y = band.y0; y < band.y1; ++y)
  {
    pixel.bricks = BricksOfRow(cast, y);
    for (int x = 0; x < frame.width; ++x)
    {
      const std::size_t p = frame.Index(x, y);
      if (!FindPixelRay(cast, x, y, p, pixel))
      {
        ClearPixel(cast.compositing, p, frame);
        continue;
      }
      frame.viewDepth[p] = static_cast<float>(cast.buffers.frontT[p] * pixel.depthPerT);
      castPixel(pixel, scratch);
    }
  }
  yield = scratch.yield;
  return scratch.samples;
}

// Casts the rays of one band of rows through its marked pixels, and clears the others; returns
// the samples taken.
template<typename T>
std::size_t CastBand(const T* data,
                     const FrameCast& cast,
                     const phase::RowBand& band,
                     Frame& frame,
                     raycast::BrickYield& yield)
{
  return VisitBand(cast,
                   band,
                   frame,
                   yield,
                   [&](const PixelRay& pixel, BandScratch& scratch)
                   {
                     switch (cast.compositing)
                     {
                       case Compositing::MaximumIntensity:
                         CastExtreme<raycast::MaximumPolicy>(data, cast, pixel, scratch, frame);
                         break;
                       case Compositing::MinimumIntensity:
                         CastExtreme<raycast::MinimumPolicy>(data, cast, pixel, scratch, frame);
                         break;
                       case Compositing::Alpha:
                         CastAlpha(data, cast, pixel, scratch, frame);
                         break;
                     }
                   });
}

// Margin reuse: the previous frame's fronts and backs (ray t, before clipping) and, per pixel,
// the extreme as found (a double: an exact frame's value is it rounded to a float, and pieces
// must be compared as one walk compares them, or two values within a float's rounding would
// pick another place; a stepped sample is a float, kept exactly). `valid` is false when nothing
// may be kept; `extreme` is written for this frame's drawn pixels as they are cast.
struct KeptSpans
{
  const std::vector<double>& frontT;
  const std::vector<double>& backT;
  std::vector<double>& extreme;
  bool superficial;
  bool valid;
};

// Whether stepped samples (t a multiple of `step`) lie in the span: when none does, March takes
// one at the span's middle, which a longer span does not take, so such a pixel is not kept.
inline bool HoldsStep(const Interval& span, double step)
{
  return std::ceil(span.lo / step) <= std::floor(span.hi / step);
}

// The part of the span (clipped) that a pixel's previous span, clipped the same way, lies inside;
// false when nothing is kept, when its owner or (superficial) its front sphere changed, when the
// previous span missed the block, when the new span does not hold the old one, or when a
// stepped span held no step: then the pixel is cast afresh. `frame` still holds the previous
// frame's ids and sample depths.
inline bool FindKeptSpan(const FrameCast& cast,
                         const KeptSpans& kept,
                         const PixelRay& pixel,
                         const Frame& frame,
                         Interval& old)
{
  const std::size_t p = pixel.p;
  if (!kept.valid || frame.object[p] != pixel.owner ||
      (kept.superficial && frame.point[p] != cast.buffers.point[p]))
  {
    return false;
  }
  const double front = cast.buffers.frontT[p];
  const double back = cast.buffers.backT[p];
  if (!(front <= kept.frontT[p] && kept.backT[p] <= back))
  {
    return false;
  }
  const std::optional<Interval> span =
    cast.block.Clip(pixel.o, pixel.d, { kept.frontT[p], kept.backT[p] });
  if (!span || span->lo < pixel.span.lo || span->hi > pixel.span.hi ||
      (cast.sampling == Sampling::Step && !HoldsStep(*span, cast.step)))
  {
    return false;
  }
  old = *span;
  return true;
}

// An exact extreme and the view depth of where it lies.
struct Extreme
{
  double value;
  float depth;
};

// The MIP or MinIP of the stepped samples over `span` (t a multiple of the step), as
// CastExtreme's ungated stepped cast takes them: one at the middle of a span that holds no step.
template<bool Maximum, typename T>
inline Extreme SteppedExtreme(const T* data,
                              const FrameCast& cast,
                              const PixelRay& pixel,
                              const Interval& span,
                              BandScratch& scratch)
{
  using Policy = std::conditional_t<Maximum, raycast::MaximumPolicy, raycast::MinimumPolicy>;
  Policy policy;
  scratch.samples += MarchStepped(data, cast, pixel, span, policy, scratch);
  return { policy.value, static_cast<float>(policy.at * pixel.depthPerT) };
}

// The extreme over [lo, hi] of the pixel's ray: exact, or of the stepped samples there (none at
// a middle); none when the piece is empty, holds no step, or every cell or sample of it was
// skipped.
template<bool Maximum, typename T>
inline Extreme CastPiece(const T* data,
                         const FrameCast& cast,
                         const PixelRay& pixel,
                         double lo,
                         double hi,
                         BandScratch& scratch)
{
  double value =
    Maximum ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  double at = std::numeric_limits<double>::infinity();
  if (cast.sampling == Sampling::Step)
  {
    return hi >= lo && HoldsStep({ lo, hi }, cast.step)
             ? SteppedExtreme<Maximum>(data, cast, pixel, { lo, hi }, scratch)
             : Extreme{ value, static_cast<float>(at * pixel.depthPerT) };
  }
  if (hi >= lo)
  {
    scratch.samples +=
      raycast::MarchExact<Maximum>(data, cast.block.dims, pixel.o, pixel.d, { lo, hi }, value, at);
  }
  return { value, static_cast<float>(at * pixel.depthPerT) };
}

// Writes a pixel's extreme to the frame, as CastExtreme does, and keeps it for the next frame.
inline void StoreExtreme(const Extreme& e, const PixelRay& pixel, KeptSpans& kept, Frame& frame)
{
  kept.extreme[pixel.p] = e.value;
  frame.value[pixel.p] = static_cast<float>(e.value);
  frame.sampleDepth[pixel.p] = e.depth;
}

// The exact extreme over the previous span's new front end [span.lo, old.lo] and back end
// [old.hi, span.hi], combined with the one kept: the extreme over a span is the extreme of those
// over its pieces, and of equal ones the nearest wins, so near to far a piece wins only when
// strictly better (the front end is nearer than the kept span, the back end farther). An end of
// no length is not cast: its one point is the kept span's.
template<bool Maximum, typename T>
inline void CombineNewEnds(const T* data,
                           const FrameCast& cast,
                           const PixelRay& pixel,
                           const Interval& old,
                           BandScratch& scratch,
                           KeptSpans& kept,
                           Frame& frame)
{
  const auto better = [](double v, double than) { return Maximum ? v > than : v < than; };
  Extreme best{ Maximum ? -std::numeric_limits<double>::infinity()
                        : std::numeric_limits<double>::infinity(),
                std::numeric_limits<float>::infinity() };
  if (old.lo > pixel.span.lo)
  {
    best = CastPiece<Maximum>(data, cast, pixel, pixel.span.lo, old.lo, scratch);
  }
  const Extreme previous{ kept.extreme[pixel.p], frame.sampleDepth[pixel.p] };
  if (better(previous.value, best.value))
  {
    best = previous;
  }
  if (pixel.span.hi > old.hi)
  {
    const Extreme back = CastPiece<Maximum>(data, cast, pixel, old.hi, pixel.span.hi, scratch);
    if (better(back.value, best.value))
    {
      best = back;
    }
  }
  StoreExtreme(best, pixel, kept, frame);
}

// One pixel with margin reuse: its span's new ends where FindKeptSpan allows it, else its whole
// span afresh (as CastExtreme's ungated cast, bit for bit); returns whether it was reused.
template<bool Maximum, typename T>
inline bool CastReusingPixel(const T* data,
                             const FrameCast& cast,
                             const PixelRay& pixel,
                             BandScratch& scratch,
                             KeptSpans& kept,
                             Frame& frame)
{
  Interval old;
  if (FindKeptSpan(cast, kept, pixel, frame, old))
  {
    CombineNewEnds<Maximum>(data, cast, pixel, old, scratch, kept, frame);
    return true;
  }
  StoreExtreme(cast.sampling == Sampling::Step
                 ? SteppedExtreme<Maximum>(data, cast, pixel, pixel.span, scratch)
                 : CastPiece<Maximum>(data, cast, pixel, pixel.span.lo, pixel.span.hi, scratch),
               pixel,
               kept,
               frame);
  return false;
}

// CastBand with margin reuse (MIP or MinIP over spans only): each drawn pixel is cast by
// CastReusingPixel. Returns the samples taken and counts the pixels reused in `reused`.
template<typename T>
std::size_t CastBandReusing(const T* data,
                            const FrameCast& cast,
                            KeptSpans& kept,
                            const phase::RowBand& band,
                            Frame& frame,
                            std::size_t& reused,
                            raycast::BrickYield& yield)
{
  const bool maximum = cast.compositing == Compositing::MaximumIntensity;
  // Counted here and stored once: the bands' counts share a cache line, and a store per pixel
  // to it from every thread took a tenth of a moving frame's cast.
  std::size_t count = 0;
  const std::size_t samples =
    VisitBand(cast,
              band,
              frame,
              yield,
              [&](const PixelRay& pixel, BandScratch& scratch)
              {
                count += maximum ? CastReusingPixel<true>(data, cast, pixel, scratch, kept, frame)
                                 : CastReusingPixel<false>(data, cast, pixel, scratch, kept, frame);
              });
  reused = count;
  return samples;
}
} // namespace

// No spheres, so nothing here depends on the objects.
void FillBlockBuffers(const Camera& camera,
                      const Grid& grid,
                      const float* opaqueDepth,
                      DepthBuffers& buffers)
{
  const raycast::Block block(grid);
  buffers.Reset(camera.width, camera.height);
  const ViewFrame view(camera);
  ParallelFor(static_cast<std::size_t>(camera.height),
              [&](std::size_t row)
              {
                const int y = static_cast<int>(row);
                for (int x = 0; x < camera.width; ++x)
                {
                  const std::size_t p = static_cast<std::size_t>(y) * camera.width + x;
                  const Ray ray = view.RayThrough(x + 0.5, y + 0.5);
                  const double scale = 1.0 / glm::dot(ray.direction, view.forward);
                  const double farDepth =
                    opaqueDepth ? std::min(camera.clipFar, static_cast<double>(opaqueDepth[p]))
                                : camera.clipFar;
                  const std::optional<Interval> span =
                    block.Clip(block.IndexOrigin(ray),
                               block.IndexDirection(ray),
                               { camera.clipNear * scale, farDepth * scale });
                  if (span)
                  {
                    buffers.frontT[p] = span->lo;
                    buffers.backT[p] = span->hi;
                    buffers.object[p] = kBlockObject;
                    buffers.point[p] = 0;
                  }
                }
              });
}

Frame Render(const Scene& scene, const RenderSettings& settings)
{
  FrameRenderer renderer;
  return renderer.Render(scene, settings.camera, settings.display, settings.opaqueDepth);
}

namespace phase
{
// The transfer function each object composites with: its own, or the state's preset in its
// colour over the window (so a preset follows the grey mapping the data suggested or the user
// set); one more at the end, the preset in white, for the block.
std::vector<TransferFunction> TransferFunctions(const Scene& scene, const DisplayState& display)
{
  std::vector<TransferFunction> result;
  const Volume::Range range{ static_cast<float>(display.level - 0.5 * display.window),
                             static_cast<float>(display.level + 0.5 * display.window) };
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    const TransferFunction* own = display.TransferOf(o);
    result.push_back(own ? *own
                         : *MakeTransferFunctionPreset(display.transferPreset,
                                                       range.min,
                                                       range.max,
                                                       glm::vec3(scene.Objects()[o].color),
                                                       display.tint));
  }
  result.push_back(*MakeTransferFunctionPreset(
    display.transferPreset, range.min, range.max, glm::vec3(1.0f), display.tint));
  return result;
}

double CheckInputs(const char* who,
                   const Volume& image,
                   const Camera& camera,
                   const DisplayState& display,
                   const std::vector<float>* opaqueDepth)
{
  camera.Validate();
  if (image.Empty())
  {
    throw Error(std::string(who) + ": the scene has no image");
  }
  // The sample step is held to the image's spacing here, as everywhere a step comes in.
  display.Validate(&image.GetGrid());
  const std::size_t pixels =
    static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height);
  if (opaqueDepth && opaqueDepth->size() != pixels)
  {
    throw Error(std::string(who) + ": the opaque depth image does not match the viewport");
  }
  return display.sampleStepMm > 0.0 ? display.sampleStepMm : DefaultSampleStep(image);
}

void Reset(const Camera& camera, Compositing compositing, Frame& frame)
{
  frame.stats = FrameStats();
  frame.width = camera.width;
  frame.height = camera.height;
  const std::size_t pixels =
    static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height);
  // Sized only: the cast writes every pixel of them.
  frame.value.resize(pixels);
  frame.viewDepth.resize(pixels);
  if (compositing == Compositing::Alpha)
  {
    frame.rgba.resize(pixels);
    frame.sampleDepth.clear();
  }
  else
  {
    frame.rgba.clear();
    frame.sampleDepth.resize(pixels);
  }
  frame.depthCued = false;
  frame.cueRange.clear();
  frame.cueSlot.clear();
  frame.margin.clear(); // keeps its capacity: filled only when the state asks (FindMarginPixels)
}

std::vector<RowBand> Bands(int height)
{
  const int count = std::min(height, 64);
  std::vector<RowBand> bands(static_cast<std::size_t>(count));
  for (int b = 0; b < count; ++b)
  {
    RowBand& band = bands[static_cast<std::size_t>(b)];
    band.y0 = static_cast<int>(static_cast<long>(b) * height / count);
    band.y1 = static_cast<int>(static_cast<long>(b + 1) * height / count);
  }
  return bands;
}

std::size_t CastBands(const std::vector<RowBand>& bands,
                      const std::function<std::size_t(const RowBand&)>& castBand)
{
  std::vector<std::size_t> samples(bands.size(), 0);
  ParallelFor(bands.size(), [&](std::size_t b) { samples[b] = castBand(bands[b]); });
  std::size_t total = 0;
  for (const std::size_t s : samples)
  {
    total += s;
  }
  return total;
}

void Finish(const Scene& scene, const DisplayState& display, Frame& frame)
{
  frame.stats.markedPixels = static_cast<std::size_t>(std::count_if(
    frame.object.begin(), frame.object.end(), [](std::int32_t o) { return o != kNoObject; }));
  if (display.depthCue && display.compositing != Compositing::Alpha)
  {
    FindDepthCueRanges(scene, frame);
  }
}
} // namespace phase

namespace
{
bool GatedRays(const DisplayState& display)
{
  return display.mode == RenderMode::Deep && display.deepRays == DeepRays::Gated;
}
} // namespace

namespace
{
bool SameCamera(const Camera& a, const Camera& b)
{
  return a.position == b.position && a.focalPoint == b.focalPoint && a.viewUp == b.viewUp &&
         a.viewAngle == b.viewAngle && a.parallel == b.parallel &&
         a.parallelScale == b.parallelScale && a.clipNear == b.clipNear && a.clipFar == b.clipFar &&
         a.width == b.width && a.height == b.height;
}

// What margin reuse can combine: the exact extreme, or that of samples anchored to the ray,
// over ungated spans.
bool ExtremeOverSpans(const DisplayState& display)
{
  return display.compositing != Compositing::Alpha && display.mode != RenderMode::Block &&
         !GatedRays(display);
}

// Whether `now` differs from `before` only in label margins, the global one and each object's
// own, and none of the `objects` draws with a smaller margin than before.
bool OnlyMarginsGrew(const DisplayState& before, const DisplayState& now, std::size_t objects)
{
  DisplayState probe = now;
  probe.labelMarginMm = before.labelMarginMm;
  for (auto& [object, own] : probe.objects)
  {
    const auto was = before.objects.find(object);
    if (was != before.objects.end())
    {
      own.labelMarginMm = was->second.labelMarginMm;
    }
  }
  if (probe != before)
  {
    return false;
  }
  for (std::size_t o = 0; o < objects; ++o)
  {
    if (now.LabelMarginOf(o) < before.LabelMarginOf(o))
    {
      return false;
    }
  }
  return true;
}

// The drawn pixels' spans, summed (FrameStats::spanMm).
double SpanTotal(const DepthBuffers& buffers)
{
  double total = 0.0;
  for (std::size_t p = 0; p < buffers.object.size(); ++p)
  {
    if (buffers.object[p] >= 0)
    {
      total += std::max(0.0, buffers.backT[p] - buffers.frontT[p]);
    }
  }
  return total;
}

// The same sphere, grown or not: what the z-buffer reads of the scene and the margins.
bool SameSphereGrown(const Sphere& before, const Sphere& now)
{
  return before.center == now.center && before.object == now.object && before.point == now.point &&
         now.radius >= before.radius;
}
} // namespace

const Frame& FrameRenderer::Render(const Scene& scene,
                                   const Camera& camera,
                                   const DisplayState& display,
                                   const std::vector<float>* opaqueDepth)
{
  const double step = phase::CheckInputs("render", scene.Image(), camera, display, opaqueDepth);
  // With reuse on, every frame it could serve is cast by CastReusing, which keeps what the next
  // frame needs; it reuses pixels only when this frame differs from the last in grown margins.
  const bool keeping = marginReuse_ && ExtremeOverSpans(display);
  bool reuse = keeping && MarginsOnlyGrew(scene, camera, display, opaqueDepth);
  previousValid_ = false; // until a kept frame is complete
  phase::Reset(camera, display.compositing, frame_);
  ZBuffer(scene, camera, display, opaqueDepth ? opaqueDepth->data() : nullptr);
  reuse = reuse && SpheresOnlyGrew();
  if (keeping)
  {
    CastReusing(scene, camera, display, step, phase::Bands(frame_.height), reuse);
  }
  else
  {
    Cast(scene, camera, display, step, phase::Bands(frame_.height));
  }
  Finish(scene, display);
  FindMarginPixels(scene, camera, display, frame_);
  frame_.stats.bufferBytes += frame_.margin.capacity();
  if (keeping)
  {
    Remember(scene, camera, display, opaqueDepth);
  }
  return frame_;
}

void FrameRenderer::Reserve(int width, int height)
{
  const std::size_t n =
    static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0));
  for (std::vector<double>* v : { &buffers_.frontT,
                                  &buffers_.backT,
                                  &previous_.frontT,
                                  &previous_.backT,
                                  &previous_.extreme })
  {
    v->reserve(n);
  }
  for (std::vector<float>* v :
       { &buffers_.radius, &frame_.value, &frame_.viewDepth, &frame_.sampleDepth })
  {
    v->reserve(n);
  }
  buffers_.object.reserve(n);
  frame_.object.reserve(n);
  buffers_.point.reserve(n);
  frame_.point.reserve(n);
}

const CoarseBoundary& FrameRenderer::CoarseSpheresFor(const Scene& scene,
                                                      const DisplayState& display)
{
  const int size = CoarseCellSize(scene, display);
  CoarseBoundary& cells = coarse_[size == 4 ? 1 : 0];
  if (cells.scene != &scene || cells.serial != scene.Serial())
  {
    cells = MakeCoarseBoundary(scene, size);
  }
  if (!coarseRuns_.Fit(scene, display))
  {
    coarseRuns_ = MakeCoarseRuns(scene, display);
  }
  return cells;
}

void FrameRenderer::ZBuffer(const Scene& scene,
                            const Camera& camera,
                            const DisplayState& display,
                            const float* opaqueDepth)
{
  auto start = Clock::now();
  if (display.mode == RenderMode::Block)
  {
    spheres_.clear();
    FillBlockBuffers(camera, scene.Image().GetGrid(), opaqueDepth, buffers_);
    frame_.stats.rasterMs = MsSince(start);
    return;
  }
  // The spheres of the drawn objects, dilated (or their cells'), then the modified z-buffer.
  const CoarseBoundary* cells = nullptr;
  if (coarseSpheres_ && display.mode == RenderMode::Deep)
  {
    cells = &CoarseSpheresFor(scene, display);
    GatherCoarseSpheres(scene, *cells, coarseRuns_, display, spheres_);
  }
  else
  {
    scene.GatherSpheres(display, spheres_);
  }
  frame_.stats.spheres = spheres_.size();
  frame_.stats.coarseBytes =
    coarse_[0].MemoryBytes() + coarse_[1].MemoryBytes() + coarseRuns_.MemoryBytes();
  frame_.stats.gatherMs = MsSince(start);
  start = Clock::now();
  RasterizeSpheres(camera,
                   scene,
                   spheres_,
                   display.mode == RenderMode::Deep,
                   opaqueDepth,
                   buffers_,
                   capCulling_,
                   cells ? &cells->cells : nullptr);
  frame_.stats.rasterMs = MsSince(start);
  frame_.stats.footprintPixels = buffers_.footprintPixels;
  frame_.stats.spanMm = SpanTotal(buffers_);
}

void FrameRenderer::Cast(const Scene& scene,
                         const Camera& camera,
                         const DisplayState& display,
                         double step,
                         const std::vector<phase::RowBand>& bands)
{
  const auto start = Clock::now();
  const raycast::Block block(scene.Image().GetGrid());
  const ViewFrame view(camera);
  const PixelRays rays(view, block);
  const std::vector<TransferFunction> transfer = display.compositing == Compositing::Alpha
                                                   ? phase::TransferFunctions(scene, display)
                                                   : std::vector<TransferFunction>{};
  if (GatedRays(display))
  {
    gates_.Prepare(scene, display); // margin-independent maps, built once per object and reach
  }
  const FrameCast cast{ block,
                        view,
                        rays,
                        buffers_,
                        display.compositing,
                        display.sampling,
                        transfer,
                        step,
                        brickSkipping_ && !scene.Bricks().Empty() ? &scene.Bricks() : nullptr,
                        GatedRays(display) ? &gates_ : nullptr,
                        bricksPay_ };
  std::vector<raycast::BrickYield> yields(bands.size());
  frame_.stats.samples = phase::CastBands(
    bands,
    [&](const phase::RowBand& band)
    {
      raycast::BrickYield& yield = yields[static_cast<std::size_t>(&band - bands.data())];
      return scene.Image().Visit([&](const auto* data)
                                 { return CastBand(data, cast, band, frame_, yield); });
    });
  JudgeBricks(MayWalkBricks(cast), yields);
  frame_.stats.castMs = MsSince(start);
}

void FrameRenderer::Finish(const Scene& scene, const DisplayState& display)
{
  Frame& frame = frame_;
  // The id buffers become the frame's by swapping, not copying; the next frame's rasterization
  // resets what the buffers get back.
  frame.object.swap(buffers_.object);
  frame.point.swap(buffers_.point);
  frame.stats.bufferBytes =
    buffers_.MemoryBytes() + frame.value.capacity() * sizeof(float) +
    frame.viewDepth.capacity() * sizeof(float) + frame.rgba.capacity() * sizeof(glm::vec4) +
    frame.sampleDepth.capacity() * sizeof(float) + frame.object.capacity() * sizeof(std::int32_t) +
    frame.point.capacity() * sizeof(std::uint32_t);
  frame.stats.gateBytes = GatedRays(display) ? gates_.MemoryBytes() : 0;
  phase::Finish(scene, display, frame);
  frame.stats.freshPixels = frame.stats.markedPixels - frame.stats.reusedPixels;
}

bool FrameRenderer::MarginsOnlyGrew(const Scene& scene,
                                    const Camera& camera,
                                    const DisplayState& display,
                                    const std::vector<float>* opaqueDepth) const
{
  // The same Scene object, whose objects were not replaced (its serial): its image is the same.
  // What else of it the cast reads, the spheres, SpheresOnlyGrew compares after they are
  // gathered.
  if (!previousValid_ || previous_.scene != &scene || previous_.serial != scene.Serial() ||
      !SameCamera(previous_.camera, camera) || !ExtremeOverSpans(display) ||
      previous_.opaque != (opaqueDepth != nullptr))
  {
    return false;
  }
  if (opaqueDepth && (opaqueDepth->size() != previous_.opaqueDepth.size() ||
                      std::memcmp(opaqueDepth->data(),
                                  previous_.opaqueDepth.data(),
                                  opaqueDepth->size() * sizeof(float)) != 0))
  {
    return false;
  }
  return OnlyMarginsGrew(previous_.display, display, scene.Objects().size());
}

bool FrameRenderer::SpheresOnlyGrew() const
{
  return spheres_.size() == previous_.spheres.size() &&
         std::equal(
           previous_.spheres.begin(), previous_.spheres.end(), spheres_.begin(), SameSphereGrown);
}

void FrameRenderer::CastReusing(const Scene& scene,
                                const Camera& camera,
                                const DisplayState& display,
                                double step,
                                const std::vector<phase::RowBand>& bands,
                                bool reuse)
{
  const auto start = Clock::now();
  const raycast::Block block(scene.Image().GetGrid());
  const ViewFrame view(camera);
  const PixelRays rays(view, block);
  const std::vector<TransferFunction> transfer;
  // Gated rays are never reused.
  const FrameCast cast{ block,
                        view,
                        rays,
                        buffers_,
                        display.compositing,
                        display.sampling,
                        transfer,
                        step,
                        brickSkipping_ && !scene.Bricks().Empty() ? &scene.Bricks() : nullptr,
                        nullptr,
                        bricksPay_ };
  previous_.extreme.resize(frame_.value.size());
  KeptSpans kept{ previous_.frontT,
                  previous_.backT,
                  previous_.extreme,
                  display.mode == RenderMode::Superficial,
                  reuse };
  std::vector<std::size_t> reused(bands.size(), 0);
  std::vector<raycast::BrickYield> yields(bands.size());
  frame_.stats.samples = phase::CastBands(
    bands,
    [&](const phase::RowBand& band)
    {
      const auto b = static_cast<std::size_t>(&band - bands.data());
      return scene.Image().Visit(
        [&](const auto* data)
        { return CastBandReusing(data, cast, kept, band, frame_, reused[b], yields[b]); });
    });
  for (const std::size_t count : reused)
  {
    frame_.stats.reusedPixels += count;
  }
  JudgeBricks(MayWalkBricks(cast), yields);
  frame_.stats.castMs = MsSince(start);
}

void FrameRenderer::JudgeBricks(bool walks, const std::vector<raycast::BrickYield>& yields)
{
  // Walking a brick costs about as much as kBrickSamples samples (the phantom's organ and tree,
  // stepped MIP on a 258x258 grid at the still step and twice it: 12.5-19 ns a brick, 3-4.4 ns
  // a sample), so it pays where it leaves out more samples than that for each brick walked: on
  // bright vessels over a dark background (the tree at the still step: 5.2 a brick, 7% faster
  // with them), not in noisy tissue, where a brick's largest value is rarely below the ray's
  // (the organ: 0.4-1.4 a brick, 30-50% slower with them). The rays that walked say which.
  raycast::BrickYield total;
  for (const raycast::BrickYield& y : yields)
  {
    total += y;
  }
  frame_.stats.bricksEverywhere = walks && bricksPay_;
  frame_.stats.bricksWalked = total.bricks;
  if (total.bricks > 0)
  {
    bricksPay_ = static_cast<double>(total.spanned) - static_cast<double>(total.taken) >
                 kBrickSamples * static_cast<double>(total.bricks);
  }
}

void FrameRenderer::Remember(const Scene& scene,
                             const Camera& camera,
                             const DisplayState& display,
                             const std::vector<float>* opaqueDepth)
{
  // Swapped, not copied: the next frame's rasterization overwrites what the buffers get back.
  previous_.frontT.swap(buffers_.frontT);
  previous_.backT.swap(buffers_.backT);
  previous_.spheres.swap(spheres_);
  previous_.scene = &scene;
  previous_.serial = scene.Serial();
  previous_.camera = camera;
  previous_.display = display;
  previous_.opaque = opaqueDepth != nullptr;
  if (opaqueDepth)
  {
    previous_.opaqueDepth.assign(opaqueDepth->begin(), opaqueDepth->end());
  }
  previousValid_ = true;
}

void FindDepthCueRanges(const Scene& scene, Frame& frame)
{
  // Each object's range of sample depths in this frame: what the cue spreads over. The tubes
  // of one vessel tree share their root's range, so that depth reads across the tree, not
  // across one vessel's width.
  frame.depthCued = true;
  const std::size_t pixels = frame.object.size();
  const std::size_t blockSlot = scene.Objects().size();
  frame.cueSlot.resize(blockSlot + 1);
  std::unordered_map<int, std::size_t> objectOfTube;
  for (std::size_t o = 0; o < blockSlot; ++o)
  {
    frame.cueSlot[o] = o;
    if (scene.Object(o).kind == ObjectKind::Tube)
    {
      objectOfTube[scene.Object(o).tubeId] = o;
    }
  }
  for (const int root : scene.Tubes().Roots())
  {
    for (const int id : scene.Tubes().Subtree(root))
    {
      frame.cueSlot[objectOfTube.at(id)] = objectOfTube.at(root);
    }
  }
  frame.cueSlot[blockSlot] = blockSlot;
  frame.cueRange.assign(
    blockSlot + 1,
    { std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() });
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const std::int32_t o = frame.object[p];
    const float depth = frame.sampleDepth[p];
    if (o == kNoObject || !std::isfinite(depth))
    {
      continue;
    }
    Interval& r =
      frame.cueRange[frame.cueSlot[o == kBlockObject ? blockSlot : static_cast<std::size_t>(o)]];
    r.lo = std::min(r.lo, static_cast<double>(depth));
    r.hi = std::max(r.hi, static_cast<double>(depth));
  }
}

PickResult Pick(const Frame& frame, const Camera& camera, int x, int y)
{
  PickResult result;
  if (x < 0 || y < 0 || x >= frame.width || y >= frame.height)
  {
    return result;
  }
  const std::size_t p = frame.Index(x, y);
  if (frame.object[p] < 0)
  {
    return result;
  }
  const ViewFrame view(camera);
  const Ray ray = view.RayThrough(x + 0.5, y + 0.5);
  result.hit = true;
  result.object = frame.object[p];
  result.point = frame.point[p];
  result.viewDepth = frame.viewDepth[p];
  result.world = ray.At(view.TAtDepth(ray, result.viewDepth));
  if (!frame.sampleDepth.empty() && std::isfinite(frame.sampleDepth[p]))
  {
    result.hasSample = true;
    result.sampleDepth = frame.sampleDepth[p];
    result.sampleWorld = ray.At(view.TAtDepth(ray, result.sampleDepth));
  }
  return result;
}

namespace
{
std::uint8_t Byte(double unit)
{
  return static_cast<std::uint8_t>(std::lround(std::clamp(unit, 0.0, 1.0) * 255.0));
}

double Windowed(float value, double window, double level)
{
  return (static_cast<double>(value) - (level - 0.5 * window)) / std::max(window, 1e-12);
}

// Frame::margin: a marked pixel on the hatch's stripes takes the hatch's grey; every other
// pixel keeps its own (so frames without marks map exactly as before).
bool OnHatch(const Frame& frame, std::size_t p)
{
  const auto width = static_cast<std::size_t>(frame.width);
  return !frame.margin.empty() && frame.margin[p] != 0 && OnMarginHatch(p % width, p / width);
}

double MarkedGrey(const Frame& frame, std::size_t p, double grey)
{
  return OnHatch(frame, p) ? MarginHatchGrey(grey) : grey;
}
} // namespace

double DepthCueFactor(const Frame& frame, std::size_t p)
{
  if (!frame.depthCued || frame.object[p] == kNoObject)
  {
    return 1.0;
  }
  const std::size_t object = frame.object[p] == kBlockObject
                               ? frame.cueRange.size() - 1
                               : static_cast<std::size_t>(frame.object[p]);
  const Interval& r = frame.cueRange[frame.cueSlot[object]];
  const double depth = frame.sampleDepth[p];
  if (!(r.hi > r.lo) || !std::isfinite(depth))
  {
    return 1.0;
  }
  return 1.0 - kDepthCueStrength * std::clamp((depth - r.lo) / (r.hi - r.lo), 0.0, 1.0);
}

namespace
{
// A MIP/MinIP pixel's grey, through the window and any depth cue.
double PixelGrey(const Frame& frame, std::size_t p, double window, double level)
{
  return std::clamp(Windowed(frame.value[p], window, level), 0.0, 1.0) * DepthCueFactor(frame, p);
}
} // namespace

std::vector<std::uint8_t> ToGrey8(const Frame& frame, double window, double level)
{
  std::vector<std::uint8_t> grey(frame.value.size(), 0);
  for (std::size_t p = 0; p < grey.size(); ++p)
  {
    if (frame.object[p] == kNoObject)
    {
      continue;
    }
    if (!frame.rgba.empty())
    {
      const glm::vec4& c = frame.rgba[p]; // premultiplied: the colour over black
      grey[p] = Byte(0.299 * c.r + 0.587 * c.g + 0.114 * c.b);
    }
    else
    {
      grey[p] = Byte(MarkedGrey(frame, p, PixelGrey(frame, p, window, level)));
    }
  }
  return grey;
}

std::vector<std::uint8_t> ToRgba8(const Frame& frame,
                                  const Scene& scene,
                                  double window,
                                  double level,
                                  double tint)
{
  std::vector<std::uint8_t> rgba;
  ToRgba8(frame, scene, window, level, rgba, tint);
  return rgba;
}

namespace
{
// One tint table per distinct colour (objects mostly share a few), and each object's (the last
// entry is the block's, white): tinting through OKLab per pixel would cost more than the blend.
// Also, per distinct colour and alpha, the bytes of a pixel off the margin hatch at each grey
// level, premultiplied and rounded as TintedPixel's colour is: such a pixel then takes one
// rounding (its level) and a copy, not five (its level and each channel).
struct TintTables
{
  using Bytes = std::array<std::array<std::uint8_t, 4>, 256>;
  std::vector<TintTable> tables;
  std::vector<std::size_t> ofObject;
  std::vector<Bytes> bytes;
  std::vector<std::size_t> bytesOfObject;
};

// The alpha of object i's pixels; the block (i == count) is opaque.
double TintAlpha(const Scene& scene, std::size_t i)
{
  return i < scene.Objects().size() ? static_cast<double>(scene.Object(i).color.a) : 1.0;
}

void MakeTintBytes(const Scene& scene, TintTables& t)
{
  std::map<std::pair<std::size_t, double>, std::size_t> byTint;
  t.bytesOfObject.resize(t.ofObject.size());
  for (std::size_t i = 0; i < t.ofObject.size(); ++i)
  {
    const double alpha = TintAlpha(scene, i);
    const auto [it, added] = byTint.emplace(std::make_pair(t.ofObject[i], alpha), t.bytes.size());
    if (added)
    {
      TintTables::Bytes& bytes = t.bytes.emplace_back();
      for (std::size_t level = 0; level < bytes.size(); ++level)
      {
        const glm::dvec4 c(t.tables[t.ofObject[i]][level] * alpha, alpha);
        for (int k = 0; k < 4; ++k)
        {
          bytes[level][static_cast<std::size_t>(k)] = Byte(c[k]);
        }
      }
    }
    t.bytesOfObject[i] = it->second;
  }
}

TintTables MakeTintTables(const Scene& scene, double tint)
{
  TintTables t;
  std::map<std::array<float, 3>, std::size_t> byColour;
  const std::size_t count = scene.Objects().size();
  t.ofObject.resize(count + 1);
  for (std::size_t i = 0; i <= count; ++i)
  {
    const glm::vec3 colour = i < count ? glm::vec3(scene.Object(i).color) : glm::vec3(1.0f);
    const auto [it, added] =
      byColour.emplace(std::array<float, 3>{ colour.r, colour.g, colour.b }, t.tables.size());
    if (added)
    {
      t.tables.push_back(MakeTintTable(colour, tint));
    }
    t.ofObject[i] = it->second;
  }
  MakeTintBytes(scene, t);
  return t;
}

// A drawn pixel's entry in TintTables::ofObject and bytesOfObject (the block's is last).
std::size_t TintSlot(const Frame& frame, const TintTables& tints, std::size_t p)
{
  return frame.object[p] == kBlockObject ? tints.ofObject.size() - 1
                                         : static_cast<std::size_t>(frame.object[p]);
}

// A MIP/MinIP pixel's premultiplied colour: its grey looked up in its object's tint table, at
// the colour's alpha.
glm::dvec4 TintedPixel(const Frame& frame,
                       const Scene& scene,
                       const TintTables& tints,
                       std::size_t p,
                       double window,
                       double level)
{
  const std::size_t object = TintSlot(frame, tints, p);
  const double alpha = TintAlpha(scene, object);
  const double grey = PixelGrey(frame, p, window, level);
  const std::size_t level8 = Byte(grey);
  const glm::dvec3 colour = tints.tables[tints.ofObject[object]][level8];
  if (OnHatch(frame, p))
  {
    // The stripe goes halfway to white, or to black where the tinted grey is light, as the
    // grey does (MarginHatchGrey).
    return glm::dvec4(
      (grey < 0.5 ? colour + 0.5 * (glm::dvec3(1.0) - colour) : 0.5 * colour) * alpha, alpha);
  }
  return glm::dvec4(colour * alpha, alpha);
}

// A drawn pixel's four bytes: its composited colour, or its grey tinted (from the tables off the
// hatch).
void PixelBytes(const Frame& frame,
                const Scene& scene,
                const TintTables& tints,
                std::size_t p,
                double window,
                double level,
                std::uint8_t* out)
{
  if (frame.rgba.empty() && !OnHatch(frame, p))
  {
    const TintTables::Bytes& bytes = tints.bytes[tints.bytesOfObject[TintSlot(frame, tints, p)]];
    std::memcpy(out, bytes[Byte(PixelGrey(frame, p, window, level))].data(), 4);
    return;
  }
  const glm::dvec4 c = !frame.rgba.empty() ? glm::dvec4(frame.rgba[p]) // already premultiplied
                                           : TintedPixel(frame, scene, tints, p, window, level);
  for (int k = 0; k < 4; ++k)
  {
    out[k] = Byte(c[k]);
  }
}
} // namespace

void ToRgba8(const Frame& frame,
             const Scene& scene,
             double window,
             double level,
             std::vector<std::uint8_t>& rgba,
             double tint)
{
  rgba.resize(frame.value.size() * 4);
  const TintTables tints = frame.rgba.empty() ? MakeTintTables(scene, tint) : TintTables{};
  // In parallel over fixed bands of rows, each writing only its own pixels: a window's frame
  // is converted at every render, and one thread would take longer than blending it.
  const std::size_t pixels = frame.value.size();
  const std::size_t bands = std::min<std::size_t>(64, std::max<std::size_t>(1, pixels / 4096));
  ParallelFor(bands,
              [&](std::size_t b)
              {
                const std::size_t begin = b * pixels / bands;
                const std::size_t end = (b + 1) * pixels / bands;
                std::fill(rgba.begin() + static_cast<std::ptrdiff_t>(4 * begin),
                          rgba.begin() + static_cast<std::ptrdiff_t>(4 * end),
                          std::uint8_t{ 0 });
                for (std::size_t p = begin; p < end; ++p)
                {
                  if (frame.object[p] != kNoObject)
                  {
                    PixelBytes(frame, scene, tints, p, window, level, &rgba[4 * p]);
                  }
                }
              });
}

} // namespace segrc
