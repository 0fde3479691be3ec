#pragma once
// Private to Logic: the pieces the .tre and the centreline readers share.

#include <string>
#include <vector>

#include "TubeTreeIO.h"

namespace segrc
{

/// Converts to LPS mm as the options say, rebuilds parent links for centreline files (which
/// have none), and builds (validates) the tree.
VesselTree FinishTree(std::vector<Tube> tubes,
                      const std::string& path,
                      const TubeReadOptions& options,
                      bool linkCenterlines = false);

VesselTree ReadTreFile(const std::string& path, const TubeReadOptions& options);
/// .vtp (XML) or .vtk (legacy) PolyData, one tube per polyline.
VesselTree ReadCenterlineFile(const std::string& path, const TubeReadOptions& options);

/// 3D Slicer Markups (.mrk.json): one tube per Curve or ClosedCurve, positions in the file's
/// coordinateSystem, radius from a "Radius" measurement's per-point values or else
/// options.curveRadiusMm (with a warning).
VesselTree ReadMarkupsCurves(const std::string& path, const TubeReadOptions& options);

/// Parent links for lines that lost them: a line whose first point lies on or next to another
/// line (within max(tolerance, that line's radius there)) becomes its child at the nearest point.
/// Ties between two lines that start at the same place go to the earlier one as the parent;
/// between points at the same distance, to the earlier line and point. A link that would close
/// a cycle is left out. The points are found through a grid, so the work grows about linearly
/// with the number of points; returns that work (the candidate points measured).
std::size_t LinkCenterlines(std::vector<Tube>& tubes, double toleranceInMm);

} // namespace segrc
