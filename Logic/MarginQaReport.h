#pragma once
/// @file MarginQaReport.h
/// @brief The margin QA report written out (a table, JSON), its pictures, and what it found
/// exported back as a segmentation for 3D Slicer or ITK-SNAP.

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "Camera.h"
#include "MarginQa.h"
#include "Study.h"
#include "segrc_logic_export.h"

namespace segrc
{

class SegmentedRayCastLogic;

/// The readable table: per object its own statistics, one row per margin, its structures
/// (size, centroid in LPS and RAS, first margin, touches, verdict) and its summary.
SEGRC_LOGIC_EXPORT void WriteQaTable(const QaReport& report, std::ostream& out);

/// What marks a flag's structure in a picture: the outline of its voxels' projected footprint
/// and a ring round its projected centroid, both in one colour that no object of the scene uses.
struct QaMarks
{
  int width = 0;
  int height = 0;
  /// Frame pixels (row 0 at the bottom) of the outline and the ring, each once.
  std::vector<std::uint32_t> pixels;
  /// The ring's centre in frame pixel coordinates (row 0 at the bottom, pixel centres at +0.5);
  /// off the picture when the centroid is behind the eye.
  glm::dvec2 centre{ 0.0 };
  double radius = 0.0; ///< of the ring, pixels
  std::array<std::uint8_t, 3> rgb{ 0, 0, 0 };
  bool visible = false; ///< whether the centroid lies in front of the eye, inside the picture
};

/// A flagged structure's pictures: which object and structure, the suggested camera and the
/// one from 90 degrees round (QaSideView), each picture's PNG path (empty when none was
/// written) and its marks.
struct QaPicture
{
  std::size_t object = 0;    ///< index in QaReport::objects
  std::size_t structure = 0; ///< index in ObjectQa::structures
  double marginMm = 0.0;
  Camera camera;
  Camera sideCamera;
  std::string png;
  std::string sidePng;
  QaMarks marks;
  QaMarks sideMarks;
};

/// The margins as segrc_qa's --margins spells them ("1,2,3,5"), in mm, as given (MarginQa checks
/// their order and range); an empty text gives no margin. Throws segrc::Error naming the item
/// that is not a number.
SEGRC_LOGIC_EXPORT std::vector<double> ParseQaMargins(const std::string& text);

/// The report as JSON text (with each flag's suggested camera and picture): what WriteQaJson
/// writes, without its last newline.
SEGRC_LOGIC_EXPORT std::string QaJson(const QaReport& report,
                                      const std::vector<QaPicture>& pictures);

/// The report as JSON (QaJson) in a file. Throws segrc::Error naming the file when it cannot be
/// written.
SEGRC_LOGIC_EXPORT void WriteQaJson(const QaReport& report,
                                    const std::vector<QaPicture>& pictures,
                                    const std::string& path);

/// Each flagged structure's suggested view: the camera of SuggestedView at the margin that holds
/// all of it (ShellStructure::wholeMarginMm), one per flag, in report order.
SEGRC_LOGIC_EXPORT std::vector<QaPicture> QaViews(const QaReport& report,
                                                  const Scene& scene,
                                                  int width,
                                                  int height);

/// The view of a finding from the side: the suggested camera turned 90 degrees about its up
/// axis through the structure's centroid, framing the same object and structure.
SEGRC_LOGIC_EXPORT Camera QaSideView(const Scene& scene,
                                     const QaReport& report,
                                     const QaPicture& finding);

/// Shows a finding in the logic's view: the object alone (every other object and tube hidden),
/// deep MIP, at the finding's margin, grey (tint 0) from the object's surroundings (black) to
/// the structure's peak (white). Returns the camera to look through: the suggested one, or
/// with `side` the one from 90 degrees round.
SEGRC_LOGIC_EXPORT Camera ShowQaFinding(SegmentedRayCastLogic& logic,
                                        const QaReport& report,
                                        const QaPicture& finding,
                                        bool side = false);

/// The colour that marks finds in the scene's pictures: of a few saturated colours, the one
/// farthest from every object's colour (never grey, which a grey picture holds).
SEGRC_LOGIC_EXPORT std::array<std::uint8_t, 3> QaMarkColour(const Scene& scene);

/// The marks of a finding's structure as `camera` sees it: each voxel's centre projected and
/// widened to its voxel's size on the screen, the outline of that footprint, and a ring round
/// the projected centroid. What the pictures, the viewer and Python draw.
SEGRC_LOGIC_EXPORT QaMarks QaFindingMarks(const Scene& scene,
                                          const QaReport& report,
                                          const QaPicture& finding,
                                          const Camera& camera);

/// Paints the marks, opaque, into an RGBA8 picture of the marks' size (row 0 at the bottom).
SEGRC_LOGIC_EXPORT void DrawQaMarks(const QaMarks& marks, std::vector<std::uint8_t>& rgba);

/// Renders each finding's two pictures (ShowQaFinding, the frame in the window it sets, then
/// its marks) to `folder`/qa-<label>-<n>.png and qa-<label>-<n>-b.png (the side view) and fills
/// in QaPicture's png, sidePng, marks and sideMarks. The logic's visibility is restored
/// afterwards; its display state is left at the last finding's.
SEGRC_LOGIC_EXPORT void RenderQaPictures(SegmentedRayCastLogic& logic,
                                         const QaReport& report,
                                         std::vector<QaPicture>& pictures,
                                         const std::string& folder);

/// The report of scene object `object`, which the user called `name`; throws segrc::Error
/// ("NAME is a tube, not a label object") when the report has none (tubes have no margin QA).
SEGRC_LOGIC_EXPORT const ObjectQa& LabelObjectQa(const QaReport& report,
                                                 std::size_t object,
                                                 const std::string& name);

/// Writes a label map on the scene's label grid (the study's image grid) that holds one object
/// dilated by a margin (the renderer's semantics: DilatedObjectVoxels) with the object's label,
/// name and colour, and, when `report` is given, that object's flagged structures as new labels
/// after the largest label of the scene, named "<object> miss <n>", every voxel of each kept
/// whatever the margin. A path ending in .seg.nrrd gets 3D Slicer's segment fields (ID, name,
/// colour, label value, layer, extent), and the structures that overlap the dilated object go to
/// a second layer (Slicer's overlapping segments); any other image path (.nrrd, .nii.gz, .mha)
/// the plain label map, where the structures win over the dilation, with an ITK-SNAP label
/// description file beside it (path + ".txt"). Returns the voxel count of each label as written,
/// in label order; a label with 0 voxels is left out of the file (the caller says so).
SEGRC_LOGIC_EXPORT std::vector<std::pair<std::uint16_t, std::uint64_t>> ExportDilatedObject(
  const Scene& scene,
  std::size_t object,
  double marginMm,
  const ObjectQa* report,
  const std::string& path);

} // namespace segrc
