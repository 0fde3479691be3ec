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

namespace
{
// A raw NRRD of the image's voxels, in either byte order, with its data attached after the
// header or detached (after `lineSkip` text lines and `byteSkip` bytes; -1: at the file's end).
std::string WriteRawNrrd(const Volume& image,
                         const std::string& dir,
                         bool bigEndian,
                         bool detached,
                         int lineSkip,
                         int byteSkip)
{
  const Grid& g = image.GetGrid();
  std::string bytes(reinterpret_cast<const char*>(image.Data<std::int16_t>()),
                    g.VoxelCount() * sizeof(std::int16_t));
  if (bigEndian)
  {
    for (std::size_t i = 0; i + 1 < bytes.size(); i += 2)
    {
      std::swap(bytes[i], bytes[i + 1]);
    }
  }
  std::string header = "NRRD0004\ntype: short\ndimension: 3\nspace: left-posterior-superior\n";
  header += "sizes: " + std::to_string(g.dims.x) + " " + std::to_string(g.dims.y) + " " +
            std::to_string(g.dims.z) + "\n";
  header += "space directions: (" + std::to_string(g.spacing.x) + ",0,0) (0," +
            std::to_string(g.spacing.y) + ",0) (0,0," + std::to_string(g.spacing.z) + ")\n";
  header += std::string("endian: ") + (bigEndian ? "big" : "little") + "\nencoding: raw\n";
  header +=
    "line skip: " + std::to_string(lineSkip) + "\nbyte skip: " + std::to_string(byteSkip) + "\n";
  std::string before;
  for (int l = 0; l < lineSkip; ++l)
  {
    before += "a line before the data\n";
  }
  before += std::string(byteSkip > 0 ? static_cast<std::size_t>(byteSkip) : 0, '\x7f');
  if (byteSkip < 0)
  {
    before += "some bytes the data's place at the end of the file skips\n";
  }
  if (detached)
  {
    test::WriteText(dir + "/image.nhdr", header + "data file: image.raw\n");
    test::WriteText(dir + "/image.raw", before + bytes);
    return dir + "/image.nhdr";
  }
  test::WriteText(dir + "/image.nrrd", header + "\n" + before + bytes);
  return dir + "/image.nrrd";
}
} // namespace

TEST(StudySlices, ARawNrrdIsReadForThoseSlicesInEveryLayout)
{
  const Written w = PhantomStudy("study-slices-raw-nrrd");
  const Grid& g = w.whole.image.GetGrid();
  struct Layout
  {
    bool bigEndian, detached;
    int lineSkip, byteSkip;
  };
  for (const Layout& l : { Layout{ false, false, 0, 0 },
                           Layout{ true, false, 0, 0 },
                           Layout{ true, true, 2, 5 },
                           Layout{ false, true, 1, -1 } })
  {
    const std::string dir =
      test::ScratchDir("study-slices-raw-nrrd-" + std::to_string(l.bigEndian) +
                       std::to_string(l.detached) + std::to_string(l.lineSkip));
    const std::string path =
      WriteRawNrrd(w.whole.image, dir, l.bigEndian, l.detached, l.lineSkip, l.byteSkip);
    for (const auto& [begin, end] : { std::pair{ 0, 1 }, std::pair{ 9, 21 }, std::pair{ 29, 30 } })
    {
      const Volume part = ReadVolumeSlices(path, { begin, end });
      ASSERT_EQ(part.GetGrid().dims.z, end - begin) << path;
      // The slices' place in the file's own grid (its header has no origin).
      const Grid file = ReadImageGrid(path);
      EXPECT_NEAR(part.GetGrid().origin.z, file.WorldFromIndex(glm::dvec3(0, 0, begin)).z, 1e-9);
      EXPECT_TRUE(
        SameSlices(w.whole.image.Data<std::int16_t>(), part.Data<std::int16_t>(), g, begin, end))
        << path << " slices " << begin << ".." << end - 1;
    }
  }
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SEGRC_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SEGRC_TEST_SANITIZED 1
#endif
#endif

#include <filesystem>
#include <fstream>

#include <sys/resource.h>

namespace
{
// The process's address space now, in bytes (what RLIMIT_AS counts).
std::uint64_t AddressSpaceBytes()
{
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key)
  {
    if (key == "VmSize:")
    {
      std::uint64_t kib = 0;
      status >> kib;
      return kib * 1024;
    }
  }
  return 0;
}

// In a child process: slices 300 and 301 under an address-space limit of 256 MiB more than the
// process holds. 0 when they were read, 1 when reading failed (the error on stderr).
int ReadTwoSlicesUnderALimit(const std::string& path)
{
  const rlim_t limit = AddressSpaceBytes() + (256ull << 20);
  const rlimit space{ limit, limit };
  setrlimit(RLIMIT_AS, &space);
  try
  {
    const Volume part = ReadVolumeSlices(path, { 300, 302 });
    return part.GetGrid().dims.z == 2 ? 0 : 2;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
} // namespace

TEST(StudySlices, ARawNrrdsSlicesNeedOnlyTheirOwnMemory)
{
#ifdef SEGRC_TEST_SANITIZED
  GTEST_SKIP() << "a sanitizer's shadow memory does not fit an address-space limit";
#else
  // A 1 GiB raw NRRD (a sparse file: nothing is written), of which a rank asks for 2 slices
  // (4 MiB). Read whole and cut, that needs the whole GiB; under a limit of 256 MiB more than
  // the process already holds, only reading the slices alone succeeds.
  const std::string dir = test::ScratchDir("study-slices-raw-nrrd-large");
  const std::string path = dir + "/large.nrrd";
  test::WriteText(path,
                  "NRRD0004\ntype: unsigned short\ndimension: 3\nsizes: 1024 1024 512\n"
                  "endian: little\nencoding: raw\n\n");
  const std::uintmax_t header = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, header + 1024ull * 1024 * 512 * 2);
  EXPECT_EXIT(std::exit(ReadTwoSlicesUnderALimit(path)), ::testing::ExitedWithCode(0), "");
  std::filesystem::remove(path);
#endif
}

TEST(StudySlices, ANiftiIsReadForThoseSlices)
{
  // ITK 5.2's NIfTI reader reads a region alone; the slices equal the whole study's.
  const Written w = PhantomStudy("study-slices-nifti");
  const Grid& g = w.whole.image.GetGrid();
  const std::string dir = test::ScratchDir("study-slices-nifti-files");
  for (const std::string name : { "image.nii", "image.nii.gz" })
  {
    WriteVolume(w.whole.image, dir + "/" + name);
    for (const auto& [begin, end] : { std::pair{ 0, 1 }, std::pair{ 9, 21 }, std::pair{ 29, 30 } })
    {
      const Volume part = ReadVolumeSlices(dir + "/" + name, { begin, end });
      ASSERT_EQ(part.GetGrid().dims.z, end - begin) << name;
      EXPECT_TRUE(
        SameSlices(w.whole.image.Data<std::int16_t>(), part.Data<std::int16_t>(), g, begin, end))
        << name << " slices " << begin << ".." << end - 1;
    }
  }
}

TEST(StudySlices, ANiftisSlicesNeedOnlyTheirOwnMemory)
{
#ifdef SEGRC_TEST_SANITIZED
  GTEST_SKIP() << "a sanitizer's shadow memory does not fit an address-space limit";
#else
  // A valid NIfTI header (ITK's, for a small image) made to claim 1024x1024x512 int16 voxels,
  // the file extended to hold them (sparse): 1 GiB, of which 2 slices are asked for.
  const Written w = PhantomStudy("study-slices-nifti-large-phantom");
  const std::string path = test::ScratchDir("study-slices-nifti-large") + "/large.nii";
  WriteVolume(w.whole.image, path);
  {
    std::fstream header(path, std::ios::in | std::ios::out | std::ios::binary);
    const std::int16_t dims[3] = { 1024, 1024, 512 };
    header.seekp(42); // dim[1..3], after sizeof_hdr, the unused fields and dim[0]
    header.write(reinterpret_cast<const char*>(dims), sizeof dims);
  }
  std::filesystem::resize_file(path, 352 + 1024ull * 1024 * 512 * 2);
  ASSERT_EQ(ReadImageGrid(path).dims, glm::ivec3(1024, 1024, 512));
  EXPECT_EXIT(std::exit(ReadTwoSlicesUnderALimit(path)), ::testing::ExitedWithCode(0), "");
  std::filesystem::remove(path);
#endif
}
