// Hostile Slicer segmentations (.seg.nrrd) and colour tables (.ctbl, colour .txt), each as a user
// met it: the reader counts what decoding will allocate before it allocates, reads numbers with
// range checks, reads every entry that is there and says once what it left out.
#include <gtest/gtest.h>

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

} // namespace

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
