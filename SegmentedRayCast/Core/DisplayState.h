#pragma once
/// @file DisplayState.h
/// @brief Everything the user sets about how a study is drawn, as one value: what the logic
/// owns, what the programs, the panel and the mapper read, checked in one place.

#include <cstddef>
#include <map>
#include <optional>
#include <string>

#include "TransferFunction.h"
#include "segrc_core_export.h"

namespace segrc
{

struct Grid;

/// Superficial: each ray samples only the span of its nearest sphere (a shell of image data at
/// the object's surface). Deep: from the owning object's front to its back, through the object.
/// Block: through the whole image block, objects or not (the paper's comparison: what a plain
/// volume renderer shows, with the same camera, step and compositing).
enum class RenderMode
{
  Superficial,
  Deep,
  Block
};

/// How samples along a ray combine: maximum or minimum intensity, or front-to-back alpha
/// compositing through each object's transfer function.
enum class Compositing
{
  MaximumIntensity,
  MinimumIntensity,
  Alpha
};

/// How MIP and MinIP look along a ray. Step: samples at the multiples of the sample step.
/// Exact: the true maximum (minimum) of the trilinear interpolant over the span, found cell by
/// cell (no step, no sample phase, no moire). Alpha compositing always steps.
enum class Sampling
{
  Step,
  Exact
};

/// Which samples of a deep ray count. Span: every sample from the owner's front to its back,
/// as the paper casts them (a concave or branching object's gaps included). Gated: only samples
/// inside the owner grown by its margin: samples whose nearest voxel is the object's, or has its
/// centre inside one of the object's dilated spheres (for a tube, its points' spheres at its
/// factor). A ray none of whose samples is inside takes one sample at its front, inside the
/// owner's nearest sphere.
enum class DeepRays
{
  Span,
  Gated
};

/// The limits every way in (options, sliders, keys, scripts) is held to (docs/UserGuide.md).
struct DisplayLimits
{
  static constexpr double kMaxLabelMarginMm = 1000.0; ///< margins are 0 ..this
  static constexpr double kMaxTubeFactor = 100.0;     ///< factors are above 0 and at most this
  static constexpr double kMaxSampleStepMm = 1000.0;  ///< 0 (automatic) or up to this
  /// A step below this fraction of the smallest voxel spacing would take hours a frame.
  static constexpr double kMinStepPerSpacing = 0.01;
  static constexpr double kMinWindow = 1e-6;
  /// What the window's sliders span: the useful part of the allowed ranges.
  static constexpr double kSliderMarginMm = 10.0;
  static constexpr double kSliderFactorLow = 0.5;
  static constexpr double kSliderFactorHigh = 4.0;
};

/// What one object draws with instead of the frame's values; an empty optional means "the
/// frame's". The margin applies to label objects, the factor to tubes.
struct ObjectDisplay
{
  std::optional<double> labelMarginMm;
  std::optional<double> tubeFactor;
  std::optional<TransferFunction> transfer;
  bool operator==(const ObjectDisplay& o) const;
  bool operator!=(const ObjectDisplay& o) const { return !(*this == o); }
};

/// The parts of a DisplayState, as bits: what a change changed.
enum DisplayField : unsigned
{
  kModeField = 1u << 0,
  kCompositingField = 1u << 1,
  kSamplingField = 1u << 2,
  kMarginField = 1u << 3,
  kTubeFactorField = 1u << 4,
  kWindowLevelField = 1u << 5,
  kTransferField = 1u << 6,  ///< the preset
  kOverridesField = 1u << 7, ///< any object's own values
  kDeepRaysField = 1u << 8,
  kDepthCueField = 1u << 9,
  kTintField = 1u << 10,
  kShowMarginField = 1u << 11,
};

/// @brief How a study is drawn: mode, compositing, sampling, dilation, grey mapping and transfer
/// functions, with per-object overrides. A plain value: compare it, copy it, diff it.
struct SEGRC_CORE_EXPORT DisplayState
{
  RenderMode mode = RenderMode::Deep;
  Compositing compositing = Compositing::MaximumIntensity;
  /// Distance between samples along a ray (mm); 0 means half the image's smallest spacing.
  double sampleStepMm = 0.0;
  /// MIP and MinIP: stepped or exact (kSamplingField, with the step).
  Sampling sampling = Sampling::Exact;
  /// Deep mode: span or gated rays (kDeepRaysField).
  DeepRays deepRays = DeepRays::Span;
  /// MIP/MinIP: dim each pixel by the depth of its sample within its object (Frame::depthCued),
  /// so that the far side of an object reads as farther (kDepthCueField).
  bool depthCue = false;
  /// Dilation: added to every label sphere's radius (mm) ...
  double labelMarginMm = 0.0;
  /// ... and multiplying every tube radius.
  double tubeFactor = 1.0;
  /// Grey mapping of MIP/MinIP values: level - window/2 is black, level + window/2 white.
  double window = 1.0;
  double level = 0.5;
  /// MIP/MinIP: how strongly the grey takes each object's colour, 0 (grey) to 1 (the colour
  /// itself where the grey is as light as it), keeping the grey's lightness (TintGrey;
  /// kTintField).
  double tint = 1.0;
  /// MIP/MinIP: mark the pixels whose sample lies in the margin shell of a dilated object
  /// (outside its own voxels, or a tube's own radius), hatched in the grey mappings
  /// (Frame::margin; kShowMarginField). Alpha compositing marks nothing.
  bool showMargin = false;
  /// The transfer function preset (TransferFunctionPresetNames) of objects without their own,
  /// spread over the window (level - window/2 .. level + window/2).
  std::string transferPreset = "ramp";
  /// Per scene object index.
  std::map<std::size_t, ObjectDisplay> objects;

  /// Throws segrc::Error naming the field, its value and the allowed range when anything is out
  /// of the limits. With a grid, the sample step is also held to a hundredth of its spacing.
  void Validate(const Grid* grid = nullptr) const;

  /// The margin (mm) or factor an object draws with: its own, else the frame's.
  double LabelMarginOf(std::size_t object) const;
  double TubeFactorOf(std::size_t object) const;
  /// The object's own transfer function, or nullptr (then the preset in its colour).
  const TransferFunction* TransferOf(std::size_t object) const;

  bool operator==(const DisplayState& o) const { return Changes(o) == 0; }
  bool operator!=(const DisplayState& o) const { return Changes(o) != 0; }
  /// The fields (DisplayField bits) in which `other` differs from this.
  unsigned Changes(const DisplayState& other) const;
};

/// The names programs and scripts use ("superficial", "deep", "block"; "mip", "minip", "alpha"),
/// and the short ones the panel shows ("MIP", "MinIP", "alpha").
SEGRC_CORE_EXPORT const char* ModeName(RenderMode mode);
SEGRC_CORE_EXPORT const char* CompositingName(Compositing compositing);
/// "step", "exact".
SEGRC_CORE_EXPORT const char* SamplingName(Sampling sampling);
/// "span", "gated".
SEGRC_CORE_EXPORT const char* DeepRaysName(DeepRays rays);
SEGRC_CORE_EXPORT DeepRays ParseDeepRays(const std::string& name, const std::string& what);
SEGRC_CORE_EXPORT Sampling ParseSampling(const std::string& name, const std::string& what);
SEGRC_CORE_EXPORT const char* CompositingLabel(Compositing compositing);
/// Parses a name as above; throws segrc::Error listing the names otherwise. `what` names the
/// option or field in the message ("--mode").
SEGRC_CORE_EXPORT RenderMode ParseMode(const std::string& name, const std::string& what);
SEGRC_CORE_EXPORT Compositing ParseCompositing(const std::string& name, const std::string& what);
/// The next mode in the panel's cycle: deep -> superficial -> block -> deep.
SEGRC_CORE_EXPORT RenderMode NextMode(RenderMode mode);
/// The next compositing in the panel's cycle: MIP -> MinIP -> alpha -> MIP.
SEGRC_CORE_EXPORT Compositing NextCompositing(Compositing compositing);
/// The panel's mode line: "deep | MIP exact | margin 0.0 mm | tubes x1.0" (the sampling is
/// named for MIP and MinIP only; gated deep rays show as "deep gated", a depth cue as "MIP
/// exact depth-cued", a marked margin shell as "margin 3.0 mm hatched").
SEGRC_CORE_EXPORT std::string FormatPanelLine(const DisplayState& state);

} // namespace segrc
