#include "QaHtmlReport.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <itksys/Base64.h>

#include "Error.h"
#include "PrintableText.h"

namespace segrc
{
namespace
{

// A picture bigger than this is not one segrc_qa wrote: refused before it is read.
constexpr std::uintmax_t kMaxPictureBytes = std::uintmax_t(64) << 20;

std::string Number(double v, int digits)
{
  std::ostringstream out;
  // What rounds to 0 prints as 0: "-0.0" would read as a sign that means something.
  out << std::fixed << std::setprecision(digits)
      << (std::abs(v) * std::pow(10.0, digits) < 0.5 ? 0.0 : v);
  return out.str();
}

// An intensity as the text table prints it (4 significant digits).
std::string Value(double v)
{
  std::ostringstream out;
  out << std::setprecision(4) << v;
  return out.str();
}

std::string Point(const glm::dvec3& p)
{
  return "(" + Number(p.x, 1) + ", " + Number(p.y, 1) + ", " + Number(p.z, 1) + ")";
}

glm::dvec3 Ras(const glm::dvec3& lps)
{
  return { -lps.x, -lps.y, lps.z };
}

std::string Plural(std::size_t n, const std::string& word)
{
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// A PNG read whole, after checking its size and signature; its pixel size from its header.
struct PngFile
{
  std::vector<std::uint8_t> bytes;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

std::uint32_t BigEndian32(const std::vector<std::uint8_t>& b, std::size_t at)
{
  return (std::uint32_t(b[at]) << 24) | (std::uint32_t(b[at + 1]) << 16) |
         (std::uint32_t(b[at + 2]) << 8) | std::uint32_t(b[at + 3]);
}

PngFile ReadPng(const std::string& path)
{
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error)
  {
    throw Error(path + ": cannot read the picture (" + error.message() + ")");
  }
  if (size > kMaxPictureBytes)
  {
    throw Error(path + ": the picture is " + std::to_string(size >> 20) +
                " MiB; pictures over 64 MiB are not embedded");
  }
  PngFile png;
  png.bytes.resize(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(png.bytes.data()), static_cast<std::streamsize>(size)))
  {
    throw Error(path + ": cannot read the picture");
  }
  static const std::uint8_t signature[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
  // The signature, then the IHDR chunk: length, "IHDR", width, height.
  if (size < 24 || !std::equal(signature, signature + 8, png.bytes.begin()) ||
      std::string(png.bytes.begin() + 12, png.bytes.begin() + 16) != "IHDR")
  {
    throw Error(path + ": the picture is not a PNG file");
  }
  png.width = BigEndian32(png.bytes, 16);
  png.height = BigEndian32(png.bytes, 20);
  return png;
}

const char* const kStyle = R"(<style>
body { font-family: sans-serif; margin: 1.5em; color: #222; background: #fff; max-width: 80em; }
h1 { font-size: 1.5em; } h2 { border-bottom: 1px solid #ccc; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: right; }
th { background: #eee; } td.text, th.text { text-align: left; }
tr.flag td { background: #fde0dc; } tr.pass td { background: #e3f0fb; }
pre.command { background: #f4f4f4; padding: 0.5em; white-space: pre-wrap; word-break: break-all; }
.flag-box { border-left: 4px solid #c62828; padding-left: 1em; margin: 1em 0; }
.pictures { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; } figure img { max-width: 100%; height: auto; border: 1px solid #888; }
figcaption { font-size: 0.9em; max-width: 32em; }
.verdict-flag { color: #c62828; font-weight: bold; } .verdict-ok { color: #2e7d32; font-weight: bold; }
.verdict-other { color: #555; font-weight: bold; }
svg text { font-family: sans-serif; font-size: 12px; }
</style>
)";

// Counts, once the page has loaded, the pictures that decoded: what a test (or a user who
// doubts a picture) reads from the body's attributes. Nothing is fetched.
const char* const kImageCount = R"(<script>
window.addEventListener('load', function () {
  var images = document.images, loaded = 0;
  for (var i = 0; i < images.length; ++i)
    if (images[i].complete && images[i].naturalWidth > 0) ++loaded;
  document.body.setAttribute('data-images', String(images.length));
  document.body.setAttribute('data-images-loaded', String(loaded));
});
</script>
)";

std::string Cell(const std::string& text, bool isText = false)
{
  return std::string(isText ? "<td class=\"text\">" : "<td>") + text + "</td>";
}

} // namespace

std::string HtmlEscape(std::string_view text)
{
  const std::string printable = PrintableText(text);
  std::string out;
  out.reserve(printable.size());
  for (char c : printable)
  {
    switch (c)
    {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Base64(const std::vector<std::uint8_t>& bytes)
{
  std::string out(((bytes.size() + 2) / 3) * 4, '\0');
  if (bytes.empty())
  {
    return out;
  }
  const std::size_t n = itksysBase64_Encode(
    bytes.data(), bytes.size(), reinterpret_cast<unsigned char*>(out.data()), 0);
  out.resize(n);
  return out;
}

namespace
{
// A picture's caption: its margin, where the camera looks from and the file's name.
std::string Caption(const QaPicture& p,
                    const Camera& camera,
                    const std::string& png,
                    const char* which)
{
  const glm::dvec3 from = camera.position - camera.focalPoint;
  const double length = std::sqrt(from.x * from.x + from.y * from.y + from.z * from.z);
  const glm::dvec3 direction = length > 0.0 ? from / length : from;
  return std::string(which) + ", at the " + Number(p.marginMm, 1) + " mm margin, looking at LPS " +
         Point(camera.focalPoint) + " from the direction LPS (" + Number(direction.x, 2) + ", " +
         Number(direction.y, 2) + ", " + Number(direction.z, 2) + "); " +
         std::filesystem::path(png).filename().string();
}
} // namespace

std::vector<QaHtmlPicture> QaHtmlPictures(const std::vector<QaPicture>& pictures)
{
  // Each flag's suggested view, then its side view (turned 90 degrees about the up axis).
  std::vector<QaHtmlPicture> out;
  for (const QaPicture& p : pictures)
  {
    if (!p.png.empty())
    {
      out.push_back(
        { p.object, p.structure, p.png, Caption(p, p.camera, p.png, "suggested view") });
    }
    if (!p.sidePng.empty())
    {
      out.push_back(
        { p.object, p.structure, p.sidePng, Caption(p, p.sideCamera, p.sidePng, "side view") });
    }
  }
  return out;
}

namespace
{

// A range [low, high] widened to round tick steps (1, 2 or 5 times a power of ten, about 5
// ticks), for an axis that reads easily.
struct Axis
{
  double low = 0.0;
  double high = 1.0;
  double step = 0.2;
};

Axis NiceAxis(double low, double high)
{
  if (!(high > low))
  {
    const double pad = std::max(1.0, std::abs(low) * 0.1);
    low -= pad;
    high += pad;
  }
  const double rough = (high - low) / 5.0;
  const double power = std::pow(10.0, std::floor(std::log10(rough)));
  double step = 10.0 * power;
  for (double m : { 1.0, 2.0, 5.0 })
  {
    if (m * power >= rough)
    {
      step = m * power;
      break;
    }
  }
  return { std::floor(low / step) * step, std::ceil(high / step) * step, step };
}

// The decimals a tick step needs (0.25 -> 2, 5 -> 0).
int Decimals(double step)
{
  return std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
}

// The plot's frame: pixel positions of the data area inside the SVG.
struct PlotFrame
{
  double left = 64.0, right = 456.0, top = 24.0, bottom = 200.0;
  Axis x, share, median;
  double X(double v) const { return left + (v - x.low) / (x.high - x.low) * (right - left); }
  double Y(const Axis& a, double v) const
  {
    return bottom - (v - a.low) / (a.high - a.low) * (bottom - top);
  }
};

PlotFrame FrameFor(const ObjectQa& o)
{
  PlotFrame f;
  double maxMargin = 0.0, maxShare = 0.0;
  double lowMedian = o.inside.median, highMedian = o.inside.median;
  for (const ShellStats& s : o.shells)
  {
    maxMargin = std::max(maxMargin, s.marginMm);
    maxShare = std::max(maxShare, 100.0 * s.brightShare);
    lowMedian = std::min(lowMedian, static_cast<double>(s.stats.median));
    highMedian = std::max(highMedian, static_cast<double>(s.stats.median));
  }
  f.x = NiceAxis(0.0, std::max(maxMargin, 1.0));
  f.share = NiceAxis(0.0, std::max(maxShare, 1.0));
  f.median = NiceAxis(lowMedian, highMedian);
  return f;
}

// The axes, their ticks and their titles: margin below, bright share left, median right.
void PlotAxes(const PlotFrame& f, std::ostream& out)
{
  out << "<rect x=\"" << f.left << "\" y=\"" << f.top << "\" width=\"" << f.right - f.left
      << "\" height=\"" << f.bottom - f.top << "\" fill=\"none\" stroke=\"#444\"/>\n";
  for (double v = f.x.low; v <= f.x.high + f.x.step / 2; v += f.x.step)
  {
    out << "<line x1=\"" << f.X(v) << "\" y1=\"" << f.bottom << "\" x2=\"" << f.X(v) << "\" y2=\""
        << f.bottom + 4 << "\" stroke=\"#444\"/><text x=\"" << f.X(v) << "\" y=\"" << f.bottom + 16
        << "\" text-anchor=\"middle\">" << Number(v, Decimals(f.x.step)) << "</text>\n";
  }
  for (double v = f.share.low; v <= f.share.high + f.share.step / 2; v += f.share.step)
  {
    out << "<text x=\"" << f.left - 6 << "\" y=\"" << f.Y(f.share, v) + 4
        << "\" text-anchor=\"end\" fill=\"#1f5fa8\">" << Number(v, Decimals(f.share.step))
        << "</text>\n";
  }
  for (double v = f.median.low; v <= f.median.high + f.median.step / 2; v += f.median.step)
  {
    out << "<text x=\"" << f.right + 6 << "\" y=\"" << f.Y(f.median, v) + 4
        << "\" fill=\"#c0500a\">" << Number(v, Decimals(f.median.step)) << "</text>\n";
  }
  const double middle = (f.top + f.bottom) / 2;
  out << "<text x=\"" << (f.left + f.right) / 2 << "\" y=\"" << f.bottom + 34
      << "\" text-anchor=\"middle\">margin (mm)</text>\n"
      << "<text transform=\"translate(16," << middle << ") rotate(-90)\" text-anchor=\"middle\" "
      << "fill=\"#1f5fa8\">bright share of the shell (%)</text>\n"
      << "<text transform=\"translate(" << f.right + 50 << "," << middle
      << ") rotate(90)\" text-anchor=\"middle\" fill=\"#c0500a\">shell median</text>\n";
}

// One series as a polyline with a dot at each margin (one margin still shows as a dot).
template<typename Get>
void PlotSeries(const ObjectQa& o,
                const PlotFrame& f,
                const Axis& axis,
                const char* colour,
                Get get,
                std::ostream& out)
{
  std::ostringstream points;
  for (const ShellStats& s : o.shells)
  {
    points << f.X(s.marginMm) << "," << f.Y(axis, get(s)) << " ";
  }
  out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\""
      << points.str() << "\"/>\n";
  for (const ShellStats& s : o.shells)
  {
    out << "<circle cx=\"" << f.X(s.marginMm) << "\" cy=\"" << f.Y(axis, get(s))
        << "\" r=\"3.5\" fill=\"" << colour << "\"/>\n";
  }
}

// The shell's bright share and median against the margin, the object's own median dashed
// for comparison: where the shell stops looking like the object.
void MarginPlot(const ObjectQa& o, std::ostream& out)
{
  if (o.shells.empty())
  {
    return;
  }
  const PlotFrame f = FrameFor(o);
  out << "<svg class=\"plot\" width=\"540\" height=\"262\" viewBox=\"0 0 540 262\" role=\"img\" "
      << "aria-label=\"bright share and median of the shell against the margin\">\n";
  PlotAxes(f, out);
  const double own = f.Y(f.median, o.inside.median);
  out << "<line x1=\"" << f.left << "\" y1=\"" << own << "\" x2=\"" << f.right << "\" y2=\"" << own
      << "\" stroke=\"#c0500a\" stroke-dasharray=\"5,4\"/>\n";
  PlotSeries(
    o, f, f.share, "#1f5fa8", [](const ShellStats& s) { return 100.0 * s.brightShare; }, out);
  PlotSeries(
    o, f, f.median, "#c0500a", [](const ShellStats& s) { return double(s.stats.median); }, out);
  out << "<text x=\"" << f.left + 8 << "\" y=\"" << f.top - 8 << "\" fill=\"#1f5fa8\">"
      << "&#9679; bright share</text><text x=\"" << f.left + 130 << "\" y=\"" << f.top - 8
      << "\" fill=\"#c0500a\">&#9679; shell median (dashed: the object&#39;s own, "
      << Value(o.inside.median) << ")</text>\n</svg>\n";
}

} // namespace

namespace
{

std::string Anchor(std::size_t object)
{
  return "object-" + std::to_string(object);
}

// The top table: one row per object, with its verdict and what it holds, linked to its section.
void SummaryTable(const QaReport& report, std::ostream& out)
{
  out << "<table class=\"summary\">\n<tr><th class=\"text\">object</th><th>label</th>"
      << "<th>voxels</th><th>median</th><th>p95</th><th>flags</th><th>passing</th>"
      << "<th class=\"text\">summary</th></tr>\n";
  for (std::size_t i = 0; i < report.objects.size(); ++i)
  {
    const ObjectQa& o = report.objects[i];
    const auto flags = std::count_if(
      o.structures.begin(), o.structures.end(), [](const ShellStructure& s) { return s.flagged; });
    const auto passing = std::count_if(
      o.structures.begin(), o.structures.end(), [](const ShellStructure& s) { return s.passing; });
    out << "<tr" << (o.flagged ? " class=\"flag\"" : "") << ">"
        << Cell("<a href=\"#" + Anchor(i) + "\">" + HtmlEscape(o.name) + "</a>", true)
        << Cell(std::to_string(o.label)) << Cell(std::to_string(o.inside.voxels))
        << Cell(Value(o.inside.median)) << Cell(Value(o.inside.p95)) << Cell(std::to_string(flags))
        << Cell(std::to_string(passing)) << Cell(HtmlEscape(o.reason), true) << "</tr>\n";
  }
  out << "</table>\n";
}

// The object's shells, one row per margin, as the text table has them.
void ShellTable(const ObjectQa& o, std::ostream& out)
{
  out << "<table class=\"shells\">\n<tr><th>margin (mm)</th><th>voxels</th><th>median</th>"
      << "<th>p95</th><th>max</th><th>bright</th></tr>\n";
  for (const ShellStats& s : o.shells)
  {
    out << "<tr>" << Cell(Number(s.marginMm, 1)) << Cell(std::to_string(s.stats.voxels))
        << Cell(Value(s.stats.median)) << Cell(Value(s.stats.p95)) << Cell(Value(s.stats.max))
        << Cell(Number(100.0 * s.brightShare, 1) + "%") << "</tr>\n";
  }
  out << "</table>\n";
}

std::string Touches(const ShellStructure& st)
{
  std::string text;
  for (std::uint16_t l : st.touchesLabels)
    text += (text.empty() ? "" : ", ") + ("label " + std::to_string(l));
  for (int t : st.touchesTubes)
    text += (text.empty() ? "" : ", ") + ("tube " + std::to_string(t));
  return text.empty() ? "nothing" : text;
}

// Where a structure is and what it is: the same for a flag and a passing structure.
std::string Where(const ShellStructure& st)
{
  return Number(st.volumeMm3, 1) + " mm3 (" + std::to_string(st.voxels) + " voxels) at LPS " +
         Point(st.centroidLps) + ", RAS " + Point(Ras(st.centroidLps));
}

// The pictures given for one flag, each with its caption, as data: URIs.
void FlagPictures(const std::vector<QaHtmlPicture>& pictures,
                  std::size_t object,
                  std::size_t structure,
                  const std::string& name,
                  std::ostream& out)
{
  std::size_t shown = 0;
  out << "<div class=\"pictures\">\n";
  for (const QaHtmlPicture& p : pictures)
  {
    if (p.object != object || p.structure != structure)
    {
      continue;
    }
    const PngFile png = ReadPng(p.png);
    ++shown;
    out << "<figure><img src=\"data:image/png;base64," << Base64(png.bytes) << "\" width=\""
        << png.width << "\" height=\"" << png.height << "\" alt=\"" << HtmlEscape(name) << ", view "
        << shown << "\"><figcaption>View " << shown << ": " << HtmlEscape(p.caption)
        << "</figcaption></figure>\n";
  }
  out << "</div>\n";
  if (shown == 0)
  {
    out << "<p>No picture was made for this flag.</p>\n";
  }
}

void FlagBox(const ObjectQa& o,
             std::size_t i,
             std::size_t s,
             std::size_t n,
             const std::vector<QaHtmlPicture>& pictures,
             std::ostream& out)
{
  const ShellStructure& st = o.structures[s];
  out << "<div class=\"flag-box\" id=\"" << Anchor(i) << "-flag-" << n << "\">\n<h4>Flag " << n
      << ": " << HtmlEscape(Where(st)) << "</h4>\n<p><b>Why:</b> " << HtmlEscape(st.reason)
      << "</p>\n<table>\n<tr><th class=\"text\">first reached at</th>"
      << Cell(Number(st.firstMarginMm, 1) + " mm") << "</tr>\n<tr><th class=\"text\">whole by</th>"
      << Cell(Number(st.wholeMarginMm, 1) + " mm") << "</tr>\n<tr><th class=\"text\">nearest</th>"
      << Cell(Number(st.nearestMm, 1) + " mm beyond the object") << "</tr>\n"
      << "<tr><th class=\"text\">mean, peak</th>" << Cell(Value(st.mean) + ", " + Value(st.peak))
      << "</tr>\n<tr><th class=\"text\">shape</th>"
      << Cell(HtmlEscape(st.shape.empty() ? "-" : st.shape)) << "</tr>\n"
      << "<tr><th class=\"text\">touches</th>" << Cell(Touches(st)) << "</tr>\n</table>\n";
  FlagPictures(pictures, i, s, o.name + " flag " + std::to_string(n), out);
  out << "</div>\n";
}

// The structures that pass through the margin (a vessel, a sinus, a membrane): not flagged,
// listed so the user sees what was set aside and why.
void PassingTable(const ObjectQa& o, std::ostream& out)
{
  std::ostringstream rows;
  for (const ShellStructure& st : o.structures)
  {
    if (!st.passing)
    {
      continue;
    }
    rows << "<tr class=\"pass\">" << Cell(HtmlEscape(Where(st)), true) << Cell(HtmlEscape(st.shape))
         << Cell(Point(st.axesMm)) << Cell(Number(st.reachMm, 1) + " mm")
         << Cell(st.flagged ? "yes" : "no") << Cell(HtmlEscape(st.reason), true) << "</tr>\n";
  }
  if (rows.str().empty())
  {
    out << "<p>No structure passes through the margin.</p>\n";
    return;
  }
  out << "<table class=\"passing\">\n<tr><th class=\"text\">structure</th><th>shape</th>"
      << "<th>axes (mm)</th><th>traced to</th><th>flagged</th><th class=\"text\">why</th></tr>\n"
      << rows.str() << "</table>\n";
}

} // namespace

namespace
{

// The structures neither flagged nor passing (noise, explained by a tube, too faint): the first
// few, as the text table shows them, and how many more there are.
void OtherStructures(const ObjectQa& o, std::ostream& out)
{
  constexpr std::size_t kShown = 5;
  std::size_t others = 0;
  std::ostringstream rows;
  for (const ShellStructure& st : o.structures)
  {
    if (st.flagged || st.passing)
    {
      continue;
    }
    if (++others <= kShown)
    {
      rows << "<tr>" << Cell(HtmlEscape(Where(st)), true) << Cell(Value(st.peak))
           << Cell(HtmlEscape(st.reason), true) << "</tr>\n";
    }
  }
  if (others == 0)
  {
    return;
  }
  out << "<h4>Other bright structures (" << others << ")</h4>\n<table class=\"others\">\n"
      << "<tr><th class=\"text\">structure</th><th>peak</th><th class=\"text\">why not flagged"
      << "</th></tr>\n"
      << rows.str() << "</table>\n";
  if (others > kShown)
  {
    out << "<p>(" << others - kShown << " more, of the same kind.)</p>\n";
  }
}

// The summary's colour: red for a flag, green for a complete object, grey for one the QA could
// not judge (not searched: darker than its surroundings, or empty).
const char* Verdict(const ObjectQa& o)
{
  if (o.flagged)
  {
    return "verdict-flag";
  }
  return o.reason.rfind("complete", 0) == 0 ? "verdict-ok" : "verdict-other";
}

void ObjectSection(const ObjectQa& o,
                   std::size_t i,
                   const std::vector<QaHtmlPicture>& pictures,
                   std::ostream& out)
{
  out << "<section id=\"" << Anchor(i) << "\">\n<h2>" << HtmlEscape(o.name) << " (label " << o.label
      << ")</h2>\n<p class=\"" << Verdict(o) << "\">" << HtmlEscape(o.reason)
      << "</p>\n<p>Inside: " << o.inside.voxels << " voxels, median " << Value(o.inside.median)
      << ", p95 " << Value(o.inside.p95) << ", max " << Value(o.inside.max) << ".</p>\n";
  ShellTable(o, out);
  MarginPlot(o, out);
  std::size_t n = 0;
  for (std::size_t s = 0; s < o.structures.size(); ++s)
  {
    if (o.structures[s].flagged)
    {
      if (n == 0)
      {
        out << "<h3>Flags</h3>\n";
      }
      FlagBox(o, i, s, ++n, pictures, out);
    }
  }
  if (n == 0)
  {
    out << "<p>No flag.</p>\n";
  }
  out << "<h3>Passing structures</h3>\n";
  PassingTable(o, out);
  OtherStructures(o, out);
  out << "</section>\n";
}

} // namespace

std::string QaHtml(const QaReport& report,
                   const std::vector<QaHtmlPicture>& pictures,
                   const std::string& command)
{
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<title>Margin QA</title>\n"
      << kStyle << kImageCount << "</head>\n<body>\n<h1>Margin QA</h1>\n"
      << "<p>" << Plural(report.objects.size(), "label object")
      << "; shells as the renderer dilates (voxels in no object); bright = above the object's "
      << "own 95th percentile; structures under " << Number(report.minStructureMm3, 1)
      << " mm3 are noise. Margins:";
  for (double m : report.marginsMm)
  {
    out << " " << Number(m, 1);
  }
  out << " mm.</p>\n<p>Made by:</p>\n<pre class=\"command\">" << HtmlEscape(command) << "</pre>\n";
  SummaryTable(report, out);
  for (std::size_t i = 0; i < report.objects.size(); ++i)
  {
    ObjectSection(report.objects[i], i, pictures, out);
  }
  out << "<p>Working memory: "
      << Number(static_cast<double>(report.peakWorkingBytes) / 1048576.0, 1)
      << " MiB at most (one object's grown box at a time).</p>\n</body>\n</html>\n";
  return out.str();
}

void WriteQaHtml(const QaReport& report,
                 const std::vector<QaHtmlPicture>& pictures,
                 const std::string& command,
                 const std::string& path)
{
  const std::string page = QaHtml(report, pictures, command);
  std::ofstream out(path, std::ios::binary);
  out << page;
  out.close();
  if (!out)
  {
    throw Error(path + ": cannot write the HTML report");
  }
}

} // namespace segrc
