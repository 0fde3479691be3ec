#pragma once
// What segrc_bench_render's sections share: options, frame timing, VTK's block MIP on the same
// camera, the table and the ratios the last lines summarise.
#include <map>
#include <string>
#include <vector>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "Renderer.h"

class vtkDataArray;
class vtkFixedPointVolumeRayCastMapper;
class vtkImageData;
class vtkRenderWindow;
class vtkRenderer;
class vtkVolume;
class vtkVolumeProperty;

namespace bench
{

struct Options
{
  int frames = 5;
  bool quick = false;
  bool brickSkipping = true;
  bool capCulling = true;
  bool scale = false;
  bool trace = false; ///< interactive: every moving frame's time, k and reuse, one line each
  /// interactive: the mapper's InteractiveSampleDistance (mm; 0, its default, twice the still
  /// step)
  double interactiveStepMm = 0.0;
  std::vector<std::string> only; ///< sections to run; empty: all but the scale case
  std::string shared;
  bool Runs(const std::string& section) const;
};

/// The median frame time of `frames` frames after one warm-up, as an interactive view sees it:
/// one FrameRenderer, buffers reused. Stats are the last frame's.
struct Timed
{
  double ms = 0.0;
  segrc::FrameStats stats;
};
Timed TimeFrames(const segrc::Scene& scene,
                 const segrc::Camera& camera,
                 const segrc::DisplayState& display,
                 const Options& options);

/// The anterior-oblique view that frames the whole block from far away (today's main cases).
segrc::Camera FarView(const segrc::Grid& grid, int size, const glm::dvec3& from);

/// A view that frames the drawn objects (as the programs' first picture does) and then moves in
/// or out until they cover about `fill` of the viewport, with the clipping range left room for
/// a 6 mm margin.
segrc::Camera FilledView(const segrc::Scene& scene,
                         const segrc::Camera& start,
                         double fill,
                         double* achieved = nullptr);

/// Shows only the objects for which keep(object index) is true.
template<typename Keep>
void ShowOnly(segrc::Scene& scene, Keep keep)
{
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    scene.Object(o).visible = keep(o);
  }
}

/// VTK's block MIP (vtkFixedPointVolumeRayCastMapper, offscreen) of the same image (shared, not
/// copied) on the same camera and sample step.
class VtkBlockMip
{
public:
  VtkBlockMip(const segrc::Volume& image, double step);
  ~VtkBlockMip();
  double Render(const segrc::Camera& camera, int frames);

private:
  vtkSmartPointer<vtkImageData> data_;
  vtkSmartPointer<vtkFixedPointVolumeRayCastMapper> mapper_;
  vtkSmartPointer<vtkVolumeProperty> property_;
  vtkSmartPointer<vtkVolume> volume_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkRenderWindow> window_;
};

/// Sets a fixed-point mapper to block MIP at `step` mm, one ray per pixel, every thread: the
/// VTK side of every comparison.
void SetUpBlockMip(vtkFixedPointVolumeRayCastMapper* mapper, double step);

/// Puts an image over a volume (ImageDataOverVolume's) where the fixed-point mapper draws it
/// where the core does: the image without its direction, the volume's matrix with it.
void PlaceForFixedPoint(const segrc::Grid& grid, vtkImageData* data, vtkVolume* volume);

/// Opacity 0 at the image's smallest value to 1 at its largest, trilinear: what VTK's block MIP
/// needs to draw anything.
void SetUpRampOpacity(const segrc::Volume& image, vtkVolumeProperty* property);

/// Ratios to VTK by mode ("superficial", "deep"), for the summary lines.
using Ratios = std::map<std::string, std::vector<double>>;

/// The table every timed section prints, and its rows; a row adds its ratio to `ratios`.
void PrintHeader(const char* title);
void PrintRow(const std::string& name,
              const std::string& mode,
              const Timed& t,
              double vtkMs,
              Ratios& ratios);

double GeometricMean(const std::vector<double>& v);
double Smallest(const std::vector<double>& v);

} // namespace bench
