// The binary image headers: NIfTI-1/-2 (and Analyze) and GIPL.
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "Error.h"
#include "FileChecks.h"
#include "ImageHeaderSupport.h"

namespace segrc::itkbridge::headers
{

namespace
{
using files::Integer;
using files::Number;
using files::Words;
// NIfTI-1 and NIfTI-2 (.nii, .nii.gz, .hdr/.img): every header field ITK's reader uses.
std::uint64_t NiftiTypeSize(const std::string& path, std::int64_t datatype, std::int64_t bitpix)
{
  static const std::map<std::int64_t, std::uint64_t> bits = {
    { 2, 8 },   { 4, 16 },   { 8, 32 },   { 16, 32 },   { 64, 64 },
    { 256, 8 }, { 512, 16 }, { 768, 32 }, { 1024, 64 }, { 1280, 64 }
  };
  const auto it = bits.find(datatype);
  if (it == bits.end())
  {
    throw Error(path + ": NIfTI datatype " + std::to_string(datatype) +
                " is not a scalar type this reader takes (complex, RGB and vector images are not "
                "scalar volumes)");
  }
  if (static_cast<std::uint64_t>(bitpix) != it->second)
  {
    throw Error(path + ": NIfTI bitpix " + std::to_string(bitpix) + " does not match datatype " +
                std::to_string(datatype) + " (" + std::to_string(it->second) + " bits)");
  }
  return it->second / 8;
}

double TypeMaximum(std::int64_t datatype)
{
  switch (datatype)
  {
    case 2:
      return 255.0;
    case 256:
      return 128.0;
    case 4:
      return 32768.0;
    case 512:
      return 65535.0;
    case 8:
    case 768:
      return 4294967295.0;
    case 1024:
    case 1280:
      return 1.8446744073709552e19;
    default:
      return 1.0; // float types: the values themselves are checked after reading
  }
}

// A NIfTI-1 or NIfTI-2 header: the same fields at other offsets and widths in each version.
struct NiftiHeader
{
  BinaryHeader h;
  bool nifti2 = false;

  // dim[i]: 16-bit at 40 (NIfTI-1), 64-bit at 16 (NIfTI-2).
  std::int64_t Dimension(std::size_t i) const
  {
    return nifti2 ? static_cast<std::int64_t>(h.Unsigned(16 + 8 * i, 8)) : h.Signed16(40 + 2 * i);
  }
  // A float field at `at1` (NIfTI-1), a double at `at2` (NIfTI-2).
  double Real(std::size_t at1, std::size_t at2) const
  {
    return nifti2 ? h.Double(at2) : static_cast<double>(h.Float(at1));
  }
  // A 16-bit code at `at1` (NIfTI-1), 32-bit at `at2` (NIfTI-2).
  std::int64_t Code(std::size_t at1, std::size_t at2) const
  {
    return nifti2 ? static_cast<std::int64_t>(static_cast<std::int32_t>(h.Unsigned(at2, 4)))
                  : h.Signed16(at1);
  }
  double VoxOffset() const
  {
    return nifti2 ? static_cast<double>(static_cast<std::int64_t>(h.Unsigned(168, 8)))
                  : static_cast<double>(h.Float(108));
  }
};

// sizeof_hdr gives the version (348 or 540) and the byte order (in which it reads so).
NiftiHeader ReadNiftiVersion(const std::string& path, const std::vector<std::uint8_t>& head)
{
  CheckHeadLength(path, head, "NIfTI", 348);
  NiftiHeader n{ BinaryHeader{ head.data(), false } };
  const std::uint64_t sizeofHdr = n.h.Unsigned(0, 4);
  n.h.swap = sizeofHdr != 348 && sizeofHdr != 540;
  n.nifti2 = n.h.Unsigned(0, 4) == 540;
  if (n.h.Unsigned(0, 4) != 348 && !n.nifti2)
  {
    throw Error(path + ": sizeof_hdr is neither 348 (NIfTI-1) nor 540 (NIfTI-2)");
  }
  if (n.nifti2 && head.size() < 540)
  {
    throw Error(path + ": the file is too short to hold a NIfTI-2 header");
  }
  return n;
}

// dim[0] axes, each of dim[1..] voxels.
std::vector<std::int64_t> NiftiSizes(const std::string& path, const NiftiHeader& n)
{
  const std::int64_t ndim = n.Dimension(0);
  if (ndim < 1 || ndim > 7)
  {
    throw Error(path + ": NIfTI dim[0] = " + std::to_string(ndim) + "; it must be 1 to 7");
  }
  std::vector<std::int64_t> sizes;
  for (std::int64_t d = 1; d <= ndim; ++d)
  {
    const std::int64_t size = n.Dimension(static_cast<std::size_t>(d));
    if (size < 1 || size > kMaxAxis)
    {
      throw Error(path + ": NIfTI dim[" + std::to_string(d) + "] = " + std::to_string(size) +
                  "; sizes must be 1 to " + std::to_string(kMaxAxis));
    }
    sizes.push_back(size);
  }
  return sizes;
}

// scl_slope and scl_inter: finite, and not scaling the data type's range beyond float's.
void CheckNiftiScaling(const std::string& path, const NiftiHeader& n, std::int64_t datatype)
{
  const double slope = n.Real(112, 176);
  const double inter = n.Real(116, 184);
  CheckFinite(path, "scl_slope", slope);
  CheckFinite(path, "scl_inter", inter);
  if (slope != 0.0 && std::abs(slope) * TypeMaximum(datatype) + std::abs(inter) >
                        static_cast<double>(std::numeric_limits<float>::max()))
  {
    throw Error(path + ": scl_slope " + std::to_string(slope) + " and scl_inter " +
                std::to_string(inter) + " scale this data type beyond the float range");
  }
}

// The orientation: ITK takes an SVD of the sform or the qform matrix in float, which never
// ends for entries whose squares overflow. Real transforms are rotations (|b|, |c|, |d| <= 1)
// times spacings and offsets within the bounds every grid has (1e6 mm, 1e8 mm).
double Bounded(const std::string& path, const std::string& field, double value, double bound)
{
  CheckFinite(path, field, value);
  if (!(std::abs(value) <= bound))
  {
    throw Error(path + ": " + field + " holds " + FormatNumber(value) + "; at most " +
                FormatNumber(bound) + " in magnitude is meaningful");
  }
  return value;
}

// The quaternion, its offset and pixdim[1..3] (of the first ndim axes).
void CheckNiftiQform(const std::string& path, const NiftiHeader& n, std::int64_t ndim)
{
  for (std::size_t q = 0; q < 6; ++q)
  {
    Bounded(path,
            q < 3 ? "quatern_b/c/d" : "qoffset_x/y/z",
            n.Real(256 + 4 * q, 352 + 8 * q),
            q < 3 ? 2.0 : 1e8);
  }
  for (std::int64_t d = 1; d <= std::min<std::int64_t>(ndim, 3); ++d)
  {
    Bounded(path,
            "pixdim[" + std::to_string(d) + "]",
            n.Real(76 + 4 * static_cast<std::size_t>(d), 104 + 8 * static_cast<std::size_t>(d)),
            1e6);
  }
}

std::int64_t NiftiCode(const std::string& path,
                       const NiftiHeader& n,
                       std::size_t at1,
                       std::size_t at2,
                       const char* field)
{
  const std::int64_t v = n.Code(at1, at2);
  if (v < 0 || v > 5)
  {
    throw Error(path + ": " + field + " is " + std::to_string(v) + "; NIfTI defines 0 to 5");
  }
  return v;
}

// The sform rows: bounded entries and, when the sform is used, no (nearly) zero axis.
void CheckNiftiSform(const std::string& path, const NiftiHeader& n, std::int64_t sformCode)
{
  std::array<std::array<double, 4>, 3> srow{};
  for (std::size_t r = 0; r < 3; ++r)
  {
    for (std::size_t c = 0; c < 4; ++c)
    {
      srow[r][c] = Bounded(path,
                           "the sform (srow_x..srow_z)",
                           n.Real(280 + 16 * r + 4 * c, 400 + 32 * r + 8 * c),
                           c < 3 ? 1e6 : 1e8);
    }
  }
  if (sformCode > 0)
  {
    for (std::size_t c = 0; c < 3; ++c)
    {
      const double norm = std::hypot(srow[0][c], srow[1][c], srow[2][c]);
      if (!(norm > 1e-6))
      {
        throw Error(path + ": the sform's column " + std::to_string(c + 1) +
                    " is (nearly) zero, so the voxel axes are undefined");
      }
    }
  }
}

// Where the pixels are: after vox_offset in this file (.nii), or in the .img beside a .hdr.
void CheckNiftiPixels(const std::string& path, bool nifti2, double voxOffset, std::uint64_t bytes)
{
  const bool gz = files::EndsWith(path, ".gz");
  std::string data = path;
  if (files::EndsWith(path, ".hdr") || files::EndsWith(path, ".hdr.gz"))
  {
    data = path.substr(0, path.size() - (gz ? 7 : 4)) + (gz ? ".img.gz" : ".img");
  }
  const double minimumOffset = data == path ? (nifti2 ? 544.0 : 352.0) : 0.0;
  if (voxOffset < minimumOffset || voxOffset > 1e15)
  {
    throw Error(path + ": vox_offset " + std::to_string(voxOffset) +
                " lies outside the file (at least " +
                std::to_string(static_cast<int>(minimumOffset)) + ")");
  }
  CheckWholeFile(data, gz, static_cast<std::uint64_t>(voxOffset) + bytes);
}

} // namespace

void CheckNifti(const std::string& path, const DecodingCost& decoding)
{
  const std::vector<std::uint8_t> head = Head(path, 544);
  const NiftiHeader n = ReadNiftiVersion(path, head);
  const std::vector<std::int64_t> sizes = NiftiSizes(path, n);
  const auto datatype = static_cast<std::int64_t>(n.h.Unsigned(n.nifti2 ? 12 : 70, 2));
  const auto bitpix = static_cast<std::int64_t>(n.h.Unsigned(n.nifti2 ? 14 : 72, 2));
  const std::uint64_t typeSize = NiftiTypeSize(path, datatype, bitpix);
  const std::uint64_t bytes = PayloadBytes(path, "the NIfTI dim field", sizes, typeSize);
  CheckDecoding(path, decoding, { sizes, 1, typeSize, datatype == 512 });
  const double voxOffset = n.VoxOffset();
  CheckFinite(path, "vox_offset", voxOffset);
  CheckNiftiScaling(path, n, datatype);
  CheckNiftiQform(path, n, static_cast<std::int64_t>(sizes.size()));
  NiftiCode(path, n, 252, 344, "qform_code");
  CheckNiftiSform(path, n, NiftiCode(path, n, 254, 348, "sform_code"));
  CheckNiftiPixels(path, n.nifti2, voxOffset, bytes);
}

// GIPL (.gipl, .gipl.gz): a 256-byte big-endian header.
void CheckGipl(const std::string& path, const DecodingCost& decoding)
{
  const bool gz = files::EndsWith(path, ".gz");
  const std::vector<std::uint8_t> head = Head(path, 256);
  CheckHeadLength(path, head, "GIPL", 256);
  const BinaryHeader h{ head.data(), true };
  const std::uint64_t magic = h.Unsigned(252, 4);
  if (magic != 0xefffe9b0u && magic != 0x2ae389b8u)
  {
    throw Error(path + ": not a GIPL file (its magic number is missing)");
  }
  std::vector<std::int64_t> sizes;
  for (std::size_t d = 0; d < 4; ++d)
  {
    const auto n = static_cast<std::int64_t>(h.Unsigned(2 * d, 2));
    if (d < 3 && n < 1)
    {
      throw Error(path + ": GIPL size " + std::to_string(d + 1) + " is 0");
    }
    if (d == 3 && n > 1)
    {
      throw Error(path + ": the GIPL file holds " + std::to_string(n) +
                  " volumes; a single 3-D volume is needed");
    }
    sizes.push_back(std::max<std::int64_t>(1, n));
  }
  static const std::map<std::uint64_t, std::uint64_t> typeSizes = {
    { 1, 1 }, { 7, 1 }, { 8, 1 }, { 15, 2 }, { 16, 2 }, { 31, 4 }, { 32, 4 }, { 64, 4 }, { 65, 8 }
  };
  const std::uint64_t type = h.Unsigned(8, 2);
  const auto it = typeSizes.find(type);
  if (it == typeSizes.end())
  {
    throw Error(path + ": GIPL image type " + std::to_string(type) +
                " is not a scalar type this reader takes");
  }
  for (std::size_t d = 0; d < 3; ++d)
  {
    const double spacing = h.Float(10 + 4 * d);
    if (!(spacing > 0.0) || !std::isfinite(spacing))
    {
      throw Error(path + ": GIPL pixel size " + std::to_string(d + 1) + " is " +
                  std::to_string(spacing) + "; it must be positive and finite");
    }
    CheckFinite(path, "the GIPL origin", h.Double(204 + 8 * d));
  }
  const std::uint64_t bytes = PayloadBytes(path, "the GIPL sizes", sizes, it->second);
  CheckDecoding(path, decoding, { sizes, 1, it->second, type == 15 });
  CheckWholeFile(path, gz, 256 + bytes);
}

} // namespace segrc::itkbridge::headers
