#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <itkGDCMImageIO.h>
#include <itkImageFileWriter.h>
#include <itkImageSeriesWriter.h>
#include <itkMetaDataObject.h>
#include <itkRGBPixel.h>

#include "ImageIO.h"
#include "TestSupport.h"

using namespace segrc;

namespace
{
Grid ObliqueGrid()
{
  Grid g;
  g.dims = { 9, 7, 5 };
  g.spacing = { 0.5, 0.8, 2.5 };
  g.origin = { -12.0, 30.5, 4.0 };
  g.direction =
    glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(20.0), glm::dvec3(0.3, 1.0, 0.2)));
  return g;
}

template<typename T>
Volume Ramp(const Grid& g)
{
  auto values = std::make_shared<std::vector<T>>(g.VoxelCount());
  for (std::size_t v = 0; v < values->size(); ++v)
    (*values)[v] = static_cast<T>((v * 7) % 200);
  return Volume::FromVector(g, values);
}

void ExpectSameGeometry(const Grid& a, const Grid& b, double tolerance = 1e-5)
{
  EXPECT_EQ(a.dims, b.dims);
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(a.spacing[i], b.spacing[i], tolerance);
    EXPECT_NEAR(a.origin[i], b.origin[i], tolerance);
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(a.direction[i][j], b.direction[i][j], tolerance);
  }
}

void ExpectSameValues(const Volume& a, const Volume& b)
{
  const Grid& g = a.GetGrid();
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
        ASSERT_EQ(a.Value(i, j, k), b.Value(i, j, k)) << i << " " << j << " " << k;
}
} // namespace

TEST(ImageIO, RoundTripKeepsObliqueGeometryAndPixelType)
{
  const std::string dir = test::ScratchDir("roundtrip");
  const Volume original = Ramp<std::int16_t>(ObliqueGrid());
  for (const char* name : { "v.mha", "v.mhd", "v.nrrd", "v.nhdr", "v.nii", "v.nii.gz" })
  {
    SCOPED_TRACE(name);
    const std::string path = dir + "/" + name;
    WriteVolume(original, path);
    const Volume back = ReadVolume(path);
    EXPECT_EQ(back.GetScalarType(), ScalarType::Int16);
    ExpectSameGeometry(back.GetGrid(), original.GetGrid());
    ExpectSameValues(back, original);
  }
}

TEST(ImageIO, GiplAndVtkKeepSpacingAndValues)
{
  // Neither format stores a direction matrix; GIPL and VTK legacy keep spacing (and VTK origin).
  const std::string dir = test::ScratchDir("gipl-vtk");
  Grid g = ObliqueGrid();
  g.direction = glm::dmat3(1.0);
  const Volume original = Ramp<std::uint16_t>(g);
  for (const char* name : { "v.gipl", "v.gipl.gz", "v.vtk" })
  {
    SCOPED_TRACE(name);
    const std::string path = dir + "/" + name;
    WriteVolume(original, path);
    const Volume back = ReadVolume(path);
    EXPECT_EQ(back.GetGrid().dims, g.dims);
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(back.GetGrid().spacing[a], g.spacing[a], 1e-5);
    ExpectSameValues(back, original);
  }
}

TEST(ImageIO, CompactTypesStayCompactOthersBecomeFloat)
{
  const std::string dir = test::ScratchDir("types");
  WriteVolume(Ramp<std::uint8_t>(ObliqueGrid()), dir + "/u8.nrrd");
  EXPECT_EQ(ReadVolume(dir + "/u8.nrrd").GetScalarType(), ScalarType::UInt8);
  WriteVolume(Ramp<float>(ObliqueGrid()), dir + "/f.mha");
  EXPECT_EQ(ReadVolume(dir + "/f.mha").GetScalarType(), ScalarType::Float32);
  // A 32-bit integer file becomes float32, values intact.
  using IntImage = itk::Image<std::int32_t, 3>;
  auto image = IntImage::New();
  IntImage::RegionType region;
  region.SetSize({ 3, 2, 2 });
  image->SetRegions(region);
  image->Allocate();
  image->FillBuffer(-123456);
  auto writer = itk::ImageFileWriter<IntImage>::New();
  writer->SetInput(image);
  writer->SetFileName(dir + "/i32.mha");
  writer->Update();
  const Volume v = ReadVolume(dir + "/i32.mha");
  EXPECT_EQ(v.GetScalarType(), ScalarType::Float32);
  EXPECT_FLOAT_EQ(v.Value(2, 1, 1), -123456.0f);
}

TEST(ImageIO, NiftiHonoursSclSlopeAndInter)
{
  const std::string dir = test::ScratchDir("nifti-scl");
  const std::string path = dir + "/scaled.nii";
  WriteVolume(Ramp<std::int16_t>(ObliqueGrid()), path);
  // NIfTI-1 header: scl_slope at byte 112, scl_inter at byte 116 (float32, little-endian here).
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  const float slope = 2.5f;
  const float inter = -10.0f;
  file.seekp(112);
  file.write(reinterpret_cast<const char*>(&slope), 4);
  file.write(reinterpret_cast<const char*>(&inter), 4);
  file.close();
  const Volume v = ReadVolume(path);
  const Volume raw = Ramp<std::int16_t>(ObliqueGrid());
  EXPECT_FLOAT_EQ(v.Value(3, 2, 1), raw.Value(3, 2, 1) * slope + inter);
  EXPECT_FLOAT_EQ(v.Value(8, 6, 4), raw.Value(8, 6, 4) * slope + inter);
}

TEST(ImageIO, ReadsADicomFolder)
{
  const std::string dir = test::ScratchDir("dicom");
  Grid g;
  g.dims = { 16, 12, 6 };
  g.spacing = { 0.7, 0.7, 1.5 };
  g.origin = { -5.0, 10.0, 20.0 };
  const Volume original = Ramp<std::int16_t>(g);
  // DICOM stores a volume as one 2-D file per slice, each saying where it lies.
  using ImageType = itk::Image<std::int16_t, 3>;
  auto image = ImageType::New();
  ImageType::RegionType region;
  region.SetSize({ 16, 12, 6 });
  image->SetRegions(region);
  image->SetSpacing(std::array<double, 3>{ 0.7, 0.7, 1.5 }.data());
  image->SetOrigin(std::array<double, 3>{ -5.0, 10.0, 20.0 }.data());
  image->Allocate();
  std::memcpy(image->GetBufferPointer(), original.Data<std::int16_t>(), g.VoxelCount() * 2);
  auto io = itk::GDCMImageIO::New();
  io->KeepOriginalUIDOn();
  std::vector<itk::MetaDataDictionary*> dictionaries;
  std::vector<std::unique_ptr<itk::MetaDataDictionary>> owned;
  for (int k = 0; k < 6; ++k)
  {
    owned.push_back(std::make_unique<itk::MetaDataDictionary>());
    itk::MetaDataDictionary& d = *owned.back();
    itk::EncapsulateMetaData<std::string>(d, "0008|0060", "MR");
    itk::EncapsulateMetaData<std::string>(d, "0020|000d", "1.2.826.0.1.3680043.2.1125.1");
    itk::EncapsulateMetaData<std::string>(d, "0020|000e", "1.2.826.0.1.3680043.2.1125.1.2");
    itk::EncapsulateMetaData<std::string>(d, "0020|0013", std::to_string(k + 1));
    itk::EncapsulateMetaData<std::string>(d, "0020|0037", "1\\0\\0\\0\\1\\0");
    itk::EncapsulateMetaData<std::string>(
      d, "0020|0032", "-5\\10\\" + std::to_string(20.0 + 1.5 * k));
    itk::EncapsulateMetaData<std::string>(d, "0018|0050", "1.5");
    dictionaries.push_back(&d);
  }
  std::vector<std::string> names;
  for (int k = 0; k < 6; ++k)
    names.push_back(dir + "/slice" + std::to_string(k) + ".dcm");
  auto writer = itk::ImageSeriesWriter<ImageType, itk::Image<std::int16_t, 2>>::New();
  writer->SetInput(image);
  writer->SetImageIO(io);
  writer->SetFileNames(names);
  writer->SetMetaDataDictionaryArray(&dictionaries);
  writer->Update();
  const Volume back = ReadVolume(dir);
  EXPECT_EQ(back.GetGrid().dims, g.dims);
  EXPECT_NEAR(back.GetGrid().spacing.x, 0.7, 1e-4);
  EXPECT_NEAR(back.GetGrid().origin.y, 10.0, 1e-4);
  ExpectSameValues(back, original);
}

TEST(ImageIO, MissingFileNamesTheFile)
{
  const std::string message = test::ErrorOf([] { ReadVolume("/no/such/dir/mra.mha"); });
  EXPECT_NE(message.find("/no/such/dir/mra.mha"), std::string::npos) << message;
  EXPECT_NE(message.find("no such file"), std::string::npos) << message;
}

TEST(ImageIO, UnknownFormat)
{
  const std::string dir = test::ScratchDir("unknown");
  const std::string path = test::WriteText(dir + "/notes.txt", "this is not an image\n");
  const std::string message = test::ErrorOf([&] { ReadVolume(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("unknown or unsupported image format"), std::string::npos) << message;
  const std::string corrupt = test::WriteText(
    dir + "/bad.mha", "ObjectType = Image\nNDims = 3\nDimSize = 4 4\nElementDataFile = LOCAL\n");
  EXPECT_NE(test::ErrorOf([&] { ReadVolume(corrupt); }).find(corrupt), std::string::npos);
}

TEST(ImageIO, FolderWithoutDicom)
{
  const std::string dir = test::ScratchDir("empty-folder");
  const std::string message = test::ErrorOf([&] { ReadVolume(dir); });
  EXPECT_NE(message.find("no DICOM series"), std::string::npos) << message;
}

TEST(ImageIO, VectorImageIsRejected)
{
  const std::string dir = test::ScratchDir("vector");
  using RgbImage = itk::Image<itk::RGBPixel<unsigned char>, 3>;
  auto image = RgbImage::New();
  RgbImage::RegionType region;
  region.SetSize({ 4, 4, 4 });
  image->SetRegions(region);
  image->Allocate(true);
  auto writer = itk::ImageFileWriter<RgbImage>::New();
  writer->SetInput(image);
  writer->SetFileName(dir + "/rgb.mha");
  writer->Update();
  const std::string message = test::ErrorOf([&] { ReadVolume(dir + "/rgb.mha"); });
  EXPECT_NE(message.find("rgb.mha"), std::string::npos) << message;
  EXPECT_NE(message.find("3 components"), std::string::npos) << message;
  EXPECT_NE(message.find("scalar volume is needed"), std::string::npos) << message;
}

TEST(ImageIO, FourDImageIsRejected)
{
  const std::string dir = test::ScratchDir("4d");
  using Image4 = itk::Image<float, 4>;
  auto image = Image4::New();
  Image4::RegionType region;
  region.SetSize({ 4, 4, 4, 3 });
  image->SetRegions(region);
  image->Allocate(true);
  auto writer = itk::ImageFileWriter<Image4>::New();
  writer->SetInput(image);
  writer->SetFileName(dir + "/series.nrrd");
  writer->Update();
  const std::string message = test::ErrorOf([&] { ReadVolume(dir + "/series.nrrd"); });
  EXPECT_NE(message.find("series.nrrd"), std::string::npos) << message;
  EXPECT_NE(message.find("4-D image"), std::string::npos) << message;
}

TEST(ImageIO, TruncatedPixelDataIsAnError)
{
  const std::string dir = test::ScratchDir("truncated");
  using ImageType = itk::Image<std::int16_t, 3>;
  auto image = ImageType::New();
  ImageType::RegionType region;
  region.SetSize({ 32, 32, 8 });
  image->SetRegions(region);
  image->Allocate();
  for (std::size_t v = 0; v < 32 * 32 * 8; ++v)
    image->GetBufferPointer()[v] = static_cast<std::int16_t>(v % 1000);
  for (const char* name : { "raw.mha",
                            "zip.mha",
                            "raw.nii",
                            "zip.nii.gz",
                            "raw.nrrd",
                            "zip.nrrd",
                            "raw.gipl",
                            "raw.vtk" })
  {
    SCOPED_TRACE(name);
    const std::string path = dir + "/" + name;
    auto writer = itk::ImageFileWriter<ImageType>::New();
    writer->SetInput(image);
    writer->SetFileName(path);
    writer->SetUseCompression(std::string(name).find("zip") != std::string::npos);
    writer->Update();
    std::filesystem::resize_file(path, std::filesystem::file_size(path) * 2 / 3);
    const std::string message = test::ErrorOf([&] { ReadVolume(path); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
  }
}
