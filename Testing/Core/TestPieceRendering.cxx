// A study split into slabs of slices, one per rank, renders the frame one process renders:
// the same object and point at every pixel, values within a grey level. The ranks are threads
// here, exchanging through shared memory; the ParaView test runs the same code under MPI.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "BoundaryVoxels.h"
#include "DataWindow.h"
#include "Error.h"
#include "Phantom.h"
#include "PieceRendering.h"
#include "StandardViews.h"

using namespace segrc;

namespace
{
// Ranks as threads: each all-reduction lays out every rank's vector, reduces into its own copy,
// and writes it back once all have read.
class ThreadExchange
{
public:
  explicit ThreadExchange(int ranks)
    : slots_(static_cast<std::size_t>(ranks), nullptr)
  {
  }

  class Member : public PixelExchange
  {
  public:
    Member(ThreadExchange& shared, int rank)
      : shared_(shared)
      , rank_(rank)
    {
    }
    void AllMin(std::vector<double>& v) override
    {
      Reduce(v, [](double a, double b) { return std::min(a, b); });
    }
    void AllMax(std::vector<double>& v) override
    {
      Reduce(v, [](double a, double b) { return std::max(a, b); });
    }
    void AllMin(std::vector<float>& v) override
    {
      Reduce(v, [](float a, float b) { return std::min(a, b); });
    }
    void AllMax(std::vector<float>& v) override
    {
      Reduce(v, [](float a, float b) { return std::max(a, b); });
    }
    int Rank() const override { return rank_; }
    int Ranks() const override { return static_cast<int>(shared_.slots_.size()); }
    void AllMin(std::vector<std::uint64_t>& v) override
    {
      Reduce(v, [](std::uint64_t a, std::uint64_t b) { return std::min(a, b); });
    }
    void AllGather(const std::vector<float>& mine, std::vector<float>& all) override
    {
      shared_.slots_[static_cast<std::size_t>(rank_)] = const_cast<std::vector<float>*>(&mine);
      shared_.Wait();
      all.clear();
      for (void* slot : shared_.slots_)
      {
        const auto& other = *static_cast<const std::vector<float>*>(slot);
        all.insert(all.end(), other.begin(), other.end());
      }
      shared_.Wait();
    }

  private:
    template<typename T, typename Op>
    void Reduce(std::vector<T>& v, Op op)
    {
      shared_.slots_[static_cast<std::size_t>(rank_)] = &v;
      shared_.Wait();
      std::vector<T> result(v);
      for (void* slot : shared_.slots_)
      {
        const auto& other = *static_cast<std::vector<T>*>(slot);
        ASSERT_EQ(other.size(), v.size());
        for (std::size_t i = 0; i < v.size(); ++i)
        {
          result[i] = op(result[i], other[i]);
        }
      }
      shared_.Wait();
      v.swap(result);
    }
    ThreadExchange& shared_;
    int rank_;
  };

private:
  void Wait()
  {
    std::unique_lock<std::mutex> lock(mutex_);
    const std::size_t generation = generation_;
    if (++arrived_ == slots_.size())
    {
      arrived_ = 0;
      ++generation_;
      ready_.notify_all();
      return;
    }
    ready_.wait(lock, [&] { return generation_ != generation; });
  }
  std::vector<void*> slots_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::size_t arrived_ = 0;
  std::size_t generation_ = 0;
};

const Phantom& SmallPhantom()
{
  static const Phantom phantom = MakePhantom({ 96, 96, 40 });
  return phantom;
}

Scene WholeScene(const Phantom& p)
{
  Scene scene(p.image);
  scene.SetLabels(p.labels, ExtractBoundaryVoxels(p.labels));
  scene.SetTubes(p.tubes);
  return scene;
}

// What one rank of `ranks` renders, composed with the others. Each rank holds only the tubes
// that reach its slices at `tubeReach` (below 0: the frame's own factor).
std::vector<Frame> RenderSplit(const Phantom& p,
                               int ranks,
                               const Camera& camera,
                               const DisplayState& display,
                               int hiddenSubtree,
                               double tubeReach = -1.0)
{
  const double reach = tubeReach < 0.0 ? display.tubeFactor : tubeReach;
  ThreadExchange shared(ranks);
  std::vector<Frame> frames(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
  {
    threads.emplace_back(
      [&, r]
      {
        const Slab slab = Slab::Split(p.image.GetGrid(), r, ranks);
        Scene piece = MakePieceScene(slab,
                                     PieceOf(p.image, slab),
                                     PieceOf(p.labels, slab),
                                     p.labels.Objects(),
                                     TubesOfPiece(p.tubes, slab, reach));
        if (hiddenSubtree > 0)
        {
          piece.Tubes().SetSubtreeVisible(hiddenSubtree, false);
        }
        ThreadExchange::Member exchange(shared, r);
        PieceRenderer renderer;
        frames[static_cast<std::size_t>(r)] =
          renderer.Render(piece, slab, camera, display, exchange);
      });
  }
  for (std::thread& t : threads)
  {
    t.join();
  }
  return frames;
}

struct Case
{
  StandardView view;
  RenderMode mode;
  Compositing compositing;
  Sampling sampling;
  double margin;
  double factor;
  int hiddenSubtree;
  DeepRays deepRays = DeepRays::Span;
};

void ExpectSameFrame(const Case& c, int ranks)
{
  const Phantom& p = SmallPhantom();
  Scene whole = WholeScene(p);
  if (c.hiddenSubtree > 0)
  {
    whole.Tubes().SetSubtreeVisible(c.hiddenSubtree, false);
  }
  const Camera camera = MakeStandardView(p.image.GetGrid(), c.view, 96, 80);
  DisplayState display;
  display.mode = c.mode;
  display.compositing = c.compositing;
  display.sampling = c.sampling;
  display.labelMarginMm = c.margin;
  display.tubeFactor = c.factor;
  display.deepRays = c.deepRays;
  display.window = 700.0;
  display.level = 350.0;
  const Frame one = Render(whole, { camera, display });
  const std::vector<Frame> split = RenderSplit(p, ranks, camera, display, c.hiddenSubtree);
  const float grey = static_cast<float>(display.window / 255.0);
  std::size_t drawn = 0;
  for (const Frame& f : split)
  {
    ASSERT_EQ(f.object.size(), one.object.size());
    std::size_t idMismatch = 0;
    std::size_t valueMismatch = 0;
    std::size_t depthMismatch = 0;
    std::size_t colourMismatch = 0;
    float largestColour = 0.0f;
    ASSERT_EQ(f.rgba.size(), one.rgba.size());
    for (std::size_t i = 0; i < one.object.size(); ++i)
    {
      idMismatch += f.object[i] != one.object[i] || f.point[i] != one.point[i];
      valueMismatch +=
        !(std::abs(f.value[i] - one.value[i]) <= grey) && !(f.value[i] == one.value[i]);
      // What a pick reports: the front's depth, and (where the value is the same) where along
      // the ray it was found.
      depthMismatch += f.viewDepth[i] != one.viewDepth[i];
      drawn += one.object[i] != kNoObject;
      if (c.compositing == Compositing::Alpha)
      {
        // Premultiplied colours within one 8-bit level per channel (a rank behind cannot stop
        // at the opacity in front of it; see PieceRenderer).
        const glm::vec4 d = glm::abs(f.rgba[i] - one.rgba[i]);
        const float largest = std::max(std::max(d.r, d.g), std::max(d.b, d.a));
        colourMismatch += !(largest <= 1.0f / 255.0f);
        largestColour = std::max(largestColour, largest);
        continue;
      }
      depthMismatch += f.value[i] == one.value[i] &&
                       !(std::abs(f.sampleDepth[i] - one.sampleDepth[i]) <= 1e-3f) &&
                       !(f.sampleDepth[i] == one.sampleDepth[i]);
    }
    EXPECT_EQ(colourMismatch, 0u) << ranks << " ranks, largest difference " << largestColour;
    EXPECT_EQ(idMismatch, 0u) << ranks << " ranks";
    EXPECT_EQ(valueMismatch, 0u) << ranks << " ranks";
    EXPECT_EQ(depthMismatch, 0u) << ranks << " ranks";
  }
  EXPECT_GT(drawn, 0u);
}
} // namespace

TEST(PieceRendering, SlabsCoverTheSlicesWithOneGhostEachSide)
{
  Grid g;
  g.dims = { 4, 4, 10 };
  int next = 0;
  for (int r = 0; r < 3; ++r)
  {
    const Slab s = Slab::Split(g, r, 3);
    EXPECT_EQ(s.ownedBegin, next);
    next = s.ownedEnd;
    EXPECT_EQ(s.pieceBegin, std::max(0, s.ownedBegin - 1));
    EXPECT_EQ(s.pieceEnd, std::min(10, s.ownedEnd + 1));
    EXPECT_EQ(s.PieceGrid().dims.z, s.pieceEnd - s.pieceBegin);
  }
  EXPECT_EQ(next, 10);
  EXPECT_THROW(Slab::Split(g, 0, 11), Error);
  EXPECT_THROW(Slab::Split(g, 3, 3), Error);
}

TEST(PieceRendering, SuperficialFramesMatchOneProcess)
{
  for (const StandardView view : { StandardView::Anterior, StandardView::Superior })
  {
    for (const double margin : { 0.0, 3.0 })
    {
      const Case c{
        view, RenderMode::Superficial, Compositing::MaximumIntensity, Sampling::Step, margin, 1.0, 0
      };
      ExpectSameFrame(c, 2);
      ExpectSameFrame(c, 3);
    }
  }
}

TEST(PieceRendering, DeepFramesMatchOneProcess)
{
  for (const StandardView view : { StandardView::Left, StandardView::Superior })
  {
    for (const Sampling sampling : { Sampling::Step, Sampling::Exact })
    {
      ExpectSameFrame(
        { view, RenderMode::Deep, Compositing::MaximumIntensity, sampling, 0.0, 1.0, 0 }, 2);
      ExpectSameFrame(
        { view, RenderMode::Deep, Compositing::MaximumIntensity, sampling, 3.0, 2.0, 0 }, 3);
    }
  }
  ExpectSameFrame({ StandardView::Anterior,
                    RenderMode::Deep,
                    Compositing::MinimumIntensity,
                    Sampling::Step,
                    1.5,
                    1.0,
                    0 },
                  2);
}

TEST(PieceRendering, AlphaFramesMatchOneProcess)
{
  // Each rank composites the samples in its own slices; the runs compose front to back in the
  // view's order of the slabs, from below (superior), from the side and front (one run per
  // rank crossed in either order), on one, two and three ranks.
  for (const int ranks : { 1, 2, 3 })
  {
    for (const StandardView view : { StandardView::Superior,
                                     StandardView::Inferior,
                                     StandardView::Left,
                                     StandardView::Anterior })
    {
      ExpectSameFrame({ view, RenderMode::Deep, Compositing::Alpha, Sampling::Step, 2.0, 1.5, 0 },
                      ranks);
      ExpectSameFrame(
        { view, RenderMode::Superficial, Compositing::Alpha, Sampling::Step, 0.0, 1.0, 0 }, ranks);
      ExpectSameFrame({ view, RenderMode::Block, Compositing::Alpha, Sampling::Step, 0.0, 1.0, 0 },
                      ranks);
    }
  }
}

TEST(PieceRendering, GatedDeepRaysMatchOneProcess)
{
  // Each rank's gates see the labels past its slab by the margin (gathered from the ranks that
  // own them), so a ray counts the same samples inside its owner as in one process: MIP
  // stepped and exact, MinIP, alpha, with a margin wider than a slab's ghost slice, on one,
  // two and three ranks.
  for (const int ranks : { 1, 2, 3 })
  {
    for (const StandardView view :
         { StandardView::Superior, StandardView::Left, StandardView::Anterior })
    {
      const auto gated = [&](Compositing compositing, Sampling sampling, double margin)
      {
        ExpectSameFrame(
          { view, RenderMode::Deep, compositing, sampling, margin, 2.0, 0, DeepRays::Gated },
          ranks);
      };
      gated(Compositing::MaximumIntensity, Sampling::Step, 3.0);
      gated(Compositing::MaximumIntensity, Sampling::Exact, 1.5);
      gated(Compositing::MinimumIntensity, Sampling::Step, 0.0);
      gated(Compositing::Alpha, Sampling::Step, 2.0);
    }
  }
  ExpectSameFrame({ StandardView::Anterior,
                    RenderMode::Deep,
                    Compositing::MaximumIntensity,
                    Sampling::Step,
                    3.0,
                    2.0,
                    PhantomTube::RightBranch,
                    DeepRays::Gated },
                  3);
}

TEST(PieceRendering, BlockFramesMatchOneProcess)
{
  ExpectSameFrame({ StandardView::Superior,
                    RenderMode::Block,
                    Compositing::MaximumIntensity,
                    Sampling::Step,
                    0.0,
                    1.0,
                    0 },
                  3);
  ExpectSameFrame({ StandardView::Anterior,
                    RenderMode::Block,
                    Compositing::MaximumIntensity,
                    Sampling::Exact,
                    0.0,
                    1.0,
                    0 },
                  2);
}

TEST(PieceRendering, HiddenSubtreesStayHiddenOnEveryRank)
{
  ExpectSameFrame({ StandardView::Anterior,
                    RenderMode::Deep,
                    Compositing::MaximumIntensity,
                    Sampling::Exact,
                    2.0,
                    2.0,
                    PhantomTube::RightBranch },
                  2);
  ExpectSameFrame({ StandardView::Superior,
                    RenderMode::Superficial,
                    Compositing::MaximumIntensity,
                    Sampling::Step,
                    0.0,
                    1.0,
                    PhantomTube::LeftBranch },
                  3);
}

TEST(PieceRendering, RefusesWhatNeedsTheWholeStudy)
{
  const Phantom& p = SmallPhantom();
  const Slab slab = Slab::Split(p.image.GetGrid(), 0, 1);
  const Scene piece = MakePieceScene(
    slab, PieceOf(p.image, slab), PieceOf(p.labels, slab), p.labels.Objects(), p.tubes);
  ThreadExchange shared(1);
  ThreadExchange::Member exchange(shared, 0);
  PieceRenderer renderer;
  const Camera camera = MakeStandardView(p.image.GetGrid(), StandardView::Anterior, 32, 32);
  // A piece that is not the slab's.
  const Slab other = Slab::Split(p.image.GetGrid(), 0, 2);
  EXPECT_THROW(renderer.Render(piece, other, camera, DisplayState(), exchange), Error);
}

TEST(PieceRendering, BothRenderersRefuseAStepBelowAHundredthOfTheSpacing)
{
  // A step of a two-hundredth of the spacing: the frame renderer once took it (its own limit was
  // twenty times laxer) and the piece renderer checked none; the display state's one limit
  // holds for both.
  const Phantom& p = SmallPhantom();
  const Camera camera = MakeStandardView(p.image.GetGrid(), StandardView::Anterior, 32, 32);
  DisplayState display;
  display.sampleStepMm = 0.005 * p.image.GetGrid().SmallestSpacing();
  FrameRenderer frames;
  EXPECT_THROW(frames.Render(WholeScene(p), camera, display), Error);

  const Slab slab = Slab::Split(p.image.GetGrid(), 0, 1);
  const Scene piece = MakePieceScene(
    slab, PieceOf(p.image, slab), PieceOf(p.labels, slab), p.labels.Objects(), p.tubes);
  ThreadExchange shared(1);
  ThreadExchange::Member exchange(shared, 0);
  PieceRenderer pieces;
  EXPECT_THROW(pieces.Render(piece, slab, camera, display, exchange), Error);

  display.sampleStepMm = 0.02 * p.image.GetGrid().SmallestSpacing(); // within the limit
  EXPECT_NO_THROW(pieces.Render(piece, slab, camera, display, exchange));
}

// The data window of a study split into slabs: each rank's counts of its owned slices, over
// the whole image's range, summed, give what one process gets from the whole (label voxels and
// tube points each counted once), with a subtree hidden, and with everything hidden (the whole
// image's counts then).
void HideForCase(Scene& scene, int hidden)
{
  if (hidden > 0)
  {
    scene.Tubes().SetSubtreeVisible(hidden, false);
  }
  for (std::size_t o = 0; hidden < 0 && o < scene.Objects().size(); ++o)
  {
    scene.Object(o).visible = false;
  }
}

TEST(PieceRendering, SlabsCountsSumToTheWholeDataWindow)
{
  const Phantom& p = SmallPhantom();
  for (const int hidden : { 0, PhantomTube::RightBranch, -1 })
  {
    Scene whole = WholeScene(p);
    HideForCase(whole, hidden);
    const DataWindow expected = ComputeDataWindow(whole, { &p.labels });
    const Volume::Range range = whole.ImageRange();
    for (const int ranks : { 2, 3, 5 })
    {
      std::vector<std::uint64_t> objects(kDataWindowBins, 0);
      std::vector<std::uint64_t> image(kDataWindowBins, 0);
      for (int r = 0; r < ranks; ++r)
      {
        const Slab slab = Slab::Split(p.image.GetGrid(), r, ranks);
        const LabelMap labels = PieceOf(p.labels, slab);
        Scene piece =
          MakePieceScene(slab, PieceOf(p.image, slab), labels, p.labels.Objects(), p.tubes);
        HideForCase(piece, hidden);
        const int begin = slab.ownedBegin - slab.pieceBegin;
        const int end = slab.ownedEnd - slab.pieceBegin;
        for (const bool fromObjects : { true, false })
        {
          const std::vector<std::uint64_t> counts =
            CountDataWindowSamples(piece, { &labels }, range, begin, end, fromObjects);
          std::vector<std::uint64_t>& sum = fromObjects ? objects : image;
          for (std::size_t b = 0; b < sum.size(); ++b)
          {
            sum[b] += counts[b];
          }
        }
      }
      EXPECT_EQ(DataWindowNeedsImageCounts(objects, range), hidden < 0);
      const DataWindow split = DataWindowFromCounts(objects, image, range);
      EXPECT_EQ(split.fromObjects, expected.fromObjects) << ranks << " ranks";
      EXPECT_EQ(split.samples, expected.samples) << ranks << " ranks";
      EXPECT_EQ(split.window, expected.window) << ranks << " ranks";
      EXPECT_EQ(split.level, expected.level) << ranks << " ranks";
    }
  }
}

// The block window of a study split into slabs: rows along x and y counted by the rank owning
// their slice, rows along z reduced over the ranks and counted once, as ComputeBlockWindow on
// the whole, for MIP and MinIP.
TEST(PieceRendering, SlabsBlockRowsGiveTheWholeBlockWindow)
{
  const Phantom& p = SmallPhantom();
  const Scene whole = WholeScene(p);
  const Volume::Range range = whole.ImageRange();
  for (const Compositing compositing :
       { Compositing::MaximumIntensity, Compositing::MinimumIntensity })
  {
    const DataWindow expected = ComputeBlockWindow(whole, compositing);
    for (const int ranks : { 2, 3 })
    {
      std::vector<std::uint64_t> sum(kDataWindowBins, 0);
      std::vector<float> columns;
      for (int r = 0; r < ranks; ++r)
      {
        const Slab slab = Slab::Split(p.image.GetGrid(), r, ranks);
        const Scene piece = MakePieceScene(
          slab, PieceOf(p.image, slab), PieceOf(p.labels, slab), p.labels.Objects(), p.tubes);
        std::vector<float> mine;
        const std::vector<std::uint64_t> counts = CountBlockRows(piece,
                                                                 compositing,
                                                                 range,
                                                                 slab.ownedBegin - slab.pieceBegin,
                                                                 slab.ownedEnd - slab.pieceBegin,
                                                                 mine);
        for (std::size_t b = 0; b < sum.size(); ++b)
        {
          sum[b] += counts[b];
        }
        columns.resize(mine.size(), mine.front());
        for (std::size_t c = 0; c < mine.size(); ++c)
        {
          columns[c] = compositing == Compositing::MinimumIntensity ? std::min(columns[c], mine[c])
                                                                    : std::max(columns[c], mine[c]);
        }
        if (r == 0)
        {
          columns = mine;
        }
      }
      CountBlockColumns(columns, range, sum);
      const DataWindow split = BlockWindowFromCounts(sum, range);
      EXPECT_TRUE(split.fromBlockRays);
      EXPECT_EQ(split.samples, expected.samples) << ranks << " ranks";
      EXPECT_EQ(split.window, expected.window) << ranks << " ranks";
      EXPECT_EQ(split.level, expected.level) << ranks << " ranks";
    }
  }
}

TEST(PieceRendering, ARankHoldsOnlyTheTubesThatReachItsSlices)
{
  const Phantom& p = SmallPhantom();
  const VesselTree& whole = p.tubes;
  const int ranks = 3;
  for (const double factor : { 0.0, 1.0, 4.0 })
  {
    std::size_t held = 0;
    for (int r = 0; r < ranks; ++r)
    {
      const Slab slab = Slab::Split(p.image.GetGrid(), r, ranks);
      const VesselTree piece = TubesOfPiece(whole, slab, factor);
      ASSERT_EQ(piece.Tubes().size(), whole.Tubes().size());
      for (std::size_t t = 0; t < whole.Tubes().size(); ++t)
      {
        const Tube& a = whole.Tubes()[t];
        const Tube& b = piece.Tubes()[t];
        // The structure stays whole; a tube keeps all its points or none.
        EXPECT_EQ(b.id, a.id);
        EXPECT_EQ(b.parentId, a.parentId);
        EXPECT_EQ(b.parentPoint, a.parentPoint);
        EXPECT_EQ(piece.Children(b.id), whole.Children(a.id));
        EXPECT_TRUE(b.points.empty() || b.points.size() == a.points.size());
        // A dropped tube has no point whose sphere at the factor comes within half a slice.
        for (const TubePoint& q : b.points.empty() ? a.points : std::vector<TubePoint>{})
        {
          const double k = slab.whole.IndexFromWorld(q.positionInWorld).z;
          const double reach = factor * q.radiusInMm / slab.whole.spacing.z;
          EXPECT_TRUE(k + reach < slab.pieceBegin - 0.5 || k - reach > slab.pieceEnd - 0.5)
            << "tube " << a.id << " dropped on rank " << r << " at factor " << factor;
        }
      }
      held += piece.PointCount();
    }
    // At the frame's factor the ranks together hold fewer points than 3 whole trees.
    EXPECT_LT(held, ranks * whole.PointCount()) << "factor " << factor;
  }
}

TEST(PieceRendering, TubesCutAtFactorZeroDrawTheSameAtAnyFactor)
{
  // A rank draws the spheres whose centres lie in its own slices, so the tubes that reach them
  // at factor 0 are all it needs for span rays at any factor.
  const Phantom& p = SmallPhantom();
  const Scene whole = WholeScene(p);
  const Camera camera = MakeStandardView(p.image.GetGrid(), StandardView::Anterior, 96, 80);
  DisplayState display;
  display.tubeFactor = 3.0;
  display.window = 700.0;
  display.level = 350.0;
  const Frame one = Render(whole, { camera, display });
  const std::vector<Frame> frames = RenderSplit(p, 2, camera, display, 0, 0.0);
  for (const Frame& f : frames)
  {
    EXPECT_EQ(f.object, one.object);
    EXPECT_EQ(f.point, one.point);
    EXPECT_EQ(f.viewDepth, one.viewDepth);
  }
}
