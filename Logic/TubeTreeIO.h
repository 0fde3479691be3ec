#pragma once
/// @file TubeTreeIO.h
/// @brief Reading vessel trees: TubeTK/ITK .tre files and VTK PolyData centrelines.

#include <cstddef>
#include <string>
#include <vector>

#include "Grid.h"
#include "VesselTree.h"
#include "segrc_logic_export.h"

namespace segrc
{

/// The world frame a file's coordinates are in. ITK, TubeTK and this project use LPS; 3D Slicer
/// and VMTK write RAS, which is LPS with x and y negated.
enum class CoordinateFrame
{
  LPS,
  RAS
};

/// The unit of a file's radii.
enum class RadiusUnit
{
  Millimetre,
  Voxel ///< multiplied by TubeReadOptions::voxelSizeInMm
};

struct TubeReadOptions
{
  CoordinateFrame frame = CoordinateFrame::LPS;
  RadiusUnit radiusUnit = RadiusUnit::Millimetre;
  /// mm per voxel for RadiusUnit::Voxel; usually the image's smallest spacing.
  double voxelSizeInMm = 0.0;
  /// Point array holding the radius in a .vtp/.vtk centreline file; empty tries "Radius" and then
  /// "MaximumInscribedSphereRadius".
  std::string radiusArray;
  /// A centreline whose first point lies within this distance (mm) of another line, or within
  /// that line's radius there, becomes that line's child.
  double linkToleranceInMm = 1.0;
  /// The radius (mm) of Markups curves that carry no Radius measurement.
  double curveRadiusMm = 1.0;
  TreeValidation validation;
  /// Where a reader notes what the user should know (a default radius used); may be null.
  std::vector<std::string>* warnings = nullptr;
  /// When set, gets the number of points the linking of centrelines and curves measured: how a
  /// test checks that the work grows as n log n, not n squared.
  std::size_t* linkWork = nullptr;
};

/// Reads a vessel tree, choosing the reader by extension: .tre (MetaIO scene of Group and Tube
/// objects), .vtp/.vtk (PolyData, one tube per polyline) or .mrk.json (3D Slicer Markups, one
/// tube per curve). Points end up in world mm (LPS).
/// Throws segrc::Error naming the file for unreadable files, bad radii, a ParentID that names no
/// object, parent cycles and truncated point lists.
SEGRC_LOGIC_EXPORT VesselTree ReadTubeTree(const std::string& path,
                                           const TubeReadOptions& options = {});

/// Writes a .tre file (Scene → Group → Tube) that TubeTK, ITK and ReadTubeTree read back.
SEGRC_LOGIC_EXPORT void WriteTubeTree(const VesselTree& tree, const std::string& path);

/// Checks a tree against the image it belongs to: when most points fall outside the image,
/// returns a warning that says so and names the likely cause (RAS vs LPS, voxel vs mm).
SEGRC_LOGIC_EXPORT std::vector<std::string> CheckTubesAgainstImage(const VesselTree& tree,
                                                                   const Grid& image,
                                                                   const std::string& path);

} // namespace segrc
