// segrc_render: the headless batch renderer. Renders a study (or the built-in phantom) through its
// segmented objects with no display, and writes PNG pictures, turntable series and the raw value,
// depth and id buffers.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include <glm/geometric.hpp>

#include "CommandLine.h"
#include "CoveredObjects.h"
#include "Error.h"
#include "FrameIO.h"
#include "MarginPixels.h"
#include "Parallel.h"
#include "Renderer.h"
#include "SegmentedRayCastLogic.h"
#include "StandardViews.h"
#include "Study.h"

namespace
{
using namespace segrc;

const char* const kUsage =
  R"(usage: segrc_render (--phantom DIR | --image FILE [--labels FILE] [--tubes FILE] ...)
                    --output FILE.png [options]

Scene:
  --mode          superficial | deep | block (default deep; block: the whole image block, as a
                  plain volume renderer shows it, for side-by-side comparison)
  --compositing   mip | minip | alpha (default mip)
  --margin MM     label dilation in mm (default 0)
  --tube-factor F tube radius factor (default 1)
  --hide LIST     objects to hide: label values, label names or tube ids as tube:ID, comma-separated
  --hide-subtree LIST  tube ids whose whole subtree is hidden
  --preset NAME   transfer function for alpha compositing: ramp (default), bright, dark, xray
  --sampling      MIP/MinIP: exact (the true extreme along each ray, cell by cell; default) or
                  step (samples every --step mm); alpha compositing always steps
  --step MM       sample step along rays (default half the smallest spacing)
  --depth-cue     MIP/MinIP: dim each pixel by the depth of its sample within its object (the far
                  side reads as farther)
  --show-margin   MIP/MinIP, dilated: hatch the pixels whose sample lies in the margin shell,
                  outside the object's own voxels (a tube: outside its own radius); stripes
                  halfway to white, or to black on light pixels
  --deep RAYS     deep mode: span (from the object's front to its back; default) or gated (only
                  inside the object grown by its margin, not in the gaps of a concave object)
  --window W --level L   grey mapping (default: the 1st..99th percentile of the intensities
                  inside the drawn objects; in block mode, of the MIP values of the whole
                  block's rays along its axes; printed)
  --tint T        MIP/MinIP: how strongly the grey takes each object's colour, 0 (grey) to 1
                  (default 1: the object's colour where the grey is as light as it); the grey's
                  lightness is kept, so the top of the window is white in every colour
  --grey          grey PNG (one channel) instead of a tinted one: --tint 0
  --transparent   leave the background transparent (default: opaque black)
Camera (a named view framing the drawn objects, or an explicit camera):
  --view NAME     anterior | posterior | left | right | superior | inferior (default anterior)
  --focus NAME    frame one object: a label value, a label name or tube:ID
  --parallel      parallel projection, framed as the named view
  --position X,Y,Z --focal X,Y,Z [--up X,Y,Z]   world mm (LPS)
  --view-angle DEG      perspective view angle (default 30)
  --parallel-scale MM   parallel projection with this half-height
  --zoom F        magnify by F (divides the view angle or parallel scale, as vtkCamera::Zoom)
  --size WxH      image size in pixels (default 512x512)
Outputs:
  --output FILE.png     the picture
  --turntable N         N pictures around the view-up axis through the framed centre,
                        FILE-000.png ... (progress on stderr)
  --values FILE --depth FILE --ids FILE   raw float value, depth (mm) and int32 id buffers as
                        NRRD (.nrrd) or MetaImage (.mha), top row first like the PNG
  --sample-depth FILE   MIP/MinIP: the view depth (mm) of each pixel's sample, the same way

Messages:
  --quiet         errors only      --verbose   also timings and buffer sizes
  --version       the version

Study options:
)";

glm::dvec3 ParseVector(const std::string& text, const std::string& option)
{
  std::istringstream in(text);
  glm::dvec3 v(0.0);
  char comma = 0;
  in >> v.x >> comma >> v.y >> comma >> v.z;
  if (!in || comma != ',' || !std::isfinite(v.x + v.y + v.z))
  {
    throw cli::UsageError("--" + option + " needs three numbers like 10,-20.5,30, not \"" + text +
                          "\"");
  }
  return v;
}

std::vector<std::string> SplitList(const std::string& text)
{
  std::vector<std::string> items;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ','))
  {
    if (!item.empty())
    {
      items.push_back(item);
    }
  }
  return items;
}

// Hides what --hide and --hide-subtree name, through the logic (as a click in the viewer would).
void Hide(SegmentedRayCastLogic& logic, const cli::CommandLine& args)
{
  for (const std::string& name : SplitList(args.Get("hide")))
  {
    try
    {
      logic.SetObjectVisible(logic.FindObject(name), false);
    }
    catch (const Error& e)
    {
      throw cli::UsageError(std::string("--hide: ") + e.what());
    }
  }
  for (const std::string& id : SplitList(args.Get("hide-subtree")))
  {
    char* end = nullptr;
    const long tube = std::strtol(id.c_str(), &end, 10);
    if (*end != '\0' || !logic.GetScene().Tubes().FindTube(static_cast<int>(tube)) ||
        tube != static_cast<int>(tube))
    {
      throw cli::UsageError("--hide-subtree: no tube has the id " + id);
    }
    logic.SetSubtreeVisible(static_cast<int>(tube), false);
  }
}

// --show-margin marks where a pixel's one MIP/MinIP sample lies: alpha compositing has no such
// sample, and block mode no object, so those are refused rather than silently unmarked.
void CheckShowMargin(const cli::CommandLine& args, const SegmentedRayCastLogic& logic)
{
  if (!args.Has("show-margin"))
  {
    return;
  }
  const DisplayState& d = logic.Display();
  if (d.compositing == Compositing::Alpha)
  {
    throw cli::UsageError("--show-margin marks MIP and MinIP pixels only: alpha compositing "
                          "blends many samples into each pixel, so no one sample says whether "
                          "it came from the margin shell");
  }
  if (d.mode == RenderMode::Block)
  {
    throw cli::UsageError(
      "--show-margin needs the objects' rays: block mode draws the whole image block, "
      "which has no margin shell (use --mode deep or superficial)");
  }
  const Scene& scene = logic.GetScene();
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    if (scene.IsDrawn(o) && DrawnDilated(scene, d, o))
    {
      return;
    }
  }
  args.Note("segrc_render",
            "note: --show-margin: no drawn object is dilated (--margin 0, --tube-factor 1 or "
            "less), so there is no margin shell and no pixel is marked");
}

// A picture of nothing is written (the user may want the frame), but not without a word.
void WarnIfAllHidden(const cli::CommandLine& args, const SegmentedRayCastLogic& logic)
{
  const Scene& scene = logic.GetScene();
  if (scene.Objects().empty() || logic.Display().mode == RenderMode::Block)
  {
    return; // the block is drawn whatever is hidden
  }
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    if (scene.IsDrawn(o))
    {
      return;
    }
  }
  args.Note("segrc_render",
            "warning: nothing is drawn: every object is hidden (by --hide or --hide-subtree); "
            "the picture is empty");
}

// The display state the options ask for, over the logic's (which holds the image's window/level);
// checked by the logic's one validation, a refusal being a usage error.
void SetDisplay(SegmentedRayCastLogic& logic, const cli::CommandLine& args)
{
  DisplayState d = logic.Display();
  try
  {
    d.mode = ParseMode(args.Get("mode", ModeName(d.mode)), "--mode");
    d.compositing =
      ParseCompositing(args.Get("compositing", CompositingName(d.compositing)), "--compositing");
    d.labelMarginMm = args.GetNumber("margin", d.labelMarginMm);
    d.tubeFactor = args.GetNumber("tube-factor", d.tubeFactor);
    d.sampleStepMm = args.GetNumber("step", d.sampleStepMm);
    d.sampling = ParseSampling(args.Get("sampling", SamplingName(d.sampling)), "--sampling");
    d.deepRays = ParseDeepRays(args.Get("deep", DeepRaysName(d.deepRays)), "--deep");
    d.depthCue = d.depthCue || args.Has("depth-cue");
    d.tint = args.Has("grey") ? 0.0 : args.GetNumber("tint", d.tint);
    d.showMargin = d.showMargin || args.Has("show-margin");
    d.window = args.GetNumber("window", d.window);
    d.level = args.GetNumber("level", d.level);
    d.transferPreset = args.Get("preset", d.transferPreset);
    logic.SetDisplay(d);
  }
  catch (const cli::UsageError&)
  {
    throw;
  }
  catch (const Error& e)
  {
    throw cli::UsageError(
      std::string(e.what()) +
      " (from --mode, --compositing, --sampling, --deep, --margin, --tube-factor, "
      "--step, --window, --level, --tint or --preset)");
  }
}

// The object --focus names (a label value, a label name or tube:ID), or -1 for all.
int FocusObject(const cli::CommandLine& args, const SegmentedRayCastLogic& logic)
{
  if (!args.Has("focus"))
  {
    return -1;
  }
  try
  {
    return static_cast<int>(logic.FindObject(args.Get("focus")));
  }
  catch (const Error& e)
  {
    throw cli::UsageError(std::string("--focus: ") + e.what());
  }
}

// --position and --focal (and --up) in world mm, in place of the framed view's.
void PlaceExplicitCamera(const cli::CommandLine& args, const Grid& grid, Camera& camera)
{
  if (!args.Has("position") || !args.Has("focal"))
  {
    throw cli::UsageError("an explicit camera needs both --position and --focal");
  }
  camera.position = ParseVector(args.Get("position"), "position");
  camera.focalPoint = ParseVector(args.Get("focal"), "focal");
  camera.viewUp = args.Has("up") ? ParseVector(args.Get("up"), "up") : glm::dvec3(0, 0, 1);
  const double distance = glm::length(camera.position - camera.focalPoint);
  camera.clipNear = 1e-3 * distance;
  camera.clipFar = distance + 4.0 * glm::length(glm::dvec3(grid.dims) * grid.spacing);
}

// --view-angle, --parallel-scale and --zoom over the camera, checked by the camera's own
// validation (a refusal being a usage error).
void ApplyLens(const cli::CommandLine& args, Camera& camera)
{
  camera.viewAngle = args.GetNumber("view-angle", camera.viewAngle);
  if (args.Has("parallel-scale"))
  {
    camera.parallel = true;
    camera.parallelScale = args.GetNumber("parallel-scale", camera.parallelScale);
  }
  const double zoom = args.GetNumber("zoom", 1.0);
  if (!(zoom >= 1e-3 && zoom <= 1e3))
  {
    throw cli::UsageError("--zoom must be 0.001 to 1000");
  }
  camera.parallelScale /= zoom;
  camera.viewAngle /= zoom;
  try
  {
    camera.Validate();
  }
  catch (const Error& e)
  {
    throw cli::UsageError(std::string(e.what()) +
                          " (from --view-angle, --parallel-scale, --zoom, --position, --focal "
                          "and --up)");
  }
}

Camera CameraFromOptions(const cli::CommandLine& args, const SegmentedRayCastLogic& logic)
{
  const auto [width, height] = cli::ParseViewportSize(args.Get("size", "512x512"), "size");
  StandardView view = StandardView::Anterior;
  try
  {
    view = StandardViewNamed(args.Get("view", "anterior"));
  }
  catch (const Error& e)
  {
    throw cli::UsageError(std::string("--view: ") + e.what());
  }
  const int focus = FocusObject(args, logic);
  const int turntable = std::max(0, args.GetWholeNumber("turntable", 0));
  Camera camera = logic.FramedView(view, width, height, args.Has("parallel"), focus, turntable);
  if (args.Has("position") || args.Has("focal"))
  {
    PlaceExplicitCamera(args, logic.GetScene().Image().GetGrid(), camera);
  }
  ApplyLens(args, camera);
  return camera;
}

std::string LowerExtension(const std::string& path)
{
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return ext;
}

std::string NumberedPath(const std::string& path, int frame)
{
  const std::filesystem::path p(path);
  char number[16];
  std::snprintf(number, sizeof(number), "-%03d", frame);
  return (p.parent_path() / (p.stem().string() + number + p.extension().string())).string();
}
// Outputs go into folders that exist, in formats that can be written: said before the study is
// read and rendered.
void CheckOutputs(const cli::CommandLine& args)
{
  for (const char* output : { "output", "values", "depth", "ids", "sample-depth" })
  {
    if (!args.Has(output))
    {
      continue;
    }
    const std::string ext = LowerExtension(args.Get(output));
    const bool picture = std::string(output) == "output";
    if (picture ? ext != ".png"
                : (ext != ".nrrd" && ext != ".nhdr" && ext != ".mha" && ext != ".mhd"))
    {
      throw cli::UsageError("--" + std::string(output) + " " + args.Get(output) +
                            ": the file must end in " +
                            (picture ? ".png" : ".nrrd, .nhdr, .mha or .mhd"));
    }
    const std::filesystem::path folder = std::filesystem::absolute(args.Get(output)).parent_path();
    if (!std::filesystem::is_directory(folder))
    {
      throw Error(args.Get(output) + ": cannot write there: the folder " + folder.string() +
                  " does not exist");
    }
  }
}

// What the program chose for the user, said once on stderr (not with --quiet): the grey
// mapping, and with --verbose the framing.
void ReportChoices(const cli::CommandLine& args,
                   const SegmentedRayCastLogic& logic,
                   const Camera& camera)
{
  const DisplayState& d = logic.Display();
  const DataWindow& data = logic.GetDataWindow();
  std::ostringstream line;
  line << "window " << d.window << " level " << d.level;
  if (!logic.WindowLevelIsUsers() && data.fromBlockRays)
  {
    line << " (" << data.low << ".." << data.high << ", block mode: from the whole block, what "
         << "the picture shows: the 1st..99th percentile of the " << data.samples << " "
         << (d.compositing == Compositing::MinimumIntensity ? "MinIP" : "MIP")
         << " values of its rays along the three axes)";
  }
  else if (!logic.WindowLevelIsUsers())
  {
    if (data.objectsAlike)
    {
      line << " (" << data.low << ".." << data.high << ": the " << data.alikeSamples
           << " intensities inside the drawn objects are all about " << data.alikeValue
           << ", too alike to set a window; the width of the 1st..99th percentile of "
           << data.samples << " image voxels, centred on them)";
    }
    else
    {
      line << " (" << data.low << ".." << data.high << ", the 1st..99th percentile of "
           << data.samples
           << (data.fromObjects ? " intensities inside the drawn objects)"
                                : " image voxels: no object is drawn)");
    }
  }
  args.Note("segrc_render", line.str());
  std::ostringstream frame;
  frame << ModeName(d.mode) << " " << CompositingName(d.compositing) << ", camera at "
        << camera.position.x << "," << camera.position.y << "," << camera.position.z
        << " looking at " << camera.focalPoint.x << "," << camera.focalPoint.y << ","
        << camera.focalPoint.z;
  args.Detail("segrc_render", frame.str());
}

// What one frame writes: the picture (grey, or tinted RGBA over black or transparent) and the
// raw buffers; `number` is the turntable's frame number, or -1 for a single picture.
void WriteOutputs(const cli::CommandLine& args,
                  const SegmentedRayCastLogic& logic,
                  const Frame& frame,
                  int number,
                  int frames)
{
  auto name = [&](const std::string& path)
  { return number >= 0 ? NumberedPath(path, number) : path; };
  const DisplayState& d = logic.Display();
  if (args.Has("output"))
  {
    const std::string out = name(args.Get("output"));
    if (args.Has("grey"))
    {
      WritePng(ToGrey8(frame, d.window, d.level), frame.width, frame.height, 1, out);
    }
    else
    {
      std::vector<std::uint8_t> rgba = ToRgba8(frame, logic.GetScene(), d.window, d.level, d.tint);
      if (args.Has("transparent"))
      {
        StraightenAlpha(rgba); // PNG's alpha is straight
      }
      else
      {
        for (std::size_t a = 3; a < rgba.size(); a += 4)
        {
          rgba[a] = 255; // the premultiplied colour is the picture over black
        }
      }
      WritePng(rgba, frame.width, frame.height, 4, out);
    }
    std::cout << (number >= 0
                    ? "frame " + std::to_string(number + 1) + "/" + std::to_string(frames) + ": "
                    : "")
              << "wrote " << out << " (" << frame.width << "x" << frame.height << ", "
              << frame.stats.markedPixels << " pixels cast, "
              << frame.stats.gatherMs + frame.stats.rasterMs + frame.stats.castMs << " ms)\n";
  }
  if (args.Has("values"))
    WriteFrameBuffer(frame, "value", name(args.Get("values")));
  if (args.Has("depth"))
    WriteFrameBuffer(frame, "depth", name(args.Get("depth")));
  if (args.Has("ids"))
    WriteFrameBuffer(frame, "id", name(args.Get("ids")));
  if (args.Has("sample-depth"))
    WriteFrameBuffer(frame, "sample-depth", name(args.Get("sample-depth")));
  if (number >= 0 && !args.Quiet())
    std::cerr << "\rsegrc_render: " << number + 1 << "/" << frames << " frames"
              << (number + 1 == frames ? "\n" : "") << std::flush;
}

cli::CommandLine ReadRenderOptions(int argc, char** argv)
{
  std::set<std::string> valued = cli::StudyOptionNames();
  for (const char* o : { "output",      "mode",      "compositing",  "margin",
                         "tube-factor", "hide",      "hide-subtree", "step",
                         "window",      "level",     "view",         "position",
                         "focal",       "up",        "view-angle",   "parallel-scale",
                         "size",        "turntable", "values",       "depth",
                         "ids",         "zoom",      "preset",       "focus",
                         "sampling",    "deep",      "sample-depth", "tint" })
  {
    valued.insert(o);
  }
  return cli::CommandLine(
    argc, argv, valued, { "help", "grey", "transparent", "parallel", "depth-cue", "show-margin" });
}

bool HasAnOutput(const cli::CommandLine& args)
{
  return args.Has("output") || args.Has("values") || args.Has("depth") || args.Has("ids") ||
         args.Has("sample-depth");
}

// --turntable: 0 (a single picture) to 3600 frames.
int TurntableFrames(const cli::CommandLine& args)
{
  const int turntable = args.GetWholeNumber("turntable", 0);
  if (turntable < 0 || turntable > 3600)
  {
    throw cli::UsageError("--turntable needs 0 to 3600 frames");
  }
  return turntable;
}

// Mode and compositing names are checked before the study is read.
void CheckDisplayNames(const cli::CommandLine& args)
{
  try
  {
    ParseMode(args.Get("mode", "deep"), "--mode");
    ParseCompositing(args.Get("compositing", "mip"), "--compositing");
    ParseSampling(args.Get("sampling", "exact"), "--sampling");
    ParseDeepRays(args.Get("deep", "span"), "--deep");
  }
  catch (const Error& e)
  {
    throw cli::UsageError(e.what());
  }
}

// The picture, or `turntable` pictures around the framed centre, with their raw buffers.
// Why a picture came out empty. A black picture does not say that a drawn tube is wider than
// the whole image (its surface, where rays start, lies outside it), nor that all is hidden.
std::string EmptyPictureReason(const SegmentedRayCastLogic& logic)
{
  const Scene& scene = logic.GetScene();
  const Grid& grid = scene.Image().GetGrid();
  const double diagonal = glm::length(grid.spacing * glm::dvec3(grid.dims));
  bool anyDrawn = false;
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    if (!scene.IsDrawn(o))
    {
      continue;
    }
    anyDrawn = true;
    const SceneObject& object = scene.Objects()[o];
    const Tube* tube =
      object.kind == ObjectKind::Label ? nullptr : scene.Tubes().FindTube(object.tubeId);
    double smallest = tube && !tube->points.empty() ? INFINITY : 0.0;
    for (const TubePoint& p : tube ? tube->points : std::vector<TubePoint>{})
    {
      smallest = std::min(smallest, p.radiusInMm);
    }
    if (smallest > diagonal)
    {
      std::ostringstream why;
      why << "tube " << tube->id << "'s radius is at least " << smallest
          << " mm, more than the image's diagonal (" << diagonal
          << " mm): its surface lies outside the image, so nothing of it is drawn";
      return why.str();
    }
  }
  return anyDrawn ? "no drawn object's surface lies inside the image and the view"
                  : "every object is hidden";
}

// Objects inside others own (almost) no pixel in superficial and deep mode: that is the method,
// so the first frame says which, and what to hide to see them.
void ReportCoveredObjects(const cli::CommandLine& args,
                          const SegmentedRayCastLogic& logic,
                          const Frame& frame,
                          const Camera& camera)
{
  if (logic.Display().mode == RenderMode::Block)
  {
    return;
  }
  const std::size_t drawn = static_cast<std::size_t>(
    std::count_if(frame.object.begin(), frame.object.end(), [](int o) { return o >= 0; }));
  for (const CoveredObject& c : FindCoveredObjects(frame, logic.GetScene(), camera))
  {
    args.Note("segrc_render", "note: " + DescribeCoveredObject(c, logic.GetScene(), drawn));
  }
}

void RenderFrames(const cli::CommandLine& args,
                  SegmentedRayCastLogic& logic,
                  const Camera& camera,
                  int turntable)
{
  const int frames = std::max(1, turntable);
  bool emptySaid = false;
  for (int f = 0; f < frames; ++f)
  {
    const Frame& frame = logic.Render(turntable ? Azimuth(camera, 360.0 * f / frames) : camera);
    if (frame.stats.markedPixels == 0 && !emptySaid)
    {
      args.Note("segrc_render", "warning: the picture is empty: " + EmptyPictureReason(logic));
      emptySaid = true;
    }
    if (f == 0)
    {
      ReportCoveredObjects(args, logic, frame, camera);
    }
    WriteOutputs(args, logic, frame, turntable ? f : -1, frames);
  }
}

int RunRender(int argc, char** argv)
{
  const cli::CommandLine args = ReadRenderOptions(argc, argv);
  if (cli::AnsweredVersionOrHelp(args, "segrc_render", kUsage + std::string(cli::kStudyUsage)))
  {
    return 0;
  }
  if (!HasAnOutput(args))
  {
    std::cerr << "segrc_render: give --output FILE.png (or a raw buffer output)\n"
              << kUsage << cli::kStudyUsage;
    return 2;
  }
  CheckOutputs(args);
  SetThreadCount(static_cast<unsigned>(std::max(0, args.GetWholeNumber("threads", 0))));
  const StudyFiles files = cli::StudyFromOptions(args);
  if (files.image.empty())
  {
    throw cli::UsageError("give --image FILE or --phantom DIR");
  }
  const int turntable = TurntableFrames(args);
  CheckDisplayNames(args);

  // The same logic the viewer's module drives: load, hide, display state, render.
  SegmentedRayCastLogic logic;
  logic.LoadStudy(files);
  for (const std::string& w : logic.Warnings())
  {
    args.Note("segrc_render", "warning: " + w);
  }
  Hide(logic, args);
  SetDisplay(logic, args);
  CheckShowMargin(args, logic);
  WarnIfAllHidden(args, logic);
  const Camera camera = CameraFromOptions(args, logic);
  ReportChoices(args, logic, camera);
  RenderFrames(args, logic, camera, turntable);
  return 0;
}
} // namespace

int main(int argc, char** argv)
{
  return cli::RunProgram("segrc_render", [&] { return RunRender(argc, argv); });
}
