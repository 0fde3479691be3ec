#pragma once
// Private to Logic: the bridge between ITK images and the core's Grid, and the checks every
// reader makes before it trusts a file. Only Logic's .cxx files include this.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <itkImage.h>
#include <itkImageFileWriter.h>
#include <itkImageIOBase.h>

#include "DecodingBudget.h"
#include "Error.h"
#include "Grid.h"

namespace segrc::itkbridge
{

using ImageIOPointer = itk::ImageIOBase::Pointer;

/// Registers the ITK image formats the project reads (once; ITK's factory list is global).
void RegisterImageFormats();

/// Opens the header of `path` (a file, or a folder holding a DICOM series) and checks that it holds
/// one scalar 3-D (or 2-D) volume. Throws segrc::Error naming the file otherwise.
struct OpenedImage
{
  ImageIOPointer io;
  std::vector<std::string> dicomFiles; // non-empty for a DICOM series folder
  std::string path;
  std::string readFrom;                // the header ITK reads: `path`, or a repaired copy of it
  std::shared_ptr<const void> scratch; // removes the repaired copy when the last user is done
  std::vector<std::string> warnings;
};
/// With `allowComponents` a file of several components per voxel is taken too (a layered Slicer
/// segmentation: one label layer per component); the caller reads them. `decoding` is what the
/// caller will allocate to decode the pixels, checked with the file's own bytes against the
/// memory limit before the pixel data are read (or inflated, for a gzip-compressed file).
OpenedImage OpenScalarImage(const std::string& path,
                            const char* role,
                            bool allowComponents = false,
                            const DecodingCost& decoding = {});

/// The header's free-text key/value pairs (NRRD "key:=value"), as ITK's reader kept them.
std::map<std::string, std::string> HeaderKeyValues(const OpenedImage& opened);

/// Pixels read from a file, kept alive by `owner`.
template<typename T>
struct Pixels
{
  Grid grid;
  std::shared_ptr<const void> owner;
  const T* data = nullptr;
  unsigned components = 1; ///< values per voxel, interleaved (voxel-major)
};

/// Reads the pixels in the file's own component type T (the caller dispatches on it), straight
/// into a buffer the core can adopt: no conversion, no second copy. A file that ends before its
/// pixel data does is an error, even where ITK's reader only prints a message (MetaImage, NIfTI,
/// GIPL and VTK in ITK 5.2 do).
/// Slices [begin, end) of the third axis; begin == end == 0 means every slice.
struct SliceRange
{
  int begin = 0;
  int end = 0;
  bool All() const { return begin == 0 && end == 0; }
};

/// With `slices`, only those slices: read alone where the format streams (uncompressed
/// MetaImage), else read whole and cut (the whole file's pixels held for the while). The grid is
/// then those slices' part of the file's.
template<typename T>
Pixels<T> ReadPixels(const OpenedImage& opened, SliceRange slices = {});

/// The geometry the header gives (validated), without reading the pixels.
Grid HeaderGrid(const OpenedImage& opened);

/// Calls f(T{}) with T the C++ type of an ITK component type.
template<typename F>
decltype(auto) DispatchComponent(itk::IOComponentEnum component, F&& f)
{
  switch (component)
  {
    case itk::IOComponentEnum::UCHAR:
      return f(std::uint8_t{});
    case itk::IOComponentEnum::CHAR:
      return f(std::int8_t{});
    case itk::IOComponentEnum::USHORT:
      return f(std::uint16_t{});
    case itk::IOComponentEnum::SHORT:
      return f(std::int16_t{});
    case itk::IOComponentEnum::UINT:
      return f(std::uint32_t{});
    case itk::IOComponentEnum::INT:
      return f(std::int32_t{});
    case itk::IOComponentEnum::ULONG:
    case itk::IOComponentEnum::ULONGLONG:
      return f(std::uint64_t{});
    case itk::IOComponentEnum::LONG:
    case itk::IOComponentEnum::LONGLONG:
      return f(std::int64_t{});
    case itk::IOComponentEnum::FLOAT:
      return f(float{});
    default:
      return f(double{});
  }
}

template<typename T>
Grid GridOf(const itk::Image<T, 3>* image)
{
  Grid grid;
  const auto size = image->GetLargestPossibleRegion().GetSize();
  for (unsigned a = 0; a < 3; ++a)
  {
    grid.dims[static_cast<int>(a)] = static_cast<int>(size[a]);
    grid.spacing[static_cast<int>(a)] = image->GetSpacing()[a];
    grid.origin[static_cast<int>(a)] = image->GetOrigin()[a];
    for (unsigned b = 0; b < 3; ++b)
    {
      // ITK's matrix is row-major with the axes as columns; GLM indexes [column][row].
      grid.direction[static_cast<int>(b)][static_cast<int>(a)] = image->GetDirection()[a][b];
    }
  }
  return grid;
}

template<typename T>
void SetGeometry(itk::Image<T, 3>* image, const Grid& grid)
{
  typename itk::Image<T, 3>::SpacingType spacing;
  typename itk::Image<T, 3>::PointType origin;
  typename itk::Image<T, 3>::DirectionType direction;
  for (unsigned a = 0; a < 3; ++a)
  {
    spacing[a] = grid.spacing[static_cast<int>(a)];
    origin[a] = grid.origin[static_cast<int>(a)];
    for (unsigned b = 0; b < 3; ++b)
    {
      direction[a][b] = grid.direction[static_cast<int>(b)][static_cast<int>(a)];
    }
  }
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
}

/// Wraps a core buffer as an ITK image without copying it (ITK does not free it).
template<typename T>
typename itk::Image<T, 3>::Pointer Wrap(const Grid& grid, const T* data)
{
  auto image = itk::Image<T, 3>::New();
  typename itk::Image<T, 3>::RegionType region;
  for (unsigned a = 0; a < 3; ++a)
  {
    region.SetSize(a, static_cast<itk::SizeValueType>(grid.dims[static_cast<int>(a)]));
  }
  image->SetRegions(region);
  SetGeometry(image.GetPointer(), grid);
  // ITK wants a mutable pointer; the writers only read from it.
  image->GetPixelContainer()->SetImportPointer(const_cast<T*>(data), grid.VoxelCount(), false);
  return image;
}

/// ITK's exception text without its trailing line breaks (for the one case that needs it: the
/// NRRD header repair). Users see Refused(io) instead.
std::string ItkMessage(const itk::ExceptionObject& e);

/// What the user is told when an ITK reader fails on a file that passed the project's checks.
std::string Refused(const itk::ImageIOBase& io);

/// Writes an ITK image of any pixel type and dimension in the format the extension names,
/// compressed where the format can be, turning ITK's exceptions into segrc::Error naming the file.
template<typename ImageType>
void Write(const ImageType* image, const std::string& path)
{
  RegisterImageFormats();
  auto writer = itk::ImageFileWriter<ImageType>::New();
  writer->SetInput(image);
  writer->SetFileName(path);
  writer->SetUseCompression(true);
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error(path + ": writing failed (no permission, a full disk, or an extension ITK "
                       "cannot write?)");
  }
}

} // namespace segrc::itkbridge
