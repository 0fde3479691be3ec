#pragma once
// Private to Logic: the polylines of a VTK PolyData file, as the centreline reader needs them,
// read by the project's own parsers of the XML (.vtp) and legacy (.vtk) formats. VTK 9.1's
// readers crash on connectivity that points outside the point array, on String-typed arrays and
// on garbled LINES sections; these parsers check every count against the bytes present, every
// point id against the point count and every needed array's type before they use it.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace segrc
{

struct PolyLines
{
  std::vector<glm::dvec3> points;
  std::vector<std::vector<std::int64_t>> lines; ///< point ids, each in [0, points.size())
  /// Point arrays with one value a point; `otherArrays` lists the rest as "Name (what)".
  std::map<std::string, std::vector<double>> pointArrays;
  std::vector<std::string> otherArrays;
};

/// VTK XML PolyData: ascii, binary (base64) and appended (raw or base64) arrays, uncompressed or
/// zlib-compressed, UInt32 or UInt64 headers, either byte order, several pieces.
PolyLines ReadVtpPolyLines(const std::string& path);

/// VTK legacy PolyData, ASCII or BINARY, with the old (count-prefixed) or the 5.1 (OFFSETS and
/// CONNECTIVITY) cell layout; point arrays from SCALARS and FIELD sections.
PolyLines ReadLegacyPolyLines(const std::string& path);

/// The number type of an array: its size in bytes and kind ('i' signed integer, 'u' unsigned,
/// 'f' floating point).
struct NumberType
{
  std::size_t size;
  char kind;
};

/// One value of `type` stored at `p`, big-endian when `bigEndian` (this machine is
/// little-endian), as a double.
double DecodeNumber(const unsigned char* p, const NumberType& type, bool bigEndian);

/// Checks that every line's point ids lie inside the point array (both readers call it).
void CheckLineIds(const PolyLines& poly, const std::string& path);

} // namespace segrc
