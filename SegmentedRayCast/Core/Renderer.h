#pragma once
/// @file Renderer.h
/// @brief One frame of segmented ray casting: the spheres of the drawn objects go into the
/// modified z-buffer, then rays are cast only through the pixels it marks.

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "Camera.h"
#include "CoarseSpheres.h"
#include "DeepGate.h"
#include "DepthBuffers.h"
#include "DisplayState.h"
#include "Scene.h"
#include "Tint.h"
#include "segrc_core_export.h"

namespace segrc
{

/// Frame::object's values for pixels no object owns: nothing drawn there, or (block mode) the
/// image block drawn there.
constexpr std::int32_t kNoObject = -1;
constexpr std::int32_t kBlockObject = -2;

/// A camera and a display state together, for a single frame (segrc::Render). Interactive views
/// keep the two apart and call FrameRenderer::Render, which copies neither.
struct RenderSettings
{
  Camera camera;
  DisplayState display;
  /// Optional, for composing with opaque geometry drawn first (surfaces, slices): per pixel
  /// (row 0 at the bottom), the view depth in mm of what is already there. Spheres and samples
  /// behind it are left out, as if the far clipping plane bent around the geometry. Not owned.
  const std::vector<float>* opaqueDepth = nullptr;
};

/// What a frame cost: counts and milliseconds per phase, and the memory of its buffers.
struct FrameStats
{
  std::size_t spheres = 0;
  std::size_t markedPixels = 0;
  std::size_t samples = 0;
  std::size_t footprintPixels = 0; ///< the z-buffer's work (DepthBuffers::footprintPixels)
  /// The drawn pixels' spans summed (mm along their rays, before the block and opaque depth cut
  /// them): what a fresh cast of this z-buffer would walk, reused pixels included. Block mode: 0.
  double spanMm = 0.0;
  double gatherMs = 0.0;
  double rasterMs = 0.0;
  double castMs = 0.0;
  std::size_t bufferBytes = 0; ///< the z-buffers plus this frame's outputs
  std::size_t gateBytes = 0;   ///< gated deep rays: the objects' gates (DeepGates), kept
  std::size_t coarseBytes = 0; ///< coarse spheres: the cells (CoarseBoundary), kept
  /// Margin reuse (FrameRenderer::SetMarginReuse): drawn pixels whose extreme was kept from the
  /// frame before (only their spans' new ends were cast), and drawn pixels cast afresh. Without
  /// reuse every drawn pixel is cast afresh.
  std::size_t reusedPixels = 0;
  std::size_t freshPixels = 0;
  /// Stepped MIP and MinIP with brick skipping (FrameRenderer::SetBrickSkipping): whether every
  /// row's rays walked the bricks (else every 16th: on the frame before, walking them cost more
  /// than the samples it left out), and the bricks they walked.
  bool bricksEverywhere = false;
  std::size_t bricksWalked = 0;
};

/// @brief A rendered frame, row-major with row 0 at the bottom (VTK display order).
///
/// value: the MIP/MinIP value (0 where nothing is drawn). A pixel is drawn only where its owner's
/// span meets the block of voxel centres, and its value comes from that part of the span: samples
/// lie at the multiples of the step along each ray, or at the span's middle when it holds none.
/// rgba: alpha
/// compositing's colour with premultiplied alpha (as it was accumulated), empty for MIP/MinIP;
/// viewDepth: view depth (mm along the direction of projection, not ray t) of the owning object's
/// front (in block mode, of the block), +infinity where nothing is drawn; object: scene object
/// index, kNoObject, or kBlockObject where block mode drew the image block; point: its point id.
struct Frame
{
  int width = 0;
  int height = 0;
  std::vector<float> value;
  std::vector<glm::vec4> rgba;
  std::vector<float> viewDepth;
  /// MIP/MinIP: the view depth of the sample that gave the value (the nearest of equal ones);
  /// +infinity where nothing is drawn; empty for alpha compositing.
  std::vector<float> sampleDepth;
  /// DisplayState::depthCue: the grey mappings dim each pixel by where its sample lies in its
  /// object's range of sample depths in this frame: cueRange[cueSlot[object]], per scene object
  /// and then the block; the tubes of one vessel tree share their root's slot.
  bool depthCued = false;
  std::vector<Interval> cueRange;
  std::vector<std::size_t> cueSlot;
  std::vector<std::int32_t> object;
  std::vector<std::uint32_t> point;
  /// DisplayState::showMargin (MIP/MinIP): one byte per pixel, 1 where the pixel's sample lies
  /// in its dilated object's margin shell (FindMarginPixels, MarginPixels.h), drawn hatched by
  /// ToGrey8 and ToRgba8; empty otherwise.
  std::vector<std::uint8_t> margin;
  FrameStats stats;

  std::size_t Index(int x, int y) const
  {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  }
};

/// How much a depth-cued pixel dims at the far end of its object's depth range (0.6: to 40%).
constexpr double kDepthCueStrength = 0.6;

/// The factor a pixel's grey is multiplied by (1 unless the frame is depth-cued): 1 at its
/// object's (its vessel tree's) nearest sample depth down to 1 - kDepthCueStrength at its
/// farthest.
SEGRC_CORE_EXPORT double DepthCueFactor(const Frame& frame, std::size_t pixel);

/// Marks a MIP/MinIP frame as depth-cued and finds its objects' ranges of sample depths
/// (Frame::cueRange, Frame::cueSlot) from its ids and sample depths: what FrameRenderer does last
/// when DisplayState::depthCue is on, and what a composed frame of a split study does once its
/// pixels are complete.
SEGRC_CORE_EXPORT void FindDepthCueRanges(const Scene& scene, Frame& frame);

/// Half the image's smallest spacing: the default sample step.
SEGRC_CORE_EXPORT double DefaultSampleStep(const Volume& image);

namespace phase
{
struct RowBand; // the cast phase's unit of work (RayCasting.h, private to the core)
}
namespace raycast
{
struct BrickYield; // what walking the bricks did (RayCasting.h)
}

/// @brief Renders frames, keeping its z-buffers and its frame from one call to the next, so an
/// interactive view pays no allocation (and no page faults) per frame.
class SEGRC_CORE_EXPORT FrameRenderer
{
public:
  /// Renders one frame, in parallel over fixed bands of rows; the frame is bit-identical on any
  /// thread count. The reference stays valid until the next call. Throws segrc::Error for a bad
  /// camera or display state (DisplayState::Validate with the image's grid: a sample step of at
  /// least a hundredth of its smallest spacing). `opaqueDepth` as RenderSettings::opaqueDepth.
  const Frame& Render(const Scene& scene,
                      const Camera& camera,
                      const DisplayState& display,
                      const std::vector<float>* opaqueDepth = nullptr);
  /// The last frame rendered (empty before the first).
  const Frame& LastFrame() const { return frame_; }
  /// Reserves the per-pixel buffers (the z-buffers, the frame's MIP outputs and ids, and what
  /// margin reuse keeps) for frames of up to width x height pixels: frames whose size changes
  /// within that (a frame budget's grids as k changes) then take no new memory. Without it
  /// each larger frame reallocated them, and the first touch of new memory costs page faults:
  /// on this project's 2-core virtual machine a UNC network's z-buffer took 27-61 ms instead of
  /// 10 in the two frames after each growth. Reserved memory costs nothing until a frame that
  /// large touches it: then 72 bytes a pixel, what such a frame takes anyway.
  void Reserve(int width, int height);
  /// Whether stepped MIP and MinIP rays step over bricks that cannot change them (on by
  /// default). The frame is bit-identical either way; only its sample count and time differ.
  /// Off is for the tests and the benchmark that show this. On, walking the bricks is judged on
  /// each frame: when it cost more than the samples it left out (noisy tissue, where a brick's
  /// largest value is rarely below the ray's), the next frame walks them on every 16th row only,
  /// which measures again whether it pays.
  void SetBrickSkipping(bool on) { brickSkipping_ = on; }
  /// Whether large label spheres are scanned only where they can be nearest (RasterizeSpheres'
  /// capCulling; on by default). The frame is bit-identical either way.
  void SetCapCulling(bool on) { capCulling_ = on; }
  /// The most memory gated deep rays' gates may take together (DeepGates::SetBudget).
  void SetGateBudget(std::size_t bytes) { gates_.SetBudget(bytes); }
  /// Margin reuse, off by default (for interactive frames only): when the only change since
  /// this renderer's previous frame is that label margins grew (the global one and each
  /// object's own, none shrinking), with the same Scene object and spheres, camera (so the same
  /// grid size), opaque depth and everything else in the display state, and that frame and this
  /// one are MIP or MinIP in superficial mode or deep mode with span rays, a pixel whose owner
  /// (and in superficial mode front sphere) is unchanged and whose new span holds its old one
  /// casts only the span's two new ends and combines them with the extreme it kept. Exact
  /// sampling takes the ends' exact extremes; stepped sampling their samples, which are anchored
  /// to the ray (a span that held no step, sampled at its middle, is cast afresh). Every
  /// other pixel, and every frame after any other change (a shrinking margin included), is cast
  /// afresh. Frames then match fresh ones in ids and view depths, with values within rounding
  /// (1e-5 relative; stepped: the same samples) and sample depths where the extreme's place is
  /// not a tie within it.
  /// Memory kept: 24 bytes per pixel (the previous fronts and backs, and each pixel's extreme
  /// as a double; the previous sample depths and ids are the frame's own), plus 4 with opaque
  /// depth (its copy), plus the previous frame's spheres. Off, frames are cast by the same code
  /// as ever.
  void SetMarginReuse(bool on) { marginReuse_ = on; }
  /// Coarse spheres, off by default (for moving frames only): in deep mode, label objects are
  /// drawn from the spheres of their boundary voxels' 2x2x2 cells (CoarseSpheres.h), about a
  /// quarter as many, or at large margins of 4x4x4 cells (CoarseCellSize), and tubes from runs
  /// of their points, each sphere holding those it stands for. The frame draws every pixel the
  /// voxels would and more: beyond the objects' dilated surfaces by half a voxel diagonal, or
  /// by up to a quarter of the dilated radius when that is more (kCoarseReach); its ids are the
  /// scene's (a cell's first boundary voxel, a run's middle point). Superficial frames ignore
  /// it (a cell's chord is not a voxel's). Memory: 12 bytes per cell (of each size drawn,
  /// built once per scene, its Serial()) and per tube run (found again when a factor changes).
  void SetCoarseSpheres(bool on) { coarseSpheres_ = on; }

private:
  // The phases of Render after validate and reset (RayCasting.h lists them all).
  void ZBuffer(const Scene& scene,
               const Camera& camera,
               const DisplayState& display,
               const float* opaqueDepth);
  void Cast(const Scene& scene,
            const Camera& camera,
            const DisplayState& display,
            double step,
            const std::vector<phase::RowBand>& bands);
  void Finish(const Scene& scene, const DisplayState& display);
  // The cells of this frame's size (CoarseCellSize) and the runs of its tube factors, each
  // built when first asked for on a scene.
  const CoarseBoundary& CoarseSpheresFor(const Scene& scene, const DisplayState& display);
  // Whether the next frame's rays walk the bricks on every row, from what walking them did on
  // the rays that did in this one.
  // `walks`: this frame's stepped MIP or MinIP rays could walk them.
  void JudgeBricks(bool walks, const std::vector<raycast::BrickYield>& yields);
  // Margin reuse: whether this frame may reuse the previous one (before and after the z-buffer),
  // its cast, and what the next frame needs from this one.
  bool MarginsOnlyGrew(const Scene& scene,
                       const Camera& camera,
                       const DisplayState& display,
                       const std::vector<float>* opaqueDepth) const;
  bool SpheresOnlyGrew() const;
  void CastReusing(const Scene& scene,
                   const Camera& camera,
                   const DisplayState& display,
                   double step,
                   const std::vector<phase::RowBand>& bands,
                   bool reuse);
  void Remember(const Scene& scene,
                const Camera& camera,
                const DisplayState& display,
                const std::vector<float>* opaqueDepth);

  // What margin reuse keeps of the previous frame (valid only while `previousValid_`).
  struct Previous
  {
    const Scene* scene = nullptr;
    std::uint64_t serial = 0;
    Camera camera;
    DisplayState display;
    bool opaque = false;
    std::vector<float> opaqueDepth;
    std::vector<Sphere> spheres;
    std::vector<double> frontT;
    std::vector<double> backT;
    std::vector<double> extreme; // per pixel, the exact extreme before rounding to a float
  };

  bool brickSkipping_ = true;
  bool bricksPay_ = true; // the last frame's rays that walked the bricks gained by it
  bool capCulling_ = true;
  bool marginReuse_ = false;
  bool coarseSpheres_ = false;
  CoarseBoundary coarse_[2]; // 2x2x2 and 4x4x4 cells, each built when first drawn
  CoarseRuns coarseRuns_;
  bool previousValid_ = false;
  Previous previous_;
  std::vector<Sphere> spheres_;
  DepthBuffers buffers_;
  DeepGates gates_;
  Frame frame_;
};

/// One frame with fresh buffers (FrameRenderer::Render for a single frame).
SEGRC_CORE_EXPORT Frame Render(const Scene& scene, const RenderSettings& settings);

/// What is under a pixel, straight from the buffers (constant time).
struct PickResult
{
  bool hit = false;
  std::int32_t object = -1;
  std::uint32_t point = 0; ///< voxel linear index (labels) or point index in the tube
  glm::dvec3 world{ 0.0 }; ///< where the pixel's ray enters the owning object (LPS mm)
  double viewDepth = 0.0;  ///< view depth of that point (mm)
  /// MIP/MinIP: where the pixel's value was found along its ray (LPS mm) and its view depth;
  /// hasSample is false for alpha compositing.
  bool hasSample = false;
  glm::dvec3 sampleWorld{ 0.0 };
  double sampleDepth = 0.0;
};
SEGRC_CORE_EXPORT PickResult Pick(const Frame& frame, const Camera& camera, int x, int y);

/// Window/level to 8-bit grey (one byte per pixel): level - window/2 maps to 0, level + window/2
/// to 255. For alpha-composited frames the grey is the luminance of the colour over black.
SEGRC_CORE_EXPORT std::vector<std::uint8_t> ToGrey8(const Frame& frame,
                                                    double window,
                                                    double level);
/// Window/level to 8-bit RGBA with premultiplied alpha, ready to lay over anything with
/// "src + (1 - src.a) dst": MIP/MinIP grey tinted (TintGrey, at `tint`, DisplayState::tint) with
/// the owning object's colour at that colour's alpha (grey for the block); alpha compositing's
/// colour and opacity. Undrawn pixels are (0, 0, 0, 0). At tint 0 an opaque object's RGB is
/// exactly ToGrey8's grey.
SEGRC_CORE_EXPORT std::vector<std::uint8_t> ToRgba8(const Frame& frame,
                                                    const Scene& scene,
                                                    double window,
                                                    double level,
                                                    double tint = kDefaultTint);
/// The same into `rgba`, which keeps its capacity: an interactive view allocates nothing per frame.
SEGRC_CORE_EXPORT void ToRgba8(const Frame& frame,
                               const Scene& scene,
                               double window,
                               double level,
                               std::vector<std::uint8_t>& rgba,
                               double tint = kDefaultTint);

} // namespace segrc
