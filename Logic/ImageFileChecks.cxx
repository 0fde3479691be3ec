#include "ImageFileChecks.h"

#include <cstring>

#include "FileChecks.h"
#include "ImageHeaderSupport.h"

namespace segrc::itkbridge
{

namespace
{
using namespace headers;

ImageFormat Sniff(const std::string& path)
{
  const std::vector<std::uint8_t> head = Head(path, 348);
  auto starts = [&](const char* magic)
  {
    const std::size_t n = std::strlen(magic);
    return head.size() >= n && std::memcmp(head.data(), magic, n) == 0;
  };
  if (starts("NRRD000"))
  {
    return ImageFormat::Nrrd;
  }
  if (starts("# vtk DataFile"))
  {
    return ImageFormat::VtkLegacy;
  }
  if (files::EndsWith(path, ".mha") || files::EndsWith(path, ".mhd"))
  {
    return ImageFormat::MetaImage;
  }
  if (files::EndsWith(path, ".gipl") || files::EndsWith(path, ".gipl.gz"))
  {
    return ImageFormat::Gipl;
  }
  if (files::EndsWith(path, ".nii") || files::EndsWith(path, ".nii.gz") ||
      files::EndsWith(path, ".hdr") || files::EndsWith(path, ".hdr.gz"))
  {
    return ImageFormat::Nifti;
  }
  if (files::EndsWith(path, ".nrrd") || files::EndsWith(path, ".nhdr"))
  {
    return ImageFormat::Nrrd; // named NRRD without the magic: CheckNrrd says so
  }
  if (files::EndsWith(path, ".vtk"))
  {
    return ImageFormat::VtkLegacy;
  }
  return ImageFormat::Other;
}
} // namespace

ImageFormat CheckImageFile(const std::string& path, const DecodingCost& decoding)
{
  const ImageFormat format = Sniff(path);
  switch (format)
  {
    case ImageFormat::MetaImage:
      CheckMetaImage(path, decoding);
      break;
    case ImageFormat::Nrrd:
      CheckNrrd(path, decoding);
      break;
    case ImageFormat::Nifti:
      CheckNifti(path, decoding);
      break;
    case ImageFormat::Gipl:
      CheckGipl(path, decoding);
      break;
    case ImageFormat::VtkLegacy:
      CheckVtkImage(path, decoding);
      break;
    case ImageFormat::Other:
      break;
  }
  return format;
}

const char* ItkReaderName(ImageFormat format)
{
  switch (format)
  {
    case ImageFormat::MetaImage:
      return "MetaImageIO";
    case ImageFormat::Nrrd:
      return "NrrdImageIO";
    case ImageFormat::Nifti:
      return "NiftiImageIO";
    case ImageFormat::Gipl:
      return "GiplImageIO";
    case ImageFormat::VtkLegacy:
      return "VTKImageIO";
    case ImageFormat::Other:
      break;
  }
  return "";
}

} // namespace segrc::itkbridge
