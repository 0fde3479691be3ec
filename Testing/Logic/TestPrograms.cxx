// The command-line programs, run as a user runs them: exit codes and what they print.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkPNGImageIOFactory.h>
#include <itkRGBAPixel.h>

#include "ImageIO.h"
#include "Renderer.h"
#include "Study.h"
#include "TestSupport.h"

namespace
{
const std::string kInfo = SEGRC_INFO_PROGRAM;
const std::string kPhantom = SEGRC_PHANTOM_PROGRAM;
} // namespace

TEST(Programs, PhantomThenInfo)
{
  const std::string dir = segrc::test::ScratchDir("programs-phantom");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 64x64x32 --output " + dir, out), 0) << out;
  EXPECT_NE(out.find("phantom-vessels.tre"), std::string::npos) << out;
  ASSERT_EQ(segrc::test::Run(kInfo + " --phantom " + dir, out), 0) << out;
  for (const char* expected : { "64 x 64 x 32",
                                "int16",
                                "organ",
                                "kidney",
                                "tumour",
                                "7 tubes",
                                "roots: 1",
                                "boundary voxels" })
    EXPECT_NE(out.find(expected), std::string::npos) << expected << "\n" << out;
  EXPECT_EQ(out.find("warning"), std::string::npos) << out;
}

// Usage errors (options) exit 2, input errors (files) exit 1, as docs/UserGuide.md says.
TEST(Programs, InfoErrorsNameTheProblem)
{
  std::string out;
  EXPECT_EQ(segrc::test::Run(kInfo + " --image /nowhere/mra.nrrd", out), 1);
  EXPECT_NE(out.find("/nowhere/mra.nrrd: no such file"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(kInfo + " --image x.mha --bogus", out), 2);
  EXPECT_NE(out.find("unknown option --bogus"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(kInfo + " --image x.mha --tube-frame XYZ", out), 2);
  EXPECT_NE(out.find("LPS or RAS"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(kInfo, out), 2);
  EXPECT_NE(out.find("usage"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(kPhantom + " --output /tmp/x --size 8x8", out), 2);
  EXPECT_NE(out.find("three sizes"), std::string::npos) << out;
}

TEST(Programs, InfoRejectsABadTubeFileAndKeepsTheMessage)
{
  const std::string dir = segrc::test::ScratchDir("programs-badtube");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  const std::string tre =
    segrc::test::WriteText(dir + "/bad.tre",
                           "ObjectType = Scene\nNDims = 3\nNObjects = 1\nObjectType = Tube\nNDims "
                           "= 3\nID = 4\nParentID = -1\n"
                           "PointDim = x y z r\nNPoints = 2\nPoints = \n0 0 0 1\n0 0 1 -2\n");
  EXPECT_EQ(segrc::test::Run(kInfo + " --phantom " + dir + " --tubes " + tre, out), 1);
  EXPECT_NE(out.find(tre + ": tube 4 point 1 has radius -2"), std::string::npos) << out;
}

namespace
{
const std::string kRender = SEGRC_RENDER_PROGRAM;

// A 2-D image written by segrc_render, as a flat array in file order (top row first).
template<typename T>
std::vector<T> ReadBuffer(const std::string& path, int& width, int& height)
{
  using ImageType = itk::Image<T, 2>;
  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(path);
  reader->Update();
  const auto size = reader->GetOutput()->GetLargestPossibleRegion().GetSize();
  width = static_cast<int>(size[0]);
  height = static_cast<int>(size[1]);
  const T* p = reader->GetOutput()->GetBufferPointer();
  return std::vector<T>(p, p + size[0] * size[1]);
}
} // namespace

TEST(Programs, RenderRawBuffersMatchTheCoreRenderer)
{
  const std::string dir = segrc::test::ScratchDir("programs-render");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 64x64x32 --output " + dir, out), 0) << out;
  ASSERT_EQ(
    segrc::test::Run(
      kRender + " --phantom " + dir + " --position 10,-300,40 --focal 0,0,0 --up 0,0,1" +
        " --view-angle 25 --size 80x60 --mode superficial --margin 1 --hide-subtree 2 --output " +
        dir + "/r.png --values " + dir + "/v.nrrd --depth " + dir + "/d.mha --ids " + dir +
        "/i.nrrd",
      out),
    0)
    << out;
  EXPECT_NE(out.find("wrote " + dir + "/r.png"), std::string::npos) << out;

  const segrc::Study study = segrc::LoadStudy(segrc::PhantomFiles(dir));
  segrc::Scene scene = segrc::MakeScene(study);
  scene.Tubes().SetSubtreeVisible(2, false);
  segrc::RenderSettings s;
  s.camera.position = { 10, -300, 40 };
  s.camera.focalPoint = { 0, 0, 0 };
  s.camera.viewUp = { 0, 0, 1 };
  s.camera.viewAngle = 25;
  s.camera.width = 80;
  s.camera.height = 60;
  const double distance = glm::length(s.camera.position);
  s.camera.clipNear = 1e-3 * distance;
  s.camera.clipFar = distance + 4.0 * glm::length(glm::dvec3(study.image.GetGrid().dims) *
                                                  study.image.GetGrid().spacing);
  s.display.mode = segrc::RenderMode::Superficial;
  s.display.labelMarginMm = 1.0;
  const segrc::Frame frame = segrc::Render(scene, s);

  int w = 0, h = 0;
  const auto values = ReadBuffer<float>(dir + "/v.nrrd", w, h);
  ASSERT_EQ(w, 80);
  ASSERT_EQ(h, 60);
  const auto depth = ReadBuffer<float>(dir + "/d.mha", w, h);
  const auto ids = ReadBuffer<std::int32_t>(dir + "/i.nrrd", w, h);
  std::size_t drawn = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
    {
      const std::size_t file = static_cast<std::size_t>(h - 1 - y) * static_cast<std::size_t>(w) +
                               static_cast<std::size_t>(x);
      const std::size_t p = frame.Index(x, y);
      ASSERT_EQ(ids[file], frame.object[p]) << x << "," << y;
      EXPECT_EQ(values[file], frame.value[p]);
      EXPECT_EQ(depth[file], frame.viewDepth[p]);
      drawn += frame.object[p] >= 0 ? 1 : 0;
    }
  EXPECT_GT(drawn, 100u);
  // The hidden subtree owns no pixel.
  for (const int tube : study.tubes.Subtree(2))
    EXPECT_EQ(std::count(ids.begin(), ids.end(), scene.FindTubeObject(tube)), 0);
}

TEST(Programs, RenderTurntableWritesNumberedFrames)
{
  const std::string dir = segrc::test::ScratchDir("programs-turntable");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  ASSERT_EQ(segrc::test::Run(kRender + " --phantom " + dir +
                               " --size 40x40 --turntable 3 --output " + dir + "/t.png",
                             out),
            0)
    << out;
  for (const char* f : { "/t-000.png", "/t-001.png", "/t-002.png" })
    EXPECT_TRUE(std::filesystem::exists(dir + f)) << f;
  // The camera really turns: the frames differ (raw ids, since a PNG could differ by encoding).
  ASSERT_EQ(segrc::test::Run(kRender + " --phantom " + dir + " --size 40x40 --turntable 3 --ids " +
                               dir + "/id.nrrd",
                             out),
            0)
    << out;
  int w = 0, h = 0;
  const auto first = ReadBuffer<std::int32_t>(dir + "/id-000.nrrd", w, h);
  const auto second = ReadBuffer<std::int32_t>(dir + "/id-001.nrrd", w, h);
  EXPECT_GT(std::count_if(first.begin(), first.end(), [](std::int32_t o) { return o >= 0; }), 10);
  EXPECT_NE(first, second);
  EXPECT_NE(out.find("3/3 frames"), std::string::npos) << out;
}

TEST(Programs, RenderErrorsAreClear)
{
  const std::string dir = segrc::test::ScratchDir("programs-render-bad");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  const std::string base = kRender + " --phantom " + dir + " --output " + dir + "/x.png";
  EXPECT_EQ(segrc::test::Run(base + " --view sideways", out), 2);
  EXPECT_NE(out.find("unknown view \"sideways\""), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(base + " --size 0x10", out), 2);
  EXPECT_NE(out.find("--size"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(base + " --size 64", out), 2);
  EXPECT_NE(out.find("width and a height"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(base + " --hide liver", out), 2);
  EXPECT_NE(out.find("no object \"liver\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"kidney\""), std::string::npos) << out; // says what there is
  EXPECT_EQ(segrc::test::Run(base + " --hide-subtree 99", out), 2);
  EXPECT_NE(out.find("no tube has the id 99"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(base + " --mode sideways", out), 2);
  EXPECT_EQ(segrc::test::Run(base + " --compositing alpha --preset neon", out), 2);
  EXPECT_NE(out.find("unknown transfer function \"neon\""), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(base + " --compositing alpha --preset dark", out), 0) << out;
  EXPECT_EQ(segrc::test::Run(base + " --position 1,2 --focal 0,0,0", out), 2);
  EXPECT_NE(out.find("three numbers"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(kRender + " --phantom " + dir, out), 2);
  EXPECT_EQ(segrc::test::Run(base + " --deep narrow", out), 2);
  EXPECT_NE(out.find("--deep must be span or gated"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(base + " --deep gated --margin 2", out), 0) << out;
}

// A new user's first five minutes: the version, quiet and verbose runs, a scan with no
// segmentation (block mode with a note, never an empty picture), a threshold object, framing
// one object, and results on stdout with notes on stderr.
TEST(Programs, FirstFiveMinutesWithANewScan)
{
  const std::string dir = segrc::test::ScratchDir("programs-first");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 48x48x24 --output " + dir, out), 0) << out;
  for (const std::string& program : { kRender, kInfo, kPhantom })
  {
    ASSERT_EQ(segrc::test::Run(program + " --version", out), 0) << out;
    EXPECT_NE(out.find(" 0.1.0"), std::string::npos) << out;
  }
  const std::string image = dir + "/phantom-image.mha";
  // The image alone: block mode, a note that says so, and a picture with pixels in it.
  ASSERT_EQ(segrc::test::Run(kRender + " --image " + image + " --size 40x40 --output " + dir +
                               "/alone.png --values " + dir + "/alone.nrrd",
                             out),
            0)
    << out;
  EXPECT_NE(out.find("block mode"), std::string::npos) << out;
  EXPECT_NE(out.find("percentile of"), std::string::npos) << out; // the chosen grey mapping
  int w = 0, h = 0;
  const auto values = ReadBuffer<float>(dir + "/alone.nrrd", w, h);
  EXPECT_GT(std::count_if(values.begin(), values.end(), [](float v) { return v > 0.0f; }), 300);
  // --quiet: nothing on stderr; the result line stays on stdout.
  const std::string quiet =
    kRender + " --image " + image + " --quiet --size 40x40 --output " + dir + "/q.png";
  ASSERT_EQ(segrc::test::Run("(" + quiet + " 2>&1 >/dev/null)", out), 0); // stderr only
  EXPECT_EQ(out, "");
  ASSERT_EQ(segrc::test::Run("(" + quiet + " 2>/dev/null)", out), 0); // stdout only
  EXPECT_NE(out.find("wrote "), std::string::npos) << out;
  EXPECT_EQ(
    segrc::test::Run(kRender + " --phantom " + dir + " --quiet --verbose --output x.png", out), 2);
  EXPECT_NE(out.find("--quiet or --verbose"), std::string::npos) << out;
  ASSERT_EQ(segrc::test::Run(kRender + " --phantom " + dir + " --verbose --size 40x40 --output " +
                               dir + "/v.png",
                             out),
            0);
  EXPECT_NE(out.find("camera at"), std::string::npos) << out;
  // A threshold makes an object of the bright voxels; the largest component is kept on request.
  ASSERT_EQ(segrc::test::Run(kRender + " --image " + image +
                               " --threshold 400 --threshold-keep largest --size 40x40 --output " +
                               dir + "/t.png --ids " + dir + "/t.nrrd",
                             out),
            0)
    << out;
  EXPECT_EQ(out.find("block mode"), std::string::npos) << out;
  const auto ids = ReadBuffer<std::int32_t>(dir + "/t.nrrd", w, h);
  EXPECT_GT(std::count(ids.begin(), ids.end(), 0), 50);
  EXPECT_EQ(
    segrc::test::Run(kRender + " --image " + image + " --threshold 9:1 --output x.png", out), 2);
  EXPECT_NE(out.find("--threshold needs LO or LO:HI"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(
              kRender + " --phantom " + dir + " --threshold-keep largest --output x.png", out),
            2);
  // --focus frames one object: the kidney fills more of the picture than in the full view.
  auto kidneyPixels = [&](const std::string& extra)
  {
    EXPECT_EQ(segrc::test::Run(kRender + " --phantom " + dir + " --size 60x60 " + extra +
                                 " --ids " + dir + "/k.nrrd",
                               out),
              0)
      << out;
    const auto k = ReadBuffer<std::int32_t>(dir + "/k.nrrd", w, h);
    return std::count(k.begin(), k.end(), 1); // the kidney is object 1
  };
  EXPECT_GT(kidneyPixels("--focus kidney"), 2 * kidneyPixels(""));
  EXPECT_EQ(segrc::test::Run(kRender + " --phantom " + dir + " --focus spleen --output x.png", out),
            2);
  EXPECT_NE(out.find("--focus: no object \"spleen\""), std::string::npos) << out;
  // The turntable's progress goes to stderr, not into the results on stdout.
  ASSERT_EQ(segrc::test::Run("(" + kRender + " --phantom " + dir +
                               " --size 20x20 --turntable 2 --output " + dir +
                               "/tt.png 2>/dev/null)",
                             out),
            0);
  EXPECT_NE(out.find("frame 2/2: wrote"), std::string::npos) << out;
  EXPECT_EQ(out.find("frames"), std::string::npos) << out;
}

// What the info report says about files a user might mix up.
TEST(Programs, InfoSaysWhatAUserMightHaveMixedUp)
{
  const std::string dir = segrc::test::ScratchDir("programs-mixup");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  const std::string image = dir + "/phantom-image.mha";
  ASSERT_EQ(segrc::test::Run(kInfo + " --image " + image + " --labels " + image, out), 0) << out;
  EXPECT_NE(out.find("the label map is the image itself"), std::string::npos) << out;
  EXPECT_NE(out.find("is this a grey image rather than a label map?"), std::string::npos) << out;
  EXPECT_EQ(out.find("-0"), std::string::npos) << out; // no negative zeros in the direction
  ASSERT_EQ(segrc::test::Run(kInfo + " --phantom " + dir, out), 0) << out;
  EXPECT_NE(out.find("Default grey mapping: window"), std::string::npos) << out;
}

// --sampling: exact (the default for MIP and MinIP) or step; the two differ, exact is never
// below a stepped sample, and a bad name is a usage error.
TEST(Programs, RenderSamplesExactlyOrByStep)
{
  const std::string dir = segrc::test::ScratchDir("programs-sampling");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 48x48x24 --output " + dir, out), 0) << out;
  int w = 0, h = 0;
  auto values = [&](const std::string& sampling)
  {
    EXPECT_EQ(segrc::test::Run(kRender + " --phantom " + dir + " --mode superficial --size 50x50" +
                                 sampling + " --values " + dir + "/v.nrrd",
                               out),
              0)
      << out;
    return ReadBuffer<float>(dir + "/v.nrrd", w, h);
  };
  const auto byDefault = values("");
  const auto exact = values(" --sampling exact");
  const auto stepped = values(" --sampling step");
  EXPECT_EQ(byDefault, exact);
  std::size_t higher = 0;
  for (std::size_t p = 0; p < exact.size(); ++p)
  {
    EXPECT_GE(exact[p], stepped[p] - 1e-3f) << p;
    higher += exact[p] > stepped[p] + 1e-3f ? 1 : 0;
  }
  EXPECT_GT(higher, 20u); // the step missed the shell's brightest points there
  EXPECT_EQ(
    segrc::test::Run(kRender + " --phantom " + dir + " --sampling fast --output x.png", out), 2);
  EXPECT_NE(out.find("--sampling must be exact or step"), std::string::npos) << out;
}

namespace
{
std::size_t Occurrences(const std::string& text, const std::string& what)
{
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
    ++n;
  return n;
}

// A 20 mm cube of grey at `originX`, and a label map of a ball, 20 mm along x from it less
// 0.4 mm: the two grids touch in a slab thinner than a voxel, far from the ball.
void WriteBarelyTouching(const std::string& dir)
{
  segrc::Grid grid;
  grid.dims = { 20, 20, 20 };
  auto grey = std::make_shared<std::vector<float>>(grid.VoxelCount(), 100.0f);
  segrc::WriteVolume(segrc::Volume::FromVector(grid, grey), dir + "/image.nrrd");
  auto ball = std::make_shared<std::vector<std::uint16_t>>(grid.VoxelCount(), 0);
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i)
        if ((i - 10) * (i - 10) + (j - 10) * (j - 10) + (k - 10) * (k - 10) < 25)
          (*ball)[grid.LinearIndex(i, j, k)] = 1;
  grid.origin.x = 19.6;
  segrc::WriteLabelMap(segrc::LabelMap::FromVector(grid, ball), dir + "/labels.nrrd");
}
} // namespace

// The rough edges a first user met (issue 25): each is said once, in the project's words.
TEST(Programs, RoughEdgesAreSaidOnceAndConsistently)
{
  const std::string dir = segrc::test::ScratchDir("programs-rough-edges");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 64x64x32 --output " + dir, out), 0) << out;
  // A folder with no DICOM series: the project's message alone, not ITK's warning first.
  std::filesystem::create_directories(dir + "/empty");
  EXPECT_EQ(
    segrc::test::Run(kRender + " --image " + dir + "/empty --output " + dir + "/a.png", out), 1);
  EXPECT_NE(out.find(dir + "/empty: the folder holds no DICOM series"), std::string::npos) << out;
  EXPECT_EQ(out.find("No Series"), std::string::npos) << out;
  EXPECT_EQ(out.find("WARNING"), std::string::npos) << out;
  // A usage error points at --help once.
  EXPECT_EQ(segrc::test::Run(kRender + " --phantom " + dir + " --output a.png --bogus", out), 2);
  EXPECT_NE(out.find("unknown option --bogus"), std::string::npos) << out;
  EXPECT_EQ(Occurrences(out, "(see --help)"), 1u) << out;
  EXPECT_EQ(segrc::test::Run(kRender + " --phantom " + dir + " --output a.png -x", out), 2);
  EXPECT_EQ(Occurrences(out, "(see --help)"), 1u) << out;
  EXPECT_EQ(segrc::test::Run(kInfo + " --phantom " + dir + " --frob", out), 2);
  EXPECT_EQ(Occurrences(out, "(see --help)"), 1u) << out;
  // GNU style, --name=FILE, as users type it.
  EXPECT_EQ(segrc::test::Run(kRender + " --image=" + dir + "/phantom-image.mha --size=32x32" +
                               " --output=" + dir + "/gnu.png",
                             out),
            0)
    << out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/gnu.png")) << out;
  // Every object hidden: the (black) picture is written, and the user is told why.
  EXPECT_EQ(segrc::test::Run(kRender + " --phantom " + dir +
                               " --hide organ,kidney,tumour --hide-subtree 1 --size 32x32" +
                               " --output " + dir + "/none.png",
                             out),
            0)
    << out;
  EXPECT_NE(out.find("nothing is drawn: every object is hidden"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(kRender + " --phantom " + dir + " --hide organ --size 32x32" +
                               " --output " + dir + "/some.png",
                             out),
            0);
  EXPECT_EQ(out.find("nothing is drawn"), std::string::npos) << out;
  // An image and a label map that barely touch: the warnings agree that a label map was given.
  WriteBarelyTouching(dir);
  EXPECT_EQ(segrc::test::Run(kRender + " --image " + dir + "/image.nrrd --labels " + dir +
                               "/labels.nrrd --size 32x32 --output " + dir + "/touch.png",
                             out),
            0)
    << out;
  EXPECT_NE(out.find("labels.nrrd: none of the label map's"), std::string::npos) << out;
  EXPECT_EQ(out.find("no label map, threshold or tubes given"), std::string::npos) << out;
  EXPECT_NE(out.find("the label map " + dir +
                     "/labels.nrrd, see the warnings above) holds no "
                     "object on the image: drawing the whole image block"),
            std::string::npos)
    << out;
}

namespace
{
// An 8-bit PNG written by segrc_render, `channels` bytes per pixel, in file order.
std::vector<unsigned char> ReadPng(const std::string& path, unsigned channels, int& w, int& h)
{
  static const bool registered = []
  {
    itk::PNGImageIOFactory::RegisterOneFactory();
    return true;
  }();
  (void)registered;
  if (channels == 1)
  {
    return ReadBuffer<unsigned char>(path, w, h);
  }
  const auto rgba = ReadBuffer<itk::RGBAPixel<unsigned char>>(path, w, h);
  std::vector<unsigned char> bytes;
  for (const auto& p : rgba)
    for (unsigned k = 0; k < channels; ++k)
      bytes.push_back(p[k]);
  return bytes;
}
} // namespace

// --tint 0 is --grey: the tinted picture's channels are the grey picture's values, exactly;
// a tint outside 0..1 is a usage error naming the range.
TEST(Programs, RenderTintZeroIsTheGreyPicture)
{
  const std::string dir = segrc::test::ScratchDir("programs-tint");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 48x48x24 --output " + dir, out), 0) << out;
  const std::string common = kRender + " --phantom " + dir + " --size 64x64 --output " + dir;
  ASSERT_EQ(segrc::test::Run(common + "/grey.png --grey", out), 0) << out;
  ASSERT_EQ(segrc::test::Run(common + "/tint0.png --tint 0", out), 0) << out;
  ASSERT_EQ(segrc::test::Run(common + "/tint1.png", out), 0) << out;
  int w = 0, h = 0;
  const auto grey = ReadPng(dir + "/grey.png", 1, w, h);
  const auto tint0 = ReadPng(dir + "/tint0.png", 4, w, h);
  const auto tint1 = ReadPng(dir + "/tint1.png", 4, w, h);
  std::size_t coloured = 0;
  unsigned brightest = 0;
  for (std::size_t p = 0; p < grey.size(); ++p)
  {
    for (unsigned k = 0; k < 3; ++k)
      ASSERT_EQ(tint0[4 * p + k], grey[p]) << p;
    coloured += tint1[4 * p] != tint1[4 * p + 1] ? 1 : 0;
    brightest =
      std::max<unsigned>(brightest, std::min({ tint1[4 * p], tint1[4 * p + 1], tint1[4 * p + 2] }));
  }
  EXPECT_GT(coloured, 100u);  // the default tints
  EXPECT_GE(brightest, 230u); // and its brightest pixel is near-white in every channel
  EXPECT_EQ(segrc::test::Run(common + "/x.png --tint 1.5", out), 2);
  EXPECT_NE(out.find("the tint must be 0 (grey) to 1, not 1.5"), std::string::npos) << out;
}

// --show-margin hatches only the margin shell's pixels: undilated (margin 0) it changes no
// pixel of the picture; at a 3 mm margin it changes some, and only drawn ones. Alpha
// compositing and block mode are refused, saying why.
TEST(Programs, RenderShowMarginChangesOnlyDilatedPictures)
{
  const std::string dir = segrc::test::ScratchDir("programs-show-margin");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 48x48x24 --output " + dir, out), 0) << out;
  const std::string common = kRender + " --phantom " + dir + " --size 64x64 --output " + dir;
  for (const std::string margin : { "0", "3" })
  {
    SCOPED_TRACE("margin " + margin);
    const std::string plain = dir + "/plain" + margin + ".png";
    const std::string marked = dir + "/marked" + margin + ".png";
    ASSERT_EQ(segrc::test::Run(common + "/plain" + margin + ".png --margin " + margin, out), 0)
      << out;
    ASSERT_EQ(
      segrc::test::Run(common + "/marked" + margin + ".png --show-margin --margin " + margin, out),
      0)
      << out;
    EXPECT_EQ(out.find("no drawn object is dilated") == std::string::npos, margin != "0") << out;
    int w = 0, h = 0;
    const auto a = ReadPng(plain, 4, w, h);
    const auto b = ReadPng(marked, 4, w, h);
    ASSERT_EQ(a.size(), b.size());
    std::size_t changed = 0, undrawnChanged = 0;
    for (std::size_t p = 0; p < a.size() / 4; ++p)
    {
      const bool differs = !std::equal(&a[4 * p], &a[4 * p] + 4, &b[4 * p]);
      changed += differs ? 1 : 0;
      undrawnChanged += differs && a[4 * p] == 0 && a[4 * p + 1] == 0 && a[4 * p + 2] == 0 &&
                            b[4 * p] == 0 && b[4 * p + 1] == 0 && b[4 * p + 2] == 0
                          ? 1
                          : 0;
    }
    if (margin == "0")
      EXPECT_EQ(changed, 0u);
    else
      EXPECT_GT(changed, 50u);
    EXPECT_EQ(undrawnChanged, 0u);
  }
  EXPECT_EQ(segrc::test::Run(common + "/x.png --show-margin --compositing alpha", out), 2);
  EXPECT_NE(out.find("--show-margin marks MIP and MinIP pixels only"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(common + "/x.png --show-margin --mode block", out), 2);
  EXPECT_NE(out.find("block mode draws the whole image block"), std::string::npos) << out;
}

// Alpha compositing's default ramp follows the drawn objects' intensities in their tinted grey:
// the phantom's drawn pixels average well above the 45/255 of the ramp in the flat colour.
TEST(Programs, RenderAlphaByDefaultIsNotDark)
{
  const std::string dir = segrc::test::ScratchDir("programs-alpha");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --output " + dir, out), 0) << out;
  ASSERT_EQ(segrc::test::Run(kRender + " --phantom " + dir + " --compositing alpha --output " +
                               dir + "/a.png --ids " + dir + "/i.nrrd",
                             out),
            0)
    << out;
  int w = 0, h = 0;
  const auto rgba = ReadPng(dir + "/a.png", 4, w, h);
  const auto ids = ReadBuffer<std::int32_t>(dir + "/i.nrrd", w, h);
  double sum = 0.0;
  std::size_t drawn = 0;
  for (std::size_t p = 0; p < ids.size(); ++p)
  {
    if (ids[p] >= 0)
    {
      sum += 0.299 * rgba[4 * p] + 0.587 * rgba[4 * p + 1] + 0.114 * rgba[4 * p + 2];
      ++drawn;
    }
  }
  ASSERT_GT(drawn, 1000u);
  EXPECT_GT(sum / static_cast<double>(drawn), 90.0) << "mean over " << drawn;
}

namespace
{
// A 32^3 study of cubes nested around the centre: label 1 (half-width 12 voxels) holds label 2
// (6) which holds label 3 (3). Returns the study's folder.
std::string WriteNestedStudy()
{
  const std::string dir = segrc::test::ScratchDir("programs-nested");
  using Grey = itk::Image<float, 3>;
  using Labels = itk::Image<unsigned short, 3>;
  const Grey::RegionType region(Grey::SizeType{ { 32, 32, 32 } });
  auto grey = Grey::New();
  auto labels = Labels::New();
  grey->SetRegions(region);
  grey->Allocate();
  labels->SetRegions(region);
  labels->Allocate();
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i)
      {
        const Grey::IndexType index{ { i, j, k } };
        const int r = std::max({ std::abs(i - 16), std::abs(j - 16), std::abs(k - 16) });
        labels->SetPixel(index,
                         static_cast<unsigned short>(r < 3    ? 3
                                                     : r < 6  ? 2
                                                     : r < 12 ? 1
                                                              : 0));
        grey->SetPixel(index, static_cast<float>(100 + 10 * (i % 5)));
      }
  auto gw = itk::ImageFileWriter<Grey>::New();
  gw->SetFileName(dir + "/grey.mha");
  gw->SetInput(grey);
  gw->Update();
  auto lw = itk::ImageFileWriter<Labels>::New();
  lw->SetFileName(dir + "/labels.mha");
  lw->SetInput(labels);
  lw->Update();
  return dir;
}
} // namespace

// Nested labels own no pixel in deep mode: segrc_render names them, and what covers them.
TEST(Programs, RenderSaysWhichNestedLabelsOwnNoPixels)
{
  const std::string dir = WriteNestedStudy();
  const std::string study =
    kRender + " --image " + dir + "/grey.mha --labels " + dir + "/labels.mha --size 64x64";
  std::string out;
  ASSERT_EQ(segrc::test::Run(study + " --output " + dir + "/o.png", out), 0) << out;
  EXPECT_NE(out.find("note: label 2 owns 0 of "), std::string::npos) << out;
  EXPECT_NE(out.find("note: label 3 owns 0 of "), std::string::npos) << out;
  EXPECT_NE(out.find("drawn pixels: it lies inside or behind label 1; hide label 1 to see it"),
            std::string::npos)
    << out;
  EXPECT_EQ(out.find("note: label 1 owns"), std::string::npos) << out;
  // Hidden, the outer label no longer covers: label 3 is now inside label 2.
  ASSERT_EQ(segrc::test::Run(study + " --hide 1 --output " + dir + "/o.png", out), 0) << out;
  EXPECT_EQ(out.find("note: label 2 owns"), std::string::npos) << out;
  EXPECT_NE(out.find("note: label 3 owns 0 of "), std::string::npos) << out;
  EXPECT_NE(out.find("hide label 2 to see it"), std::string::npos) << out;
  // The block view shows no object, so nothing is said.
  ASSERT_EQ(segrc::test::Run(study + " --mode block --output " + dir + "/o.png", out), 0) << out;
  EXPECT_EQ(out.find("owns 0 of"), std::string::npos) << out;
}
