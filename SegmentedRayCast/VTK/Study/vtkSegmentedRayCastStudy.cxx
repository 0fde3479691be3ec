#include "vtkSegmentedRayCastStudy.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>

#include <vtkCamera.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>

#include "Error.h"
#include "MarginQaReport.h"
#include "SegmentedRayCastLogic.h"
#include "StudyOptions.h"
#include "vtkSegmentedRayCastConversions.h"
#include "vtkSegmentedRayCastMapper.h"

vtkStandardNewMacro(vtkSegmentedRayCastStudy);

struct vtkSegmentedRayCastStudy::Internals
{
  segrc::SegmentedRayCastLogic Logic;
  vtkSmartPointer<vtkSegmentedRayCastMapper> Mapper =
    vtkSmartPointer<vtkSegmentedRayCastMapper>::New();
  int Observer = 0;
  // The programs' camera: --view and --focus (-1: everything drawn).
  segrc::StandardView View = segrc::StandardView::Anterior;
  int Focus = -1;
  // --threshold, --threshold-keep and --threshold-of, by the options' names, for the next load.
  std::map<std::string, std::string> Threshold;
  // The last margin QA (of the current study), its flags' views, JSON and shell tables.
  std::unique_ptr<segrc::QaReport> Report;
  std::vector<segrc::QaPicture> Views;
  std::string Json;
  std::map<std::size_t, vtkSmartPointer<vtkTable>> Shells;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> Exported;

  void ForgetQa()
  {
    this->Report.reset();
    this->Views.clear();
    this->Json.clear();
    this->Shells.clear();
  }
};

namespace
{
// Runs a call into the logic; an Error becomes false and the message.
bool Try(std::string& message, const std::function<void()>& call)
{
  try
  {
    call();
    message.clear();
    return true;
  }
  catch (const std::exception& e)
  {
    message = e.what();
    return false;
  }
}

// The side segrc_qa's pictures have by default (--size 512x512): the flags' suggested cameras
// are framed for it, in the JSON as in the program's.
constexpr int kQaPictureSide = 512;

// A number as an option's text, read back to the same double.
std::string OptionNumber(double value)
{
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

// Checks threshold options the way the programs read them (no file is opened).
void CheckThresholdOptions(const std::map<std::string, std::string>& threshold)
{
  std::map<std::string, std::string> options = threshold;
  options["image"] = "image";
  segrc::StudyFromOptions(options);
}

// Puts a core camera into a vtkCamera: the same view, lens and clipping range.
void SetVtkCamera(const segrc::Camera& c, vtkCamera* camera)
{
  camera->SetFocalPoint(c.focalPoint.x, c.focalPoint.y, c.focalPoint.z);
  camera->SetPosition(c.position.x, c.position.y, c.position.z);
  camera->SetViewUp(c.viewUp.x, c.viewUp.y, c.viewUp.z);
  camera->SetViewAngle(c.viewAngle);
  camera->SetParallelProjection(c.parallel ? 1 : 0);
  camera->SetParallelScale(c.parallelScale);
  camera->SetClippingRange(c.clipNear, c.clipFar);
}

// One object's shells as a table: a row per margin.
vtkSmartPointer<vtkTable> ShellTable(const segrc::ObjectQa& o)
{
  auto table = vtkSmartPointer<vtkTable>::New();
  const char* names[] = { "MarginMm", "Voxels", "Median", "P95", "Max", "BrightShare" };
  for (const char* name : names)
  {
    auto column = vtkSmartPointer<vtkDoubleArray>::New();
    column->SetName(name);
    column->SetNumberOfValues(static_cast<vtkIdType>(o.shells.size()));
    table->AddColumn(column);
  }
  for (std::size_t r = 0; r < o.shells.size(); ++r)
  {
    const segrc::ShellStats& s = o.shells[r];
    const double row[] = { s.marginMm,     static_cast<double>(s.stats.voxels),
                           s.stats.median, s.stats.p95,
                           s.stats.max,    s.brightShare };
    for (int c = 0; c < 6; ++c)
    {
      vtkDoubleArray::SafeDownCast(table->GetColumn(c))
        ->SetValue(static_cast<vtkIdType>(r), row[c]);
    }
  }
  return table;
}
} // namespace

//----------------------------------------------------------------------------
vtkSegmentedRayCastStudy::vtkSegmentedRayCastStudy()
  : Internal(new Internals)
{
  // The mapper follows the logic: the scene when a study comes, the state when it changes, and
  // a new render for any change (visibility is read from the scene at each render).
  Internals* in = this->Internal;
  in->Observer = in->Logic.AddObserver(
    [in](const segrc::SegmentedRayCastLogic::Change& change)
    {
      if (change.Study())
      {
        in->Mapper->SetScene(&in->Logic.GetScene());
        in->Focus = -1; // it named an object of the last study
        in->ForgetQa(); // the report was of the last study
      }
      if (change.Display() != 0)
      {
        in->Mapper->SetDisplayState(in->Logic.Display());
      }
      in->Mapper->Modified();
    });
}

//----------------------------------------------------------------------------
vtkSegmentedRayCastStudy::~vtkSegmentedRayCastStudy()
{
  this->Internal->Logic.RemoveObserver(this->Internal->Observer);
  this->Internal->Mapper->SetScene(nullptr);
  delete this->Internal;
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastStudy::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Objects: " << this->GetNumberOfObjects() << "\n"
     << indent << "Display: " << segrc::FormatPanelLine(this->Internal->Logic.Display()) << "\n";
}

//----------------------------------------------------------------------------
segrc::SegmentedRayCastLogic& vtkSegmentedRayCastStudy::GetLogic()
{
  return this->Internal->Logic;
}

//----------------------------------------------------------------------------
vtkSegmentedRayCastMapper* vtkSegmentedRayCastStudy::GetMapper()
{
  return this->Internal->Mapper;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::Load(const char* image, const char* labels, const char* tubes)
{
  return Try(this->ErrorMessage,
             [&]
             {
               // The files and the threshold by the options' names, read as the programs read
               // them.
               std::map<std::string, std::string> options = this->Internal->Threshold;
               options["image"] = image ? image : "";
               if (labels && *labels)
               {
                 options["labels"] = labels;
               }
               if (tubes && *tubes)
               {
                 options["tubes"] = tubes;
               }
               this->Internal->Logic.LoadStudy(segrc::StudyFromOptions(options));
             });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetThreshold(double low, double high, const char* keep)
{
  return Try(this->ErrorMessage,
             [&]
             {
               std::map<std::string, std::string> threshold = this->Internal->Threshold;
               threshold["threshold"] = std::isinf(high) && high > 0
                                          ? OptionNumber(low)
                                          : OptionNumber(low) + ":" + OptionNumber(high);
               threshold.erase("threshold-keep");
               if (keep && *keep)
               {
                 threshold["threshold-keep"] = keep;
               }
               CheckThresholdOptions(threshold);
               this->Internal->Threshold = threshold;
             });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetThresholdOf(const char* path)
{
  return Try(this->ErrorMessage,
             [&]
             {
               std::map<std::string, std::string> threshold = this->Internal->Threshold;
               threshold.erase("threshold-of");
               if (path && *path)
               {
                 threshold["threshold-of"] = path;
               }
               CheckThresholdOptions(threshold);
               this->Internal->Threshold = threshold;
             });
}

//----------------------------------------------------------------------------
void vtkSegmentedRayCastStudy::ClearThreshold()
{
  this->Internal->Threshold.clear();
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::LoadPhantom(int nx, int ny, int nz)
{
  return Try(this->ErrorMessage,
             [&]
             {
               if (nx < 8 || ny < 8 || nz < 8 || nx > 1024 || ny > 1024 || nz > 1024)
               {
                 throw segrc::Error("the phantom needs 8 to 1024 voxels on each axis");
               }
               this->Internal->Logic.LoadPhantom({ nx, ny, nz });
             });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::HasStudy()
{
  return this->Internal->Logic.HasStudy();
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastStudy::GetWarnings()
{
  std::string all;
  if (this->HasStudy())
  {
    for (const std::string& w : this->Internal->Logic.Warnings())
    {
      all += w + "\n";
    }
  }
  return all;
}

//----------------------------------------------------------------------------
int vtkSegmentedRayCastStudy::GetNumberOfObjects()
{
  return this->HasStudy() ? static_cast<int>(this->Internal->Logic.GetScene().Objects().size()) : 0;
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastStudy::GetObjectName(int object)
{
  if (object < 0 || object >= this->GetNumberOfObjects())
  {
    return "";
  }
  return this->Internal->Logic.GetScene().Object(static_cast<std::size_t>(object)).name;
}

//----------------------------------------------------------------------------
int vtkSegmentedRayCastStudy::FindObject(const char* name)
{
  int object = -1;
  Try(this->ErrorMessage,
      [&] { object = static_cast<int>(this->Internal->Logic.FindObject(name ? name : "")); });
  return object;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetObjectVisible(int object, bool visible)
{
  return Try(this->ErrorMessage,
             [&]
             {
               if (object < 0 || object >= this->GetNumberOfObjects())
               {
                 throw segrc::Error("there is no object " + std::to_string(object));
               }
               this->Internal->Logic.SetObjectVisible(static_cast<std::size_t>(object), visible);
             });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::GetObjectVisible(int object)
{
  return object >= 0 && object < this->GetNumberOfObjects() &&
         this->Internal->Logic.IsObjectVisible(static_cast<std::size_t>(object));
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetSubtreeVisible(int tubeId, bool visible)
{
  return Try(this->ErrorMessage, [&] { this->Internal->Logic.SetSubtreeVisible(tubeId, visible); });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::ShowAll()
{
  return Try(this->ErrorMessage, [&] { this->Internal->Logic.ShowAll(); });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::UndoVisibility()
{
  return this->Internal->Logic.UndoVisibility();
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetMode(const char* mode)
{
  return Try(this->ErrorMessage,
             [&] { this->Internal->Logic.SetMode(segrc::ParseMode(mode ? mode : "", "mode")); });
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastStudy::GetMode()
{
  return segrc::ModeName(this->Internal->Logic.Display().mode);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetCompositing(const char* compositing)
{
  return Try(this->ErrorMessage,
             [&]
             {
               this->Internal->Logic.SetCompositing(
                 segrc::ParseCompositing(compositing ? compositing : "", "compositing"));
             });
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastStudy::GetCompositing()
{
  return segrc::CompositingName(this->Internal->Logic.Display().compositing);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetSampling(const char* sampling)
{
  return Try(this->ErrorMessage,
             [&] {
               this->Internal->Logic.SetSampling(
                 segrc::ParseSampling(sampling ? sampling : "", "sampling"));
             });
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastStudy::GetSampling()
{
  return segrc::SamplingName(this->Internal->Logic.Display().sampling);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetDeepRays(const char* rays)
{
  return Try(
    this->ErrorMessage,
    [&]
    { this->Internal->Logic.SetDeepRays(segrc::ParseDeepRays(rays ? rays : "", "deep rays")); });
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastStudy::GetDeepRays()
{
  return segrc::DeepRaysName(this->Internal->Logic.Display().deepRays);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetDepthCue(bool on)
{
  return Try(this->ErrorMessage, [&] { this->Internal->Logic.SetDepthCue(on); });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::GetDepthCue()
{
  return this->Internal->Logic.Display().depthCue;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetTint(double tint)
{
  return Try(this->ErrorMessage, [&] { this->Internal->Logic.SetTint(tint); });
}

//----------------------------------------------------------------------------
double vtkSegmentedRayCastStudy::GetTint()
{
  return this->Internal->Logic.Display().tint;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetShowMargin(bool on)
{
  return Try(this->ErrorMessage, [&] { this->Internal->Logic.SetShowMargin(on); });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::GetShowMargin()
{
  return this->Internal->Logic.Display().showMargin;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetLabelMargin(double mm)
{
  return Try(this->ErrorMessage, [&] { this->Internal->Logic.SetLabelMargin(mm); });
}

//----------------------------------------------------------------------------
double vtkSegmentedRayCastStudy::GetLabelMargin()
{
  return this->Internal->Logic.Display().labelMarginMm;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetTubeFactor(double factor)
{
  return Try(this->ErrorMessage, [&] { this->Internal->Logic.SetTubeFactor(factor); });
}

//----------------------------------------------------------------------------
double vtkSegmentedRayCastStudy::GetTubeFactor()
{
  return this->Internal->Logic.Display().tubeFactor;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetWindowLevel(double window, double level)
{
  return Try(this->ErrorMessage, [&] { this->Internal->Logic.SetWindowLevel(window, level); });
}

//----------------------------------------------------------------------------
double vtkSegmentedRayCastStudy::GetWindow()
{
  return this->Internal->Logic.Display().window;
}

//----------------------------------------------------------------------------
double vtkSegmentedRayCastStudy::GetLevel()
{
  return this->Internal->Logic.Display().level;
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetTransferPreset(const char* name)
{
  return Try(this->ErrorMessage,
             [&] { this->Internal->Logic.SetTransferPreset(name ? name : ""); });
}

//----------------------------------------------------------------------------
int vtkSegmentedRayCastStudy::PickObject(int x, int y)
{
  return this->Internal->Mapper->PickDisplay(x, y).object;
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastStudy::DescribePick(int x, int y)
{
  return this->Internal->Logic.Describe(this->Internal->Mapper->PickDisplay(x, y));
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::HidePicked(int x, int y)
{
  return this->Internal->Logic.HidePicked(this->Internal->Mapper->PickDisplay(x, y));
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::RenderImage(vtkCamera* camera,
                                           int width,
                                           int height,
                                           vtkImageData* rgba)
{
  return Try(this->ErrorMessage,
             [&]
             {
               if (!camera || !rgba)
               {
                 throw segrc::Error("RenderImage needs a camera and an image");
               }
               segrc::SegmentedRayCastLogic& logic = this->Internal->Logic;
               const segrc::Frame& frame =
                 logic.Render(segrc::CameraFromVtk(camera, width, height));
               const std::vector<std::uint8_t> pixels = segrc::ToRgba8(frame,
                                                                       logic.GetScene(),
                                                                       logic.Display().window,
                                                                       logic.Display().level,
                                                                       logic.Display().tint);
               rgba->SetDimensions(width, height, 1);
               rgba->AllocateScalars(VTK_UNSIGNED_CHAR, 4);
               auto* out = static_cast<unsigned char*>(rgba->GetScalarPointer());
               std::copy(pixels.begin(), pixels.end(), out);
             });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::ResetWindowLevel()
{
  return Try(this->ErrorMessage, [&] { this->Internal->Logic.ResetWindowLevel(); });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::SetView(const char* view)
{
  return Try(this->ErrorMessage,
             [&] { this->Internal->View = segrc::StandardViewNamed(view ? view : ""); });
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastStudy::GetView()
{
  return segrc::StandardViewName(this->Internal->View);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::Focus(const char* name)
{
  return Try(this->ErrorMessage,
             [&]
             {
               const std::string n = name ? name : "";
               this->Internal->Focus =
                 n.empty() ? -1 : static_cast<int>(this->Internal->Logic.FindObject(n));
             });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::FrameCamera(vtkCamera* camera, double aspect)
{
  return Try(this->ErrorMessage,
             [&]
             {
               if (!camera)
               {
                 throw segrc::Error("FrameCamera needs a camera");
               }
               if (!(aspect >= 1e-3 && aspect <= 1e3))
               {
                 throw segrc::Error("FrameCamera: the aspect (width / height) must be 0.001 to "
                                    "1000, not " +
                                    OptionNumber(aspect));
               }
               // Framing reads the aspect alone: a tall virtual viewport carries it to 1e-6.
               const int height = 1 << 20;
               const int width = static_cast<int>(std::lround(aspect * height));
               const Internals* in = this->Internal;
               SetVtkCamera(
                 in->Logic.FramedView(
                   in->View, width, height, camera->GetParallelProjection() != 0, in->Focus),
                 camera);
             });
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastStudy::RunMarginQa(const char* margins)
{
  const bool ok = Try(this->ErrorMessage,
                      [&]
                      {
                        Internals* in = this->Internal;
                        segrc::QaOptions options;
                        const std::string text = margins ? margins : "";
                        if (!text.empty())
                        {
                          options.marginsMm = segrc::ParseQaMargins(text);
                        }
                        const segrc::Scene& scene = in->Logic.GetScene();
                        auto report =
                          std::make_unique<segrc::QaReport>(segrc::MarginQa(scene, options));
                        in->ForgetQa();
                        in->Views = segrc::QaViews(*report, scene, kQaPictureSide, kQaPictureSide);
                        in->Json = segrc::QaJson(*report, in->Views);
                        for (const segrc::ObjectQa& o : report->objects)
                        {
                          in->Shells[o.object] = ShellTable(o);
                        }
                        in->Report = std::move(report);
                      });
  return ok ? this->Internal->Json : std::string();
}

//----------------------------------------------------------------------------
std::string vtkSegmentedRayCastStudy::GetQaJson()
{
  return this->Internal->Json;
}

//----------------------------------------------------------------------------
vtkTable* vtkSegmentedRayCastStudy::GetQaShellTable(int object)
{
  const auto it = this->Internal->Shells.find(static_cast<std::size_t>(object));
  return object >= 0 && it != this->Internal->Shells.end() ? it->second.Get() : nullptr;
}

//----------------------------------------------------------------------------
int vtkSegmentedRayCastStudy::GetNumberOfQaFlags(int object)
{
  int flags = 0;
  if (this->Internal->Report)
  {
    for (const segrc::QaPicture& p : this->Internal->Views)
    {
      flags += static_cast<int>(this->Internal->Report->objects[p.object].object) == object;
    }
  }
  return flags;
}

//----------------------------------------------------------------------------
const segrc::QaPicture& vtkSegmentedRayCastStudy::QaFlag(int object, int flag, const char* call)
{
  Internals* in = this->Internal;
  if (!in->Report)
  {
    throw segrc::Error(std::string(call) + " needs a report (RunMarginQa)");
  }
  int seen = 0;
  for (const segrc::QaPicture& p : in->Views)
  {
    if (static_cast<int>(in->Report->objects[p.object].object) == object && seen++ == flag)
    {
      return p;
    }
  }
  throw segrc::Error(std::string(call) + ": object " + std::to_string(object) + " has " +
                     std::to_string(seen) + " flags; there is no flag " + std::to_string(flag));
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::ApplyQaView(int object, int flag, vtkCamera* camera)
{
  return this->ApplyQaView(object, flag, camera, false);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::ApplyQaView(int object, int flag, vtkCamera* camera, bool side)
{
  return Try(this->ErrorMessage,
             [&]
             {
               if (!camera)
               {
                 throw segrc::Error("ApplyQaView needs a camera and a report (RunMarginQa)");
               }
               const segrc::QaPicture& p = this->QaFlag(object, flag, "ApplyQaView");
               Internals* in = this->Internal;
               SetVtkCamera(segrc::ShowQaFinding(in->Logic, *in->Report, p, side), camera);
             });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::DrawQaMarks(int object,
                                           int flag,
                                           vtkCamera* camera,
                                           vtkImageData* rgba)
{
  return Try(
    this->ErrorMessage,
    [&]
    {
      if (!camera || !rgba || rgba->GetScalarType() != VTK_UNSIGNED_CHAR ||
          rgba->GetNumberOfScalarComponents() != 4)
      {
        throw segrc::Error("DrawQaMarks needs a camera and an RGBA picture (RenderImage's)");
      }
      const segrc::QaPicture& p = this->QaFlag(object, flag, "DrawQaMarks");
      int* dims = rgba->GetDimensions();
      Internals* in = this->Internal;
      const segrc::QaMarks marks = segrc::QaFindingMarks(
        in->Logic.GetScene(), *in->Report, p, segrc::CameraFromVtk(camera, dims[0], dims[1]));
      auto* pixels = static_cast<unsigned char*>(rgba->GetScalarPointer());
      std::vector<std::uint8_t> buffer(pixels, pixels + 4 * std::size_t(dims[0]) * dims[1]);
      segrc::DrawQaMarks(marks, buffer);
      std::copy(buffer.begin(), buffer.end(), pixels);
      rgba->Modified();
    });
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::ExportDilatedObject(const char* path,
                                                   const char* object,
                                                   double margin)
{
  return this->Export(path, object, &margin);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::ExportDilatedObject(const char* path, const char* object)
{
  return this->Export(path, object, nullptr);
}

//----------------------------------------------------------------------------
bool vtkSegmentedRayCastStudy::Export(const char* path, const char* object, const double* margin)
{
  if (!this->Internal->Report && this->RunMarginQa("").empty())
  {
    return false;
  }
  return Try(this->ErrorMessage,
             [&]
             {
               // What segrc_qa --export --object does, by the same calls.
               Internals* in = this->Internal;
               const std::string name = object ? object : "";
               const std::size_t o = in->Logic.FindObject(name);
               const segrc::ObjectQa& qa = segrc::LabelObjectQa(*in->Report, o, name);
               in->Exported.clear();
               in->Exported =
                 segrc::ExportDilatedObject(in->Logic.GetScene(),
                                            o,
                                            margin ? *margin : in->Report->marginsMm.back(),
                                            &qa,
                                            path ? path : "");
             });
}

//----------------------------------------------------------------------------
int vtkSegmentedRayCastStudy::GetNumberOfExportedLabels()
{
  return static_cast<int>(this->Internal->Exported.size());
}

//----------------------------------------------------------------------------
int vtkSegmentedRayCastStudy::GetExportedLabel(int i)
{
  return i >= 0 && i < this->GetNumberOfExportedLabels()
           ? this->Internal->Exported[static_cast<std::size_t>(i)].first
           : 0;
}

//----------------------------------------------------------------------------
double vtkSegmentedRayCastStudy::GetExportedVoxels(int i)
{
  return i >= 0 && i < this->GetNumberOfExportedLabels()
           ? static_cast<double>(this->Internal->Exported[static_cast<std::size_t>(i)].second)
           : 0.0;
}
