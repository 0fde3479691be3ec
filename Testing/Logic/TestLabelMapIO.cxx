#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include <itkImageFileWriter.h>

#include "ImageIO.h"
#include "LabelDescriptionIO.h"
#include "TestSupport.h"

using namespace segrc;

namespace
{
Grid SmallGrid()
{
  Grid g;
  g.dims = { 10, 8, 6 };
  g.spacing = { 1.0, 1.0, 2.0 };
  g.origin = { 0.0, 0.0, 0.0 };
  return g;
}

// Writes an image of pixel type T with value a at voxel (1,1,1) and b at (5,4,3), or at the far
// corner when the grid is smaller than that.
template<typename T>
std::string WriteLabels(const std::string& path, T a, T b, const Grid& g = SmallGrid())
{
  using ImageType = itk::Image<T, 3>;
  auto image = ImageType::New();
  typename ImageType::RegionType region;
  region.SetSize({ static_cast<itk::SizeValueType>(g.dims.x),
                   static_cast<itk::SizeValueType>(g.dims.y),
                   static_cast<itk::SizeValueType>(g.dims.z) });
  image->SetRegions(region);
  image->SetSpacing(std::array<double, 3>{ g.spacing.x, g.spacing.y, g.spacing.z }.data());
  image->SetOrigin(std::array<double, 3>{ g.origin.x, g.origin.y, g.origin.z }.data());
  image->Allocate(true);
  image->SetPixel({ 1, 1, 1 }, a);
  image->SetPixel(
    { std::min(5, g.dims.x - 1), std::min(4, g.dims.y - 1), std::min(3, g.dims.z - 1) }, b);
  auto writer = itk::ImageFileWriter<ImageType>::New();
  writer->SetInput(image);
  writer->SetFileName(path);
  writer->Update();
  return path;
}

LabelMap Read(const std::string& path,
              std::vector<std::string>& warnings,
              const Grid* grid = nullptr,
              const std::string& names = "")
{
  LabelMapReadOptions options;
  options.imageGrid = grid;
  options.descriptionPath = names;
  return ReadLabelMap(path, options, warnings);
}
} // namespace

TEST(LabelMapIO, AnyIntegerTypeAndWholeFloats)
{
  const std::string dir = test::ScratchDir("label-types");
  std::vector<std::string> warnings;
  const LabelMap u8 = Read(WriteLabels<std::uint8_t>(dir + "/u8.nrrd", 3, 200), warnings);
  EXPECT_EQ(u8.At(1, 1, 1), 3);
  EXPECT_EQ(u8.At(5, 4, 3), 200);
  ASSERT_EQ(u8.Objects().size(), 2u);
  const LabelMap u16 = Read(WriteLabels<std::uint16_t>(dir + "/u16.mha", 1, 65535), warnings);
  EXPECT_EQ(u16.At(5, 4, 3), 65535);
  const LabelMap i32 = Read(WriteLabels<std::int32_t>(dir + "/i32.nii.gz", 7, 9), warnings);
  EXPECT_EQ(i32.At(5, 4, 3), 9);
  const LabelMap f = Read(WriteLabels<float>(dir + "/f.nii", 2.0f, 12.0f), warnings);
  EXPECT_EQ(f.At(1, 1, 1), 2);
  EXPECT_EQ(f.At(5, 4, 3), 12);
  EXPECT_TRUE(warnings.empty());
}

TEST(LabelMapIO, NonIntegerLabelsAreAnError)
{
  const std::string dir = test::ScratchDir("label-fraction");
  const std::string path = WriteLabels<float>(dir + "/prob.nii", 1.0f, 0.5f);
  std::vector<std::string> warnings;
  const std::string message = test::ErrorOf([&] { Read(path, warnings); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("(5, 4, 3)"), std::string::npos) << message;
  EXPECT_NE(message.find("whole numbers"), std::string::npos) << message;
}

TEST(LabelMapIO, NegativeAndHugeLabelsAreAnError)
{
  const std::string dir = test::ScratchDir("label-range");
  std::vector<std::string> warnings;
  EXPECT_NE(
    test::ErrorOf([&] { Read(WriteLabels<std::int16_t>(dir + "/neg.mha", -1, 2), warnings); })
      .find("0 to 65535"),
    std::string::npos);
  EXPECT_NE(
    test::ErrorOf([&] { Read(WriteLabels<std::int32_t>(dir + "/big.mha", 70000, 2), warnings); })
      .find("70000"),
    std::string::npos);
}

TEST(LabelMapIO, EmptyLabelMapIsAWarning)
{
  const std::string dir = test::ScratchDir("label-empty");
  std::vector<std::string> warnings;
  const LabelMap labels = Read(WriteLabels<std::uint8_t>(dir + "/empty.nrrd", 0, 0), warnings);
  EXPECT_TRUE(labels.Objects().empty());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("empty.nrrd"), std::string::npos);
  EXPECT_NE(warnings[0].find("empty"), std::string::npos);
}

TEST(LabelMapIO, OtherGridIsResampledWithAWarning)
{
  const std::string dir = test::ScratchDir("label-resample");
  // Labels on a grid twice as coarse and shifted by one image voxel; same physical space.
  Grid coarse = SmallGrid();
  coarse.dims = { 5, 4, 3 };
  coarse.spacing = { 2.0, 2.0, 4.0 };
  coarse.origin = { 0.5, 0.5, 1.0 };
  const std::string path = WriteLabels<std::uint8_t>(dir + "/coarse.nrrd", 4, 6, coarse);
  std::vector<std::string> warnings;
  const Grid image = SmallGrid();
  const LabelMap labels = Read(path, warnings, &image);
  EXPECT_TRUE(labels.GetGrid().SameGeometry(image));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("resampled"), std::string::npos) << warnings[0];
  // Coarse voxel (1,1,1) is centred at world (2.5, 2.5, 5): image voxels (2..3, 2..3, 2) cover it.
  EXPECT_EQ(labels.At(2, 2, 2), 4);
  EXPECT_EQ(labels.At(3, 3, 2), 4);
  EXPECT_EQ(labels.At(0, 0, 0), 0);
  // Compare every voxel with an independent nearest-neighbour lookup.
  for (int k = 0; k < image.dims.z; ++k)
    for (int j = 0; j < image.dims.y; ++j)
      for (int i = 0; i < image.dims.x; ++i)
      {
        const glm::dvec3 c = coarse.IndexFromWorld(image.WorldFromIndex({ i, j, k }));
        const glm::ivec3 n(glm::round(c));
        int expected = 0;
        if (n == glm::ivec3(1, 1, 1))
          expected = 4;
        else if (n == glm::ivec3(4, 3, 2))
          expected = 6;
        // Voxels whose centre falls on a cell border are ambiguous; skip them.
        const glm::dvec3 frac = glm::abs(c - glm::floor(c) - 0.5);
        if (glm::min(glm::min(frac.x, frac.y), frac.z) < 1e-6)
          continue;
        EXPECT_EQ(labels.At(i, j, k), expected) << i << " " << j << " " << k;
      }
}

TEST(LabelMapIO, NoOverlapIsAnError)
{
  const std::string dir = test::ScratchDir("label-disjoint");
  Grid far = SmallGrid();
  far.origin = { 500.0, 0.0, 0.0 };
  const std::string path = WriteLabels<std::uint8_t>(dir + "/far.nrrd", 1, 2, far);
  std::vector<std::string> warnings;
  const Grid image = SmallGrid();
  const std::string message = test::ErrorOf([&] { Read(path, warnings, &image); });
  EXPECT_NE(message.find("far.nrrd"), std::string::npos) << message;
  EXPECT_NE(message.find("does not overlap"), std::string::npos) << message;
}

TEST(LabelMapIO, ItkSnapDescriptions)
{
  const std::string dir = test::ScratchDir("label-names");
  const std::string names =
    test::WriteText(dir + "/names.txt",
                    "################################################\n"
                    "# ITK-SnAP Label Description File\n"
                    "#  IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL\n"
                    "    0     0    0    0        0  0  0    \"Clear Label\"\n"
                    "    3   255    0    0        1  1  1    \"left ventricle\"\n"
                    "  200     0  255  128      0.5  1  0    \"vessel\"\n"
                    "   17     9    9    9        1  1  1    \"not in the map\"\n");
  std::vector<std::string> warnings;
  const LabelMap labels =
    Read(WriteLabels<std::uint8_t>(dir + "/l.nrrd", 3, 200), warnings, nullptr, names);
  ASSERT_EQ(labels.Objects().size(), 2u);
  EXPECT_EQ(labels.Objects()[0].name, "left ventricle");
  EXPECT_FLOAT_EQ(labels.Objects()[0].color.r, 1.0f);
  EXPECT_EQ(labels.Objects()[1].name, "vessel");
  EXPECT_FLOAT_EQ(labels.Objects()[1].color.a, 0.5f);
  // Round trip through the writer.
  WriteLabelDescriptions(labels.Objects(), dir + "/again.txt");
  const auto again = ReadLabelDescriptions(dir + "/again.txt");
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again[1].name, "vessel");
  EXPECT_EQ(again[1].label, 200);
}

TEST(LabelMapIO, BadDescriptionFileNamesTheLine)
{
  const std::string dir = test::ScratchDir("label-names-bad");
  const std::string names =
    test::WriteText(dir + "/names.txt", "# header\n  1 255 0 0 1 1 1 \"ok\"\n  2 oops\n");
  const std::string message = test::ErrorOf([&] { ReadLabelDescriptions(names); });
  EXPECT_NE(message.find("names.txt: line 3"), std::string::npos) << message;
  EXPECT_NE(test::ErrorOf([&] { ReadLabelDescriptions(dir + "/absent.txt"); }).find("absent.txt"),
            std::string::npos);
}
