// The mapper's frame budget in a real VTK window (offscreen, Mesa under Xvfb): the image sample
// distance k it takes from the allocated render time, the grid frames it casts at k > 1, still
// frames, picks and opaque surfaces at any k, thread counts, VTK's interactor, and the ranks'
// agreement on k. No test times anything: a tiny allocation (a million frames a second) stands
// for a frame that cannot meet its budget, the still rate for one at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkPlaneSource.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>

#include "BoundaryVoxels.h"
#include "Parallel.h"
#include "PieceRendering.h"
#include "vtkSegmentedRayCastConversions.h"
#include "vtkSegmentedRayCastMapper.h"

using namespace segrc;

namespace
{
// Not square, and not a multiple of the distances used: the grid's rounding is exercised.
constexpr int kWidth = 150;
constexpr int kHeight = 100;
constexpr double kMoving = 1e6; // frames a second that no frame can meet
constexpr double kStill = 0.0001;

// A 41^3 grid of 1 mm voxels centred on the origin, intensity 100 + 3x + 2y, with three balls
// (labels 1, 2, 3) at different depths, so that picks and edges tell objects apart.
struct Balls
{
  Volume image;
  LabelMap labels;
  Scene scene;
};

std::unique_ptr<Balls> MakeBalls()
{
  auto t = std::make_unique<Balls>();
  Grid g;
  g.dims = { 41, 41, 41 };
  g.origin = { -20, -20, -20 };
  const glm::dvec3 centre[3] = { { -9, 2, 4 }, { 8, -5, -6 }, { 4, 11, 9 } };
  const double radius[3] = { 7.5, 8.0, 5.0 };
  auto values = std::make_shared<std::vector<std::int16_t>>(g.VoxelCount());
  auto labels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount());
  for (int k = 0; k < 41; ++k)
    for (int j = 0; j < 41; ++j)
      for (int i = 0; i < 41; ++i)
      {
        const glm::dvec3 p = g.WorldFromIndex({ i, j, k });
        const std::size_t v = g.LinearIndex(i, j, k);
        (*values)[v] = static_cast<std::int16_t>(100 + 3 * p.x + 2 * p.y);
        for (std::uint16_t b = 0; b < 3; ++b)
          if (glm::length(p - centre[b]) <= radius[b])
            (*labels)[v] = static_cast<std::uint16_t>(b + 1);
      }
  t->image = Volume::FromVector(g, values);
  t->labels = LabelMap::FromVector(g, labels);
  t->labels.DiscoverObjects({ { 1, "left", { 1.0f, 0.3f, 0.3f, 1.0f } },
                              { 2, "right", { 0.3f, 1.0f, 0.3f, 0.8f } },
                              { 3, "top", { 0.3f, 0.3f, 1.0f, 1.0f } } });
  t->scene = Scene(t->image);
  t->scene.SetLabels(t->labels, ExtractBoundaryVoxels(t->labels));
  return t;
}

DisplayState DeepMip()
{
  DisplayState d;
  d.window = 200;
  d.level = 100;
  d.mode = RenderMode::Deep;
  return d;
}

// The displays the grid must render as the core does: deep MIP, depth-cued MIP, superficial
// alpha compositing.
std::vector<DisplayState> Displays()
{
  DisplayState cued = DeepMip();
  cued.depthCue = true;
  DisplayState alpha = DeepMip();
  alpha.mode = RenderMode::Superficial;
  alpha.compositing = Compositing::Alpha;
  alpha.labelMarginMm = 1.5;
  return { DeepMip(), cued, alpha };
}

struct View
{
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkSegmentedRayCastMapper> mapper;
  vtkNew<vtkVolume> volume;
  const Scene& scene;

  explicit View(const Scene& s)
    : scene(s)
  {
    window->SetOffScreenRendering(1);
    window->SetMultiSamples(0);
    window->SetSize(kWidth, kHeight);
    window->AddRenderer(renderer);
    renderer->SetBackground(0, 0, 0);
    mapper->SetScene(&scene);
    mapper->SetDisplayState(DeepMip());
    volume->SetMapper(mapper);
    renderer->AddVolume(volume);
    vtkCamera* c = renderer->GetActiveCamera();
    c->SetPosition(30, 25, 85);
    c->SetFocalPoint(0, 0, 0);
    c->SetViewUp(0, 1, 0);
    c->SetViewAngle(30);
    c->SetClippingRange(40, 160);
  }

  // Renders at a rate; returns the k the mapper used.
  float Render(double rate)
  {
    window->SetDesiredUpdateRate(rate);
    window->Render();
    return mapper->GetImageSampleDistance();
  }
  int GridWidth() { return mapper->GetLastGridSize()[0]; }
  int GridHeight() { return mapper->GetLastGridSize()[1]; }
  Camera ViewCamera(int width, int height)
  {
    return CameraFromVtk(renderer->GetActiveCamera(), width, height);
  }
  // The core's frame through this view's camera on a width x height grid; `moving`, as the
  // mapper renders a moving frame: its coarse spheres in deep mode (CoarseSpheresWhileMoving)
  // and, with its budget on, stepped rays at the interactive step (InteractiveSampleDistance,
  // 0 for twice the still step), exact ones included.
  Frame Core(int width, int height, const std::vector<float>* opaque = nullptr, bool moving = false)
  {
    FrameRenderer core;
    core.SetCoarseSpheres(moving && mapper->GetCoarseSpheresWhileMoving());
    return core.Render(scene, ViewCamera(width, height), Shown(moving), opaque);
  }
  DisplayState Shown(bool moving)
  {
    DisplayState display = mapper->GetDisplayState();
    if (moving && mapper->GetAutoAdjustSampleDistances())
    {
      const double still =
        display.sampleStepMm > 0.0 ? display.sampleStepMm : DefaultSampleStep(scene.Image());
      const float set = mapper->GetInteractiveSampleDistance();
      display.sampleStepMm = set > 0.0f ? set : 2.0 * still;
      display.sampling = Sampling::Step;
    }
    return display;
  }
  // RGB of the window, bottom row first.
  std::vector<unsigned char> Pixels()
  {
    vtkNew<vtkUnsignedCharArray> rgb;
    window->GetPixelData(0, 0, kWidth - 1, kHeight - 1, 0, rgb);
    return std::vector<unsigned char>(rgb->GetPointer(0),
                                      rgb->GetPointer(0) + 3 * kWidth * kHeight);
  }
};

template<typename T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b)
{
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Every buffer of the frame, bit for bit.
void ExpectSameFrame(const Frame& got, const Frame& want, const char* what)
{
  ASSERT_EQ(got.width, want.width) << what;
  ASSERT_EQ(got.height, want.height) << what;
  EXPECT_TRUE(SameBits(got.value, want.value)) << what;
  EXPECT_TRUE(SameBits(got.rgba, want.rgba)) << what;
  EXPECT_TRUE(SameBits(got.viewDepth, want.viewDepth)) << what;
  EXPECT_TRUE(SameBits(got.sampleDepth, want.sampleDepth)) << what;
  EXPECT_TRUE(SameBits(got.object, want.object)) << what;
  EXPECT_TRUE(SameBits(got.point, want.point)) << what;
  EXPECT_EQ(got.depthCued, want.depthCued) << what;
}

std::size_t Drawn(const Frame& f)
{
  std::size_t n = 0;
  for (const std::int32_t o : f.object)
    n += o >= 0 ? 1 : 0;
  return n;
}

// The grid cell a viewport pixel shows: the one its centre falls in.
int Cell(int x, int n, int gridN)
{
  return static_cast<int>(std::floor((x + 0.5) * gridN / n));
}

// Each window pixel shows its grid pixel's colour over the black background.
void ExpectStretched(View& view, const Frame& grid, const char* what)
{
  const std::vector<unsigned char> rgb = view.Pixels();
  const std::vector<std::uint8_t> colours = ToRgba8(
    grid, view.scene, view.mapper->GetDisplayState().window, view.mapper->GetDisplayState().level);
  int worst = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
    {
      const std::size_t cell =
        grid.Index(Cell(x, kWidth, grid.width), Cell(y, kHeight, grid.height));
      for (int c = 0; c < 3; ++c)
        worst = std::max(
          worst,
          std::abs(int(rgb[3 * (std::size_t(y) * kWidth + x) + c]) - int(colours[4 * cell + c])));
    }
  EXPECT_LE(worst, 1) << what;
}
} // namespace

TEST(FrameBudget, ATinyAllocationCastsACoarseGridThatIsTheCoresFrameAtThatSize)
{
  auto t = MakeBalls();
  View view(t->scene);
  view.mapper->SetMaximumImageSampleDistance(3.0f);
  view.Render(kStill);
  for (const DisplayState& d : Displays())
  {
    view.mapper->SetDisplayState(d);
    const float k = view.Render(kMoving);
    // Measured, the frame cannot meet a microsecond: the coarsest grid allowed.
    EXPECT_FLOAT_EQ(k, 3.0f);
    EXPECT_EQ(view.GridWidth(), 50);
    EXPECT_EQ(view.GridHeight(), 33);
    const Frame core = view.Core(50, 33, nullptr, true);
    EXPECT_GT(Drawn(core), 200u);
    ExpectSameFrame(view.mapper->GetLastFrame(), core, "a grid frame");
    ExpectStretched(view, core, "a grid frame in the window");
    EXPECT_EQ(view.mapper->GetLastCamera().width, 50);
    EXPECT_EQ(view.mapper->GetLastViewportCamera().width, kWidth);
  }
}

TEST(FrameBudget, AStillFrameIsTheCoresFullFrameBitForBit)
{
  auto t = MakeBalls();
  View view(t->scene);
  for (const DisplayState& d : Displays())
  {
    view.mapper->SetDisplayState(d);
    view.Render(kMoving);
    EXPECT_GT(view.Render(kMoving), 1.0f);
    // At rest the allocation is huge: every pixel, the core's own frame.
    EXPECT_FLOAT_EQ(view.Render(kStill), 1.0f);
    EXPECT_EQ(view.GridWidth(), kWidth);
    EXPECT_EQ(view.GridHeight(), kHeight);
    const Frame core = view.Core(kWidth, kHeight);
    ExpectSameFrame(view.mapper->GetLastFrame(), core, "a still frame");
    ExpectStretched(view, core, "a still frame in the window");
  }
}

TEST(FrameBudget, MovingDeepFramesDrawCellsAndStillFramesTheVoxels)
{
  auto t = MakeBalls();
  View view(t->scene);
  view.mapper->AutoAdjustSampleDistancesOff();
  view.mapper->SetImageSampleDistance(2.0f);
  EXPECT_TRUE(view.mapper->GetCoarseSpheresWhileMoving());
  view.Render(kMoving);
  const Frame moving = view.mapper->GetLastFrame();
  ExpectSameFrame(moving, view.Core(75, 50, nullptr, true), "a moving frame");
  view.Render(kStill);
  const Frame still = view.mapper->GetLastFrame();
  ExpectSameFrame(still, view.Core(75, 50), "a still frame at the same k");
  EXPECT_LT(2 * moving.stats.spheres, still.stats.spheres);
  // Off, moving frames draw the voxels too.
  view.mapper->CoarseSpheresWhileMovingOff();
  view.Render(kMoving);
  ExpectSameFrame(view.mapper->GetLastFrame(), view.Core(75, 50), "moving, cells off");
}

TEST(FrameBudget, MovingRaysTakeTheInteractiveStepAndStillRaysTheirOwn)
{
  auto t = MakeBalls();
  View view(t->scene);
  EXPECT_FLOAT_EQ(view.mapper->GetInteractiveSampleDistance(), 0.0f); // twice the still step
  view.mapper->CoarseSpheresWhileMovingOff(); // the same spans moving and still
  DisplayState stepped = DeepMip();
  stepped.sampling = Sampling::Step;
  stepped.sampleStepMm = 0.5;
  DisplayState alpha = Displays()[2];
  alpha.sampleStepMm = 0.5;
  for (const DisplayState& d : { stepped, alpha })
  {
    view.mapper->SetDisplayState(d);
    view.mapper->SetInteractiveSampleDistance(0.0f);
    view.Render(kStill);
    const std::size_t stillSamples = view.mapper->GetLastFrame().stats.samples;
    view.mapper->SetMaximumImageSampleDistance(1.0f);
    view.Render(kMoving);
    const Frame moving = view.mapper->GetLastFrame();
    ExpectSameFrame(moving, view.Core(kWidth, kHeight, nullptr, true), "a moving frame, 1 mm");
    // The same rays at twice the step take about half the samples.
    EXPECT_LT(moving.stats.samples, 0.6 * static_cast<double>(stillSamples));
    EXPECT_GT(moving.stats.samples, 0.4 * static_cast<double>(stillSamples));
    view.mapper->SetInteractiveSampleDistance(1.5f);
    view.Render(kMoving);
    ExpectSameFrame(view.mapper->GetLastFrame(),
                    view.Core(kWidth, kHeight, nullptr, true),
                    "a moving frame, 1.5 mm");
    // At rest the still step again: the core's full frame.
    view.Render(kStill);
    ExpectSameFrame(view.mapper->GetLastFrame(), view.Core(kWidth, kHeight), "a still frame");
    view.mapper->SetMaximumImageSampleDistance(10.0f);
  }
  // Exact MIP is stepped while moving, at twice the default step, and exact again at rest.
  view.mapper->SetDisplayState(DeepMip());
  view.mapper->SetInteractiveSampleDistance(0.0f);
  view.mapper->SetMaximumImageSampleDistance(1.0f);
  view.Render(kMoving);
  const Frame exactMoving = view.mapper->GetLastFrame();
  EXPECT_EQ(view.Shown(true).sampling, Sampling::Step);
  EXPECT_DOUBLE_EQ(view.Shown(true).sampleStepMm, 2.0 * DefaultSampleStep(t->image));
  ExpectSameFrame(exactMoving, view.Core(kWidth, kHeight, nullptr, true), "exact, moving");
  view.Render(kStill);
  ExpectSameFrame(view.mapper->GetLastFrame(), view.Core(kWidth, kHeight), "exact, still");
  EXPECT_FALSE(SameBits(exactMoving.value, view.mapper->GetLastFrame().value));
  // With the budget off the step is the display's at any rate, as in VTK.
  view.mapper->SetDisplayState(stepped);
  view.mapper->AutoAdjustSampleDistancesOff();
  view.mapper->SetImageSampleDistance(1.0f);
  view.Render(kMoving);
  ExpectSameFrame(view.mapper->GetLastFrame(), view.Core(kWidth, kHeight), "budget off, moving");
  view.mapper->SetInteractiveSampleDistance(-2.0f);
  EXPECT_FLOAT_EQ(view.mapper->GetInteractiveSampleDistance(), 0.0f);
}

TEST(FrameBudget, AFixedSampleDistanceIsUsedAsSetAtAnyRate)
{
  auto t = MakeBalls();
  View view(t->scene);
  view.mapper->AutoAdjustSampleDistancesOff();
  struct Case
  {
    float k;
    int width, height;
  };
  for (const Case c : { Case{ 2.0f, 75, 50 }, Case{ 2.5f, 60, 40 }, Case{ 1.0f, kWidth, kHeight } })
  {
    view.mapper->SetImageSampleDistance(c.k);
    for (const double rate : { kMoving, kStill })
    {
      EXPECT_FLOAT_EQ(view.Render(rate), c.k);
      EXPECT_EQ(view.GridWidth(), c.width);
      EXPECT_EQ(view.GridHeight(), c.height);
    }
    ExpectSameFrame(view.mapper->GetLastFrame(), view.Core(c.width, c.height), "a set k");
  }
}

TEST(FrameBudget, TheChosenDistanceStaysInItsRange)
{
  auto t = MakeBalls();
  View view(t->scene);
  EXPECT_TRUE(view.mapper->GetAutoAdjustSampleDistances());
  EXPECT_FLOAT_EQ(view.mapper->GetMinimumImageSampleDistance(), 1.0f); // VTK's defaults
  EXPECT_FLOAT_EQ(view.mapper->GetMaximumImageSampleDistance(), 10.0f);
  view.Render(kMoving);
  EXPECT_FLOAT_EQ(view.Render(kMoving), 10.0f);
  EXPECT_EQ(view.GridWidth(), 15);
  view.mapper->SetMaximumImageSampleDistance(4.0f);
  EXPECT_FLOAT_EQ(view.Render(kMoving), 4.0f);
  // The minimum holds at rest too, as in VTK.
  view.mapper->SetMinimumImageSampleDistance(3.0f);
  EXPECT_FLOAT_EQ(view.Render(kStill), 3.0f);
  // A minimum above the maximum wins.
  view.mapper->SetMinimumImageSampleDistance(5.0f);
  EXPECT_FLOAT_EQ(view.Render(kMoving), 5.0f);
  view.mapper->SetMinimumImageSampleDistance(0.25f); // no finer than one ray per pixel
  EXPECT_FLOAT_EQ(view.mapper->GetMinimumImageSampleDistance(), 1.0f);
  EXPECT_FLOAT_EQ(view.Render(kStill), 1.0f);
}

TEST(FrameBudget, PicksAtAnyDistanceWhatTheFullFrameHoldsThere)
{
  auto t = MakeBalls();
  View view(t->scene);
  view.mapper->AutoAdjustSampleDistancesOff();
  view.mapper->SetImageSampleDistance(3.0f);
  view.Render(kMoving);
  const Frame grid = view.mapper->GetLastFrame();
  const Frame full = view.Core(kWidth, kHeight);
  const Camera camera = view.ViewCamera(kWidth, kHeight);
  std::size_t hits = 0;
  std::size_t unlikeTheGrid = 0; // pixels whose grid pixel holds another object
  auto checkAll = [&]
  {
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
      {
        const PickResult got = view.mapper->PickDisplay(x, y);
        const PickResult want = Pick(full, camera, x, y);
        ASSERT_EQ(got.hit, want.hit) << x << "," << y;
        EXPECT_EQ(got.object, want.object) << x << "," << y;
        EXPECT_EQ(got.point, want.point) << x << "," << y;
        EXPECT_EQ(got.world, want.world) << x << "," << y;
        hits += got.hit ? 1 : 0;
        const std::int32_t shown =
          grid.object[grid.Index(Cell(x, kWidth, grid.width), Cell(y, kHeight, grid.height))];
        unlikeTheGrid += shown != want.object ? 1 : 0;
      }
  };
  checkAll();
  EXPECT_GT(hits, 1000u);
  EXPECT_GT(unlikeTheGrid, 20u); // so a pick from the grid would have been wrong there
  // A still frame, then a coarse one with the same camera and state: picks read the kept one.
  view.mapper->SetImageSampleDistance(1.0f);
  view.Render(kStill);
  view.mapper->SetImageSampleDistance(3.0f);
  view.Render(kMoving);
  checkAll();
}

TEST(FrameBudget, ComposesWithSurfacesAtAnyDistance)
{
  auto t = MakeBalls();
  View view(t->scene);
  // An opaque plane through the balls on the left (its edge off the grid's lines) and one
  // behind them on the right.
  auto quad = [](double x0, double x1, double z)
  {
    vtkNew<vtkPlaneSource> plane;
    plane->SetOrigin(x0, -30, z);
    plane->SetPoint1(x1, -30, z);
    plane->SetPoint2(x0, 30, z);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(plane->GetOutputPort());
    vtkSmartPointer<vtkActor> actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(0.2, 0.6, 0.9);
    actor->GetProperty()->LightingOff();
    return actor;
  };
  view.renderer->AddActor(quad(-30, 1.3, 3.0));
  view.renderer->AddActor(quad(1.3, 30, -25.0));
  view.mapper->AutoAdjustSampleDistancesOff();
  for (const float k : { 2.0f, 1.0f })
  {
    view.mapper->SetImageSampleDistance(k);
    view.Render(kMoving);
    // The window's depth after the frame is the planes' (the frame writes no depth): per grid
    // pixel the nearest over the viewport pixels that show it.
    std::vector<float> z(static_cast<std::size_t>(kWidth) * kHeight);
    ASSERT_TRUE(view.window->GetZbufferData(0, 0, kWidth - 1, kHeight - 1, z.data()));
    std::vector<float> depth;
    ViewDepthFromZBuffer(view.ViewCamera(kWidth, kHeight), z.data(), z.size(), depth);
    const int gw = view.GridWidth();
    const int gh = view.GridHeight();
    std::vector<float> nearest(static_cast<std::size_t>(gw) * gh, INFINITY);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
      {
        float& cell =
          nearest[static_cast<std::size_t>(Cell(y, kHeight, gh)) * gw + Cell(x, kWidth, gw)];
        cell = std::min(cell, depth[static_cast<std::size_t>(y) * kWidth + x]);
      }
    // (The mapper reads only the grid rectangle the balls can cover: outside it no ray exists,
    // so the depth there changes nothing.)
    const Frame core = view.Core(gw, gh, &nearest, true);
    ExpectSameFrame(view.mapper->GetLastFrame(), core, "composed with planes");
    const Frame free = view.Core(gw, gh, nullptr, true);
    EXPECT_LT(Drawn(core), Drawn(free)); // the planes cut the balls
  }
}

TEST(FrameBudget, GridFramesAreTheSameOnAnyThreadCount)
{
  auto t = MakeBalls();
  View view(t->scene);
  view.mapper->AutoAdjustSampleDistancesOff();
  for (const float k : { 2.0f, 2.5f, 1.0f })
  {
    view.mapper->SetImageSampleDistance(k);
    for (const DisplayState& d : Displays())
    {
      view.mapper->SetDisplayState(d);
      std::unique_ptr<Frame> first;
      for (const unsigned threads : { 1u, 2u, 5u })
      {
        SetThreadCount(threads);
        view.Render(kMoving);
        if (!first)
          first = std::make_unique<Frame>(view.mapper->GetLastFrame());
        else
          ExpectSameFrame(view.mapper->GetLastFrame(), *first, "another thread count");
      }
    }
  }
  SetThreadCount(0);
}

// VTK's interactor drives the rates: a drag rotates at the interactive rate (here one no frame
// meets, so the frames are coarse on any machine) and letting go renders the still frame.
TEST(FrameBudget, RotatingThroughTheInteractorIsCoarseAndLettingGoIsStill)
{
  auto t = MakeBalls();
  View view(t->scene);
  vtkNew<vtkRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor->SetRenderWindow(view.window);
  interactor->SetInteractorStyle(style);
  interactor->SetDesiredUpdateRate(kMoving);
  interactor->Initialize();
  std::vector<int> widths;
  view.window->Render();
  auto send = [&](unsigned long event, int x, int y)
  {
    interactor->SetEventInformation(x, y);
    interactor->InvokeEvent(event);
  };
  send(vtkCommand::MouseMoveEvent, kWidth / 2, kHeight / 2);
  send(vtkCommand::LeftButtonPressEvent, kWidth / 2, kHeight / 2);
  for (int step = 1; step <= 4; ++step)
  {
    send(vtkCommand::MouseMoveEvent, kWidth / 2 + 5 * step, kHeight / 2);
    widths.push_back(view.GridWidth());
  }
  send(vtkCommand::LeftButtonReleaseEvent, kWidth / 2 + 20, kHeight / 2);
  for (const int w : widths)
    EXPECT_LT(w, kWidth) << "a frame while moving";
  EXPECT_EQ(view.GridWidth(), kWidth); // the still frame after the release
  ExpectSameFrame(view.mapper->GetLastFrame(), view.Core(kWidth, kHeight), "released");
  EXPECT_EQ(view.window->GetDesiredUpdateRate(), interactor->GetStillUpdateRate());
}

namespace
{
// One rank of a split study, with a second rank that is only seen through the exchange: it
// asks for an image sample distance of `other`, moving or not (the budget's reduction of the
// frame's k and moving flag, its only two-element one), and adds nothing to the pixels'
// reductions.
class OtherRank : public PixelExchange
{
public:
  double other = 1.0;
  bool otherMoving = false;
  void AllMin(std::vector<double>&) override {}
  void AllMax(std::vector<double>& values) override
  {
    if (values.size() == 2)
    {
      values[0] = std::max(values[0], other);
      values[1] = std::max(values[1], otherMoving ? 1.0 : 0.0);
    }
  }
  void AllMin(std::vector<float>&) override {}
  void AllMax(std::vector<float>&) override {}
  void AllMin(std::vector<std::uint64_t>&) override {}
  void AllGather(const std::vector<float>& mine, std::vector<float>& all) override { all = mine; }
  int Rank() const override { return 0; }
  int Ranks() const override { return 1; }
};
} // namespace

TEST(FrameBudget, RanksCastTheLargestDistanceAnyOfThemChose)
{
  auto t = MakeBalls();
  const Slab slab = Slab::Split(t->image.GetGrid(), 0, 1);
  const Scene piece = MakePieceScene(
    slab, PieceOf(t->image, slab), PieceOf(t->labels, slab), t->labels.Objects(), VesselTree());
  View view(piece);
  OtherRank exchange;
  view.mapper->SetPieces(&slab, &exchange);
  exchange.other = 3.0;
  // This rank, at rest, would cast every pixel; the other asks for 3.
  EXPECT_FLOAT_EQ(view.Render(kStill), 3.0f);
  EXPECT_EQ(view.GridWidth(), 50);
  PieceRenderer direct;
  ExpectSameFrame(view.mapper->GetLastFrame(),
                  direct.Render(piece, slab, view.ViewCamera(50, 33), DeepMip(), exchange),
                  "the agreed grid");
  // The pick of a piece at k > 1 is the grid pixel shown there (no rank can render alone).
  const PickResult centre = view.mapper->PickDisplay(kWidth / 2, kHeight / 2);
  EXPECT_EQ(centre.object,
            view.mapper->GetLastFrame().object[view.mapper->GetLastFrame().Index(
              Cell(kWidth / 2, kWidth, 50), Cell(kHeight / 2, kHeight, 33))]);
  exchange.other = 1.0;
  EXPECT_FLOAT_EQ(view.Render(kStill), 1.0f);
  EXPECT_EQ(view.GridWidth(), kWidth);
  // With the distance set, the ranks still agree (a rank may have set another).
  view.mapper->AutoAdjustSampleDistancesOff();
  view.mapper->SetImageSampleDistance(2.0f);
  exchange.other = 2.5;
  view.Render(kMoving);
  EXPECT_EQ(view.GridWidth(), 60);
  // A rank at rest casts a moving frame when another rank moves: every rank's rays take the
  // same step.
  DisplayState stepped = DeepMip();
  stepped.sampling = Sampling::Step;
  stepped.sampleStepMm = 0.5;
  view.mapper->SetDisplayState(stepped);
  view.mapper->AutoAdjustSampleDistancesOn();
  exchange.other = 1.0;
  exchange.otherMoving = true;
  EXPECT_FLOAT_EQ(view.Render(kStill), 1.0f);
  DisplayState moving = stepped;
  moving.sampleStepMm = 1.0;
  PieceRenderer atOneMm;
  ExpectSameFrame(view.mapper->GetLastFrame(),
                  atOneMm.Render(piece, slab, view.ViewCamera(kWidth, kHeight), moving, exchange),
                  "a rank at rest, another moving");
}

namespace
{
// A margin drag at k = 1, 0 to 2 mm, each moving frame against the core's fresh frame, then the
// still frame.
void DragAtOnePixel(View& view)
{
  DisplayState d = DeepMip();
  std::size_t reused = 0;
  for (int step = 0; step <= 8; ++step)
  {
    d.labelMarginMm = 0.25 * step;
    view.mapper->SetDisplayState(d);
    view.Render(kMoving);
    const Frame& got = view.mapper->GetLastFrame();
    const Frame want = view.Core(kWidth, kHeight, nullptr, true);
    ASSERT_EQ(got.object.size(), want.object.size());
    EXPECT_TRUE(SameBits(got.object, want.object)) << "margin " << d.labelMarginMm;
    EXPECT_TRUE(SameBits(got.point, want.point)) << "margin " << d.labelMarginMm;
    EXPECT_TRUE(SameBits(got.viewDepth, want.viewDepth)) << "margin " << d.labelMarginMm;
    std::size_t off = 0;
    for (std::size_t i = 0; i < want.value.size(); ++i)
    {
      off += std::abs(got.value[i] - want.value[i]) > 1e-5f * std::abs(want.value[i]) + 1e-30f;
    }
    EXPECT_EQ(off, 0u) << "margin " << d.labelMarginMm;
    if (step > 0)
    {
      EXPECT_GT(got.stats.reusedPixels, Drawn(want) / 2) << "margin " << d.labelMarginMm;
      EXPECT_LT(got.stats.samples, want.stats.samples) << "margin " << d.labelMarginMm;
    }
    reused += got.stats.reusedPixels;
  }
  EXPECT_GT(reused, 0u);
  view.Render(kStill);
  EXPECT_EQ(view.mapper->GetLastFrame().stats.reusedPixels, 0u);
  ExpectSameFrame(view.mapper->GetLastFrame(), view.Core(kWidth, kHeight), "the still frame");
}
} // namespace

TEST(FrameBudget, AMarginDragReusesTheLastMovingFrameAndLettingGoIsStill)
{
  // While the margin grows at a fixed k (1 here, so every frame can be held to the core's full
  // frame), moving frames cast only the spans' new ends, and each equals a fresh frame: the
  // same ids and view depths, values within 1e-5 relative. Letting go renders still, afresh,
  // bit for bit the core's frame.
  // With the budget on (held to k = 1 here) the moving frames are stepped at the interactive
  // step, and reuse holds on them too.
  auto t = MakeBalls();
  for (const bool budget : { false, true })
  {
    View view(t->scene);
    view.mapper->SetAutoAdjustSampleDistances(budget);
    view.mapper->SetImageSampleDistance(1.0f);
    view.mapper->SetMaximumImageSampleDistance(1.0f);
    DragAtOnePixel(view);
  }
}
