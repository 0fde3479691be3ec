// segrc_qa: the margin QA report of a study (or of the built-in phantom): what lies just outside
// each label object at the margins a user would dilate it by, the bright structures there that
// no object holds, and, for each, a suggested view and picture; optionally an object dilated by
// a margin, with what was found, written back as a segmentation.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>

#include "CommandLine.h"
#include "Error.h"
#include "MarginQaReport.h"
#include "Parallel.h"
#include "QaHtmlReport.h"
#include "SegmentedRayCastLogic.h"
#include "StudyOptions.h"

namespace
{
using namespace segrc;

const char* const kUsage =
  "usage: segrc_qa --image FILE --labels FILE [study options] [--margins 1,2,3,5]\n"
  "                [--min-volume MM3] [--json FILE] [--pictures DIR] [--html FILE] [--size WxH]\n"
  "                [--export FILE --object NAME [--margin MM] [--no-structures]] [--threads N]\n"
  "       segrc_qa --phantom DIR ...\n\n"
  "  --margins      the margins (mm) to report, ascending (default 1,2,3,5)\n"
  "  --min-volume   bright structures smaller than this (mm3) are noise (default 5)\n"
  "  --json FILE    the report as JSON, with each flag's suggested camera\n"
  "  --pictures DIR two PNGs per flag: the object alone, grey deep MIP at the flag's margin,\n"
  "                 from its suggested camera and from 90 degrees round (-b.png), the find\n"
  "                 outlined and ringed in a colour no object uses (--size, default 512x512)\n"
  "  --html FILE    the report as one self-contained web page: the tables, a plot per object,\n"
  "                 each flag with its pictures (made in --pictures DIR, or a temporary folder),\n"
  "                 the passing structures and this command\n"
  "  --export FILE  the object (--object: label value, name) dilated by --margin (default the\n"
  "                 largest of --margins) and its flagged structures as new labels, each whole:\n"
  "                 .seg.nrrd for 3D Slicer (finds that overlap the object in a second layer),\n"
  "                 or .nrrd/.nii.gz/.mha with an ITK-SNAP label file beside it (finds win)\n\n";

cli::CommandLine ReadQaOptions(int argc, char** argv)
{
  std::set<std::string> valued = cli::StudyOptionNames();
  valued.insert(
    { "margins", "min-volume", "json", "pictures", "html", "size", "export", "object", "margin" });
  return cli::CommandLine(argc, argv, valued, { "help", "no-structures" });
}

QaOptions QaOptionsFrom(const cli::CommandLine& args)
{
  QaOptions options;
  if (args.Has("margins"))
  {
    try
    {
      options.marginsMm = ParseQaMargins(args.Get("margins"));
    }
    catch (const Error& e)
    {
      throw cli::UsageError(e.what()); // the option's text alone is read here
    }
  }
  options.minStructureMm3 = args.GetNumber("min-volume", options.minStructureMm3);
  if (!(options.minStructureMm3 >= 0.0) || options.minStructureMm3 > 1e9)
  {
    throw cli::UsageError("--min-volume needs 0 to 1e9 mm3");
  }
  return options;
}

// Loads the study the options name, its warnings said on stderr (not with --quiet).
void LoadQaStudy(const cli::CommandLine& args, SegmentedRayCastLogic& logic)
{
  const StudyFiles files = cli::StudyFromOptions(args);
  if (files.image.empty())
  {
    throw cli::UsageError("give --image FILE and --labels FILE (or --phantom DIR)");
  }
  logic.LoadStudy(files);
  for (const std::string& w : logic.Warnings())
  {
    args.Note("segrc_qa", "warning: " + w);
  }
}

// The report, written as a table on stdout (and what it took with --verbose).
QaReport ReportMargins(const cli::CommandLine& args,
                       const SegmentedRayCastLogic& logic,
                       const QaOptions& options)
{
  const auto start = std::chrono::steady_clock::now();
  QaReport report = MarginQa(logic.GetScene(), options);
  const double ms =
    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (report.objects.empty())
  {
    args.Note("segrc_qa", "warning: the study has no label objects: nothing to report");
  }
  WriteQaTable(report, std::cout);
  args.Detail("segrc_qa", "report took " + std::to_string(static_cast<int>(ms)) + " ms");
  return report;
}

// The command line as a shell would take it back: each argument quoted unless it is plain.
std::string QuotedCommand(int argc, char** argv)
{
  std::string text;
  for (int a = 0; a < argc; ++a)
  {
    const std::string arg = argv[a];
    const bool plain =
      !arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                            "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                            "0123456789-_./=:,+@%") == std::string::npos;
    std::string quoted = "'";
    for (char c : arg)
    {
      quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    text += (a ? " " : "") + (plain ? arg : quoted + "'");
  }
  return text;
}

// A new, empty folder under the system's temporary folder for pictures that only the HTML
// report needs; removed when this goes out of scope.
struct TemporaryFolder
{
  std::filesystem::path path;
  TemporaryFolder()
  {
    std::random_device random;
    for (int attempt = 0; attempt < 100 && path.empty(); ++attempt)
    {
      const auto candidate =
        std::filesystem::temp_directory_path() / ("segrc_qa-" + std::to_string(random()));
      if (std::filesystem::create_directory(candidate))
      {
        path = candidate;
      }
    }
    if (path.empty())
    {
      throw Error(std::filesystem::temp_directory_path().string() +
                  ": cannot make a temporary folder for the HTML report's pictures");
    }
  }
  ~TemporaryFolder()
  {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

// --pictures, --html and --json: a picture per flag, the page with them embedded, and the
// report with each flag's camera. --html without --pictures renders into a temporary folder.
void WritePicturesAndReports(const cli::CommandLine& args,
                             SegmentedRayCastLogic& logic,
                             const QaReport& report,
                             std::vector<QaPicture>& views,
                             const std::string& command)
{
  std::unique_ptr<TemporaryFolder> scratch;
  if (args.Has("pictures"))
  {
    RenderQaPictures(logic, report, views, args.Get("pictures"));
    for (const QaPicture& p : views)
    {
      std::cout << "picture: " << p.png << "\npicture: " << p.sidePng << "\n";
    }
  }
  else if (args.Has("html"))
  {
    scratch = std::make_unique<TemporaryFolder>();
    RenderQaPictures(logic, report, views, scratch->path.string());
  }
  if (args.Has("html"))
  {
    WriteQaHtml(report, QaHtmlPictures(views), command, args.Get("html"));
    std::cout << "html: " << args.Get("html") << "\n";
  }
  if (args.Has("json"))
  {
    std::vector<QaPicture> written = views;
    for (QaPicture& p : written)
    {
      if (scratch)
      {
        p.png.clear(); // the temporary pictures are gone once the page holds them
        p.sidePng.clear();
      }
    }
    WriteQaJson(report, written, args.Get("json"));
  }
}

// --export: the --object dilated by --margin, with its flagged structures unless
// --no-structures, and the voxels of each label written.
void ExportObject(const cli::CommandLine& args,
                  const SegmentedRayCastLogic& logic,
                  const QaReport& report,
                  const QaOptions& options)
{
  const std::size_t object = logic.FindObject(args.Get("object"));
  const double margin = args.GetNumber("margin", options.marginsMm.back());
  const ObjectQa* found = nullptr;
  try
  {
    found = &LabelObjectQa(report, object, args.Get("object"));
  }
  catch (const Error& e)
  {
    throw cli::UsageError(std::string("--object ") + e.what());
  }
  const auto counts = ExportDilatedObject(logic.GetScene(),
                                          object,
                                          margin,
                                          args.Has("no-structures") ? nullptr : found,
                                          args.Get("export"));
  std::cout << "exported " << args.Get("export") << ":";
  for (const auto& [label, n] : counts)
  {
    std::cout << " label " << label << " " << n << " voxels;";
  }
  std::cout << "\n";
  for (const auto& [label, n] : counts)
  {
    if (n == 0)
    {
      args.Note("segrc_qa",
                "warning: label " + std::to_string(label) +
                  " would be empty in the export; it was left out of " + args.Get("export"));
    }
  }
}

int RunQa(int argc, char** argv)
{
  const cli::CommandLine args = ReadQaOptions(argc, argv);
  if (cli::AnsweredVersionOrHelp(args, "segrc_qa", kUsage + std::string(cli::kStudyUsage)))
  {
    return 0;
  }
  SetThreadCount(static_cast<unsigned>(std::max(0, args.GetWholeNumber("threads", 0))));
  const QaOptions options = QaOptionsFrom(args);
  const auto [width, height] = cli::ParseViewportSize(args.Get("size", "512x512"), "--size");
  if (args.Has("export") && !args.Has("object"))
  {
    throw cli::UsageError("--export needs --object NAME (a label value or name)");
  }
  SegmentedRayCastLogic logic;
  LoadQaStudy(args, logic);
  const QaReport report = ReportMargins(args, logic, options);
  std::vector<QaPicture> views = QaViews(report, logic.GetScene(), width, height);
  WritePicturesAndReports(args, logic, report, views, QuotedCommand(argc, argv));
  if (args.Has("export"))
  {
    ExportObject(args, logic, report, options);
  }
  return 0;
}
} // namespace

int main(int argc, char** argv)
{
  return segrc::cli::RunProgram("segrc_qa", [&] { return RunQa(argc, argv); });
}
