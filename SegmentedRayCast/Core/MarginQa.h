#pragma once
/// @file MarginQa.h
/// @brief The margin QA report: what the image holds just outside each label object, at the
/// margins a user would dilate it by, and the bright structures there that suggest the
/// segmentation left something out.

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "Bounds.h"
#include "Camera.h"
#include "LabelMap.h"
#include "Scene.h"
#include "segrc_core_export.h"

namespace segrc
{

struct QaOptions
{
  /// The margins (mm) to report, ascending; the largest bounds the search.
  std::vector<double> marginsMm{ 1.0, 2.0, 3.0, 5.0 };
  /// A bright structure smaller than this (mm^3) is listed as noise, never flagged.
  double minStructureMm3 = 5.0;
  /// How far (mm) past the largest margin's shell a bright structure is traced: one whose
  /// connected bright voxels (in no object) reach this far beyond the shell, or the image's
  /// edge, runs on through the margin (a vessel, a sinus, a membrane) and is not part of the
  /// object.
  double passingTraceMm = 3.0;
  /// An object whose working buffers would need more than this is refused with an error that
  /// says so (a margin of hundreds of mm on a big volume), before anything is allocated.
  std::size_t maxWorkingBytes = std::size_t(4) << 30;
};

/// Intensity statistics of a set of voxels, NaN-marked ones left out (0 voxels: all values 0).
struct IntensityStats
{
  std::uint64_t voxels = 0;
  float median = 0.0f;
  float p95 = 0.0f;
  float max = 0.0f;
};

/// The shell between an object and the object dilated by `marginMm`, as the renderer dilates it
/// (its voxels, and the voxels whose centres lie in the union of its boundary voxels' spheres
/// grown by the margin), less every voxel some object owns: what the segmentation left out.
struct ShellStats
{
  double marginMm = 0.0;
  IntensityStats stats;
  /// The share of the shell's voxels brighter than the object's own 95th percentile.
  double brightShare = 0.0;
};

/// A connected (26-neighbour) set of bright shell voxels: brighter than the object's 95th
/// percentile, within the largest margin, in no object. It is flagged when it is at least
/// QaOptions::minStructureMm3, clearly bright (its mean above the object's 95th percentile by
/// the object's own spread, p95 - median: a noise cluster just over the p95 is not), and either no
/// tube explains it (under half its voxels lie in tubes) or it lies in a notch of the object (where
/// a vessel enters a hilum the label left out), and it does not pass through the margin (its bright
/// region, traced QaOptions::passingTraceMm past the largest margin's shell, ends there) unless it
/// lies in a notch.
struct ShellStructure
{
  std::uint64_t voxels = 0;
  double volumeMm3 = 0.0;
  glm::dvec3 centroidLps{ 0.0 };
  Bounds bounds;              ///< of its voxels (world, each voxel's box)
  double firstMarginMm = 0.0; ///< the smallest reported margin whose shell reaches it
  double wholeMarginMm = 0.0; ///< the smallest reported margin whose shell holds all of it
  double nearestMm = 0.0;     ///< how far its nearest voxel lies beyond the object's spheres
  float peak = 0.0f;          ///< its brightest voxel
  float mean = 0.0f;
  /// Other label objects (label values) it touches, and tubes (ids) whose spheres reach it.
  std::vector<std::uint16_t> touchesLabels;
  std::vector<int> touchesTubes;
  /// The share of its voxels that lie inside a tube's spheres (radius plus half a voxel).
  double shareInTubes = 0.0;
  /// On how many of the 6 axis directions from its centroid the object lies (within the
  /// object's box): 4 or more means it sits in a notch or hollow of the object.
  int enclosedSides = 0;
  /// Its bright region, traced past the largest margin's shell, goes on at least
  /// QaOptions::passingTraceMm further (or to the image's edge): it passes through the margin.
  /// Traced only for structures big and bright enough to be flagged otherwise.
  bool passing = false;
  /// How far (mm) beyond the object's spheres the traced region reaches (at most the largest
  /// margin plus the trace and a voxel); for an untraced structure, its own farthest voxel's.
  double reachMm = 0.0;
  /// The standard deviations (mm) of its voxel centres (and of the voxels traced past the shell)
  /// along their principal axes, largest first, and the shape they give (the eigenvalues of the
  /// covariance, l1 >= l2 >= l3): "tube" when l1 >= 4 l2 (one axis at least twice the next),
  /// else "sheet" when l2 >= 4 l3 (two axes at least twice the third), else "blob".
  glm::dvec3 axesMm{ 0.0 };
  std::string shape;
  bool flagged = false;
  std::string reason; ///< plain words: why it is flagged, or why not
  /// Its voxels (linear indices, ascending), kept for export only when it is flagged.
  std::vector<std::uint32_t> voxelIndices;
};

/// The report for one label object.
struct ObjectQa
{
  std::size_t object = 0; ///< scene object index
  std::uint16_t label = 0;
  std::string name;
  IntensityStats inside;
  std::vector<ShellStats> shells;         ///< one per reported margin
  std::vector<ShellStructure> structures; ///< largest first
  /// The object's edge lies outside its label all round: the smallest margin's shell is still
  /// nearer the object's median than its surroundings' (the largest margin's shell median), in
  /// an object whose contrast with its surroundings is at least twice its own spread (p95 -
  /// median). What a threshold set too tight gives.
  bool edgeOutside = false;
  bool flagged = false;
  std::string reason; ///< the object's summary in plain words
};

struct QaReport
{
  std::vector<double> marginsMm;
  double minStructureMm3 = 0.0;
  std::vector<ObjectQa> objects; ///< every label object, in scene order
  /// The most memory the report's working buffers held at once (one object's box at a time).
  std::size_t peakWorkingBytes = 0;
};

/// Builds the report for every label object of `scene`, whose voxels it reads from the scene's
/// label layers (Scene::LabelLayers). Per object it works in the object's box grown by the largest
/// margin: an exact Euclidean distance map to its boundary voxels' centres (4 bytes a box voxel)
/// and a component map (4 more), freed before the next object. Throws segrc::Error for margins that
/// are negative, not ascending, or over DisplayLimits::kMaxLabelMarginMm, and for an object whose
/// buffers would exceed QaOptions::maxWorkingBytes.
SEGRC_CORE_EXPORT QaReport MarginQa(const Scene& scene, const QaOptions& options = {});

/// A camera for looking at a structure: from outside, along the line from the object's centre
/// through the structure (so the structure lies in front of the object), framing the object as
/// dilated by `marginMm` together with the structure.
SEGRC_CORE_EXPORT Camera SuggestedView(const Scene& scene,
                                       const ObjectQa& object,
                                       const ShellStructure& structure,
                                       double marginMm,
                                       int width,
                                       int height);

/// The voxels of an object dilated by a margin with the renderer's semantics (its own voxels, and
/// voxels in no other object whose centres lie in its dilated spheres): ascending linear
/// indices. Costs the distance map of the object's grown box while it runs.
SEGRC_CORE_EXPORT std::vector<std::uint32_t> DilatedObjectVoxels(const Scene& scene,
                                                                 std::size_t object,
                                                                 double marginMm);

} // namespace segrc
