#pragma once
/// @file InfoReport.h
/// @brief The `info` report of a study: geometry, intensities, objects, boundary voxels, trees.

#include <iosfwd>

#include "Study.h"
#include "segrc_logic_export.h"

namespace segrc
{

/// Writes the report. It extracts the boundary voxels (the points the renderer will project) and
/// reports their count, bounding box and memory per object.
SEGRC_LOGIC_EXPORT void WriteInfoReport(const Study& study, std::ostream& out);

} // namespace segrc
