// The margin QA report as a web page: every flag is there with its pictures embedded (the bytes
// of the PNG files, in base64), every name is escaped, nothing is fetched from elsewhere, and
// segrc_qa --html writes the page on the phantom and on a real MR.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>

#include <itkImageFileReader.h>
#include <itkImageRegionConstIterator.h>
#include <itkPNGImageIO.h>
#include <itkRGBPixel.h>

#include <nlohmann/json.hpp>

#include "Error.h"
#include "FrameIO.h"
#include "QaHtmlReport.h"
#include "TestSupport.h"

using namespace segrc;

namespace
{
const std::string kQa = SEGRC_QA_PROGRAM;
const std::string kPhantom = SEGRC_PHANTOM_PROGRAM;

std::string ReadAll(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return { std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>() };
}

std::size_t CountOf(const std::string& text, const std::string& what)
{
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
    ++n;
  return n;
}

// A small PNG of one colour, w x h.
std::string Png(const std::string& path, int w, int h, std::uint8_t red)
{
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w * h * 4), 0);
  for (std::size_t i = 0; i < rgba.size(); i += 4)
  {
    rgba[i] = red;
    rgba[i + 3] = 255;
  }
  WritePng(rgba, w, h, 4, path);
  return path;
}

ShellStructure Structure(bool flagged, bool passing, const std::string& reason)
{
  ShellStructure st;
  st.voxels = 12;
  st.volumeMm3 = 12.0;
  st.centroidLps = { 10.0, -20.0, 30.0 };
  st.flagged = flagged;
  st.passing = passing;
  st.shape = passing ? "sheet" : "blob";
  st.reason = reason;
  return st;
}

// Two objects with hostile names; the first has two flags and a passing sheet, the second none.
QaReport HostileReport()
{
  QaReport report;
  report.marginsMm = { 1.0, 3.0 };
  ObjectQa a;
  a.label = 4;
  a.name = "edema <script>alert(1)</script> & \"co\"";
  a.inside = { 100, 50.0f, 80.0f, 90.0f };
  a.shells = { { 1.0, { 10, 40.0f, 70.0f, 95.0f }, 0.01 },
               { 3.0, { 30, 30.0f, 60.0f, 99.0f }, 0.05 } };
  a.structures = { Structure(true, false, "first <miss>"),
                   Structure(false, true, "a sheet 'passing' on"),
                   Structure(true, false, "second miss") };
  a.flagged = true;
  a.reason = "likely under-segmented";
  ObjectQa b;
  b.label = 5;
  b.name = "necrosis";
  b.shells = a.shells;
  b.reason = "complete";
  report.objects = { a, b };
  return report;
}
} // namespace

TEST(QaHtmlReport, Base64MatchesTheStandardsExamples)
{
  // RFC 4648, section 10.
  const std::pair<std::string, std::string> cases[] = { { "", "" },
                                                        { "f", "Zg==" },
                                                        { "fo", "Zm8=" },
                                                        { "foo", "Zm9v" },
                                                        { "foob", "Zm9vYg==" },
                                                        { "fooba", "Zm9vYmE=" },
                                                        { "foobar", "Zm9vYmFy" } };
  for (const auto& [in, out] : cases)
    EXPECT_EQ(Base64(std::vector<std::uint8_t>(in.begin(), in.end())), out) << in;
  // Bytes that are not text, as a PNG holds them.
  EXPECT_EQ(Base64({ 0xff, 0xfe, 0x00, 0x80 }), "//4AgA==");
}

TEST(QaHtmlReport, EscapesEveryText)
{
  EXPECT_EQ(HtmlEscape("a<b>&\"c\"'d'"), "a&lt;b&gt;&amp;&quot;c&quot;&#39;d&#39;");
  // A newline or an escape byte in a label name is written out, as in the text table.
  EXPECT_EQ(HtmlEscape("x\ny\x1b"), "x\\ny\\x1b");
  EXPECT_EQ(HtmlEscape("Ödem"), "Ödem");
}

TEST(QaHtmlReport, EveryFlagHasItsPicturesAndNothingIsFetched)
{
  const std::string dir = test::ScratchDir("qa-html-unit");
  const QaReport report = HostileReport();
  const std::string first = Png(dir + "/a<1>.png", 8, 6, 200);
  const std::string side = Png(dir + "/a-side.png", 6, 8, 100);
  const std::string second = Png(dir + "/b.png", 5, 5, 50);
  const std::vector<QaHtmlPicture> pictures = { { 0, 0, first, "front <view>" },
                                                { 0, 0, side, "side view" },
                                                { 0, 2, second, "front" } };
  const std::string page = QaHtml(report, pictures, "segrc_qa --labels 'my <labels>.nrrd'");
  // Each flag, its reason and each of its pictures, the bytes of the PNG file as given.
  EXPECT_EQ(CountOf(page, "class=\"flag-box\""), 2u);
  EXPECT_NE(page.find("first &lt;miss&gt;"), std::string::npos);
  EXPECT_NE(page.find("second miss"), std::string::npos);
  EXPECT_NE(page.find("LPS (10.0, -20.0, 30.0), RAS (-10.0, 20.0, 30.0)"), std::string::npos);
  EXPECT_EQ(CountOf(page, "<img "), 3u);
  for (const auto& p : pictures)
  {
    const std::string png = ReadAll(p.png);
    const std::string uri =
      "data:image/png;base64," + Base64(std::vector<std::uint8_t>(png.begin(), png.end()));
    EXPECT_EQ(CountOf(page, "src=\"" + uri + "\""), 1u) << p.png;
  }
  EXPECT_NE(page.find("width=\"6\" height=\"8\""), std::string::npos) << "the side view's size";
  EXPECT_NE(page.find("front &lt;view&gt;"), std::string::npos);
  // The passing sheet, the command, a plot per object with both series.
  EXPECT_NE(page.find("a sheet &#39;passing&#39; on"), std::string::npos);
  EXPECT_NE(page.find("segrc_qa --labels &#39;my &lt;labels&gt;.nrrd&#39;"), std::string::npos);
  EXPECT_EQ(CountOf(page, "<svg "), 2u);
  EXPECT_EQ(CountOf(page, "<polyline "), 4u);
  EXPECT_NE(page.find(">margin (mm)</text>"), std::string::npos);
  EXPECT_NE(page.find("class=\"verdict-flag\">likely under-segmented"), std::string::npos);
  EXPECT_NE(page.find("class=\"verdict-ok\">complete"), std::string::npos);
  // No name reaches the page unescaped, and nothing is fetched from elsewhere.
  EXPECT_EQ(page.find("<script>alert"), std::string::npos);
  EXPECT_NE(page.find("edema &lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;co&quot;"),
            std::string::npos);
  EXPECT_EQ(page.find("http:"), std::string::npos);
  EXPECT_EQ(page.find("https:"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  const std::regex source("(src|href)=\"([^\"]*)\"");
  for (auto m = std::sregex_iterator(page.begin(), page.end(), source); m != std::sregex_iterator();
       ++m)
  {
    const std::string target = (*m)[2];
    EXPECT_TRUE(target.rfind("data:image/png;base64,", 0) == 0 || target.rfind("#", 0) == 0)
      << target.substr(0, 80);
  }
}

TEST(QaHtmlReport, ABadPictureOrFolderIsNamed)
{
  const std::string dir = test::ScratchDir("qa-html-bad");
  const QaReport report = HostileReport();
  const std::string text = test::WriteText(dir + "/not-a.png", "hello, not a picture at all");
  EXPECT_NE(test::ErrorOf(
              [&] {
                QaHtml(report, { { 0, 0, text, "" } }, "");
              })
              .find("not-a.png: the picture is not a PNG file"),
            std::string::npos);
  EXPECT_NE(test::ErrorOf(
              [&] {
                QaHtml(report, { { 0, 0, dir + "/gone.png", "" } }, "");
              })
              .find("gone.png: cannot read the picture"),
            std::string::npos);
  EXPECT_NE(test::ErrorOf([&] { WriteQaHtml(report, {}, "", dir + "/none/r.html"); })
              .find("none/r.html: cannot write the HTML report"),
            std::string::npos);
}

namespace
{
// segrc_qa --html on a study (its options), into `dir`/report.html: the page, checked for what
// any report holds (a box per flag of the JSON report, each with a picture). Returns the page.
std::string QaPage(const std::string& study, const std::string& dir)
{
  std::filesystem::create_directories(dir + "/tmp");
  std::string out;
  // The pictures go to a temporary folder (TMPDIR here), which is gone afterwards.
  EXPECT_EQ(test::Run("TMPDIR=" + dir + "/tmp " + kQa + " " + study + " --size 160x160 --html " +
                        dir + "/report.html --json " + dir + "/qa.json",
                      out),
            0)
    << out;
  EXPECT_NE(out.find("html: " + dir + "/report.html"), std::string::npos) << out;
  EXPECT_TRUE(std::filesystem::is_empty(dir + "/tmp")) << "the temporary pictures are removed";
  const std::string page = ReadAll(dir + "/report.html");
  std::size_t flags = 0;
  const nlohmann::json json = nlohmann::json::parse(ReadAll(dir + "/qa.json"));
  for (const auto& o : json["objects"])
    for (const auto& st : o["structures"])
      flags += st["flagged"].get<bool>() ? 1 : 0;
  EXPECT_EQ(CountOf(page, "class=\"flag-box\""), flags);
  EXPECT_EQ(CountOf(page, "<img src=\"data:image/png;base64,"), 2 * flags)
    << "two pictures per flag: the suggested view and the side view";
  EXPECT_EQ(CountOf(page, "side view, at the"), flags);
  EXPECT_EQ(CountOf(page, "No picture was made"), 0u);
  EXPECT_NE(page.find(kQa + " " + study), std::string::npos) << "the command that made it";
  return page;
}

std::string MrStudy(const std::string& dir)
{
  return "--image " + dir + "/MRIcrop-orig.gipl.gz --labels " + dir +
         "/MRIcrop-seg.gipl.gz --label-names " + dir + "/MRIcrop-seg.label";
}
} // namespace

TEST(QaHtmlReport, ProgramWritesThePageOnThePhantom)
{
  const std::string dir = test::ScratchDir("qa-html-phantom");
  std::string out;
  ASSERT_EQ(test::Run(kPhantom + " --output " + dir + "/phantom", out), 0) << out;
  const std::string page = QaPage("--phantom " + dir + "/phantom", dir);
  EXPECT_EQ(CountOf(page, "class=\"flag-box\""), 2u) << "the missed vessel and the hilum";
  for (const char* expected : { ">organ (label 1)</h2>",
                                ">kidney (label 2)</h2>",
                                ">tumour (label 3)</h2>",
                                "a likely miss",
                                "notch of the kidney",
                                "segmented vessel passing the organ" })
    EXPECT_NE(page.find(expected), std::string::npos) << expected;
  // With --pictures the page embeds the pictures of that folder, which stay.
  ASSERT_EQ(test::Run(kQa + " --phantom " + dir + "/phantom --size 64x64 --pictures " + dir +
                        "/pictures --html " + dir + "/kept.html",
                      out),
            0)
    << out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/pictures/qa-2-1.png"));
  const std::string png = ReadAll(dir + "/pictures/qa-2-1.png");
  const std::string side = ReadAll(dir + "/pictures/qa-2-1-b.png");
  for (const std::string& picture : { png, side })
  {
    EXPECT_NE(ReadAll(dir + "/kept.html")
                .find(Base64(std::vector<std::uint8_t>(picture.begin(), picture.end()))),
              std::string::npos);
  }
  EXPECT_EQ(test::Run(kQa + " --phantom " + dir + "/phantom --html " + dir + "/none/r.html", out),
            1);
  EXPECT_NE(out.find("none/r.html: cannot write the HTML report"), std::string::npos) << out;
}

TEST(QaHtmlReport, ProgramWritesThePageOnARealMr)
{
  const std::string data = test::SharedData("itksnap_mricrop");
  SEGRC_REQUIRE_SHARED(data);
  const std::string dir = test::ScratchDir("qa-html-mr");
  const std::string page = QaPage(MrStudy(data), dir);
  EXPECT_GE(CountOf(page, "class=\"flag-box\""), 1u) << "the corpus callosum's finds";
  EXPECT_NE(page.find(">corpus-callosum (label 8)</h2>"), std::string::npos);
  // The ventricles, darker than their surroundings, are not judged: neither red nor green.
  EXPECT_NE(page.find("class=\"verdict-other\">not searched: the vent-lat"), std::string::npos);
  EXPECT_EQ(CountOf(page, "<svg "), 8u) << "a plot per object";
}

namespace
{
const std::string kChromium = SEGRC_CHROMIUM_PROGRAM;

// Colours in a screenshot, and the share of its pixels that are white.
struct Shot
{
  std::set<std::uint32_t> colours;
  double whiteShare = 1.0;
};

Shot ReadShot(const std::string& path)
{
  using Image = itk::Image<itk::RGBPixel<unsigned char>, 2>;
  auto reader = itk::ImageFileReader<Image>::New();
  reader->SetImageIO(itk::PNGImageIO::New());
  reader->SetFileName(path);
  reader->Update();
  Shot shot;
  std::size_t white = 0, all = 0;
  itk::ImageRegionConstIterator<Image> it(reader->GetOutput(),
                                          reader->GetOutput()->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it, ++all)
  {
    const auto p = it.Get();
    shot.colours.insert((std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2]);
    white += (p[0] == 255 && p[1] == 255 && p[2] == 255) ? 1 : 0;
  }
  shot.whiteShare = all ? double(white) / double(all) : 1.0;
  return shot;
}

// Opens `dir`/report.html in headless Chromium from the file, with no server: every picture of
// the page decoded (the page's own count, read from the DOM after the load event), and its
// screenshot is a page, not a blank.
void CheckInChromium(const std::string& dir, const std::string& page)
{
  ASSERT_EQ(kChromium.find("NOTFOUND"), std::string::npos)
    << "chromium was not found when the build was configured: install Debian's chromium "
       "(.ci/setup does), or configure with -DSEGRC_TEST_IN_CHROMIUM=OFF to leave this test out";
  const std::string url = "file://" + std::filesystem::absolute(dir + "/report.html").string();
  const std::string browser = "(timeout 120 " + kChromium +
                              " --headless --no-sandbox --disable-gpu --user-data-dir=" + dir +
                              "/profile --window-size=1200,3000 ";
  std::string dom;
  ASSERT_EQ(test::Run(browser + "--dump-dom " + url + " 2>/dev/null)", dom), 0) << dom;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
    dom, m, std::regex("data-images=\"([0-9]+)\" data-images-loaded=\"([0-9]+)\"")))
    << "the page's script did not run: " << dom.substr(0, 400);
  EXPECT_EQ(std::stoul(m[1]), CountOf(page, "<img "));
  EXPECT_EQ(m[2], m[1]) << "pictures that did not load";
  std::string out;
  ASSERT_EQ(test::Run(browser + "--screenshot=" + dir + "/shot.png " + url + ")", out), 0) << out;
  ASSERT_TRUE(std::filesystem::exists(dir + "/shot.png")) << out;
  const Shot shot = ReadShot(dir + "/shot.png");
  EXPECT_GT(shot.colours.size(), 100u) << "text, tables, plots and pictures";
  EXPECT_LT(shot.whiteShare, 0.95);
}
} // namespace

TEST(QaHtmlReport, ThePhantomsPageOpensInABrowserWithEveryPicture)
{
  if (kChromium.empty())
    GTEST_SKIP() << "configured with SEGRC_TEST_IN_CHROMIUM=OFF";
  const std::string dir = test::ScratchDir("qa-html-chromium-phantom");
  std::string out;
  ASSERT_EQ(test::Run(kPhantom + " --output " + dir + "/phantom", out), 0) << out;
  CheckInChromium(dir, QaPage("--phantom " + dir + "/phantom", dir));
}

TEST(QaHtmlReport, TheMrsPageOpensInABrowserWithEveryPicture)
{
  if (kChromium.empty())
    GTEST_SKIP() << "configured with SEGRC_TEST_IN_CHROMIUM=OFF";
  const std::string data = test::SharedData("itksnap_mricrop");
  SEGRC_REQUIRE_SHARED(data);
  const std::string dir = test::ScratchDir("qa-html-chromium-mr");
  CheckInChromium(dir, QaPage(MrStudy(data), dir));
}
