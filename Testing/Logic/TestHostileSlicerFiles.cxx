// Hostile Slicer segmentations (.seg.nrrd) and colour tables (.ctbl, colour .txt), each as a user
// met it: the reader counts what decoding will allocate before it allocates, reads numbers with
// range checks, reads every entry that is there and says once what it left out.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ImageIO.h"
#include "LabelDescriptionIO.h"
#include "TestSupport.h"

using namespace segrc;

namespace
{
#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

std::string WriteBytes(const std::string& path, const std::string& bytes)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// A layered .seg.nrrd header (uint8, the layers' "list" axis first) over an n^3 grid, with the
// segment table's lines as given.
std::string SegHeader(int layers, int n, const std::string& table, const std::string& encoding)
{
  std::ostringstream h;
  h << "NRRD0004\ntype: unsigned char\ndimension: 4\nspace: left-posterior-superior\nsizes: "
    << layers << " " << n << " " << n << " " << n
    << "\nspace directions: none (1,0,0) (0,1,0) (0,0,1)\nkinds: list domain domain domain\n"
    << "encoding: " << encoding << "\nspace origin: (0,0,0)\n"
    << table << "\n";
  return h.str();
}

// Voxels of `layers` layers on an n^3 grid: voxel(v, layer) gives each value.
template<typename F>
std::string SegVoxels(int layers, int n, F voxel)
{
  std::string bytes;
  for (int v = 0; v < n * n * n; ++v)
    for (int l = 0; l < layers; ++l)
      bytes.push_back(static_cast<char>(voxel(v, l)));
  return bytes;
}

std::string Entry(int segment, const std::string& name, int value, int layer)
{
  const std::string p = "Segment" + std::to_string(segment) + "_";
  return p + "ID:=s" + std::to_string(segment) + "\n" + p + "Name:=" + name + "\n" + p +
         "LabelValue:=" + std::to_string(value) + "\n" + p + "Layer:=" + std::to_string(layer) +
         "\n";
}

std::string Joined(const std::vector<std::string>& lines)
{
  std::string all;
  for (const std::string& w : lines)
    all += w + "\n";
  return all;
}

std::size_t Count(const std::vector<std::string>& lines, const std::string& part)
{
  return static_cast<std::size_t>(std::count_if(lines.begin(),
                                                lines.end(),
                                                [&](const std::string& w)
                                                { return w.find(part) != std::string::npos; }));
}

// The memory limit the reader holds files to (docs/UserGuide.md): 16 GiB, or three quarters of
// this machine's memory when that is less.
std::uint64_t Limit()
{
  const auto memory = static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) *
                      static_cast<std::uint64_t>(sysconf(_SC_PAGE_SIZE));
  return std::min<std::uint64_t>(16ull << 30, memory / 4 * 3);
}

// A gzip stream of 1000 zero bytes: a bomb's header may claim any size over it.
std::string TinyGzip()
{
  std::string out(2000, '\0');
  z_stream z{};
  deflateInit2(&z, 9, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string zeros(1000, '\0');
  z.next_in = reinterpret_cast<Bytef*>(zeros.data());
  z.avail_in = static_cast<uInt>(zeros.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}
} // namespace

// ---- What decoding allocates
// ---------------------------------------------------------------------

// The file's own pixel bytes fit the limit, but decoding adds 2 bytes a voxel a layer: the
// refusal comes before anything is inflated or allocated, and says what it would need.
TEST(HostileSlicerFiles, GzipBombsAreRefusedForWhatDecodingNeeds)
{
  const std::string dir = test::ScratchDir("hostile-seg-bomb");
  const std::uint64_t layers = std::max<std::uint64_t>(1, Limit() >> 30); // 1 GiB a layer
  std::vector<std::string> warnings;
  const std::string path =
    WriteBytes(dir + "/bomb.seg.nrrd",
               SegHeader(static_cast<int>(layers), 1024, Entry(0, "a", 1, 0), "gzip") + TinyGzip());
  const std::string e = test::ErrorOf([&] { ReadLabelLayers(path, {}, warnings); });
  EXPECT_HAS(e, "bomb.seg.nrrd: needs ");
  EXPECT_HAS(e, std::to_string(layers) + " layers on a 1024x1024x1024 grid");
  EXPECT_HAS(e, "the limit is ");
  EXPECT_EQ(e.find("ends before"), std::string::npos) << e; // not inflated first
  // One layer, 8 bits: the file's bytes fit, their 16-bit copy does not.
  std::ostringstream one;
  one << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1024 1024 "
      << std::max<std::uint64_t>(1, Limit() >> 20) << "\nencoding: gzip\n\n";
  const std::string single = WriteBytes(dir + "/single.nrrd", one.str() + TinyGzip());
  const std::string s = test::ErrorOf([&] { ReadLabelLayers(single, {}, warnings); });
  EXPECT_HAS(s, "single.nrrd: needs ");
  EXPECT_HAS(s, "for one layer on a 1024x1024x");
}

// Small layers placed on a large image grid cost the image grid each: counted before reading.
TEST(HostileSlicerFiles, LayersResampledOntoALargeGridAreCountedFirst)
{
  const std::string dir = test::ScratchDir("hostile-seg-resample-cost");
  const int layers = 40;
  std::string table;
  for (int l = 0; l < layers; ++l)
    table += Entry(l, "s" + std::to_string(l), 1, l);
  const std::string path = WriteBytes(dir + "/many.seg.nrrd",
                                      SegHeader(layers, 2, table, "raw") +
                                        SegVoxels(layers, 2, [](int, int) { return 1; }));
  Grid image;
  image.dims = { 1024, 1024, 1024 };
  LabelMapReadOptions options;
  options.imageGrid = &image;
  std::vector<std::string> warnings;
  const std::string e = test::ErrorOf([&] { ReadLabelLayers(path, options, warnings); });
  EXPECT_HAS(e, "many.seg.nrrd: needs ");
  EXPECT_HAS(e, "for 40 layers on a 2x2x2 grid");
  EXPECT_HAS(e, "resample them onto the image's 1024x1024x1024 grid");
}

// Layers that do not overlap share one map: 400 layers of one voxel each cost one grid, and the
// resampling onto the image grid is said once, not once a layer.
TEST(HostileSlicerFiles, LayersThatDoNotOverlapShareOneMapAndOneWarning)
{
  const std::string dir = test::ScratchDir("hostile-seg-merge");
  const int layers = 400, n = 8; // 512 voxels: layer l labels voxel l alone
  std::string table;
  for (int l = 0; l < layers; ++l)
    table += Entry(l, "s" + std::to_string(l), 1, l);
  const std::string path = WriteBytes(dir + "/sparse.seg.nrrd",
                                      SegHeader(layers, n, table, "raw") +
                                        SegVoxels(layers, n, [](int v, int l) { return v == l; }));
  Grid image;
  image.dims = { 16, 16, 16 };
  image.spacing = { 0.5, 0.5, 0.5 };
  image.origin = { -0.25, -0.25, -0.25 };
  LabelMapReadOptions options;
  options.imageGrid = &image;
  std::vector<std::string> warnings;
  const std::vector<LabelMap> maps = ReadLabelLayers(path, options, warnings);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].Objects().size(), static_cast<std::size_t>(layers));
  EXPECT_EQ(Count(warnings, "was resampled"), 1u) << Joined(warnings);
  // Overlapping layers still get a map each, and the warning is still said once.
  const std::string overlapping =
    WriteBytes(dir + "/overlap.seg.nrrd",
               SegHeader(6,
                         n,
                         Entry(0, "a", 1, 0) + Entry(1, "b", 1, 1) + Entry(2, "c", 1, 2) +
                           Entry(3, "d", 1, 3) + Entry(4, "e", 1, 4) + Entry(5, "f", 1, 5),
                         "raw") +
                 SegVoxels(6, n, [](int v, int) { return v < 64; }));
  warnings.clear();
  EXPECT_EQ(ReadLabelLayers(overlapping, options, warnings).size(), 6u);
  EXPECT_EQ(Count(warnings, "was resampled"), 1u) << Joined(warnings);
}

// ---- Numbers with range checks
// -------------------------------------------------------------------

TEST(HostileSlicerFiles, NumbersPast32BitsAreErrorsNotWrapped)
{
  const std::string dir = test::ScratchDir("hostile-seg-numbers");
  const std::string voxels = SegVoxels(2, 4, [](int v, int l) { return v < 8 ? l + 1 : 0; });
  auto error = [&](const std::string& name, const std::string& table)
  {
    const std::string path = WriteBytes(dir + "/" + name, SegHeader(2, 4, table, "raw") + voxels);
    std::vector<std::string> warnings;
    return test::ErrorOf([&] { ReadLabelLayers(path, {}, warnings); });
  };
  const std::string a = "Segment0_Name:=a\nSegment0_LabelValue:=1\nSegment0_Layer:=0\n";
  std::string e = error(
    "value.seg.nrrd", a + "Segment1_Name:=b\nSegment1_LabelValue:=4294967299\nSegment1_Layer:=1\n");
  EXPECT_HAS(e, "value.seg.nrrd: Segment1_LabelValue holds \"4294967299\"");
  e = error("layer.seg.nrrd",
            a + "Segment1_Name:=b\nSegment1_LabelValue:=2\nSegment1_Layer:=4294967297\n");
  EXPECT_HAS(e, "layer.seg.nrrd: Segment1_Layer is 4294967297 but the file has 2 layers");
  e = error("huge.seg.nrrd",
            a + "Segment1_Name:=b\nSegment1_LabelValue:=99999999999999999999\nSegment1_Layer:=1\n");
  EXPECT_HAS(e, "huge.seg.nrrd: Segment1_LabelValue holds \"99999999999999999999\"");
}

// ---- Gaps in the segment table
// --------------------------------------------------------------------

TEST(HostileSlicerFiles, AGapInTheSegmentTableLosesNothingUnsaid)
{
  const std::string dir = test::ScratchDir("hostile-seg-gap");
  // Three layers, 64 voxels each; the table has Segment0 and Segment2, and nothing for layer 1.
  const std::string path =
    WriteBytes(dir + "/gap.seg.nrrd",
               SegHeader(3, 8, Entry(0, "liver", 1, 0) + Entry(2, "spleen", 1, 2), "raw") +
                 SegVoxels(3, 8, [](int v, int l) { return v / 64 == l; }));
  std::vector<std::string> warnings;
  const std::vector<LabelMap> maps = ReadLabelLayers(path, {}, warnings);
  std::vector<std::string> names;
  for (const LabelMap& m : maps)
    for (const LabelObject& o : m.Objects())
      names.push_back(o.name);
  EXPECT_NE(std::find(names.begin(), names.end(), "spleen"), names.end()) << Joined(names);
  EXPECT_NE(std::find(names.begin(), names.end(), "liver"), names.end()) << Joined(names);
  const std::string all = Joined(warnings);
  EXPECT_HAS(all, "gap.seg.nrrd: the segment table has no entry for Segment1");
  EXPECT_HAS(all,
             "gap.seg.nrrd: layer 1 holds 64 labelled voxels, but no entry of the segment "
             "table is in it; they were left out");
  EXPECT_EQ(Count(warnings, "Segment1"), 1u) << all;
}

// ---- Colour tables ----------------------------------------------------------------------------

TEST(HostileSlicerFiles, ColourTablesSayWhatTheyClampRefuseAndRepeat)
{
  const std::string dir = test::ScratchDir("hostile-ctbl");
  // A colour field that is not a number is an error naming the line and the field, not a name.
  const std::string nan =
    test::WriteText(dir + "/nan.ctbl", "0 Background 0 0 0 0\n1 liver nan 0 0 255\n");
  EXPECT_HAS(test::ErrorOf([&] { ReadLabelDescriptions(nan); }),
             "nan.ctbl: line 2: the red value \"nan\" is not a number from 0 to 255");
  // Out of range: clamped, as Slicer does, and said once with the lines.
  const std::string range = test::WriteText(
    dir + "/range.ctbl", "1 a 300 0 0 255\n2 b -5 0 0 255\n3 c 1e300 0 0 255\n4 d 1 2 3 255\n");
  std::vector<std::string> warnings;
  std::vector<LabelObject> objects = ReadLabelDescriptions(range, warnings);
  ASSERT_EQ(objects.size(), 4u);
  EXPECT_FLOAT_EQ(objects[0].color.r, 1.0f);
  EXPECT_FLOAT_EQ(objects[1].color.r, 0.0f);
  ASSERT_EQ(warnings.size(), 1u) << Joined(warnings);
  EXPECT_HAS(warnings[0], "range.ctbl: colour values outside 0..255");
  EXPECT_HAS(warnings[0], "lines 1, 2, 3 were clamped");
  // A label given twice: the last one is used, and the user is told which label.
  const std::string twice = test::WriteText(
    dir + "/twice.txt", "1 liver 1 2 3 255\n2 spleen 1 2 3 255\n1 lung 4 5 6 255\n");
  warnings.clear();
  objects = ReadLabelDescriptions(twice, warnings);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].name, "lung");
  ASSERT_EQ(warnings.size(), 1u) << Joined(warnings);
  EXPECT_HAS(warnings[0], "twice.txt: label 1 is given 2 times (lines 1, 3); the last one is used");
  // A UTF-8 byte-order mark (as Windows editors write) is not a damaged first line.
  const std::string bom =
    test::WriteText(dir + "/bom.ctbl", "\xEF\xBB\xBF# Color table\n1 liver 221 130 101 255\n");
  warnings.clear();
  objects = ReadLabelDescriptions(bom, warnings);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].name, "liver");
  EXPECT_TRUE(warnings.empty()) << Joined(warnings);
}

// ---- Text from files on the terminal
// -------------------------------------------------------------

namespace
{
const std::string kInfo = SEGRC_INFO_PROGRAM;
const std::string kQa = SEGRC_QA_PROGRAM;
const std::string kPhantom = SEGRC_PHANTOM_PROGRAM;
} // namespace

// A name can neither forge a report line nor drive the terminal: its control characters are
// written out, in the report, in warnings and in errors.
TEST(HostileSlicerFiles, NamesFromFilesAreShownWithControlCharactersEscaped)
{
  const std::string dir = test::ScratchDir("hostile-names");
  std::string out;
  ASSERT_EQ(test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  const std::string names = WriteBytes(
    dir + "/names.ctbl",
    "1 liver\x1b[2J 221 130 101 255\n2 kidney 1 2 3 255\n2 kidney\x1b]0;x\x07 1 2 3 255\n");
  ASSERT_EQ(test::Run(kInfo + " --phantom " + dir + " --label-names " + names, out), 0) << out;
  EXPECT_HAS(out, "liver\\x1b[2J");
  EXPECT_HAS(out, "kidney\\x1b]0;x\\x07");
  EXPECT_EQ(out.find('\x1b'), std::string::npos) << out;
  // A segment name's "\n" (NRRD's escape for a newline) cannot start a "warning:" line.
  const std::string seg =
    WriteBytes(dir + "/forged.seg.nrrd",
               SegHeader(2, 4, Entry(0, "a\\nwarning: forged", 1, 0) + Entry(1, "b", 1, 0), "raw") +
                 SegVoxels(2, 4, [](int v, int) { return v < 8; }));
  EXPECT_EQ(test::Run(kInfo + " --phantom " + dir + " --labels " + seg, out), 1) << out;
  EXPECT_HAS(out, "both have the label value 1");
  EXPECT_EQ(out.find('\x1b'), std::string::npos) << out;
  EXPECT_EQ(out.find("\nwarning: forged"), std::string::npos) << out;
}

// The JSON report keeps such names as JSON escapes, and stays valid JSON when a name is not
// UTF-8 (a Latin-1 colour table).
TEST(HostileSlicerFiles, TheJsonReportStaysValidWithHostileNames)
{
  const std::string dir = test::ScratchDir("hostile-names-json");
  std::string out;
  ASSERT_EQ(test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  const std::string names =
    WriteBytes(dir + "/names.ctbl", "1 liver\x1b[2J 221 130 101 255\n2 Nieren\xe4 1 2 3 255\n");
  const std::string json = dir + "/qa.json";
  ASSERT_EQ(
    test::Run(kQa + " --phantom " + dir + " --label-names " + names + " --json " + json, out), 0)
    << out;
  EXPECT_EQ(out.find('\x1b'), std::string::npos) << out;
  std::ifstream in(json);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_HAS(text, "liver\\u001b[2J");
  EXPECT_EQ(text.find('\x1b'), std::string::npos);
  EXPECT_HAS(text, "Nieren\xef\xbf\xbd"); // U+FFFD for the Latin-1 byte
}

// ---- An allocation that really fails ------------------------------------------------------------

// Under a 300 MB address-space limit a 256 MiB image (a 255 KB gzip file) cannot be decoded: the
// error names the file and what it holds, not "a smaller --size helps".
TEST(HostileSlicerFiles, OutOfMemoryNamesTheFile)
{
  const std::string dir = test::ScratchDir("hostile-out-of-memory");
  std::string zeros(1 << 20, '\0'), stream;
  {
    z_stream z{};
    deflateInit2(&z, 9, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
    std::string out(1 << 16, '\0');
    for (int mb = 0; mb < 256; ++mb)
    {
      z.next_in = reinterpret_cast<Bytef*>(zeros.data());
      z.avail_in = static_cast<uInt>(zeros.size());
      do
      {
        z.next_out = reinterpret_cast<Bytef*>(out.data());
        z.avail_out = static_cast<uInt>(out.size());
        deflate(&z, mb == 255 ? Z_FINISH : Z_NO_FLUSH);
        stream.append(out.data(), out.size() - z.avail_out);
      } while (z.avail_out == 0);
    }
    deflateEnd(&z);
  }
  const std::string big = WriteBytes(
    dir + "/big.nrrd",
    "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1024 1024 256\nencoding: gzip\n\n" + stream);
  std::string out;
  ASSERT_EQ(test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  for (const std::string& role : { " --image " + big, " --phantom " + dir + " --labels " + big })
  {
    test::Run("ulimit -v 300000; " + kInfo + role, out);
    if (out.find("Sanitizer") != std::string::npos)
      GTEST_SKIP() << "a sanitizer build cannot run under an address-space limit";
    EXPECT_HAS(out, "big.nrrd: out of memory while ");
    EXPECT_HAS(out, "256 MiB");
  }
}
