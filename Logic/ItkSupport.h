#pragma once
// Private to Logic: the bridge between ITK images and the core's Grid, and the checks every
// reader makes before it trusts a file. Only Logic's .cxx files include this.

#include <string>
#include <vector>

#include <itkImage.h>
#include <itkImageIOBase.h>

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
};
OpenedImage OpenScalarImage(const std::string& path, const char* role);

/// Reads the image as pixel type T (ITK converts from the file's type when they differ).
template <typename T>
typename itk::Image<T, 3>::Pointer Read(const OpenedImage& opened);

template <typename T>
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

template <typename T>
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
template <typename T>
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

/// Writes an ITK image, turning ITK's exceptions into segrc::Error naming the file.
template <typename T>
void Write(const itk::Image<T, 3>* image, const std::string& path);

} // namespace segrc::itkbridge
