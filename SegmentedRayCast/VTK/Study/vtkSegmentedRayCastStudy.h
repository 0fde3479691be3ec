#pragma once
/// @file vtkSegmentedRayCastStudy.h

#include <string>

#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include "SegmentedRayCastVTKModule.h"

class vtkCamera;
class vtkImageData;
class vtkSegmentedRayCastMapper;
class vtkTable;

#ifndef __VTK_WRAP__
namespace segrc
{
class SegmentedRayCastLogic;
struct QaPicture;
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
  /// A threshold set with SetThreshold stands in for the label map, as --threshold does.
  bool Load(const char* image, const char* labels, const char* tubes);
  bool LoadPhantom(int nx, int ny, int nz);
  bool HasStudy();
  /// Why the last call that returned false or -1 failed.
  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }
  /// Warnings of the last load, one per line.
  std::string GetWarnings();
  ///@}

  ///@{
  /// segrc_render's --threshold LO:HI and --threshold-keep ("all" or "largest"; "" for all), for
  /// the next Load: one object of the voxels from `low` to `high` (inclusive; +inf for "LO and
  /// above") instead of the label map. SetThresholdOf is --threshold-of: the image the threshold
  /// reads (a level set, a probability map on the image's grid); "" for the image itself.
  /// ClearThreshold goes back to label maps. Refused values keep the previous setting.
  bool SetThreshold(double low, double high, const char* keep);
  bool SetThresholdOf(const char* path);
  void ClearThreshold();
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
  /// How strongly MIP/MinIP grey takes each object's colour: 0 (grey, as segrc_render --grey)
  /// to 1 (the default), keeping the grey's lightness. False (with the reason) outside 0..1.
  bool SetTint(double tint);
  double GetTint();
  /// Hatch the MIP/MinIP pixels whose sample lies in a dilated object's margin shell (outside
  /// its own voxels, or a tube's own radius), as segrc_render --show-margin.
  bool SetShowMargin(bool on);
  bool GetShowMargin();
  bool SetLabelMargin(double mm);
  double GetLabelMargin();
  bool SetTubeFactor(double factor);
  double GetTubeFactor();
  bool SetWindowLevel(double window, double level);
  double GetWindow();
  double GetLevel();
  bool SetTransferPreset(const char* name);
  /// Back to the data's window (the 1st..99th percentile of the drawn objects' intensities),
  /// following what is shown, as the programs' default.
  bool ResetWindowLevel();
  ///@}

  ///@{
  /// segrc_render's camera: --view (anterior, posterior, left, right, superior, inferior, or
  /// their first letters; default anterior) and --focus (a label value, a label name or
  /// "tube:ID"; "" for everything drawn). FrameCamera sets `camera` to that view framing what is
  /// drawn now (the margin included), exactly as the programs frame a picture of that aspect
  /// (width / height); a camera with parallel projection on is framed as --parallel.
  bool SetView(const char* view);
  std::string GetView();
  bool Focus(const char* name);
  bool FrameCamera(vtkCamera* camera, double aspect);
  ///@}

  ///@{
  /// segrc_qa from a script. RunMarginQa takes the margins as --margins spells them ("1,2,3,5";
  /// "" for that default) and returns the report as the JSON of segrc_qa --json (each flag's
  /// suggested camera for 512x512, no pictures), or "" when refused (GetErrorMessage says why).
  /// The report stays until the next run or load.
  std::string RunMarginQa(const char* margins);
  std::string GetQaJson();
  /// A label object's shells (index as FindObject gives; nullptr for a tube or with no report):
  /// one row per margin, columns MarginMm, Voxels, Median, P95, Max, BrightShare. Owned by the
  /// study until the next run.
  vtkTable* GetQaShellTable(int object);
  /// How many structures the report flags next to an object.
  int GetNumberOfQaFlags(int object);
  /// Shows flag `flag` (0 = the first) of an object as segrc_qa's picture of it (the object
  /// alone, grey deep MIP at the flag's margin, from its surroundings to the structure's peak)
  /// and sets `camera` to the flag's suggested view, or with `side` to the view from 90 degrees
  /// round (segrc_qa's -b.png).
  bool ApplyQaView(int object, int flag, vtkCamera* camera);
  bool ApplyQaView(int object, int flag, vtkCamera* camera, bool side);
  /// Draws the flag's marks (the structure's outline and the ring round its centroid, as
  /// segrc_qa --pictures draws them) into `rgba`, RenderImage's picture through `camera`.
  bool DrawQaMarks(int object, int flag, vtkCamera* camera, vtkImageData* rgba);
  /// segrc_qa --export FILE --object NAME [--margin MM]: the object dilated by the margin
  /// (default: the largest of the report's margins) with its flagged structures as new labels;
  /// .seg.nrrd for 3D Slicer, or .nrrd/.nii.gz/.mha with an ITK-SNAP label file beside it. Runs
  /// the default QA first when there is no report. The voxels written: GetExportedLabel(i) and
  /// GetExportedVoxels(i), i < GetNumberOfExportedLabels().
  bool ExportDilatedObject(const char* path, const char* object, double margin);
  bool ExportDilatedObject(const char* path, const char* object);
  int GetNumberOfExportedLabels();
  int GetExportedLabel(int i);
  double GetExportedVoxels(int i);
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
  bool Export(const char* path, const char* object, const double* margin);
#ifndef __VTK_WRAP__
  // The report's flag `flag` of scene object `object`; throws naming `call` when there is none.
  const segrc::QaPicture& QaFlag(int object, int flag, const char* call);
#endif
  std::string ErrorMessage;
};
