#include "DisplayState.h"

#include <cmath>
#include <sstream>

#include "Error.h"
#include "Grid.h"
#include "TransferFunctionPresets.h"

namespace segrc
{

bool ObjectDisplay::operator==(const ObjectDisplay& o) const
{
  return labelMarginMm == o.labelMarginMm && tubeFactor == o.tubeFactor && transfer == o.transfer;
}

namespace
{
using Limits = DisplayLimits;

// The two checks every dilation passes, for the frame's value and each object's own.
void CheckMargin(double mm, const std::string& what)
{
  if (!(mm >= 0.0 && mm <= Limits::kMaxLabelMarginMm))
  {
    throw Error(what + " must be 0 to " + FormatNumber(Limits::kMaxLabelMarginMm) + " mm, not " +
                FormatNumber(mm));
  }
}

void CheckFactor(double factor, const std::string& what)
{
  if (!(factor > 0.0 && factor <= Limits::kMaxTubeFactor))
  {
    throw Error(what + " must be above 0 and at most " + FormatNumber(Limits::kMaxTubeFactor) +
                ", not " + FormatNumber(factor));
  }
}

void CheckTransfer(const TransferFunction& tf, const std::string& what)
{
  for (const TransferFunction::Node& n : tf.Nodes())
  {
    const float sum = n.intensity + n.rgba.r + n.rgba.g + n.rgba.b + n.rgba.a;
    if (!std::isfinite(sum) || n.rgba.a < 0.0f)
    {
      throw Error(what + ": every node needs finite numbers and an opacity of at least 0");
    }
  }
}
} // namespace

void DisplayState::Validate(const Grid* grid) const
{
  CheckMargin(labelMarginMm, "the label margin");
  CheckFactor(tubeFactor, "the tube factor");
  if (!(tint >= 0.0 && tint <= 1.0))
  {
    throw Error("the tint must be 0 (grey) to 1, not " + FormatNumber(tint));
  }
  if (!(sampleStepMm >= 0.0 && sampleStepMm <= Limits::kMaxSampleStepMm))
  {
    throw Error("the sample step must be 0 (automatic) to " +
                FormatNumber(Limits::kMaxSampleStepMm) + " mm, not " + FormatNumber(sampleStepMm));
  }
  if (grid && sampleStepMm > 0.0 &&
      sampleStepMm < Limits::kMinStepPerSpacing * grid->SmallestSpacing())
  {
    throw Error("the sample step " + FormatNumber(sampleStepMm) +
                " mm is below a hundredth of the smallest voxel spacing (" +
                FormatNumber(grid->SmallestSpacing()) + " mm); such frames would take hours");
  }
  if (!(window >= Limits::kMinWindow && std::isfinite(window)) || !std::isfinite(level))
  {
    throw Error("the window must be a positive width (at least " +
                FormatNumber(Limits::kMinWindow) + ") and the level a finite number, not " +
                FormatNumber(window) + " / " + FormatNumber(level));
  }
  if (!MakeTransferFunctionPreset(transferPreset, 0.0f, 1.0f, glm::vec3(1.0f)))
  {
    std::string names;
    for (const std::string& n : TransferFunctionPresetNames())
    {
      names += (names.empty() ? "" : ", ") + n;
    }
    throw Error("unknown transfer function \"" + transferPreset + "\" (" + names + ")");
  }
  for (const auto& [object, own] : objects)
  {
    const std::string what = "object " + std::to_string(object) + "'s ";
    if (own.labelMarginMm)
      CheckMargin(*own.labelMarginMm, what + "margin");
    if (own.tubeFactor)
      CheckFactor(*own.tubeFactor, what + "tube factor");
    if (own.transfer)
      CheckTransfer(*own.transfer, what + "transfer function");
  }
}

double DisplayState::LabelMarginOf(std::size_t object) const
{
  const auto it = objects.find(object);
  return it != objects.end() && it->second.labelMarginMm ? *it->second.labelMarginMm
                                                         : labelMarginMm;
}

double DisplayState::TubeFactorOf(std::size_t object) const
{
  const auto it = objects.find(object);
  return it != objects.end() && it->second.tubeFactor ? *it->second.tubeFactor : tubeFactor;
}

const TransferFunction* DisplayState::TransferOf(std::size_t object) const
{
  const auto it = objects.find(object);
  return it != objects.end() && it->second.transfer ? &*it->second.transfer : nullptr;
}

unsigned DisplayState::Changes(const DisplayState& o) const
{
  unsigned changed = 0;
  changed |= mode != o.mode ? kModeField : 0u;
  changed |= compositing != o.compositing ? kCompositingField : 0u;
  changed |= sampleStepMm != o.sampleStepMm || sampling != o.sampling ? kSamplingField : 0u;
  changed |= labelMarginMm != o.labelMarginMm ? kMarginField : 0u;
  changed |= tubeFactor != o.tubeFactor ? kTubeFactorField : 0u;
  changed |= window != o.window || level != o.level ? kWindowLevelField : 0u;
  changed |= transferPreset != o.transferPreset ? kTransferField : 0u;
  changed |= objects != o.objects ? kOverridesField : 0u;
  changed |= deepRays != o.deepRays ? kDeepRaysField : 0u;
  changed |= depthCue != o.depthCue ? kDepthCueField : 0u;
  changed |= tint != o.tint ? kTintField : 0u;
  changed |= showMargin != o.showMargin ? kShowMarginField : 0u;
  return changed;
}

const char* ModeName(RenderMode mode)
{
  switch (mode)
  {
    case RenderMode::Superficial:
      return "superficial";
    case RenderMode::Deep:
      return "deep";
    case RenderMode::Block:
      return "block";
  }
  return "deep";
}

RenderMode NextMode(RenderMode mode)
{
  switch (mode)
  {
    case RenderMode::Deep:
      return RenderMode::Superficial;
    case RenderMode::Superficial:
      return RenderMode::Block;
    case RenderMode::Block:
      return RenderMode::Deep;
  }
  return RenderMode::Deep;
}

namespace
{
// Each compositing's option name and panel label, in the panel's cycle order.
struct CompositingNames
{
  Compositing value;
  const char* name;
  const char* label;
};
constexpr CompositingNames kCompositings[] = {
  { Compositing::MaximumIntensity, "mip", "MIP" },
  { Compositing::MinimumIntensity, "minip", "MinIP" },
  { Compositing::Alpha, "alpha", "alpha" },
};
constexpr std::size_t kCompositingCount = sizeof(kCompositings) / sizeof(kCompositings[0]);

std::size_t IndexOf(Compositing compositing)
{
  std::size_t i = 0;
  while (i + 1 < kCompositingCount && kCompositings[i].value != compositing)
  {
    ++i;
  }
  return i;
}
} // namespace

const char* CompositingName(Compositing compositing)
{
  return kCompositings[IndexOf(compositing)].name;
}

const char* CompositingLabel(Compositing compositing)
{
  return kCompositings[IndexOf(compositing)].label;
}

RenderMode ParseMode(const std::string& name, const std::string& what)
{
  for (const RenderMode m : { RenderMode::Superficial, RenderMode::Deep, RenderMode::Block })
  {
    if (name == ModeName(m))
      return m;
  }
  throw Error(what + " must be superficial, deep or block, not \"" + name + "\"");
}

const char* SamplingName(Sampling sampling)
{
  return sampling == Sampling::Exact ? "exact" : "step";
}

Sampling ParseSampling(const std::string& name, const std::string& what)
{
  if (name == "step")
    return Sampling::Step;
  if (name == "exact")
    return Sampling::Exact;
  throw Error(what + " must be exact or step, not \"" + name + "\"");
}

const char* DeepRaysName(DeepRays rays)
{
  return rays == DeepRays::Gated ? "gated" : "span";
}

DeepRays ParseDeepRays(const std::string& name, const std::string& what)
{
  if (name == "span")
    return DeepRays::Span;
  if (name == "gated")
    return DeepRays::Gated;
  throw Error(what + " must be span or gated, not \"" + name + "\"");
}

Compositing ParseCompositing(const std::string& name, const std::string& what)
{
  for (const CompositingNames& c : kCompositings)
  {
    if (name == c.name)
      return c.value;
  }
  throw Error(what + " must be mip, minip or alpha, not \"" + name + "\"");
}

Compositing NextCompositing(Compositing compositing)
{
  return kCompositings[(IndexOf(compositing) + 1) % kCompositingCount].value;
}

std::string FormatPanelLine(const DisplayState& state)
{
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(1);
  line << ModeName(state.mode);
  if (state.mode == RenderMode::Deep && state.deepRays == DeepRays::Gated)
  {
    line << " gated";
  }
  line << " | " << CompositingLabel(state.compositing);
  if (state.compositing != Compositing::Alpha)
  {
    line << " " << SamplingName(state.sampling); // alpha always steps
    if (state.depthCue)
    {
      line << " depth-cued";
    }
    if (state.tint != 1.0) // the default says nothing, as before tints could be set
    {
      line << (state.tint == 0.0 ? " grey" : " tint " + FormatNumber(state.tint));
    }
  }
  line << " | margin " << state.labelMarginMm << " mm";
  if (state.showMargin && state.compositing != Compositing::Alpha)
  {
    line << " hatched"; // the shell's pixels are marked (alpha compositing marks none)
  }
  line << " | tubes x" << state.tubeFactor;
  return line.str();
}

} // namespace segrc
