#pragma once
/// @file PieceRendering.h
/// @brief Frames of a study split over processes (MPI ranks, ParaView's pieces), each holding
/// a slab of slices: every rank ends with the frame one process would render, composed pixel
/// by pixel through a few elementwise all-reductions.
///
/// Spheres are geometry only: a rank draws the spheres of the boundary voxels and tube points
/// that lie in its own slices, and samples the image only inside its own slices. So a piece
/// needs one ghost slice on each side (for the boundary test at its faces and the trilinear
/// cells between slabs), whatever the margin or tube factor: the ghost does not grow with
/// dilation.
///
/// A frame, in passes (each ends in all-reductions over the pixels):
/// 1. fronts: each rank's nearest sphere per pixel; the minimum entry t, then among the ranks
///    at that t the smallest (object, point): the single process's tie rule. The winner's exit
///    goes along (superficial: the span's end).
/// 2. deep backs: each rank extends the global owner's back over its own spheres of that object;
///    the maximum.
/// 3. samples: each rank's MIP (MinIP) over the part of the owner's span inside its slices, on
///    the same samples (the multiples of the step along the ray); the maximum (minimum), then
///    the nearest t among equal values.
///    Alpha compositing: each rank composites, front to back, the samples of pass 3 whose
///    whole-grid k lies in its own slices (a sample on the plane between two slabs belongs to
///    the upper one, so each sample is taken once), giving premultiplied RGBA and the ray t of
///    its first sample per drawn pixel. A slab is convex, so a rank's samples along a ray are
///    one run: an all-gather of those five floats, then every rank sorts the runs by t and
///    composes them with "over".
/// Block mode has no spheres: every rank finds the same spans, and only pass 3 is exchanged.

#include <cstdint>
#include <memory>
#include <vector>

#include "Camera.h"
#include "DeepGate.h"
#include "DepthBuffers.h"
#include "DisplayState.h"
#include "Grid.h"
#include "LabelMap.h"
#include "Renderer.h"
#include "Scene.h"
#include "VesselTree.h"
#include "Volume.h"
#include "segrc_core_export.h"

namespace segrc
{

/// One rank's slab of the whole grid: the slices it owns and the piece it holds (owned slices
/// plus up to one ghost slice each side).
struct SEGRC_CORE_EXPORT Slab
{
  Grid whole;
  int ownedBegin = 0; ///< first owned slice (whole grid's k)
  int ownedEnd = 0;   ///< one past the last owned slice
  int pieceBegin = 0; ///< first slice of the piece (ownedBegin - 1, or 0)
  int pieceEnd = 0;   ///< one past the piece's last slice (ownedEnd + 1, or the slice count)

  /// Rank `rank` of `ranks` owns slices [k * rank / ranks, k * (rank + 1) / ranks). Throws
  /// segrc::Error when there are more ranks than slices.
  static Slab Split(const Grid& whole, int rank, int ranks);
  /// Slices [begin, end) alone, no ghosts (what PieceOf then cuts out of a whole buffer).
  static Slab Slices(const Grid& whole, int begin, int end);
  /// The grid of the piece's slices (origin moved to its first slice).
  Grid PieceGrid() const;
  /// The piece's part of a whole-grid buffer starts this many voxels in.
  std::size_t PieceOffset() const;
};

/// Copies of the piece's slices of a whole image or label map (what a rank keeps when it has
/// read the whole file; a reader that reads only its slices makes the same).
SEGRC_CORE_EXPORT Volume PieceOf(const Volume& whole, const Slab& slab);
SEGRC_CORE_EXPORT LabelMap PieceOf(const LabelMap& whole, const Slab& slab);

/// A rank's scene: its piece of the image and of the label map (both on Slab::PieceGrid()),
/// the label objects of the whole study (the same list on every rank, so object indices agree),
/// and the whole vessel tree (tubes are drawn by the rank that holds each point).
SEGRC_CORE_EXPORT Scene MakePieceScene(const Slab& slab,
                                       Volume pieceImage,
                                       const LabelMap& pieceLabels,
                                       const std::vector<LabelObject>& objects,
                                       VesselTree tree);

/// The part of a vessel tree a rank needs: every tube keeps its id, parent, name and colour (the
/// tree's structure, which hiding a subtree follows), but only a tube with a point whose sphere
/// at `factor` times its radius reaches the piece's slices keeps its points, all of them, so that
/// point ids stay the whole tree's. A rank draws the spheres whose centres lie in its own slices,
/// so any factor draws the same; a gated frame's tube gate needs the points within its factor,
/// which `factor` must cover. Build the piece's scene with TreeValidation::partial.
SEGRC_CORE_EXPORT VesselTree TubesOfPiece(const VesselTree& whole, const Slab& slab, double factor);

/// What the ranks share: elementwise all-reductions, each rank's vector replaced by the
/// reduction over all ranks. Every rank calls them in the same order (MPI's collectives).
class SEGRC_CORE_EXPORT PixelExchange
{
public:
  virtual ~PixelExchange() = default;
  virtual void AllMin(std::vector<double>& values) = 0;
  virtual void AllMax(std::vector<double>& values) = 0;
  virtual void AllMin(std::vector<float>& values) = 0;
  virtual void AllMax(std::vector<float>& values) = 0;
  virtual void AllMin(std::vector<std::uint64_t>& values) = 0;
  /// Every rank's `mine` (the same length on every rank) laid end to end in rank order:
  /// `all` holds Ranks() * mine.size() values, rank r's from r * mine.size() on.
  virtual void AllGather(const std::vector<float>& mine, std::vector<float>& all) = 0;
  /// This rank and how many there are (what a window that shows the frame splits its pixels by).
  virtual int Rank() const = 0;
  virtual int Ranks() const = 0;
};

/// @brief Renders one rank's part of a frame and composes it with the others' through a
/// PixelExchange. Every rank gets the whole frame; its stats count this rank's own work.
/// Superficial, deep and block modes with MIP or MinIP, stepped or exact, dilation, hidden
/// objects and subtrees, depth cue and opaque depth, alpha compositing and gated deep rays
/// behave as in FrameRenderer (alpha: within one 8-bit level, since a rank cannot stop its ray
/// at the opacity that the ranks in front of it reach; see docs/Design.md). Refused
/// (segrc::Error): a bad camera and a display state out of its limits, with the sample step
/// held to the piece's spacing, as FrameRenderer holds it.
///
/// Gated deep rays: a rank's gate must see the labels beyond its slab by the sphere radius plus
/// the margin (with the gates' headroom), more than its one ghost slice. The ranks all-gather
/// the first and last slices of their slabs (4 bytes a voxel), and each keeps the labels of its
/// slab widened by those slices (2 bytes a voxel, 1 more for an empty image the gates' scene
/// needs), rebuilt only when the piece or the slices needed change.
class SEGRC_CORE_EXPORT PieceRenderer
{
public:
  const Frame& Render(const Scene& piece,
                      const Slab& slab,
                      const Camera& camera,
                      const DisplayState& display,
                      PixelExchange& exchange,
                      const std::vector<float>* opaqueDepth = nullptr);
  /// Bytes this renderer keeps beyond the frame: buffers and what the exchange sends.
  std::size_t MemoryBytes() const;

private:
  // The phases of Render after validate and reset (RayCasting.h lists them all), and the
  // exchanges that make a rank's part of a frame the whole frame's.
  void ZBuffer(const Scene& piece,
               const Slab& slab,
               const Camera& camera,
               const DisplayState& display,
               const float* opaqueDepth,
               PixelExchange& exchange);
  void ExchangeFronts(PixelExchange& exchange);
  void ExchangeDeepBacks(const Camera& camera,
                         const Scene& piece,
                         const float* opaqueDepth,
                         PixelExchange& exchange);
  void Cast(const Scene& piece,
            const Slab& slab,
            const Camera& camera,
            const DisplayState& display,
            double step,
            const std::vector<phase::RowBand>& bands,
            PixelExchange& exchange);
  void StartSamples(Compositing compositing);
  void ExchangeSamples(bool maximum, PixelExchange& exchange);
  void TakeSamples(bool alpha);
  void ComposeAlpha(PixelExchange& exchange);
  void PrepareGates(const Scene& piece,
                    const Slab& slab,
                    const DisplayState& display,
                    PixelExchange& exchange);
  void GatherGateLabels(const Scene& piece, const Slab& slab, int slices, PixelExchange& exchange);
  void ExchangeFallbacks(bool maximum, PixelExchange& exchange);
  void Finish(const Scene& piece, const DisplayState& display);

  std::vector<Sphere> spheres_;
  DepthBuffers buffers_;
  std::vector<double> reduceT_;
  std::vector<std::uint64_t> reduceKey_;
  std::vector<float> reduceValue_;
  std::vector<double> depthPerT_; // view depth per unit of ray t, per pixel
  std::vector<float> runs_;       // alpha: this rank's (t, rgba) per drawn pixel
  std::vector<float> gathered_;   // alpha: every rank's runs_, in rank order
  // Gated deep rays: the scene of the labels around the slab (nullptr: no labels), the slices
  // it reaches past the slab each side, its first slice, the piece it was gathered for; the
  // gates; per pixel, the ray t of the span's start and its sample, which a ray takes when no
  // rank took a sample inside the owner.
  std::unique_ptr<Scene> gateScene_;
  int gateSlices_ = -1;
  int gateBegin_ = 0;
  const void* gateSource_ = nullptr;
  DeepGates gates_;
  std::vector<double> fallbackT_;
  std::vector<float> fallback_;

  Frame frame_;
};

} // namespace segrc
