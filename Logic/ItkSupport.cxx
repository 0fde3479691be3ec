#include "ItkSupport.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include <itkGDCMImageIO.h>
#include <itkGDCMImageIOFactory.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkGiplImageIO.h>
#include <itkGiplImageIOFactory.h>
#include <itkImageIOFactory.h>
#include <itkImageSeriesReader.h>
#include <itkMetaDataObject.h>
#include <itkMetaImageIO.h>
#include <itkMetaImageIOFactory.h>
#include <itkNiftiImageIO.h>
#include <itkNiftiImageIOFactory.h>
#include <itkNrrdImageIO.h>
#include <itkNrrdImageIOFactory.h>
#include <itkVTKImageIO.h>
#include <itkVTKImageIOFactory.h>

#include "Error.h"
#include "FileChecks.h"
#include "ImageFileChecks.h"
#include "ImageHeaderSupport.h"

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

std::string Refused(const itk::ImageIOBase& io)
{
  // ITK's own text names its source files and classes; the user gets the project's words.
  return std::string("ITK's ") + io.GetNameOfClass() +
         " reader refused the file, although its header passed the project's checks (a damaged "
         "file, or a feature of the format that reader lacks)";
}

std::string ItkMessage(const itk::ExceptionObject& e)
{
  std::string message = e.GetDescription();
  while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
  {
    message.pop_back();
  }
  return message;
}

namespace
{
// ITK's own warnings off while one object works (ITK has only the global switch), so that a
// folder with no series is said once, in the project's words, not first by ITK on stderr.
class QuietItk
{
public:
  QuietItk()
    : was_(itk::Object::GetGlobalWarningDisplay())
  {
    itk::Object::SetGlobalWarningDisplay(false);
  }
  ~QuietItk() { itk::Object::SetGlobalWarningDisplay(was_); }
  QuietItk(const QuietItk&) = delete;
  QuietItk& operator=(const QuietItk&) = delete;

private:
  bool was_;
};

std::vector<std::string> DicomSeries(const std::string& folder)
{
  const QuietItk quiet;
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

namespace
{
// teem (ITK's NRRD library) rejects a header that gives per-axis "spacings" together with a
// "space" field, though VTK and many writers produce it (VTK's own headsq sample does). For a
// detached header, read a copy without the "space" line, with its data file paths made absolute.
bool RepairNrrdSpacingWithSpace(OpenedImage& opened)
{
  namespace fs = std::filesystem;
  std::ifstream in(opened.path);
  std::vector<std::string> lines;
  std::string line;
  bool hasSpace = false;
  bool hasSpacings = false;
  bool attached = true;
  bool listFollows = false;
  const fs::path folder = fs::absolute(opened.path).parent_path();
  while (std::getline(in, line))
  {
    if (line.empty() && !listFollows)
    {
      break; // an attached header ends at a blank line, and the data follows
    }
    if (listFollows)
    {
      lines.push_back((folder / line).string());
      continue;
    }
    if (line.rfind("space:", 0) == 0)
    {
      hasSpace = true;
      continue;
    }
    hasSpacings = hasSpacings || line.rfind("spacings:", 0) == 0;
    if (line.rfind("data file:", 0) == 0 || line.rfind("datafile:", 0) == 0)
    {
      attached = false;
      std::string value = line.substr(line.find(':') + 1);
      value.erase(0, value.find_first_not_of(' '));
      listFollows = value.rfind("LIST", 0) == 0;
      line = listFollows ? line : "data file: " + (folder / value).string();
    }
    lines.push_back(line);
  }
  if (!hasSpace || !hasSpacings || attached)
  {
    return false;
  }
  const fs::path copy =
    fs::temp_directory_path() / ("segrc-" +
                                 std::to_string(std::hash<std::string>{}(opened.path) ^
                                                reinterpret_cast<std::uintptr_t>(&opened)) +
                                 ".nhdr");
  std::ofstream out(copy);
  for (const std::string& l : lines)
  {
    out << l << "\n";
  }
  out.close();
  opened.readFrom = copy.string();
  opened.scratch = std::shared_ptr<const void>(nullptr,
                                               [copy](const void*)
                                               {
                                                 std::error_code ec;
                                                 fs::remove(copy, ec);
                                               });
  opened.warnings.push_back(
    opened.path +
    ": the NRRD header gives \"spacings\" with a \"space\" field, which "
    "strict NRRD readers reject; it was read without the space field (identity directions)");
  return true;
}
} // namespace

namespace
{
ImageIOPointer ReaderFor(ImageFormat format, const std::string& path)
{
  ImageIOPointer io;
  switch (format)
  {
    case ImageFormat::MetaImage:
      io = itk::MetaImageIO::New().GetPointer();
      break;
    case ImageFormat::Nrrd:
      io = itk::NrrdImageIO::New().GetPointer();
      break;
    case ImageFormat::Nifti:
      io = itk::NiftiImageIO::New().GetPointer();
      break;
    case ImageFormat::Gipl:
      io = itk::GiplImageIO::New().GetPointer();
      break;
    case ImageFormat::VtkLegacy:
      io = itk::VTKImageIO::New().GetPointer();
      break;
    case ImageFormat::Other:
      // DICOM files and whatever else ITK knows: its factory decides.
      return itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::IOFileModeEnum::ReadMode);
  }
  // CanReadFile also sets up the reader's state (GIPL's byte order, say).
  if (!io->CanReadFile(path.c_str()))
  {
    throw Error(path + ": the file passed the project's header checks, but ITK's " +
                ItkReaderName(format) + " reader does not recognise it");
  }
  return io;
}
} // namespace

OpenedImage OpenScalarImage(const std::string& path,
                            const char* role,
                            bool allowComponents,
                            const DecodingCost& decoding)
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
    files::CheckRegularFile(path, role); // before opening: a named pipe would block
    if (!std::ifstream(path).good())
    {
      throw Error(path + ": the file cannot be opened for reading (permissions?)");
    }
    // The project checks the header and the pixel byte count itself, then hands the file to
    // the ITK reader of the format it found (never to ITK's guess).
    opened.io = ReaderFor(CheckImageFile(path, decoding), path);
    if (!opened.io)
    {
      throw Error(path + ": unknown or unsupported image format (expected MetaImage, NRRD, NIfTI, "
                         "GIPL, VTK structured points or a DICOM series folder)");
    }
  }
  opened.readFrom = headerFile;
  try
  {
    opened.io->SetFileName(headerFile);
    opened.io->ReadImageInformation();
  }
  catch (const itk::ExceptionObject& e)
  {
    const std::string message = ItkMessage(e);
    if (message.find("SpacingStatusScalarWithSpace") == std::string::npos ||
        !RepairNrrdSpacingWithSpace(opened))
    {
      throw Error(path + ": cannot read the image header: " + Refused(*opened.io));
    }
    try
    {
      opened.io->SetFileName(opened.readFrom);
      opened.io->ReadImageInformation();
    }
    catch (const itk::ExceptionObject& again)
    {
      throw Error(path + ": cannot read the image header: " + Refused(*opened.io));
    }
  }
  const itk::ImageIOBase& io = *opened.io;
  if (io.GetNumberOfComponents() != 1 && !allowComponents)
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
                  "-D image (" + std::to_string(io.GetDimensions(d)) + " volumes along axis " +
                  std::to_string(d + 1) + "); a single 3-D volume is needed");
    }
  }
  return opened;
}

namespace
{
// The tail of the buffer is primed with this pattern before the read; if the same bytes (or
// their byte-swapped form, for big-endian files swapped in place) are still there afterwards,
// the file did not supply them.
constexpr std::size_t kTailBytes = 64;

std::uint8_t TailByte(std::size_t i)
{
  return static_cast<std::uint8_t>((i * 0x9Du + 0x3Bu) ^ (i >> 3) ^ 0xA5u);
}

bool TailUntouched(const std::uint8_t* tail, std::size_t bytes, std::size_t elementSize)
{
  bool asWritten = true;
  bool swapped = true;
  for (std::size_t i = 0; i < bytes; ++i)
  {
    asWritten = asWritten && tail[i] == TailByte(i);
    const std::size_t element = i / elementSize * elementSize;
    const std::size_t mirrored = element + (elementSize - 1 - (i - element));
    swapped = swapped && tail[i] == TailByte(mirrored);
  }
  return asWritten || swapped;
}

template<typename T>
Pixels<T> ReadDicomSeries(const OpenedImage& opened)
{
  using ImageType = itk::Image<T, 3>;
  auto reader = itk::ImageSeriesReader<ImageType>::New();
  reader->SetImageIO(opened.io);
  reader->SetFileNames(opened.dicomFiles);
  reader->Update();
  typename ImageType::Pointer image = reader->GetOutput();
  image->DisconnectPipeline();
  Pixels<T> pixels;
  pixels.grid = GridOf(image.GetPointer());
  pixels.data = image->GetBufferPointer();
  pixels.owner = std::make_shared<typename ImageType::Pointer>(image);
  return pixels;
}

Grid GridOfHeader(const itk::ImageIOBase& io)
{
  Grid grid;
  const unsigned n = std::min(3u, io.GetNumberOfDimensions());
  for (unsigned a = 0; a < n; ++a)
  {
    const int ia = static_cast<int>(a);
    grid.dims[ia] = static_cast<int>(io.GetDimensions(a));
    grid.spacing[ia] = io.GetSpacing(a);
    grid.origin[ia] = io.GetOrigin(a);
    const std::vector<double> axis = io.GetDirection(a);
    for (unsigned r = 0; r < n && r < axis.size(); ++r)
    {
      grid.direction[ia][static_cast<int>(r)] = axis[r];
    }
  }
  for (unsigned a = n; a < 3; ++a)
  {
    grid.dims[static_cast<int>(a)] = 1;
  }
  return grid;
}
} // namespace

namespace
{
// Reads slices [begin, begin + count) of the file's third axis (all of them when they are all
// the file has) into a new buffer, checking that the file held them.
template<typename T>
Pixels<T> ReadSlices(const OpenedImage& opened, const Grid& file, int begin, int count)
{
  itk::ImageIOBase& io = *opened.io;
  Pixels<T> pixels;
  pixels.grid = file;
  pixels.grid.dims.z = count;
  pixels.grid.origin = file.WorldFromIndex(glm::dvec3(0.0, 0.0, begin));
  pixels.components = std::max(1u, io.GetNumberOfComponents());
  const std::size_t count3 = pixels.grid.VoxelCount() * pixels.components;
  std::shared_ptr<T[]> buffer(new T[count3]);
  auto* bytes = reinterpret_cast<std::uint8_t*>(buffer.get());
  const std::size_t total = count3 * sizeof(T);
  const std::size_t tail = std::min(kTailBytes, total);
  for (std::size_t i = 0; i < tail; ++i)
  {
    bytes[total - tail + i] = TailByte(i);
  }
  itk::ImageIORegion region(io.GetNumberOfDimensions());
  for (unsigned d = 0; d < io.GetNumberOfDimensions(); ++d)
  {
    region.SetIndex(d, 0);
    region.SetSize(d, io.GetDimensions(d));
  }
  if (count != file.dims.z)
  {
    io.SetUseStreamedReading(true);
    region.SetIndex(2, begin);
    region.SetSize(2, static_cast<itk::SizeValueType>(count));
  }
  io.SetIORegion(region);
  io.Read(buffer.get());
  if (TailUntouched(bytes + total - tail, tail, sizeof(T)))
  {
    throw Error(opened.path +
                ": the file ends before its pixel data does (truncated or corrupt file)");
  }
  pixels.data = buffer.get();
  pixels.owner = std::move(buffer);
  return pixels;
}
} // namespace

namespace
{
// Slices [begin, begin + count) of a raw NRRD, read alone from where they lie in its data file
// (ITK 5.2's NRRD reader reads every slice), in this machine's byte order.
template<typename T>
Pixels<T> ReadRawNrrdSlices(const std::string& path,
                            const headers::RawNrrdData& raw,
                            const Grid& file,
                            int begin,
                            int count)
{
  if (raw.typeSize != sizeof(T))
  {
    throw Error(path + ": the NRRD type's size does not match its pixel type");
  }
  Pixels<T> pixels;
  pixels.grid = file;
  pixels.grid.dims.z = count;
  pixels.grid.origin = file.WorldFromIndex(glm::dvec3(0.0, 0.0, begin));
  const std::size_t slice =
    static_cast<std::size_t>(file.dims.x) * static_cast<std::size_t>(file.dims.y);
  const std::size_t values = slice * static_cast<std::size_t>(count);
  std::shared_ptr<T[]> buffer(new T[values]);
  std::ifstream in(raw.file, std::ios::binary);
  in.seekg(
    static_cast<std::streamoff>(raw.offset + slice * static_cast<std::size_t>(begin) * sizeof(T)));
  in.read(reinterpret_cast<char*>(buffer.get()), static_cast<std::streamsize>(values * sizeof(T)));
  if (!in || static_cast<std::size_t>(in.gcount()) != values * sizeof(T))
  {
    throw Error(path + ": the file ends before its pixel data does (truncated or corrupt file)");
  }
  if (raw.bigEndian && sizeof(T) > 1)
  {
    auto* bytes = reinterpret_cast<std::uint8_t*>(buffer.get());
    for (std::size_t v = 0; v < values; ++v)
    {
      std::reverse(bytes + v * sizeof(T), bytes + (v + 1) * sizeof(T));
    }
  }
  pixels.data = buffer.get();
  pixels.owner = std::move(buffer);
  return pixels;
}
} // namespace

Grid HeaderGrid(const OpenedImage& opened)
{
  Grid grid = GridOfHeader(*opened.io);
  grid.Validate(opened.path.c_str());
  return grid;
}

template<typename T>
Pixels<T> ReadPixels(const OpenedImage& opened, SliceRange slices)
{
  try
  {
    if (!opened.dicomFiles.empty() && slices.All())
    {
      return ReadDicomSeries<T>(opened);
    }
    itk::ImageIOBase& io = *opened.io;
    const Grid file = opened.dicomFiles.empty() ? HeaderGrid(opened) : Grid{};
    const std::size_t components = std::max(1u, io.GetNumberOfComponents());
    if (opened.dicomFiles.empty() && static_cast<std::size_t>(io.GetImageSizeInBytes()) !=
                                       file.VoxelCount() * components * sizeof(T))
    {
      throw Error(opened.path + ": the header's pixel size does not match its pixel type");
    }
    if (slices.All())
    {
      return ReadSlices<T>(opened, file, 0, file.dims.z);
    }
    const Pixels<T> whole = opened.dicomFiles.empty() ? Pixels<T>{} : ReadDicomSeries<T>(opened);
    const Grid& grid = opened.dicomFiles.empty() ? file : whole.grid;
    if (slices.begin < 0 || slices.end > grid.dims.z || slices.begin >= slices.end)
    {
      throw Error(opened.path + ": slices " + std::to_string(slices.begin) + ".." +
                  std::to_string(slices.end - 1) + " are not slices of its " +
                  std::to_string(grid.dims.z));
    }
    const int count = slices.end - slices.begin;
    // ITK 5.2's NIfTI reader reads a region alone (nifti_read_subregion_image) though it says
    // it cannot stream.
    const bool streams = io.CanStreamRead() || std::string(io.GetNameOfClass()) == "NiftiImageIO";
    if (opened.dicomFiles.empty() && io.GetNumberOfDimensions() == 3 && streams)
    {
      return ReadSlices<T>(opened, file, slices.begin, count);
    }
    if (opened.dicomFiles.empty() && std::string(io.GetNameOfClass()) == "NrrdImageIO" &&
        components == 1)
    {
      if (const auto raw = headers::FindRawNrrdData(opened.path))
      {
        return ReadRawNrrdSlices<T>(opened.path, *raw, file, slices.begin, count);
      }
    }
    // The format does not stream (compressed, NIfTI, DICOM): the whole, then the slices.
    const Pixels<T> all =
      opened.dicomFiles.empty() ? ReadSlices<T>(opened, file, 0, file.dims.z) : whole;
    const std::size_t slice = static_cast<std::size_t>(grid.dims.x) *
                              static_cast<std::size_t>(grid.dims.y) * all.components;
    auto part = std::make_shared<std::vector<T>>(all.data + slice * slices.begin,
                                                 all.data + slice * slices.end);
    Pixels<T> pixels;
    pixels.grid = grid;
    pixels.grid.dims.z = count;
    pixels.grid.origin = grid.WorldFromIndex(glm::dvec3(0.0, 0.0, slices.begin));
    pixels.components = all.components;
    pixels.data = part->data();
    pixels.owner = std::move(part);
    return pixels;
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error(opened.path + ": reading the pixels failed: " + Refused(*opened.io));
  }
}

std::map<std::string, std::string> HeaderKeyValues(const OpenedImage& opened)
{
  std::map<std::string, std::string> values;
  const itk::MetaDataDictionary& dictionary = opened.io->GetMetaDataDictionary();
  for (const std::string& key : dictionary.GetKeys())
  {
    std::string value;
    if (itk::ExposeMetaData<std::string>(dictionary, key, value))
    {
      values[key] = value;
    }
  }
  return values;
}

template Pixels<std::uint8_t> ReadPixels(const OpenedImage&, SliceRange);
template Pixels<std::int8_t> ReadPixels(const OpenedImage&, SliceRange);
template Pixels<std::uint16_t> ReadPixels(const OpenedImage&, SliceRange);
template Pixels<std::int16_t> ReadPixels(const OpenedImage&, SliceRange);
template Pixels<std::uint32_t> ReadPixels(const OpenedImage&, SliceRange);
template Pixels<std::int32_t> ReadPixels(const OpenedImage&, SliceRange);
template Pixels<std::uint64_t> ReadPixels(const OpenedImage&, SliceRange);
template Pixels<std::int64_t> ReadPixels(const OpenedImage&, SliceRange);
template Pixels<float> ReadPixels(const OpenedImage&, SliceRange);
template Pixels<double> ReadPixels(const OpenedImage&, SliceRange);

} // namespace segrc::itkbridge
