#pragma once
// The sections of segrc_bench_render, one file each beside the phantom's in BenchRender.cxx.
#include "BenchCommon.h"

namespace bench
{

/// The real data of ../shared/data, each in its first-picture view: the aorta CT with its level
/// set as a label, the MR crop with its 8 labels, the UNC vessel networks. Skipped, saying so,
/// where the data is absent.
void TimeRealData(const Options& options, Ratios& ratios);

/// The mapper in a vtkRenderWindow at 800^2, against vtkFixedPointVolumeRayCastMapper and
/// vtkGPUVolumeRayCastMapper (block MIP) in the same window and camera; returns the worst ratio
/// of each mode against the faster VTK mapper.
Ratios TimeWindow(const Options& options);

/// A 1024^3 int16 phantom with its label map and a tree of over a million tube points: set-up
/// time, memory beyond the volume and labels, frame times at 1024^2.
void TimeScale(const Options& options);

} // namespace bench
