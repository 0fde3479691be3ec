#pragma once
/// @file vtkSegmentedRayCastStudy.h

#include <string>

#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include "SegmentedRayCastVTKModule.h"

class vtkCamera;
class vtkImageData;
class vtkSegmentedRayCastMapper;

#ifndef __VTK_WRAP__
namespace segrc
{
class SegmentedRayCastLogic;
}
#endif

/**
 * @class vtkSegmentedRayCastStudy
 * @brief A study (grey image, label map, vessel tubes) as a VTK object: it loads the files
 * through the module's logic, owns that logic, and keeps a vtkSegmentedRayCastMapper showing it.
 * This is what Python scripts and the loadable module both drive.
 *
 * Every change (loading, hiding, the display state) goes through the logic, which checks it; the
 * mapper follows the logic's change notices. Calls that can fail return false (or -1) and leave
 * what was there; GetErrorMessage() then says why, naming the file or the value.
 *
 * @code{.py}
 * study = segmentedraycast.vtkSegmentedRayCastStudy()
 * study.LoadPhantom(96, 96, 48)
 * volume = vtk.vtkVolume(); volume.SetMapper(study.GetMapper())
 * @endcode
 */
class SEGMENTEDRAYCASTVTK_EXPORT vtkSegmentedRayCastStudy : public vtkObject
{
public:
  static vtkSegmentedRayCastStudy* New();
  vtkTypeMacro(vtkSegmentedRayCastStudy, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Loads a study from files (labels and tubes may be empty strings), or the built-in phantom.
  bool Load(const char* image, const char* labels, const char* tubes);
  bool LoadPhantom(int nx, int ny, int nz);
  bool HasStudy();
  /// Why the last call that returned false or -1 failed.
  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }
  /// Warnings of the last load, one per line.
  std::string GetWarnings();
  ///@}

  /// The mapper that draws the study (owned; put it in a vtkVolume).
  vtkSegmentedRayCastMapper* GetMapper();

  ///@{
  /// Objects: label objects first (in label order), then one per tube.
  int GetNumberOfObjects();
  std::string GetObjectName(int object);
  /// The object a user names: a label value ("2"), a label name or "tube:ID"; -1 if none.
  int FindObject(const char* name);
  bool SetObjectVisible(int object, bool visible);
  bool GetObjectVisible(int object);
  bool SetSubtreeVisible(int tubeId, bool visible);
  bool ShowAll();
  bool UndoVisibility();
  ///@}

  ///@{
  /// The display state, by the names the programs use ("deep", "superficial", "block"; "mip",
  /// "minip", "alpha"; sampling "exact", "step"; deep rays "span", "gated"; presets "ramp",
  /// "bright", "dark", "xray").
  bool SetMode(const char* mode);
  std::string GetMode();
  bool SetCompositing(const char* compositing);
  std::string GetCompositing();
  bool SetSampling(const char* sampling);
  std::string GetSampling();
  /// Deep rays "span" (front to back) or "gated" (only inside the object grown by its margin).
  bool SetDeepRays(const char* rays);
  std::string GetDeepRays();
  /// MIP/MinIP dimmed by the depth of each pixel's sample within its object.
  bool SetDepthCue(bool on);
  bool GetDepthCue();
  bool SetLabelMargin(double mm);
  double GetLabelMargin();
  bool SetTubeFactor(double factor);
  double GetTubeFactor();
  bool SetWindowLevel(double window, double level);
  double GetWindow();
  double GetLevel();
  bool SetTransferPreset(const char* name);
  ///@}

  ///@{
  /// What the mapper's last frame shows at a display position (origin bottom-left): the object
  /// index (-1 for nothing), a one-line description, and the click action (a tube hides its
  /// subtree, a label object itself; false when nothing is there).
  int PickObject(int x, int y);
  std::string DescribePick(int x, int y);
  bool HidePicked(int x, int y);
  ///@}

  /// Renders the study headless through the logic, for a camera and size, into `rgba` (4
  /// unsigned chars per pixel, premultiplied alpha, row 0 at the bottom): what the mapper lays
  /// over a window, for comparing with the window's pixels.
  bool RenderImage(vtkCamera* camera, int width, int height, vtkImageData* rgba);

#ifndef __VTK_WRAP__
  /// The logic itself, for C++ hosts (the module) that wire widgets to it.
  segrc::SegmentedRayCastLogic& GetLogic();
#endif

protected:
  vtkSegmentedRayCastStudy();
  ~vtkSegmentedRayCastStudy() override;

private:
  vtkSegmentedRayCastStudy(const vtkSegmentedRayCastStudy&) = delete;
  void operator=(const vtkSegmentedRayCastStudy&) = delete;

  struct Internals;
  Internals* Internal;
  std::string ErrorMessage;
};
