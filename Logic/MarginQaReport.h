#pragma once
/// @file MarginQaReport.h
/// @brief The margin QA report written out (a table, JSON), its pictures, and what it found
/// exported back as a segmentation for 3D Slicer or ITK-SNAP.

#include <iosfwd>
#include <string>
#include <vector>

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

/// A flagged structure's picture: which object and structure, the camera, and the PNG's path
/// (empty when none was written).
struct QaPicture
{
  std::size_t object = 0;    ///< index in QaReport::objects
  std::size_t structure = 0; ///< index in ObjectQa::structures
  double marginMm = 0.0;
  Camera camera;
  std::string png;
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

/// Shows a finding in the logic's view: the object alone (every other object and tube hidden),
/// deep MIP, at the finding's margin, grey from the object's surroundings (black) to the
/// structure's peak (white). Returns the camera to look through.
SEGRC_LOGIC_EXPORT Camera ShowQaFinding(SegmentedRayCastLogic& logic,
                                        const QaReport& report,
                                        const QaPicture& finding);

/// Renders each picture (ShowQaFinding, then the frame with the data's window) to
/// `folder`/qa-<label>-<n>.png and fills in QaPicture::png. The logic's visibility is restored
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
