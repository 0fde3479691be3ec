// segrc_bench_parallel: the plugin's parallel frame, measured per phase under mpirun, and a
// model of larger studies on more ranks made from what was measured.
//
// Each rank reads its slab of the phantom through the plugin's study reader (as pvserver does)
// and renders frames with segrc::PieceRenderer over MPI. Per frame and rank it times the
// z-buffer, the cast, the wait for the slowest rank (a barrier before each reduction), the
// reductions themselves and the rest (composing the frame: the sample depths, the colours),
// and counts the bytes each rank reduces. A row shows the slowest rank's figures (it sets the
// frame's time), the bytes and the memory per rank: the piece's image and labels, the scene's
// spheres, the renderer's buffers and the process's peak resident size.
//
// The model then scales the per-core costs of this run to a 2048^3 study on 8, 32 and 128
// ranks (docs/Benchmarks.md states the assumptions it prints). Speed is never asserted here:
// the ctest entry only runs a small case to keep the program working.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <sys/resource.h>

#include <vtkCommunicator.h>
#include <vtkImageData.h>
#include <vtkMPIController.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include <segrc/Error.h>
#include <segrc/Parallel.h>
#include <segrc/Phantom.h>
#include <segrc/PieceRendering.h>
#include <segrc/StandardViews.h>
#include <segrc/Study.h>

#include "vtkSegmentedRayCastPieces.h"
#include "vtkSegmentedRayCastStudyReader.h"

namespace
{
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Options
{
  std::string dir = "bench-parallel";
  int frames = 3;
  std::vector<int> sizes{ 256, 512 };
  std::vector<int> viewports{ 512, 1024 };
  unsigned threads = 0; // per rank; 0: the machine's cores shared out among the ranks
};

std::vector<int> ParseList(const std::string& text)
{
  std::vector<int> values;
  std::size_t at = 0;
  while (at <= text.size())
  {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    values.push_back(std::stoi(text.substr(at, comma - at)));
    at = comma + 1;
  }
  return values;
}

Options ParseOptions(int argc, char* argv[])
{
  Options o;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (i + 1 >= argc)
    {
      throw std::invalid_argument(a + " needs a value");
    }
    const std::string v = argv[++i];
    if (a == "--dir")
      o.dir = v;
    else if (a == "--frames")
      o.frames = std::max(1, std::stoi(v));
    else if (a == "--sizes")
      o.sizes = ParseList(v);
    else if (a == "--viewports")
      o.viewports = ParseList(v);
    else if (a == "--threads")
      o.threads = static_cast<unsigned>(std::max(1, std::stoi(v)));
    else
      throw std::invalid_argument("unknown option " + a);
  }
  return o;
}

// The plugin's reductions, each preceded by a barrier: the barrier's time is the wait for the
// slowest rank, the reduction's the exchange itself.
class TimedExchange : public segrc::PixelExchange
{
public:
  struct Call
  {
    double waitMs = 0.0;
    double reduceMs = 0.0;
    std::size_t bytes = 0;
  };

  explicit TimedExchange(vtkMultiProcessController* controller)
    : controller_(controller)
    , inner_(controller)
  {
  }
  void AllMin(std::vector<double>& v) override
  {
    Time([&] { inner_.AllMin(v); });
  }
  void AllMax(std::vector<double>& v) override
  {
    Time([&] { inner_.AllMax(v); });
  }
  void AllMin(std::vector<float>& v) override
  {
    Time([&] { inner_.AllMin(v); });
  }
  void AllMax(std::vector<float>& v) override
  {
    Time([&] { inner_.AllMax(v); });
  }
  void AllMin(std::vector<std::uint64_t>& v) override
  {
    Time([&] { inner_.AllMin(v); });
  }
  void AllGather(const std::vector<float>& mine, std::vector<float>& all) override
  {
    Time([&] { inner_.AllGather(mine, all); });
  }
  int Rank() const override { return inner_.Rank(); }
  int Ranks() const override { return inner_.Ranks(); }

  std::vector<Call> calls;

private:
  void Time(const std::function<void()>& reduce)
  {
    Call c;
    const std::size_t before = inner_.BytesReduced();
    auto start = Clock::now();
    controller_->Barrier();
    c.waitMs = MsSince(start);
    start = Clock::now();
    reduce();
    c.reduceMs = MsSince(start);
    c.bytes = inner_.BytesReduced() - before;
    calls.push_back(c);
  }

  vtkMultiProcessController* controller_;
  segrc::pv::ControllerExchange inner_;
};

// One rank's figures for one frame. The samples' reductions are a MIP frame's last two (the
// values, then where they lie); the others belong to the z-buffer.
struct Phases
{
  double frameMs = 0.0, zbufferMs = 0.0, castMs = 0.0, waitMs = 0.0, exchangeMs = 0.0,
         composeMs = 0.0;
  double bytes = 0.0, calls = 0.0, samples = 0.0, spheres = 0.0, footprint = 0.0;
};

Phases Split(const segrc::Frame& frame,
             double frameMs,
             const std::vector<TimedExchange::Call>& calls)
{
  Phases p;
  p.frameMs = frameMs;
  double zbufferExchange = 0.0;
  double castExchange = 0.0;
  for (std::size_t i = 0; i < calls.size(); ++i)
  {
    const double ms = calls[i].waitMs + calls[i].reduceMs;
    (i + 2 >= calls.size() ? castExchange : zbufferExchange) += ms;
    p.waitMs += calls[i].waitMs;
    p.exchangeMs += calls[i].reduceMs;
    p.bytes += static_cast<double>(calls[i].bytes);
  }
  p.calls = static_cast<double>(calls.size());
  p.zbufferMs = std::max(0.0, frame.stats.gatherMs + frame.stats.rasterMs - zbufferExchange);
  p.castMs = std::max(0.0, frame.stats.castMs - castExchange);
  p.composeMs = std::max(0.0, frameMs - p.zbufferMs - p.castMs - p.waitMs - p.exchangeMs);
  p.samples = static_cast<double>(frame.stats.samples);
  p.spheres = static_cast<double>(frame.stats.spheres);
  p.footprint = static_cast<double>(frame.stats.footprintPixels);
  return p;
}

constexpr int kPhaseFields = 11;

std::vector<double> Fields(const Phases& p)
{
  return { p.frameMs, p.zbufferMs, p.castMs,  p.waitMs,  p.exchangeMs, p.composeMs,
           p.bytes,   p.calls,     p.samples, p.spheres, p.footprint };
}

Phases FromFields(const std::vector<double>& f)
{
  Phases p;
  p.frameMs = f[0];
  p.zbufferMs = f[1];
  p.castMs = f[2];
  p.waitMs = f[3];
  p.exchangeMs = f[4];
  p.composeMs = f[5];
  p.bytes = f[6];
  p.calls = f[7];
  p.samples = f[8];
  p.spheres = f[9];
  p.footprint = f[10];
  return p;
}

// Memory a rank holds for the frame, in bytes.
struct Memory
{
  double image = 0.0, labels = 0.0, spheres = 0.0, buffers = 0.0, peakResident = 0.0;
};

double PeakResidentBytes()
{
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) * 1024.0; // Linux reports KiB
}

Memory MemoryOf(const segrc::pv::Piece& piece,
                const segrc::PieceRenderer& renderer,
                const segrc::Frame& f)
{
  Memory m;
  m.image = static_cast<double>(piece.scene.Image().MemoryBytes());
  // The label map is read (the peak holds it) and let go once its boundary voxels are found.
  m.labels = static_cast<double>(piece.scene.LabelGrid().VoxelCount() * sizeof(std::uint16_t));
  m.spheres = static_cast<double>(piece.scene.Boundary().MemoryBytes());
  m.buffers = static_cast<double>(std::max(f.stats.bufferBytes, renderer.MemoryBytes()));
  m.peakResident = PeakResidentBytes();
  return m;
}

// What one case measured: the slowest rank's phases (each phase's maximum over the ranks), the
// mean over the ranks, and the largest memory of any rank.
struct Measured
{
  int size = 0, viewport = 0, ranks = 0;
  std::string mode;
  Phases slowest, mean;
  Memory memory;
  double pixels = 0.0;
  double voxels = 0.0; // of the whole study
};

segrc::pv::Piece ReadPiece(const std::string& folder, vtkMultiProcessController* controller)
{
  const segrc::StudyFiles files = segrc::PhantomFiles(folder);
  vtkNew<vtkSegmentedRayCastStudyReader> reader;
  reader->SetFileName(files.image.c_str());
  reader->SetLabelFileName(files.labels.c_str());
  reader->SetLabelNamesFileName(files.labelDescriptions.c_str());
  reader->SetTubeFileName(files.tubes.c_str());
  reader->UpdatePiece(controller->GetLocalProcessId(), controller->GetNumberOfProcesses(), 0);
  const segrc::pv::Agreement agreed =
    segrc::pv::Agree(segrc::pv::ObjectsFromReader(reader->GetOutput()), true, controller);
  return segrc::pv::PieceFromReader(reader->GetOutput(), reader->GetTubesOutput(), &agreed.objects);
}

segrc::DisplayState BenchDisplay(segrc::RenderMode mode)
{
  segrc::DisplayState d;
  d.mode = mode; // MIP, exact (the default sampling)
  d.labelMarginMm = mode == segrc::RenderMode::Deep ? 3.0 : 0.0;
  d.window = 700.0;
  d.level = 350.0;
  return d;
}

std::vector<double> Reduced(const std::vector<double>& mine, int op, vtkMultiProcessController* c)
{
  std::vector<double> all(mine.size());
  c->AllReduce(mine.data(), all.data(), static_cast<vtkIdType>(mine.size()), op);
  return all;
}

// Renders `frames` frames (after one that warms the buffers up) and keeps the median frame's
// phases, the same frame on every rank.
Measured MeasureCase(const segrc::pv::Piece& piece,
                     segrc::RenderMode mode,
                     int viewport,
                     int frames,
                     vtkMultiProcessController* controller)
{
  TimedExchange exchange(controller);
  segrc::PieceRenderer renderer;
  const segrc::Camera camera =
    segrc::MakeStandardView(piece.slab.whole, segrc::StandardView::Anterior, viewport, viewport);
  const segrc::DisplayState display = BenchDisplay(mode);
  std::vector<std::vector<double>> runs;
  const segrc::Frame* last = nullptr;
  for (int i = 0; i <= frames; ++i)
  {
    exchange.calls.clear();
    controller->Barrier();
    const auto start = Clock::now();
    last = &renderer.Render(piece.scene, piece.slab, camera, display, exchange);
    const Phases p = Split(*last, MsSince(start), exchange.calls);
    if (i > 0)
      runs.push_back(Fields(p));
  }
  // The median by the slowest rank's frame time, so every rank keeps the same frame.
  std::vector<double> slowestFrame(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i)
    slowestFrame[i] = runs[i][0];
  slowestFrame = Reduced(slowestFrame, vtkCommunicator::MAX_OP, controller);
  std::vector<std::size_t> order(runs.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  std::sort(order.begin(),
            order.end(),
            [&](std::size_t a, std::size_t b) { return slowestFrame[a] < slowestFrame[b]; });
  const std::vector<double>& median = runs[order[order.size() / 2]];
  Measured m;
  m.mode = mode == segrc::RenderMode::Deep ? "deep +3mm" : "block";
  m.viewport = viewport;
  m.ranks = controller->GetNumberOfProcesses();
  m.pixels = static_cast<double>(viewport) * viewport;
  m.voxels = static_cast<double>(piece.slab.whole.VoxelCount());
  m.slowest = FromFields(Reduced(median, vtkCommunicator::MAX_OP, controller));
  std::vector<double> sum = Reduced(median, vtkCommunicator::SUM_OP, controller);
  for (double& v : sum)
    v /= m.ranks;
  m.mean = FromFields(sum);
  const Memory mine = MemoryOf(piece, renderer, *last);
  const std::vector<double> most =
    Reduced({ mine.image, mine.labels, mine.spheres, mine.buffers, mine.peakResident },
            vtkCommunicator::MAX_OP,
            controller);
  m.memory = { most[0], most[1], most[2], most[3], most[4] };
  return m;
}

constexpr double kMiB = 1048576.0;

// The benchmarks' phantom sizes: 256x256x100 (the default) and 512x512x108 (the large one);
// other sizes keep the default's slab proportion.
glm::ivec3 PhantomDims(int size)
{
  return { size, size, size == 512 ? 108 : std::max(8, size * 100 / 256) };
}

void PrintHeader(int ranks, unsigned threads)
{
  std::printf("segrc_bench_parallel: %d rank(s), %u thread(s) a rank, %u hardware threads\n"
              "(ms: the slowest rank's phases, median frame; wait: at the barrier before each "
              "reduction, i.e. the ranks' imbalance; bytes: what each rank reduces a frame; MiB: "
              "the largest rank's)\n",
              ranks,
              threads,
              std::thread::hardware_concurrency());
  std::printf("%-5s %5s %-9s %5s | %8s %7s %7s %6s %8s %7s | %9s %6s | %7s %7s %7s %7s %8s\n",
              "size",
              "view",
              "mode",
              "ranks",
              "frame",
              "zbuf",
              "cast",
              "wait",
              "exchange",
              "compose",
              "MB/frame",
              "B/px",
              "image",
              "labels",
              "spheres",
              "buffers",
              "peak RSS");
}

void PrintRow(const Measured& m)
{
  const Phases& s = m.slowest;
  std::printf("%-5d %5d %-9s %5d | %8.1f %7.1f %7.1f %6.1f %8.1f %7.1f | %9.1f %6.1f | %7.1f "
              "%7.1f %7.1f %7.1f %8.1f\n",
              m.size,
              m.viewport,
              m.mode.c_str(),
              m.ranks,
              s.frameMs,
              s.zbufferMs,
              s.castMs,
              s.waitMs,
              s.exchangeMs,
              s.composeMs,
              m.mean.bytes / 1e6,
              m.mean.bytes / m.pixels,
              m.memory.image / kMiB,
              m.memory.labels / kMiB,
              m.memory.spheres / kMiB,
              m.memory.buffers / kMiB,
              m.memory.peakResident / kMiB);
}

// ---- The model ---------------------------------------------------------------------------
// Per-core costs from this run's largest deep case, scaled to a 2048^3 study: the same anatomy
// sampled isotropically finer (each axis by s = cbrt(2048^3 / voxels measured)), so a ray holds
// s times the samples, the objects' surfaces s^2 times the boundary voxels (each s times smaller
// on the screen, so the z-buffer's pixel work stays), and the viewport the same. One rank a core.

struct Network
{
  const char* name;
  double bytesPerSecond; // each link, each way
  double latencySeconds; // a message's start-up
};

constexpr Network kNetworks[] = { { "InfiniBand HDR 100 Gb/s", 12.0e9, 2.0e-6 },
                                  { "10 Gb Ethernet", 1.1e9, 25.0e-6 } };

struct Costs
{
  double nsPerSample = 0.0;          // cast, a core
  double nsPerSphere = 0.0;          // z-buffer, a core
  double nsPerFootprint = 0.0;       // z-buffer, a core, each pixel a sphere covers
  double nsPerPixel = 0.0;           // composing, every rank the whole frame
  double bytesPerPixel = 0.0;        // reduced by each rank
  double calls = 0.0;                // reductions a frame
  double reduceBytesPerSecond = 0.0; // a rank's own reduction (measured; on one rank a copy)
  double sphereBytes = 0.0;          // the scene's per boundary sphere
  double bufferBytesPerPixel = 0.0;
};

// z-buffer ms x threads = a spheres + b footprint, least squares over the deep cases.
void FitZBuffer(const std::vector<Measured>& deep, unsigned threads, Costs& c)
{
  double ss = 0, sf = 0, ff = 0, sz = 0, fz = 0;
  for (const Measured& m : deep)
  {
    const double z = m.mean.zbufferMs * 1e6 * threads;
    ss += m.mean.spheres * m.mean.spheres;
    sf += m.mean.spheres * m.mean.footprint;
    ff += m.mean.footprint * m.mean.footprint;
    sz += m.mean.spheres * z;
    fz += m.mean.footprint * z;
  }
  const double det = ss * ff - sf * sf;
  if (deep.size() >= 2 && det > 1e-9 * ss * ff)
  {
    c.nsPerSphere = std::max(0.0, (sz * ff - fz * sf) / det);
    c.nsPerFootprint = std::max(0.0, (ss * fz - sf * sz) / det);
  }
  if (c.nsPerSphere == 0.0 && c.nsPerFootprint == 0.0 && ss > 0.0)
  {
    c.nsPerSphere = sz / ss; // one case: all of it per sphere
  }
}

Costs CostsOf(const std::vector<Measured>& measured, const Measured& ref, unsigned threads)
{
  Costs c;
  std::vector<Measured> deep;
  for (const Measured& m : measured)
    if (m.mode != "block")
      deep.push_back(m);
  FitZBuffer(deep, threads, c);
  c.nsPerSample = ref.mean.castMs * 1e6 * threads / std::max(1.0, ref.mean.samples);
  c.nsPerPixel = ref.slowest.composeMs * 1e6 / ref.pixels;
  c.bytesPerPixel = ref.mean.bytes / ref.pixels;
  c.calls = ref.mean.calls;
  c.reduceBytesPerSecond = ref.mean.bytes / std::max(1e-6, ref.mean.exchangeMs * 1e-3);
  // The scene's boundary lists per sphere, plus the renderer's own copy of each drawn sphere;
  // the rest of the renderer's memory is per pixel.
  const double drawn = std::max(1.0, ref.slowest.spheres);
  const double sphereCopies = drawn * static_cast<double>(sizeof(segrc::Sphere));
  c.sphereBytes = (ref.memory.spheres + sphereCopies) / drawn;
  c.bufferBytesPerPixel = std::max(0.0, ref.memory.buffers - sphereCopies) / ref.pixels;
  return c;
}

struct Predicted
{
  double zbufferMs, castMs, composeMs, exchangeMs, memoryBytes;
  double FrameMs() const { return zbufferMs + castMs + composeMs + exchangeMs; }
};

// A ring all-reduce: 2 messages a call, 2 (R-1)/R of the bytes over each link, and the
// rank's own reduction of (R-1)/R of them.
double ExchangeMs(const Costs& c, double pixels, int ranks, const Network& n)
{
  if (ranks < 2)
    return 0.0;
  const double bytes = c.bytesPerPixel * pixels;
  const double share = (ranks - 1.0) / ranks;
  return 1e3 * (c.calls * 2.0 * (ranks - 1) * n.latencySeconds +
                2.0 * share * bytes / n.bytesPerSecond + share * bytes / c.reduceBytesPerSecond);
}

Predicted Predict(const Costs& c, const Measured& ref, double scale, int ranks, const Network& n)
{
  const double refRanks = ref.ranks;
  const double samples = ref.mean.samples * refRanks * scale;
  const double spheres = ref.mean.spheres * refRanks * scale * scale;
  const double footprint = std::max(ref.mean.footprint * refRanks, spheres);
  const double slices = 2048.0 / ranks + 2.0; // owned plus a ghost each side
  Predicted p;
  p.castMs = c.nsPerSample * samples / ranks * 1e-6;
  p.zbufferMs = (c.nsPerSphere * spheres + c.nsPerFootprint * footprint) / ranks * 1e-6;
  p.composeMs = c.nsPerPixel * ref.pixels * 1e-6;
  p.exchangeMs = ExchangeMs(c, ref.pixels, ranks, n);
  p.memoryBytes = 4.0 * slices * 2048.0 * 2048.0 + c.sphereBytes * spheres / ranks +
                  c.bufferBytesPerPixel * ref.pixels;
  return p;
}

void PrintCosts(const Costs& c, const Measured& ref, double scale)
{
  std::printf(
    "\nmodel: a 2048^3 int16 study with labels, %dx%d viewport, deep MIP +3mm; one rank a "
    "core; per-core costs from this run's %d phantom at %d^2 (%d rank(s)), scaled by "
    "s = %.2f per axis\n",
    ref.viewport,
    ref.viewport,
    ref.size,
    ref.viewport,
    ref.ranks,
    scale);
  std::printf("  measured: %.2f ns a sample, %.1f ns a sphere + %.2f ns a covered pixel "
              "(z-buffer), %.1f ns a pixel composed, %.1f bytes a pixel in %.0f reductions, a "
              "rank's reduction at %.2f GB/s, %.0f bytes a sphere, %.1f bytes a pixel of buffers\n",
              c.nsPerSample,
              c.nsPerSphere,
              c.nsPerFootprint,
              c.nsPerPixel,
              c.bytesPerPixel,
              c.calls,
              c.reduceBytesPerSecond / 1e9,
              c.sphereBytes,
              c.bufferBytesPerPixel);
}

// The rank count from which the exchange costs more than the z-buffer and the cast together.
int ExchangeDominatesFrom(const Costs& c, const Measured& ref, double scale, const Network& n)
{
  for (int r = 2; r <= 1 << 20; r *= 2)
  {
    const Predicted p = Predict(c, ref, scale, r, n);
    if (p.exchangeMs > p.zbufferMs + p.castMs)
      return r;
  }
  return 0;
}

void PrintModel(const std::vector<Measured>& measured, unsigned threads)
{
  const Measured* ref = nullptr;
  for (const Measured& m : measured)
    if (m.mode != "block" && (!ref || m.size * 1e6 + m.viewport > ref->size * 1e6 + ref->viewport))
      ref = &m;
  if (!ref)
    return;
  const double scale = std::cbrt(std::pow(2048.0, 3) / ref->voxels);
  const Costs c = CostsOf(measured, *ref, threads);
  PrintCosts(c, *ref, scale);
  std::printf("  %-24s %5s | %9s %8s %8s %8s %9s | %9s %14s\n",
              "network",
              "ranks",
              "frame ms",
              "zbuf",
              "cast",
              "compose",
              "exchange",
              "exchange%",
              "GiB a rank");
  for (const Network& n : kNetworks)
  {
    for (const int r : { 8, 32, 128 })
    {
      const Predicted p = Predict(c, *ref, scale, r, n);
      std::printf("  %-24s %5d | %9.1f %8.1f %8.1f %8.1f %9.1f | %8.0f%% %14.2f\n",
                  n.name,
                  r,
                  p.FrameMs(),
                  p.zbufferMs,
                  p.castMs,
                  p.composeMs,
                  p.exchangeMs,
                  100.0 * p.exchangeMs / p.FrameMs(),
                  p.memoryBytes / (kMiB * 1024.0));
    }
    std::printf("  %-24s exchange > z-buffer + cast from %d ranks\n",
                n.name,
                ExchangeDominatesFrom(c, *ref, scale, n));
  }
}
} // namespace

int main(int argc, char* argv[])
{
  vtkNew<vtkMPIController> controller;
  controller->Initialize(&argc, &argv);
  vtkMultiProcessController::SetGlobalController(controller);
  const int rank = controller->GetLocalProcessId();
  const int ranks = controller->GetNumberOfProcesses();
  int failed = 0;
  try
  {
    Options options = ParseOptions(argc, argv);
    if (options.threads == 0)
    {
      options.threads =
        std::max(1u, std::thread::hardware_concurrency() / static_cast<unsigned>(ranks));
    }
    segrc::SetThreadCount(options.threads);
    if (rank == 0)
      PrintHeader(ranks, options.threads);
    std::vector<Measured> measured;
    for (const int size : options.sizes)
    {
      const std::string folder = options.dir + "/phantom-" + std::to_string(size);
      if (rank == 0 && !std::filesystem::exists(folder + "/phantom-image.mha"))
      {
        segrc::WritePhantom(segrc::MakePhantom(PhantomDims(size)), folder);
      }
      controller->Barrier();
      const segrc::pv::Piece piece = ReadPiece(folder, controller);
      for (const int viewport : options.viewports)
      {
        for (const segrc::RenderMode mode : { segrc::RenderMode::Deep, segrc::RenderMode::Block })
        {
          Measured m = MeasureCase(piece, mode, viewport, options.frames, controller);
          m.size = size;
          if (rank == 0)
            PrintRow(m);
          measured.push_back(m);
        }
      }
    }
    if (rank == 0)
      PrintModel(measured, options.threads);
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "segrc_bench_parallel (rank %d): %s\n", rank, e.what());
    failed = 1;
  }
  int any = 0;
  controller->AllReduce(&failed, &any, 1, vtkCommunicator::MAX_OP);
  controller->Finalize();
  return any;
}
