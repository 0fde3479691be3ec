// Renders the phantom through the ParaView plugin's reader and segrc::PieceRenderer over MPI
// (vtkMPIController), one frame per mode, margin and hidden subtree. With --write DIR (one
// rank) it checks each frame against the single-process FrameRenderer of the whole study and
// keeps it; with --compare DIR (any number of ranks) it checks each rank's composed frame
// against the kept one: the same object and point at every pixel, values within one grey level
// (alpha compositing: premultiplied colours within one 8-bit level a channel).
// Exits 1 on any difference, 2 on bad arguments.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <glm/common.hpp>

#include <vtkCommunicator.h>
#include <vtkImageData.h>
#include <vtkMPIController.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include <segrc/Error.h>
#include <segrc/Phantom.h>
#include <segrc/PieceRendering.h>
#include <segrc/StandardViews.h>
#include <segrc/Study.h>

#include "vtkSegmentedRayCastPieces.h"
#include "vtkSegmentedRayCastStudyReader.h"

namespace
{
struct Case
{
  std::string name;
  segrc::StandardView view;
  segrc::RenderMode mode;
  segrc::Compositing compositing;
  segrc::Sampling sampling;
  double margin;
  double factor;
  int hiddenSubtree;
  segrc::DeepRays deepRays = segrc::DeepRays::Span;
};

std::vector<Case> Cases()
{
  using segrc::Compositing;
  using segrc::RenderMode;
  using segrc::Sampling;
  using segrc::StandardView;
  std::vector<Case> cases;
  for (const auto& [view, viewName] : { std::pair{ StandardView::Anterior, "anterior" },
                                        std::pair{ StandardView::Superior, "superior" } })
  {
    const std::string v = viewName;
    cases.push_back({ "superficial-" + v,
                      view,
                      RenderMode::Superficial,
                      Compositing::MaximumIntensity,
                      Sampling::Step,
                      0.0,
                      1.0,
                      0 });
    cases.push_back({ "superficial-3mm-" + v,
                      view,
                      RenderMode::Superficial,
                      Compositing::MaximumIntensity,
                      Sampling::Step,
                      3.0,
                      2.0,
                      0 });
    cases.push_back({ "deep-" + v,
                      view,
                      RenderMode::Deep,
                      Compositing::MaximumIntensity,
                      Sampling::Exact,
                      0.0,
                      1.0,
                      0 });
    cases.push_back({ "deep-3mm-" + v,
                      view,
                      RenderMode::Deep,
                      Compositing::MaximumIntensity,
                      Sampling::Exact,
                      3.0,
                      2.0,
                      0 });
    cases.push_back({ "deep-stepped-1.5mm-" + v,
                      view,
                      RenderMode::Deep,
                      Compositing::MaximumIntensity,
                      Sampling::Step,
                      1.5,
                      1.0,
                      0 });
    cases.push_back({ "deep-minip-" + v,
                      view,
                      RenderMode::Deep,
                      Compositing::MinimumIntensity,
                      Sampling::Step,
                      0.0,
                      1.0,
                      0 });
    cases.push_back({ "deep-3mm-hidden-right-branch-" + v,
                      view,
                      RenderMode::Deep,
                      Compositing::MaximumIntensity,
                      Sampling::Exact,
                      3.0,
                      2.0,
                      segrc::PhantomTube::RightBranch });
    cases.push_back({ "block-" + v,
                      view,
                      RenderMode::Block,
                      Compositing::MaximumIntensity,
                      Sampling::Exact,
                      0.0,
                      1.0,
                      0 });
    // Alpha: each rank composites its slab's run of every ray; the runs compose in the view's
    // order of the slabs.
    cases.push_back({ "alpha-deep-1.5mm-" + v,
                      view,
                      RenderMode::Deep,
                      Compositing::Alpha,
                      Sampling::Step,
                      1.5,
                      2.0,
                      0 });
    cases.push_back({ "alpha-superficial-" + v,
                      view,
                      RenderMode::Superficial,
                      Compositing::Alpha,
                      Sampling::Step,
                      0.0,
                      1.0,
                      0 });
    // Gated deep rays: each rank's gates need the labels past its slab by the margin.
    cases.push_back({ "gated-3mm-" + v,
                      view,
                      RenderMode::Deep,
                      Compositing::MaximumIntensity,
                      Sampling::Step,
                      3.0,
                      2.0,
                      0,
                      segrc::DeepRays::Gated });
    cases.push_back({ "gated-exact-1.5mm-" + v,
                      view,
                      RenderMode::Deep,
                      Compositing::MaximumIntensity,
                      Sampling::Exact,
                      1.5,
                      2.0,
                      0,
                      segrc::DeepRays::Gated });
    cases.push_back({ "gated-alpha-2mm-" + v,
                      view,
                      RenderMode::Deep,
                      Compositing::Alpha,
                      Sampling::Step,
                      2.0,
                      2.0,
                      0,
                      segrc::DeepRays::Gated });
    cases.push_back({ "alpha-block-" + v,
                      view,
                      RenderMode::Block,
                      Compositing::Alpha,
                      Sampling::Step,
                      0.0,
                      1.0,
                      0 });
  }
  return cases;
}

segrc::DisplayState Display(const Case& c)
{
  segrc::DisplayState d;
  d.mode = c.mode;
  d.compositing = c.compositing;
  d.sampling = c.sampling;
  d.labelMarginMm = c.margin;
  d.tubeFactor = c.factor;
  d.deepRays = c.deepRays;
  d.window = 700.0;
  d.level = 350.0;
  return d;
}

// A frame's ids and values, then (alpha compositing) its premultiplied colours.
void Write(const std::string& path, const segrc::Frame& f)
{
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(f.object.data()),
            static_cast<std::streamsize>(f.object.size() * sizeof(f.object[0])));
  out.write(reinterpret_cast<const char*>(f.point.data()),
            static_cast<std::streamsize>(f.point.size() * sizeof(f.point[0])));
  out.write(reinterpret_cast<const char*>(f.value.data()),
            static_cast<std::streamsize>(f.value.size() * sizeof(f.value[0])));
  out.write(reinterpret_cast<const char*>(f.rgba.data()),
            static_cast<std::streamsize>(f.rgba.size() * sizeof(f.rgba[0])));
}

bool Read(const std::string& path, segrc::Frame& f, std::size_t pixels, bool alpha)
{
  std::ifstream in(path, std::ios::binary);
  f.object.resize(pixels);
  f.point.resize(pixels);
  f.value.resize(pixels);
  f.rgba.resize(alpha ? pixels : 0);
  in.read(reinterpret_cast<char*>(f.object.data()),
          static_cast<std::streamsize>(pixels * sizeof(f.object[0])));
  in.read(reinterpret_cast<char*>(f.point.data()),
          static_cast<std::streamsize>(pixels * sizeof(f.point[0])));
  in.read(reinterpret_cast<char*>(f.value.data()),
          static_cast<std::streamsize>(pixels * sizeof(f.value[0])));
  in.read(reinterpret_cast<char*>(f.rgba.data()),
          static_cast<std::streamsize>(f.rgba.size() * sizeof(f.rgba[0])));
  return static_cast<bool>(in);
}

// Pixels whose ids differ, whose values differ by more than one grey level, and (alpha) whose
// premultiplied colours differ by more than one 8-bit level in a channel.
struct Difference
{
  std::size_t ids = 0;
  std::size_t values = 0;
  std::size_t drawn = 0;
  double largest = 0.0;
};

Difference Compare(const segrc::Frame& a, const segrc::Frame& b, double grey)
{
  Difference d;
  const bool alpha = !a.rgba.empty() || !b.rgba.empty();
  if (alpha && a.rgba.size() != b.rgba.size())
  {
    d.values = a.object.size();
    return d;
  }
  for (std::size_t i = 0; i < a.object.size(); ++i)
  {
    d.ids += a.object[i] != b.object[i] || a.point[i] != b.point[i];
    d.drawn += a.object[i] != segrc::kNoObject;
    if (alpha)
    {
      const glm::vec4 off = glm::abs(a.rgba[i] - b.rgba[i]);
      const double most = std::max(std::max(off.r, off.g), std::max(off.b, off.a));
      d.largest = std::max(d.largest, most);
      d.values += !(most <= 1.0 / 255.0);
    }
    else if (a.value[i] != b.value[i])
    {
      const double off = std::abs(static_cast<double>(a.value[i]) - b.value[i]);
      d.largest = std::max(d.largest, off);
      d.values += !(off <= grey);
    }
  }
  return d;
}
// On several ranks each holds only the tubes that reach its slices (all their points), every
// tube's id and parent still there: together they hold fewer points than a whole tree each.
int CheckTubesHeld(const segrc::pv::Piece& piece,
                   const segrc::StudyFiles& files,
                   vtkMultiProcessController* controller)
{
  const segrc::VesselTree whole = segrc::LoadStudy(files).tubes;
  const segrc::VesselTree& held = piece.scene.Tubes();
  int bad = held.Tubes().size() != whole.Tubes().size() ? 1 : 0;
  for (std::size_t t = 0; t < whole.Tubes().size() && !bad; ++t)
  {
    const segrc::Tube& a = whole.Tubes()[t];
    const segrc::Tube& b = held.Tubes()[t];
    bad |= a.id != b.id || a.parentId != b.parentId ||
           !(b.points.empty() || b.points.size() == a.points.size());
  }
  const double mine = static_cast<double>(held.PointCount());
  double all = 0.0;
  controller->AllReduce(&mine, &all, 1, vtkCommunicator::SUM_OP);
  const int ranks = controller->GetNumberOfProcesses();
  const double ceiling = static_cast<double>(ranks) * static_cast<double>(whole.PointCount());
  if (ranks > 1 && !(all < ceiling))
    bad = 1;
  if (controller->GetLocalProcessId() == 0 || bad)
  {
    std::printf("rank %d of %d: holds %.0f of the tree's %zu tube points (reach %g); the ranks "
                "together %.0f%s\n",
                controller->GetLocalProcessId(),
                ranks,
                mine,
                whole.PointCount(),
                piece.tubeReach,
                all,
                bad ? ": WRONG (each rank should hold only the tubes reaching its slices)" : "");
  }
  return bad;
}
} // namespace

int main(int argc, char* argv[])
{
  vtkNew<vtkMPIController> controller;
  controller->Initialize(&argc, &argv);
  vtkMultiProcessController::SetGlobalController(controller);
  const int rank = controller->GetLocalProcessId();
  const int ranks = controller->GetNumberOfProcesses();
  std::string phantomDir;
  std::string writeDir;
  std::string compareDir;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string a = argv[i];
    (a == "--phantom"   ? phantomDir
     : a == "--write"   ? writeDir
     : a == "--compare" ? compareDir
                        : phantomDir) = argv[i + 1];
    if (a != "--phantom" && a != "--write" && a != "--compare")
    {
      std::cerr << "usage: segrc_pv_pieces --phantom DIR (--write DIR | --compare DIR)\n";
      return 2;
    }
  }
  if (phantomDir.empty() || writeDir.empty() == compareDir.empty() ||
      (!writeDir.empty() && ranks != 1))
  {
    std::cerr << "usage: segrc_pv_pieces --phantom DIR (--write DIR on one rank | --compare DIR)\n";
    controller->Finalize();
    return 2;
  }
  int failed = 0;
  try
  {
    if (rank == 0 && !std::filesystem::exists(phantomDir + "/phantom-image.mha"))
    {
      segrc::WritePhantom(segrc::MakePhantom({ 128, 128, 50 }), phantomDir);
    }
    controller->Barrier();
    const segrc::StudyFiles files = segrc::PhantomFiles(phantomDir);
    vtkNew<vtkSegmentedRayCastStudyReader> reader;
    reader->SetFileName(files.image.c_str());
    reader->SetLabelFileName(files.labels.c_str());
    reader->SetLabelNamesFileName(files.labelDescriptions.c_str());
    reader->SetTubeFileName(files.tubes.c_str());
    reader->UpdatePiece(rank, ranks, 0);
    // Each rank read its slices alone; the ranks agree on the label objects of all of them.
    const segrc::pv::Agreement agreed =
      segrc::pv::Agree(segrc::pv::ObjectsFromReader(reader->GetOutput()), true, controller);
    segrc::pv::Piece piece =
      segrc::pv::PieceFromReader(reader->GetOutput(), reader->GetTubesOutput(), &agreed.objects);
    failed |= CheckTubesHeld(piece, files, controller);
    segrc::pv::ControllerExchange exchange(controller);
    segrc::PieceRenderer renderer;
    // One process's frames of the whole study, for --write.
    segrc::Study study;
    segrc::Scene whole;
    if (!writeDir.empty())
    {
      study = segrc::LoadStudy(files);
      whole = segrc::MakeScene(study);
      std::filesystem::create_directories(writeDir);
    }
    for (const Case& c : Cases())
    {
      const segrc::Camera camera = segrc::MakeStandardView(piece.slab.whole, c.view, 200, 160);
      const segrc::DisplayState display = Display(c);
      piece.scene.Tubes().ShowAll();
      if (c.hiddenSubtree > 0)
      {
        piece.scene.Tubes().SetSubtreeVisible(c.hiddenSubtree, false);
      }
      const std::size_t sent = exchange.BytesReduced();
      const segrc::Frame& frame =
        renderer.Render(piece.scene, piece.slab, camera, display, exchange);
      segrc::Frame reference;
      std::string against;
      if (!writeDir.empty())
      {
        whole.Tubes().ShowAll();
        if (c.hiddenSubtree > 0)
        {
          whole.Tubes().SetSubtreeVisible(c.hiddenSubtree, false);
        }
        reference = segrc::Render(whole, { camera, display });
        against = "one process";
        Write(writeDir + "/" + c.name + ".frame", frame);
      }
      else
      {
        if (!Read(compareDir + "/" + c.name + ".frame",
                  reference,
                  frame.object.size(),
                  c.compositing == segrc::Compositing::Alpha))
        {
          throw segrc::Error("no one-rank frame " + compareDir + "/" + c.name +
                             ".frame (run --write first)");
        }
        against = "the one-rank frame";
      }
      const Difference d = Compare(frame, reference, display.window / 255.0);
      const bool bad = d.ids > 0 || d.values > 0 || d.drawn == 0;
      if (rank == 0 || bad)
      {
        std::printf("rank %d of %d, %-34s %6zu drawn pixels; against %s: ids differ at %zu, values "
                    "(alpha: colours) beyond a level at %zu (largest difference %.4g); %zu samples "
                    "here, %.1f "
                    "bytes a pixel reduced\n",
                    rank,
                    ranks,
                    (c.name + ":").c_str(),
                    d.drawn,
                    against.c_str(),
                    d.ids,
                    d.values,
                    d.largest,
                    frame.stats.samples,
                    static_cast<double>(exchange.BytesReduced() - sent) /
                      static_cast<double>(frame.object.size()));
      }
      failed |= bad ? 1 : 0;
    }
    int local = failed;
    controller->AllReduce(&local, &failed, 1, vtkCommunicator::MAX_OP);
  }
  catch (const std::exception& e)
  {
    std::cerr << "segrc_pv_pieces (rank " << rank << "): " << e.what() << "\n";
    failed = 1;
  }
  controller->Finalize();
  return failed;
}
