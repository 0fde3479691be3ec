// Damaged and hostile files, each as a user met it: the reader must answer with an error that
// names the file and the problem, quickly and without a large allocation, never a crash, a hang
// or a wrong picture.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <itkObjectFactoryBase.h>
#include <itkPNGImageIO.h>

#include "BoundaryVoxels.h"
#include "FrameIO.h"
#include "ImageIO.h"
#include "LabelDescriptionIO.h"
#include "Renderer.h"
#include "Study.h"
#include "StudyOptions.h"
#include "TestSupport.h"
#include "TubeTreeIO.h"

using namespace segrc;

namespace
{
const std::string kInfo = SEGRC_INFO_PROGRAM;
const std::string kRender = SEGRC_RENDER_PROGRAM;
const std::string kPhantom = SEGRC_PHANTOM_PROGRAM;

std::string WriteBytes(const std::string& path, const std::string& bytes)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

std::string ReadBytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Eight int16 voxels 60..700, little-endian: the payload of the small images below.
std::string Payload()
{
  std::string bytes;
  for (const std::int16_t v : { 60, 100, 200, 300, 400, 500, 600, 700 })
  {
    bytes.append(reinterpret_cast<const char*>(&v), 2);
  }
  return bytes;
}

const char* const kMhaHeader = "ObjectType = Image\nNDims = 3\nBinaryData = True\n"
                               "BinaryDataByteOrderMSB = False\nElementSpacing = 1 1 1\n"
                               "DimSize = 2 2 2\nElementType = MET_SHORT\n";

std::string Zlib(const std::string& bytes)
{
  uLongf size = compressBound(static_cast<uLong>(bytes.size()));
  std::string out(size, '\0');
  compress(reinterpret_cast<Bytef*>(out.data()),
           &size,
           reinterpret_cast<const Bytef*>(bytes.data()),
           static_cast<uLong>(bytes.size()));
  out.resize(size);
  return out;
}

// A NIfTI-1 header for the 2x2x2 int16 payload (vox_offset 352, identity sform).
std::string NiftiHeader()
{
  std::string h(352, '\0');
  auto put = [&](std::size_t at, const auto& value) { std::memcpy(&h[at], &value, sizeof(value)); };
  put(0, std::int32_t{ 348 });
  const std::int16_t dims[8] = { 3, 2, 2, 2, 1, 1, 1, 1 };
  std::memcpy(&h[40], dims, sizeof(dims));
  put(70, std::int16_t{ 4 });  // datatype int16
  put(72, std::int16_t{ 16 }); // bitpix
  for (int d = 0; d < 8; ++d)
  {
    put(76 + 4 * static_cast<std::size_t>(d), 1.0f);
  }
  put(108, 352.0f); // vox_offset
  put(112, 1.0f);   // scl_slope
  put(252, std::int16_t{ 1 });
  put(254, std::int16_t{ 1 });
  const float srow[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
  std::memcpy(&h[280], srow, sizeof(srow));
  std::memcpy(&h[344], "n+1", 4);
  return h;
}

template<typename T>
void PutAt(std::string& bytes, std::size_t at, T value)
{
  std::memcpy(&bytes[at], &value, sizeof(T));
}

// Reads the image and returns the error; the read must also be quick (no hang, no huge work).
std::string ImageError(const std::string& path)
{
  const auto start = std::chrono::steady_clock::now();
  const std::string message = test::ErrorOf([&] { ReadVolume(path); });
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 2.0) << path;
  return message;
}

std::string TubeError(const std::string& path)
{
  const auto start = std::chrono::steady_clock::now();
  const std::string message = test::ErrorOf([&] { ReadTubeTree(path); });
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0)
    << path;
  return message;
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

const char* const kVtpHead = R"(<?xml version="1.0"?>
<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">
  <PolyData>
    <Piece NumberOfPoints="4" NumberOfLines="1">
      <PointData>
        <DataArray type="RADIUSTYPE" Name="Radius" format="ascii">1 1 1 1</DataArray>
      </PointData>
      <Points>
        <DataArray type="Float32" NumberOfComponents="3" format="ascii">0 0 0 0 0 5 0 0 10 0 0 15</DataArray>
      </Points>
      <Lines>
        <DataArray type="Int64" Name="connectivity" format="ascii">IDS</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>
      </Lines>
    </Piece>
  </PolyData>
</VTKFile>
)";

std::string Vtp(const std::string& radiusType, const std::string& ids)
{
  std::string text = kVtpHead;
  text.replace(text.find("RADIUSTYPE"), 10, radiusType);
  text.replace(text.find("IDS"), 3, ids);
  return text;
}

const char* const kLegacyHead = "# vtk DataFile Version 3.0\nlines\nASCII\nDATASET POLYDATA\n"
                                "POINTS 4 float\n0 0 0 0 0 5 0 0 10 0 0 15\n";
const char* const kLegacyTail =
  "POINT_DATA 4\nSCALARS Radius float 1\nLOOKUP_TABLE default\n1 1 1 1\n";

// A small valid .tre: a scene, a group and one tube of three points.
std::string Tre(const std::string& tubeFields, const std::string& rows)
{
  return "ObjectType = Scene\nNDims = 3\nNObjects = 2\n"
         "ObjectType = Group\nNDims = 3\nID = 0\nEndGroup = \n"
         "ObjectType = Tube\nNDims = 3\nID = 1\nParentID = 0\n" +
         tubeFields + "PointDim = x y z r\nPoints = \n" + rows;
}
const char* const kRows = "0 0 0 1\n0 0 1 1\n0 0 2 1\n";
} // namespace

// ---- Crashes seen before ----------------------------------------------------------------------

TEST(HostileFiles, NiftiSformWithNaNIsAnErrorNotAnAbort)
{
  const std::string dir = test::ScratchDir("hostile-nifti-nan");
  std::string header = NiftiHeader();
  PutAt(header, 280, std::numeric_limits<float>::quiet_NaN());
  const std::string path = WriteBytes(dir + "/nan-sform.nii", header + Payload());
  const std::string message = ImageError(path);
  EXPECT_HAS(message, path);
  EXPECT_HAS(message, "sform");
}

TEST(HostileFiles, CentrelineIdsOutsideThePointArray)
{
  const std::string dir = test::ScratchDir("hostile-centreline-ids");
  for (const char* ids : { "0 1 999999 3", "0 -5 2 3" })
  {
    const std::string vtp = WriteBytes(dir + "/c.vtp", Vtp("Float32", ids));
    const std::string message = TubeError(vtp);
    EXPECT_HAS(message, vtp);
    EXPECT_HAS(message, "names point");
  }
  const std::string legacy = WriteBytes(
    dir + "/c.vtk", std::string(kLegacyHead) + "LINES 1 5\n4 0 1 999999 3\n" + kLegacyTail);
  const std::string message = TubeError(legacy);
  EXPECT_HAS(message, "999999");
  EXPECT_EQ(message.find("radius 0"), std::string::npos) << message; // the old, wrong diagnosis
}

TEST(HostileFiles, CentrelineRadiusOfStringType)
{
  const std::string dir = test::ScratchDir("hostile-centreline-string");
  const std::string vtp = WriteBytes(dir + "/c.vtp", Vtp("String", "0 1 2 3"));
  const std::string message = TubeError(vtp);
  EXPECT_HAS(message, "Radius (String)");
}

TEST(HostileFiles, LegacyPolyDataWithMissingOrGarbledLines)
{
  const std::string dir = test::ScratchDir("hostile-legacy-lines");
  for (const std::string& lines : { std::string("LINES 1 5\n"),
                                    std::string("LINES 1 5\n4 x y\n"),
                                    std::string("LINES\n"),
                                    std::string("LINES 2 5\n4 0 1 2 3\n") })
  {
    const std::string path = WriteBytes(dir + "/c.vtk", std::string(kLegacyHead) + lines);
    const std::string message = TubeError(path);
    EXPECT_HAS(message, path);
    EXPECT_HAS(message, "LINES");
  }
}

TEST(HostileFiles, MetaImageWithoutElementDataFile)
{
  const std::string dir = test::ScratchDir("hostile-mha-nodatafile");
  std::string payload;
  for (int k = 0; k < 200; ++k)
  {
    payload += Payload();
  }
  const std::string path = WriteBytes(dir + "/x.mha", std::string(kMhaHeader) + payload);
  EXPECT_HAS(ImageError(path), "no ElementDataFile");
}

TEST(HostileFiles, MetaImageKeysAndValuesTooLongForMetaIO)
{
  // MetaIO copies a key into a 255-byte field unchecked: the project refuses it first.
  const std::string dir = test::ScratchDir("hostile-mha-long");
  const std::string tail = "ElementDataFile = LOCAL\n" + Payload();
  const std::string longKey =
    WriteBytes(dir + "/key.mha", std::string(kMhaHeader) + std::string(300, 'm') + " = 1\n" + tail);
  EXPECT_HAS(ImageError(longKey), "key longer than 64 characters");
  const std::string longValue =
    WriteBytes(dir + "/value.mha",
               std::string(kMhaHeader) + "Comment = " + std::string(3000, 'v') + "\n" + tail);
  EXPECT_HAS(ImageError(longValue), "value longer than 1024 characters");
}

TEST(HostileFiles, TreLinesOutOfOrderInAGroup)
{
  const std::string dir = test::ScratchDir("hostile-tre-swapped");
  // The group's ObjectType line and its NDims line swapped: NDims then belongs to the scene.
  std::string text = Tre("", kRows);
  const std::string swapped = "NDims = 3\nObjectType = Group\n";
  text.replace(text.find("ObjectType = Group\nNDims = 3\n"), swapped.size(), swapped);
  const std::string path = WriteBytes(dir + "/swapped.tre", text);
  EXPECT_HAS(TubeError(path), "second time");
  // A point list inside the group: the group has no PointDim to read it by.
  std::string inGroup = Tre("", kRows);
  inGroup.replace(inGroup.find("EndGroup = \n"), 12, "NPoints = 3\nPoints = \n0 0 0 1\n");
  EXPECT_HAS(TubeError(WriteBytes(dir + "/group-points.tre", inGroup)), "PointDim");
}

TEST(HostileFiles, CoordinatesAndIdsAtTheEdgeOfTheNumbers)
{
  const std::string dir = test::ScratchDir("hostile-tre-extremes");
  const std::string far =
    WriteBytes(dir + "/far.tre", Tre("NPoints = 2\n", "1e30 0 0 1\n0 0 1 1\n"));
  EXPECT_HAS(TubeError(far), "within 1e6 mm");
  std::string big = Tre("NPoints = 3\n", kRows);
  big.replace(big.find("ID = 1\n"), 7, "ID = 2147483647\n");
  EXPECT_HAS(TubeError(WriteBytes(dir + "/id.tre", big)), "2147483647");
  // The largest allowed id, and a tube without an id after it: no id is left to give.
  std::string last = Tre("NPoints = 3\n", kRows) +
                     "ObjectType = Tube\nNDims = 3\nPointDim = x y z r\nNPoints = "
                     "1\nPoints = \n0 0 0 1\n";
  last.replace(last.find("ID = 1\n"), 7, "ID = 2147483646\n");
  last.replace(last.find("NObjects = 2"), 12, "NObjects = 3");
  EXPECT_HAS(TubeError(WriteBytes(dir + "/last.tre", last)), "no tube id is left");
}

TEST(HostileFiles, CameraRequestsAtTheEdgeOfTheNumbersAreUsageErrors)
{
  const std::string dir = test::ScratchDir("hostile-camera");
  std::string out;
  ASSERT_EQ(test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  const std::string base = kRender + " --phantom " + dir + " --output " + dir + "/x.png";
  for (const char* option : { "--zoom 1e300",
                              "--view-angle 1e-9",
                              "--parallel-scale 1e-12",
                              "--size 16384x16384",
                              "--size 8192x8192",
                              "--zoom 0" })
  {
    EXPECT_EQ(test::Run(base + " " + option, out), 2) << option << "\n" << out;
    EXPECT_HAS(out, "error");
  }
  EXPECT_EQ(test::Run(base + " --size 8192x2048", out), 0) << out; // the largest, and it works
}

// ---- Hangs and memory --------------------------------------------------------------------------

TEST(HostileFiles, HeadersThatClaimTooMuchFailAtOnce)
{
  const std::string dir = test::ScratchDir("hostile-claims");
  std::string ndims = kMhaHeader;
  ndims.replace(ndims.find("NDims = 3"), 9, "NDims = 1000000");
  for (const char* ext : { "/n.mha", "/n.mhd" })
  {
    const std::string path =
      WriteBytes(dir + ext,
                 ndims + (std::string(ext) == "/n.mha" ? "ElementDataFile = LOCAL\n" + Payload()
                                                       : std::string("ElementDataFile = n.raw\n")));
    EXPECT_HAS(ImageError(path), "NDims");
  }
  WriteBytes(dir + "/n.raw", Payload());
  std::string huge = kMhaHeader;
  huge.replace(huge.find("DimSize = 2 2 2"), 15, "DimSize = 100000 100000 100000");
  huge.replace(huge.find("MET_SHORT"), 9, "MET_DOUBLE");
  const std::string message =
    ImageError(WriteBytes(dir + "/huge.mha", huge + "ElementDataFile = LOCAL\n" + Payload()));
  EXPECT_HAS(message, "DimSize asks for");
  EXPECT_EQ(message.find("bad_alloc"), std::string::npos);
  const std::string nrrd =
    WriteBytes(dir + "/big.nrrd",
               "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 65535 65535 1\nencoding: "
               "raw\n\n" +
                 std::string(100, 'x'));
  const std::string nrrdMessage = ImageError(nrrd);
  EXPECT_HAS(nrrdMessage, "4294836225 bytes are needed, 100 are there");
}

TEST(HostileFiles, TreCountsThatLie)
{
  const std::string dir = test::ScratchDir("hostile-tre-counts");
  std::string negative = Tre("NPoints = 3\n", kRows);
  negative.replace(negative.find("NDims = 3\nNObjects"), 9, "NDims = -3");
  EXPECT_HAS(TubeError(WriteBytes(dir + "/ndims.tre", negative)), "NDims");
  // NObjects = 2e9 once hung MetaIO; the file holds two objects, and they are read at once.
  std::string objects = Tre("NPoints = 3\n", kRows);
  objects.replace(objects.find("NObjects = 2"), 12, "NObjects = 2000000000");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(ReadTubeTree(WriteBytes(dir + "/nobjects.tre", objects)).PointCount(), 3u);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  objects.replace(objects.find("NObjects = 2000000000"), 21, "NObjects = -5");
  EXPECT_HAS(TubeError(WriteBytes(dir + "/nobjects.tre", objects)), "NObjects");
  for (const char* count : { "10000000", "2147483647" })
  {
    const std::string path =
      WriteBytes(dir + "/npoints.tre", Tre("NPoints = " + std::string(count) + "\n", kRows));
    const std::string message = TubeError(path);
    EXPECT_HAS(message, "NPoints = " + std::string(count));
    EXPECT_HAS(message, "are left in the file");
  }
}

// ---- Silently wrong before ---------------------------------------------------------------------

TEST(HostileFiles, ImagesShortByEvenOneByteAreErrors)
{
  const std::string dir = test::ScratchDir("hostile-short");
  Grid g;
  g.dims = { 9, 7, 5 };
  auto values = std::make_shared<std::vector<std::int16_t>>(g.VoxelCount());
  for (std::size_t v = 0; v < values->size(); ++v)
  {
    (*values)[v] = static_cast<std::int16_t>(60 + (v * 7) % 640);
  }
  const Volume volume = Volume::FromVector(g, values);
  for (const char* name : { "v.gipl", "v.vtk", "v.nii" })
  {
    const std::string whole = dir + "/" + name;
    WriteVolume(volume, whole);
    const std::string bytes = ReadBytes(whole);
    for (const std::size_t k : { 1u, 2u, 7u, 63u })
    {
      SCOPED_TRACE(std::string(name) + " short by " + std::to_string(k));
      const std::string path =
        WriteBytes(dir + "/short-" + name, bytes.substr(0, bytes.size() - k));
      EXPECT_HAS(ImageError(path), "ends before its pixel data does");
    }
  }
  // MetaImage raw and compressed, NRRD raw and gzip: written here, short by k payload bytes.
  const std::string payload(reinterpret_cast<const char*>(values->data()), g.VoxelCount() * 2);
  const std::string header = "ObjectType = Image\nNDims = 3\nBinaryData = True\n"
                             "BinaryDataByteOrderMSB = False\nDimSize = 9 7 5\n"
                             "ElementType = MET_SHORT\n";
  for (const std::size_t k : { 1u, 2u, 63u })
  {
    const std::string part = payload.substr(0, payload.size() - k);
    EXPECT_HAS(
      ImageError(WriteBytes(dir + "/raw.mha", header + "ElementDataFile = LOCAL\n" + part)),
      "ends before its pixel data does");
    const std::string z = Zlib(part);
    EXPECT_HAS(
      ImageError(WriteBytes(dir + "/z.mha",
                            header +
                              "CompressedData = True\n"
                              "CompressedDataSize = " +
                              std::to_string(z.size()) + "\nElementDataFile = LOCAL\n" + z)),
      "ends before its compressed pixel data does");
    EXPECT_HAS(ImageError(WriteBytes(dir + "/raw.nrrd",
                                     "NRRD0004\ntype: short\ndimension: 3\nsizes: 9 7 5\nendian: "
                                     "little\nencoding: raw\n\n" +
                                       part)),
               "ends before its pixel data does");
  }
  // The whole payload reads, with the intensities the file holds.
  const Volume back =
    ReadVolume(WriteBytes(dir + "/whole.mha", header + "ElementDataFile = LOCAL\n" + payload));
  EXPECT_EQ(back.ComputeRange().min,
            static_cast<float>(*std::min_element(values->begin(), values->end())));
  EXPECT_EQ(back.ComputeRange().max,
            static_cast<float>(*std::max_element(values->begin(), values->end())));
}

// A NRRD header of eight int16 voxels: "NRRD0004", the fields given, then raw data.
std::string SmallNrrd(const std::string& dir, const std::string& name, const std::string& fields)
{
  return WriteBytes(dir + "/" + name + ".nrrd",
                    "NRRD0004\n" + fields + "endian: little\nencoding: raw\n\n" + Payload());
}

// Headers each refused with a message that names the file and says `message`.
struct NrrdRefusal
{
  const char* name;
  std::string fields;
  const char* message;
};

void ExpectRefusals(const std::string& dir, const std::vector<NrrdRefusal>& refusals)
{
  for (const NrrdRefusal& r : refusals)
  {
    SCOPED_TRACE(r.name);
    EXPECT_HAS(ImageError(SmallNrrd(dir, r.name, r.fields)),
               std::string(r.name) + ".nrrd: " + r.message);
  }
}

const char* const kNrrdFields = "type: short\ndimension: 3\nsizes: 2 2 2\n";

// A NRRD field before the one it depends on: refused by name, as the fuzzer met it (ITK's reader
// says only "don't yet have a valid dimension", and its parser leaks on that path).
TEST(HostileFiles, NrrdFieldsBeforeWhatTheyNeed)
{
  const std::string dir = test::ScratchDir("hostile-nrrd-order");
  const std::string known = kNrrdFields;
  ExpectRefusals(
    dir,
    { { "centers",
        "centers: cell cell cell\n" + known,
        "the \"centers\" field comes before \"dimension\"" },
      { "sizes",
        "type: short\nsizes: 2 2 2\ndimension: 3\n",
        "the \"sizes\" field comes before \"dimension\"" },
      { "origin",
        known + "space origin: (0,0,0)\nspace: left-posterior-superior\n",
        "the \"space origin\" field comes before \"space\"" },
      { "both",
        known + "space: RAS\nspace dimension: 3\n",
        "the header gives both \"space\" and \"space dimension\"" },
      { "list",
        "type: short\ndimension: 3\ndata file: LIST\n",
        "the \"data file\" field comes before \"sizes\"" },
      // The old spellings are the same fields: their order and repetition are checked too.
      { "spelling",
        known + "spacedirections: (1,0,0) (0,1,0) (0,0,1)\n",
        "the \"space directions\" field comes before \"space\"" },
      { "again",
        known + "centers: cell cell cell\ncenterings: cell cell cell\n",
        "the header gives \"centers\" twice" } });
  // In their order, the same fields read.
  const Volume fine =
    ReadVolume(SmallNrrd(dir,
                         "fine",
                         "type: short\ndimension: 3\nspace: left-posterior-superior\nsizes: 2 2 2\n"
                         "centerings: cell cell cell\nspacedirections: (2,0,0) (0,1,0) (0,0,1)\n"
                         "space origin: (0,0,0)\n"));
  EXPECT_EQ(fine.GetGrid().spacing.x, 2.0);
  EXPECT_EQ(fine.ComputeRange().max, 700.0f);
}

// Labels and units: one quoted value per axis, every quote closed (teem's parser leaks on an
// unclosed one, and ITK's message names no field).
TEST(HostileFiles, NrrdLabelsAndUnitsAreQuotedOnePerAxis)
{
  const std::string dir = test::ScratchDir("hostile-nrrd-quotes");
  const std::string known = kNrrdFields;
  ExpectRefusals(dir,
                 { { "open",
                     known + "labels: \"x\" \"y\" \"z\n",
                     "a quote in the \"labels\" field is not closed" },
                   { "four",
                     known + "labels: \"a\" \"b\" \"c\" \"d\"\n",
                     "the \"labels\" field holds 4 values, but the image has 3 axes" },
                   { "bare",
                     known + "units: mm mm mm\n",
                     "the \"units\" field holds \"mm mm mm\" outside quotes" },
                   { "space",
                     known + "space: RAS\nspace units: \"mm\" \"mm\" \"mm\n",
                     "a quote in the \"space units\" field is not closed" } });
  // An escaped quote stays inside its value.
  const Volume fine = ReadVolume(SmallNrrd(
    dir, "fine", known + "labels: \"a \\\"b\\\"\" \"\" \"c\"\nunits: \"mm\" \"mm\" \"mm\"\n"));
  EXPECT_EQ(fine.ComputeRange().max, 700.0f);
}

TEST(HostileFiles, TreRowsThatDoNotMatchPointDim)
{
  const std::string dir = test::ScratchDir("hostile-tre-rows");
  const std::string shortRow =
    WriteBytes(dir + "/short-row.tre",
               Tre("NPoints = 3\n", "0.5 0.5 0.5 1.5\n0.5 0.5 1.5\n0.5 0.5 2.5 1.5\n"));
  std::string message = TubeError(shortRow);
  EXPECT_HAS(message, "holds 3 numbers, but PointDim names 4 columns");
  EXPECT_HAS(message, "line 16");
  const std::string extraRows = WriteBytes(dir + "/extra.tre", Tre("NPoints = 2\n", kRows));
  EXPECT_HAS(TubeError(extraRows), "NPoints is smaller than the rows given");
  const std::string garbled =
    WriteBytes(dir + "/garbled.tre", Tre("NPoints = 3\nColor = red\n", kRows));
  EXPECT_HAS(TubeError(garbled), "Color");
  const std::string empty = WriteBytes(dir + "/empty.tre", Tre("NPoints = 0\n", ""));
  EXPECT_HAS(TubeError(empty), "no points");
  // The same file, correct, reads.
  const VesselTree tree = ReadTubeTree(WriteBytes(dir + "/ok.tre", Tre("NPoints = 3\n", kRows)));
  EXPECT_EQ(tree.PointCount(), 3u);
}

TEST(HostileFiles, NiftiFieldsOutOfRange)
{
  const std::string dir = test::ScratchDir("hostile-nifti-fields");
  struct Case
  {
    std::size_t at;
    float value;
    const char* expected;
  };
  for (const Case& c : { Case{ 108, 1e30f, "vox_offset" },
                         Case{ 108, -1000.0f, "vox_offset" },
                         Case{ 112, 1e38f, "scl_slope" },
                         Case{ 80, std::numeric_limits<float>::infinity(), "pixdim" } })
  {
    std::string header = NiftiHeader();
    PutAt(header, c.at, c.value);
    const std::string path = WriteBytes(dir + "/f.nii", header + Payload());
    EXPECT_HAS(ImageError(path), c.expected);
  }
  // Found by the fuzzer: ITK's SVD of an orientation never ended for an Analyze header whose
  // sform_code was 17990 and whose sform held 3e30.
  std::string code = NiftiHeader();
  PutAt(code, 254, std::int16_t{ 17990 });
  EXPECT_HAS(ImageError(WriteBytes(dir + "/code.nii", code + Payload())), "sform_code");
  std::string huge = NiftiHeader();
  PutAt(huge, 284, 3e30f);
  EXPECT_HAS(ImageError(WriteBytes(dir + "/huge.nii", huge + Payload())), "sform");
  EXPECT_EQ(ReadVolume(WriteBytes(dir + "/ok.nii", NiftiHeader() + Payload())).ComputeRange().max,
            700.0f);
}

TEST(HostileFiles, NonFiniteVoxelsHaveAPolicy)
{
  const std::string dir = test::ScratchDir("hostile-nan-voxels");
  Grid g;
  g.dims = { 8, 8, 8 };
  auto nan =
    std::make_shared<std::vector<float>>(g.VoxelCount(), std::numeric_limits<float>::quiet_NaN());
  WriteVolume(Volume::FromVector(g, nan), dir + "/all-nan.mha");
  EXPECT_HAS(ImageError(dir + "/all-nan.mha"), "every voxel is NaN or infinite");
  // Some NaN and infinite voxels: a warning with the count; they never win a MIP or a MinIP.
  auto some = std::make_shared<std::vector<float>>(g.VoxelCount(), 10.0f);
  (*some)[g.VoxelCount() / 2 + 36] = std::numeric_limits<float>::infinity();
  (*some)[g.VoxelCount() / 2 + 37] = -std::numeric_limits<float>::infinity();
  (*some)[g.VoxelCount() / 2 + 38] = std::numeric_limits<float>::quiet_NaN();
  WriteVolume(Volume::FromVector(g, some), dir + "/some.mha");
  std::vector<std::string> warnings;
  const Volume volume = ReadVolume(dir + "/some.mha", &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_HAS(warnings[0], "3 of 512 voxels are NaN or infinite");
  EXPECT_EQ(volume.ComputeRange().min, 10.0f);
  EXPECT_EQ(volume.ComputeRange().max, 10.0f);
  auto labels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 1);
  Scene scene(volume);
  LabelMap map = LabelMap::FromVector(g, labels);
  map.DiscoverObjects({});
  scene.SetLabels(map, ExtractBoundaryVoxels(map));
  for (const Compositing c :
       { Compositing::MaximumIntensity, Compositing::MinimumIntensity, Compositing::Alpha })
  {
    RenderSettings settings;
    settings.display.mode = RenderMode::Deep;
    settings.display.compositing = c;
    settings.camera.position = { 3.5, 3.5, 60 };
    settings.camera.focalPoint = { 3.5, 3.5, 3.5 };
    settings.camera.width = settings.camera.height = 32;
    settings.camera.clipFar = 200;
    FrameRenderer renderer;
    const Frame& frame = renderer.Render(scene, settings.camera, settings.display);
    for (std::size_t p = 0; p < frame.value.size(); ++p)
    {
      if (frame.object[p] >= 0)
      {
        ASSERT_TRUE(std::isfinite(frame.value[p])) << p;
        ASSERT_LE(frame.value[p], 10.0f) << p;
      }
    }
    // The centre ray passes next to the NaN and infinite voxels: it shows the finite ones.
    const std::size_t centre = 16 * 32 + 16;
    ASSERT_GE(frame.object[centre], 0);
    if (c != Compositing::Alpha)
    {
      EXPECT_EQ(frame.value[centre], 10.0f);
    }
  }
  // A label map with a NaN voxel is an error.
  auto nanLabels = std::make_shared<std::vector<float>>(g.VoxelCount(), 1.0f);
  (*nanLabels)[5] = std::numeric_limits<float>::quiet_NaN();
  WriteVolume(Volume::FromVector(g, nanLabels), dir + "/nan-labels.mha");
  std::vector<std::string> w;
  EXPECT_HAS(test::ErrorOf([&] { ReadLabelMap(dir + "/nan-labels.mha", {}, w); }), "holds nan");
}

TEST(HostileFiles, SmallThingsThatWereSilentlyWrong)
{
  const std::string dir = test::ScratchDir("hostile-small");
  std::string zero = kMhaHeader;
  zero.replace(zero.find("NDims = 3"), 9, "NDims = 0");
  EXPECT_HAS(
    ImageError(WriteBytes(dir + "/ndims0.mha", zero + "ElementDataFile = LOCAL\n" + Payload())),
    "NDims");
  EXPECT_HAS(test::ErrorOf([&] { ReadLabelDescriptions(dir); }), "not a regular file");
  std::string out;
  ASSERT_EQ(test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  EXPECT_EQ(test::Run(kInfo + " --phantom " + dir + " --label-names " + dir, out), 1) << out;
  EXPECT_HAS(out, "not a regular file");
  EXPECT_EQ(test::Run(kInfo + " --phantom " + dir + " --tube-radius voxel --voxel-size -1", out),
            2);
  EXPECT_HAS(out, "--voxel-size");
  // A 1x1x1 image with its voxel labelled: an error, not a black picture of "7232 pixels cast".
  Grid one;
  one.dims = { 1, 1, 1 };
  WriteVolume(Volume::FromVector(one, std::make_shared<std::vector<std::int16_t>>(1, 500)),
              dir + "/one.mha");
  WriteLabelMap(LabelMap::FromVector(one, std::make_shared<std::vector<std::uint16_t>>(1, 1)),
                dir + "/one-labels.nrrd");
  EXPECT_EQ(test::Run(kRender + " --image " + dir + "/one.mha --labels " + dir +
                        "/one-labels.nrrd --output " + dir + "/one.png",
                      out),
            1);
  EXPECT_HAS(out, "at least 2 voxels along each axis");
  // A picture that cannot be written is an error, not "wrote ...".
  EXPECT_EQ(test::Run(kRender + " --phantom " + dir + " --output /nowhere/x.png", out), 1);
  EXPECT_HAS(out, "/nowhere/x.png");
  EXPECT_EQ(out.find("wrote"), std::string::npos) << out;
}

// ---- Messages ----------------------------------------------------------------------------------

TEST(HostileFiles, MessagesAreTheProjectsOwn)
{
  const std::string dir = test::ScratchDir("hostile-messages");
  std::string out;
  const std::string empty = WriteBytes(dir + "/empty.vtk", "");
  EXPECT_EQ(test::Run(kInfo + " --image " + empty, out), 1);
  EXPECT_HAS(out, empty);
  EXPECT_EQ(out.find(".cxx"), std::string::npos) << out; // no source paths
  EXPECT_EQ(out.find("unexpected"), std::string::npos) << out;
  std::string tiny = kMhaHeader;
  tiny.replace(tiny.find("ElementSpacing = 1 1 1"), 22, "ElementSpacing = 1e-300 1 1");
  const std::string spacing =
    WriteBytes(dir + "/tiny.mha", tiny + "ElementDataFile = LOCAL\n" + Payload());
  EXPECT_EQ(test::Run(kInfo + " --image " + spacing, out), 1);
  EXPECT_HAS(out, "spacing");
  EXPECT_EQ(out.find("camera"), std::string::npos) << out;
  ASSERT_EQ(test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  EXPECT_EQ(test::Run(kRender + " --phantom " + dir + " --margin --output " + dir + "/x.png", out),
            2);
  EXPECT_HAS(out, "option --margin needs a value");
  EXPECT_EQ(test::Run(kRender + " --phantom " + dir + " --no-such-option", out), 2);
  // A picture in a format the renderer does not write: said before rendering, in its words.
  EXPECT_EQ(test::Run(kRender + " --phantom " + dir + " --output " + dir + "/x.jpg", out), 2);
  EXPECT_HAS(out, "must end in .png");
  EXPECT_EQ(out.find("wrote"), std::string::npos) << out;
  EXPECT_EQ(
    test::Run(kRender + " --phantom " + dir + " --output " + dir + "/x.png --window 0", out), 2);
}

// ---- Soak: no per-frame growth ------------------------------------------------------------------

TEST(HostileFiles, WritingManyPicturesRegistersNoFactoriesEachTime)
{
  const std::string dir = test::ScratchDir("hostile-png");
  const std::vector<std::uint8_t> pixels(4 * 4 * 4, 128);
  WritePng(pixels, 4, 4, 4, dir + "/a.png");
  const std::size_t factories = itk::ObjectFactoryBase::GetRegisteredFactories().size();
  for (int f = 0; f < 20; ++f)
  {
    WritePng(pixels, 4, 4, 4, dir + "/a.png");
  }
  EXPECT_EQ(itk::ObjectFactoryBase::GetRegisteredFactories().size(), factories);
}

TEST(HostileFiles, APngOfThreeChannelsIsRefusedNotOverrun)
{
  // Only grey and RGBA are written; three channels were once read as four, past the buffer.
  const std::string dir = test::ScratchDir("hostile-png-channels");
  const std::vector<std::uint8_t> rgb(4 * 4 * 3, 128);
  EXPECT_NE(test::ErrorOf([&] { WritePng(rgb, 4, 4, 3, dir + "/rgb.png"); })
              .find("rgb.png: a PNG is written from 1 (grey) or 4 (RGBA) channels, not 3"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/rgb.png"));
}

namespace
{
std::string Base64Of(const std::string& bytes)
{
  static const char* const digits =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3)
  {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t group = 0;
    for (std::size_t k = 0; k < 3; ++k)
    {
      group = (group << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    }
    for (std::size_t k = 0; k < 4; ++k)
    {
      out += k <= n ? digits[(group >> (18 - 6 * k)) & 63] : '=';
    }
  }
  return out;
}
} // namespace

// PolyData whose counts claim more than the file holds: an error before anything that size is
// allocated (the fuzz build's malloc limit would catch a large reservation).
TEST(HostileFiles, PolyDataCountsThatLie)
{
  const std::string dir = test::ScratchDir("hostile-polydata-counts");
  std::string many = Vtp("Float32", "0 1 2 3");
  many.replace(many.find("NumberOfPoints=\"4\""), 18, "NumberOfPoints=\"200000000\"");
  const std::string message = TubeError(WriteBytes(dir + "/many.vtp", many));
  EXPECT_HAS(message, "600000000 are needed");
  // A zlib block table that claims 2 GiB for four points.
  std::string table;
  for (const std::uint32_t word : { 1u, 0x7fffffffu, 0x7fffffffu, 8u })
  {
    table.append(reinterpret_cast<const char*>(&word), 4);
  }
  std::string compressed = Vtp("Float32", "0 1 2 3");
  compressed.replace(compressed.find("byte_order=\"LittleEndian\""),
                     25,
                     "byte_order=\"LittleEndian\" compressor=\"vtkZLibDataCompressor\"");
  const std::string points = "format=\"ascii\">0 0 0 0 0 5 0 0 10 0 0 15<";
  compressed.replace(compressed.find(points),
                     points.size(),
                     "format=\"binary\">" + Base64Of(table) + Base64Of(std::string(8, 'x')) + "<");
  EXPECT_HAS(TubeError(WriteBytes(dir + "/table.vtp", compressed)),
             "decompress to 2147483647 bytes");
}

namespace
{
// The refusal `read` throws for a named pipe, within seconds. Opening a pipe for reading blocks
// until something writes to it: if the reader ever opens it again, the pipe is opened for
// writing here and closed, which lets the reader go on, and the test fails instead of hanging.
std::string PipeRefusal(const std::string& fifo, const std::function<void()>& read)
{
  auto refusal = std::async(std::launch::async, [&] { return test::ErrorOf(read); });
  if (refusal.wait_for(std::chrono::seconds(10)) == std::future_status::timeout)
  {
    const int writer = open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (writer >= 0)
    {
      close(writer);
    }
    ADD_FAILURE() << "reading " << fifo << " blocked";
  }
  return refusal.get();
}
} // namespace

// A named pipe never ends: every reader must look at what a path is before it opens it, and
// say what it found (a named pipe, a folder, a device) with the file's name.
TEST(HostileFiles, PipesFoldersAndDevicesAreRefusedByName)
{
  const std::string dir = test::ScratchDir("hostile-pipes");
  std::string out;
  ASSERT_EQ(test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  const std::string phantom = " --phantom " + dir;
  const std::string pipes = dir + "/pipes";
  std::filesystem::create_directory(pipes);
  for (const std::string name : { "image.mha",
                                  "labels.seg.nrrd",
                                  "tubes.mrk.json",
                                  "tubes.vtp",
                                  "tubes.tre",
                                  "names.ctbl",
                                  "study.segrc" })
  {
    ASSERT_EQ(mkfifo((pipes + "/" + name).c_str(), 0600), 0) << name;
  }
  // The programs: `timeout` ends one that blocks (exit 124).
  auto refusal = [&](const std::string& options)
  {
    EXPECT_EQ(test::Run("timeout 20 " + kInfo + options, out), 1) << options << "\n" << out;
    return out;
  };
  EXPECT_HAS(refusal(" --image " + pipes + "/image.mha"),
             "image.mha: a named pipe, not a regular file");
  EXPECT_HAS(refusal(phantom + " --labels " + pipes + "/labels.seg.nrrd"),
             "labels.seg.nrrd: a named pipe, not a regular file");
  EXPECT_HAS(refusal(phantom + " --label-names " + pipes + "/names.ctbl"),
             "names.ctbl: a named pipe, not a regular file");
  for (const std::string tubes : { "tubes.mrk.json", "tubes.vtp", "tubes.tre" })
  {
    EXPECT_HAS(PipeRefusal(pipes + "/" + tubes, [&] { ReadTubeTree(pipes + "/" + tubes); }),
               tubes + ": a named pipe, not a regular file (vessel tree)");
  }
  EXPECT_HAS(refusal(phantom + " --tubes " + pipes + "/tubes.mrk.json"),
             "tubes.mrk.json: a named pipe");
  EXPECT_HAS(PipeRefusal(pipes + "/study.segrc", [&] { ReadStudyFile(pipes + "/study.segrc"); }),
             "study.segrc: a named pipe, not a regular file (study file)");
  // A folder and a device where a file belongs.
  EXPECT_HAS(test::ErrorOf([&] { ReadTubeTree(dir); }),
             ": a folder, not a regular file (vessel tree)");
  EXPECT_HAS(test::ErrorOf([&] { ReadStudyFile(dir); }),
             ": a folder, not a regular file (study file)");
  EXPECT_HAS(test::ErrorOf([&] { ReadTubeTree("/dev/null"); }),
             "/dev/null: a device, not a regular file (vessel tree)");
  EXPECT_HAS(refusal(phantom + " --labels /dev/zero"), "/dev/zero: a device, not a regular file");
  // A study file's tubes that are a folder: said so, not "no such file".
  std::filesystem::create_directory(dir + "/afolder.tre");
  const std::string study =
    test::WriteText(dir + "/folder.segrc", "phantom .\ntubes afolder.tre\n");
  EXPECT_HAS(test::ErrorOf([&] { LoadStudy(ReadStudyFile(study)); }),
             "afolder.tre: a folder, not a regular file (vessel tree)");
}

namespace
{
// How many grey levels a grey PNG that segrc_render wrote shows: a window one intensity wide
// draws each pixel black or white.
std::size_t GreyLevels(const std::string& png)
{
  auto io = itk::PNGImageIO::New();
  io->SetFileName(png);
  io->ReadImageInformation();
  std::vector<std::uint8_t> pixels(io->GetImageSizeInBytes());
  io->Read(pixels.data());
  std::vector<bool> seen(256, false);
  for (const std::uint8_t g : pixels)
  {
    seen[g] = true;
  }
  return static_cast<std::size_t>(std::count(seen.begin(), seen.end(), true));
}
} // namespace

// A curve of one point, or of a thousand copies of one, gave a window one intensity wide and a
// black picture; a radius wider than the image gave an empty one with no word.
TEST(HostileFiles, DegenerateCurvesGetAReadablePictureOrANote)
{
  const std::string dir = test::ScratchDir("hostile-degenerate");
  std::string out;
  ASSERT_EQ(test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  const std::string image = dir + "/phantom-image.mha";
  const glm::dvec3 c = ReadImageGrid(image).WorldFromIndex(glm::dvec3(16, 16, 8));
  std::ostringstream point;
  point << "{\"position\": [" << c.x << ", " << c.y << ", " << c.z << "]}";
  auto curve = [&](const std::string& name, int copies, const std::string& radius)
  {
    std::string points = point.str();
    for (int p = 1; p < copies; ++p)
    {
      points += ", " + point.str();
    }
    return test::WriteText(dir + "/" + name,
                           "{\"markups\": [{\"type\": \"Curve\", \"controlPoints\": [" + points +
                             "]" + radius + "}]}");
  };
  auto render = [&](const std::string& tubes, const std::string& png)
  {
    EXPECT_EQ(test::Run(kRender + " --image " + image + " --tubes " + tubes + " --size 64x64 " +
                          "--grey --output " + dir + "/" + png,
                        out),
              0)
      << out;
    return out;
  };
  for (const auto& [name, copies] : { std::pair<std::string, int>{ "one.mrk.json", 1 },
                                      std::pair<std::string, int>{ "same.mrk.json", 1000 } })
  {
    EXPECT_HAS(render(curve(name, copies, ""), name + ".png"),
               "intensities inside the drawn objects are all about");
    EXPECT_GE(GreyLevels(dir + "/" + name + ".png"), 16u) << name << ": black and white only";
  }
  const std::string huge =
    curve("huge.mrk.json",
          2,
          ", \"measurements\": [{\"name\": \"Radius\", \"controlPointValues\": [1e5, 1e5]}]");
  EXPECT_HAS(render(huge, "huge.png"),
             "the picture is empty: tube 1's radius is at least 100000 mm, more than the image's "
             "diagonal");
}
