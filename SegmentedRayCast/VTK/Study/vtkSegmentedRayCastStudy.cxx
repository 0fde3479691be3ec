#include "vtkSegmentedRayCastStudy.h"

#include <functional>

#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include "Error.h"
#include "SegmentedRayCastLogic.h"
#include "vtkSegmentedRayCastConversions.h"
#include "vtkSegmentedRayCastMapper.h"

vtkStandardNewMacro(vtkSegmentedRayCastStudy);

struct vtkSegmentedRayCastStudy::Internals
{
  segrc::SegmentedRayCastLogic Logic;
  vtkSmartPointer<vtkSegmentedRayCastMapper> Mapper =
    vtkSmartPointer<vtkSegmentedRayCastMapper>::New();
  int Observer = 0;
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
  segrc::StudyFiles files;
  files.image = image ? image : "";
  files.labels = labels ? labels : "";
  files.tubes = tubes ? tubes : "";
  return Try(this->ErrorMessage, [&] { this->Internal->Logic.LoadStudy(files); });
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
               const std::vector<std::uint8_t> pixels = segrc::ToRgba8(
                 frame, logic.GetScene(), logic.Display().window, logic.Display().level);
               rgba->SetDimensions(width, height, 1);
               rgba->AllocateScalars(VTK_UNSIGNED_CHAR, 4);
               auto* out = static_cast<unsigned char*>(rgba->GetScalarPointer());
               std::copy(pixels.begin(), pixels.end(), out);
             });
}
