#include "ItkSupport.h"

#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include <itkGDCMImageIO.h>
#include <itkGDCMImageIOFactory.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkGiplImageIOFactory.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>
#include <itkImageSeriesReader.h>
#include <itkMetaImageIOFactory.h>
#include <itkNiftiImageIOFactory.h>
#include <itkNrrdImageIOFactory.h>
#include <itkVTKImageIOFactory.h>

#include "Error.h"

namespace segrc::itkbridge
{

void RegisterImageFormats()
{
  static std::once_flag once;
  std::call_once(once,
    []
    {
      itk::MetaImageIOFactory::RegisterOneFactory();
      itk::NrrdImageIOFactory::RegisterOneFactory();
      itk::NiftiImageIOFactory::RegisterOneFactory();
      itk::GiplImageIOFactory::RegisterOneFactory();
      itk::VTKImageIOFactory::RegisterOneFactory();
      itk::GDCMImageIOFactory::RegisterOneFactory();
    });
}

namespace
{
std::string ItkMessage(const itk::ExceptionObject& e)
{
  std::string message = e.GetDescription();
  while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
  {
    message.pop_back();
  }
  return message;
}

std::vector<std::string> DicomSeries(const std::string& folder)
{
  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(true);
  names->SetDirectory(folder);
  const auto& uids = names->GetSeriesUIDs();
  if (uids.empty())
  {
    throw Error(folder + ": the folder holds no DICOM series");
  }
  // Several series: take the one with the most slices, as a viewer's default would.
  std::vector<std::string> best;
  for (const std::string& uid : uids)
  {
    std::vector<std::string> files = names->GetFileNames(uid);
    if (files.size() > best.size())
    {
      best = std::move(files);
    }
  }
  return best;
}
} // namespace

OpenedImage OpenScalarImage(const std::string& path, const char* role)
{
  RegisterImageFormats();
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status))
  {
    throw Error(path + ": no such file or folder (" + role + ")");
  }
  OpenedImage opened;
  opened.path = path;
  std::string headerFile = path;
  if (fs::is_directory(status))
  {
    opened.dicomFiles = DicomSeries(path);
    headerFile = opened.dicomFiles.front();
    opened.io = itk::GDCMImageIO::New().GetPointer();
  }
  else
  {
    if (!std::ifstream(path).good())
    {
      throw Error(path + ": the file cannot be opened for reading (permissions?)");
    }
    opened.io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::IOFileModeEnum::ReadMode);
    if (!opened.io)
    {
      throw Error(path + ": unknown or unsupported image format (expected MetaImage, NRRD, NIfTI, "
                         "GIPL, VTK structured points or a DICOM series folder)");
    }
  }
  try
  {
    opened.io->SetFileName(headerFile);
    opened.io->ReadImageInformation();
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error(path + ": cannot read the image header: " + ItkMessage(e));
  }
  const itk::ImageIOBase& io = *opened.io;
  if (io.GetNumberOfComponents() != 1)
  {
    std::ostringstream message;
    message << path << ": the " << role << " has " << io.GetNumberOfComponents()
            << " components per voxel ("
            << itk::ImageIOBase::GetPixelTypeAsString(io.GetPixelType())
            << "); a scalar volume is needed";
    throw Error(message.str());
  }
  for (unsigned d = 3; d < io.GetNumberOfDimensions(); ++d)
  {
    if (io.GetDimensions(d) > 1)
    {
      throw Error(path + ": the " + role + " is a " + std::to_string(io.GetNumberOfDimensions()) +
        "-D image (" + std::to_string(io.GetDimensions(d)) +
        " volumes along axis " + std::to_string(d + 1) + "); a single 3-D volume is needed");
    }
  }
  return opened;
}

template <typename T>
typename itk::Image<T, 3>::Pointer Read(const OpenedImage& opened)
{
  using ImageType = itk::Image<T, 3>;
  try
  {
    typename ImageType::Pointer image;
    if (!opened.dicomFiles.empty())
    {
      auto reader = itk::ImageSeriesReader<ImageType>::New();
      reader->SetImageIO(opened.io);
      reader->SetFileNames(opened.dicomFiles);
      reader->Update();
      image = reader->GetOutput();
    }
    else
    {
      auto reader = itk::ImageFileReader<ImageType>::New();
      reader->SetImageIO(opened.io);
      reader->SetFileName(opened.path);
      reader->Update();
      image = reader->GetOutput();
    }
    image->DisconnectPipeline();
    return image;
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error(opened.path + ": reading the pixels failed (truncated or corrupt file?): " + ItkMessage(e));
  }
}

template <typename T>
void Write(const itk::Image<T, 3>* image, const std::string& path)
{
  RegisterImageFormats();
  auto writer = itk::ImageFileWriter<itk::Image<T, 3>>::New();
  writer->SetInput(image);
  writer->SetFileName(path);
  writer->SetUseCompression(true);
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error(path + ": writing failed: " + ItkMessage(e));
  }
}

#define SEGRC_INSTANTIATE(T)                                                                       \
  template itk::Image<T, 3>::Pointer Read<T>(const OpenedImage&);                                  \
  template void Write<T>(const itk::Image<T, 3>*, const std::string&);
SEGRC_INSTANTIATE(std::uint8_t)
SEGRC_INSTANTIATE(std::int16_t)
SEGRC_INSTANTIATE(std::uint16_t)
SEGRC_INSTANTIATE(std::int32_t)
SEGRC_INSTANTIATE(std::uint32_t)
SEGRC_INSTANTIATE(float)
SEGRC_INSTANTIATE(double)
#undef SEGRC_INSTANTIATE

} // namespace segrc::itkbridge
