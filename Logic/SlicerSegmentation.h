#pragma once
// Private to Logic: the segment table of a 3D Slicer segmentation file (.seg.nrrd), read from
// the NRRD header's key/value pairs (Segment<N>_ID, _Name, _Color, _LabelValue, _Layer).

#include <map>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

namespace segrc
{

struct SlicerSegment
{
  std::string id;
  std::string name;
  glm::vec4 color{ 1.0f };
  int labelValue = 1; ///< the voxel value of the segment in its layer
  int layer = 0;      ///< which layer (component) holds it
};

/// The segments the header lists, in their order; empty when the file is not a Slicer
/// segmentation. Files from Slicer before 4.11 give no _LabelValue and no _Layer: each segment
/// is then its own layer with the value 1, as Slicer wrote them. Throws segrc::Error naming the
/// file and the field for a malformed or out-of-range value (a layer beyond `layers`, a label
/// value outside 1..65535, a colour outside 0..1, a number past its range). Every
/// Segment<N>_ entry there is read, in the order of N; a gap in the numbering adds one warning.
std::vector<SlicerSegment> ParseSlicerSegments(const std::map<std::string, std::string>& header,
                                               unsigned layers,
                                               const std::string& path,
                                               std::vector<std::string>& warnings);

} // namespace segrc
