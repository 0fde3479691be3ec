#pragma once
// The sections of segrc_bench_render, one file each beside the phantom's in BenchRender.cxx.
#include <memory>
#include <string>

#include "BenchCommon.h"
#include "StandardViews.h"

namespace segrc
{
struct Study;
}

namespace bench
{

/// A real data set's scene together with what it refers to, and the view its first picture
/// takes.
struct RealData
{
  std::string name;
  segrc::StandardView view = segrc::StandardView::Anterior;
  bool tubes = false;
  std::shared_ptr<segrc::Study> study;
  std::shared_ptr<segrc::Scene> scene;
};

/// The MR crop of ../shared/data/itksnap_mricrop with its 8 labels, and a UNC network (`id`
/// 002, 003, 004) of ../shared/data/tubetk_unc_mra, its grey volume made from its vessel mask.
/// Throw segrc::Error when a file cannot be read.
RealData MrCrop(const std::string& folder);
RealData Unc(const std::string& folder, const std::string& id);

/// The real data of ../shared/data, each in its first-picture view: the aorta CT with its level
/// set as a label, the MR crop with its 8 labels, the UNC vessel networks. Skipped, saying so,
/// where the data is absent.
void TimeRealData(const Options& options, Ratios& ratios);

/// The mapper in a vtkRenderWindow at 800^2, against vtkFixedPointVolumeRayCastMapper and
/// vtkGPUVolumeRayCastMapper (block MIP) in the same window and camera; returns the worst ratio
/// of each mode against the faster VTK mapper.
Ratios TimeWindow(const Options& options);

/// The mapper in an 800^2 window driven as VTK's interactor drives one (15 frames a second while
/// moving, still at rest): a rotation and a margin drag per case, against
/// vtkFixedPointVolumeRayCastMapper's rotation with its own frame budget.
struct InteractiveSummary
{
  bool ran = false;
  double budgetMs = 0.0;
  double worstMedianMs = 0.0; ///< the largest median frame while moving, over the cases
  double worstFrameMs = 0.0;  ///< the largest frame after each case's first two
  double worstMedianK = 0.0;  ///< the largest median image sample distance while moving
  double vtkMedianK = 0.0;    ///< VTK's median k in the rotation of that case's view
  bool stillIdentical = true; ///< every still frame the core's full frame, bit for bit
  double dragDeep = 0.0;      ///< growing drag at k = 1 over fresh frames, worst of two
  double dragSuperficial = 0.0;
};
InteractiveSummary TimeInteractive(const Options& options);

/// A 1024^3 int16 phantom with its label map and a tree of over a million tube points: set-up
/// time, memory beyond the volume and labels, frame times at 1024^2.
void TimeScale(const Options& options);

} // namespace bench
