// One rank's slices of a study (LoadStudySlices): the same voxels as the whole study's slices,
// read alone from an uncompressed MetaImage and cut from a format that does not stream; the
// objects those slices hold; the tubes whole; slices the image lacks refused.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "Error.h"
#include "ImageIO.h"
#include "Phantom.h"
#include "PieceRendering.h"
#include "Study.h"
#include "TestSupport.h"

using namespace segrc;

namespace
{
struct Written
{
  StudyFiles files;
  Study whole;
};

// Each test writes its own phantom: ctest runs the tests as processes side by side, and one
// folder shared between them would be read while another rewrites it.
Written PhantomStudy(const std::string& folder)
{
  Written w;
  w.files = WritePhantom(MakePhantom({ 64, 64, 30 }), test::ScratchDir(folder));
  w.whole = LoadStudy(w.files);
  return w;
}

// The bytes of slices [begin, end) of a whole-grid buffer.
template<typename T>
bool SameSlices(const T* whole, const T* part, const Grid& grid, int begin, int end)
{
  const std::size_t slice = static_cast<std::size_t>(grid.dims.x) * grid.dims.y;
  return std::memcmp(whole + slice * begin, part, slice * (end - begin) * sizeof(T)) == 0;
}
} // namespace

TEST(StudySlices, HoldTheWholeStudysVoxelsOfThoseSlices)
{
  const Written w = PhantomStudy("study-slices-whole");
  for (const auto& [begin, end] : { std::pair{ 0, 11 }, std::pair{ 9, 21 }, std::pair{ 19, 30 } })
  {
    Grid grid;
    const Study part = LoadStudySlices(w.files, begin, end, grid);
    EXPECT_EQ(grid.dims, w.whole.image.GetGrid().dims);
    EXPECT_EQ(part.image.GetGrid().dims.z, end - begin);
    const glm::dvec3 origin = grid.WorldFromIndex(glm::dvec3(0.0, 0.0, begin));
    EXPECT_NEAR(part.image.GetGrid().origin.z, origin.z, 1e-9);
    ASSERT_NE(part.image.Data<std::int16_t>(), nullptr);
    EXPECT_TRUE(SameSlices(
      w.whole.image.Data<std::int16_t>(), part.image.Data<std::int16_t>(), grid, begin, end));
    ASSERT_FALSE(part.labels.Empty());
    EXPECT_TRUE(SameSlices(w.whole.labels.Voxels(), part.labels.Voxels(), grid, begin, end));
    // The objects are those the slices hold, named as in the whole study.
    const LabelMap expected = PieceOf(w.whole.labels, Slab::Slices(grid, begin, end));
    ASSERT_EQ(part.labels.Objects().size(), expected.Objects().size());
    for (std::size_t o = 0; o < expected.Objects().size(); ++o)
    {
      EXPECT_EQ(part.labels.Objects()[o].label, expected.Objects()[o].label);
      EXPECT_EQ(part.labels.Objects()[o].name, expected.Objects()[o].name);
    }
    EXPECT_EQ(part.tubes.PointCount(), w.whole.tubes.PointCount());
  }
}

TEST(StudySlices, AnUncompressedMetaImageIsReadForThoseSlices)
{
  // MetaIO streams an uncompressed file: ITK reads the slices' bytes alone (the phantom's own
  // .mha is compressed, so it is read whole and cut).
  const Written w = PhantomStudy("study-slices-streamed");
  const Grid& g = w.whole.image.GetGrid();
  const std::string dir = test::ScratchDir("study-slices-raw");
  std::string header = "ObjectType = Image\nNDims = 3\nBinaryData = True\n"
                       "BinaryDataByteOrderMSB = False\nCompressedData = False\n";
  header += "DimSize = " + std::to_string(g.dims.x) + " " + std::to_string(g.dims.y) + " " +
            std::to_string(g.dims.z) + "\n";
  header += "ElementSpacing = " + std::to_string(g.spacing.x) + " " + std::to_string(g.spacing.y) +
            " " + std::to_string(g.spacing.z) + "\n";
  header += "ElementType = MET_SHORT\nElementDataFile = image.raw\n";
  test::WriteText(dir + "/image.mhd", header);
  test::WriteText(dir + "/image.raw",
                  std::string(reinterpret_cast<const char*>(w.whole.image.Data<std::int16_t>()),
                              g.VoxelCount() * sizeof(std::int16_t)));
  const Volume part = ReadVolumeSlices(dir + "/image.mhd", { 9, 21 });
  ASSERT_EQ(part.GetGrid().dims.z, 12);
  EXPECT_TRUE(SameSlices(w.whole.image.Data<std::int16_t>(), part.Data<std::int16_t>(), g, 9, 21));
  const Volume last = ReadVolumeSlices(dir + "/image.mhd", { 29, 30 });
  ASSERT_EQ(last.GetGrid().dims.z, 1);
  EXPECT_TRUE(SameSlices(w.whole.image.Data<std::int16_t>(), last.Data<std::int16_t>(), g, 29, 30));
}

TEST(StudySlices, AFormatThatDoesNotStreamIsReadWholeAndCut)
{
  const Written w = PhantomStudy("study-slices-cut");
  // The phantom's label map is NRRD (it does not stream); the image written as NRRD too.
  const std::string nrrd = test::ScratchDir("study-slices-nrrd") + "/image.nrrd";
  WriteVolume(w.whole.image, nrrd);
  const Volume part = ReadVolumeSlices(nrrd, { 5, 17 });
  EXPECT_EQ(part.GetGrid().dims.z, 12);
  EXPECT_TRUE(SameSlices(
    w.whole.image.Data<std::int16_t>(), part.Data<std::int16_t>(), w.whole.image.GetGrid(), 5, 17));
  EXPECT_EQ(ReadImageGrid(nrrd).dims, w.whole.image.GetGrid().dims);
}

TEST(StudySlices, SlicesTheImageLacksAreRefused)
{
  const Written w = PhantomStudy("study-slices-refused");
  Grid grid;
  EXPECT_NE(test::ErrorOf([&] { LoadStudySlices(w.files, 25, 31, grid); })
              .find("slices 25..30 are not slices of its 30"),
            std::string::npos);
  EXPECT_NE(test::ErrorOf([&] { LoadStudySlices(w.files, 5, 5, grid); }), "");
  EXPECT_NE(test::ErrorOf([&] { ReadVolumeSlices(w.files.image, { -1, 3 }); }), "");
}
