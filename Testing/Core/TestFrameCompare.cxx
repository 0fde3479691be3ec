// The comparison the exact shortcuts' tests rely on (FrameCompare.h) must see a change in any
// one of a frame's buffers: a buffer it skipped would let a shortcut break that buffer unseen.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "FrameCompare.h"
#include "Renderer.h"

using namespace segrc;

namespace
{
// A 3 x 2 frame with every buffer filled, as no single render fills them (alpha compositing has
// no sample depths, MIP no colours), so that each can be changed on its own.
Frame FullFrame()
{
  Frame f;
  f.width = 3;
  f.height = 2;
  const std::size_t n = 6;
  for (std::size_t p = 0; p < n; ++p)
  {
    const auto v = static_cast<float>(p);
    f.value.push_back(10.0f + v);
    f.rgba.push_back(glm::vec4(0.1f * v, 0.2f, 0.3f, 0.5f));
    f.viewDepth.push_back(50.0f + v);
    f.sampleDepth.push_back(52.0f + v);
    f.object.push_back(p == 0 ? kNoObject : static_cast<std::int32_t>(p % 2));
    f.point.push_back(static_cast<std::uint32_t>(100 + p));
    f.margin.push_back(static_cast<std::uint8_t>(p % 2));
  }
  f.viewDepth[0] = std::numeric_limits<float>::infinity();
  f.depthCued = true;
  f.cueRange = { Interval{ 50.0, 55.0 }, Interval{ 51.0, 56.0 } };
  f.cueSlot = { 0, 1 };
  return f;
}
} // namespace

TEST(FrameCompare, AFrameIsItsOwnCopy)
{
  const Frame f = FullFrame();
  const Frame copy = f;
  EXPECT_TRUE(test::SameFrame(f, copy));
  // The stats are what a shortcut changes; they do not make frames differ.
  Frame slower = f;
  slower.stats.samples = 1000;
  slower.stats.footprintPixels = 2000;
  EXPECT_TRUE(test::SameFrame(f, slower));
}

TEST(FrameCompare, AChangeInAnyOneBufferIsSeen)
{
  const std::vector<std::pair<std::string, std::function<void(Frame&)>>> changes = {
    { "width", [](Frame& f) { std::swap(f.width, f.height); } },
    { "value", [](Frame& f) { f.value[4] += 1e-3f; } },
    { "rgba", [](Frame& f) { f.rgba[5].a = 0.75f; } },
    { "rgba size", [](Frame& f) { f.rgba.clear(); } },
    { "viewDepth", [](Frame& f) { f.viewDepth[2] = 49.0f; } },
    { "sampleDepth", [](Frame& f) { f.sampleDepth[3] = 60.0f; } },
    { "object", [](Frame& f) { f.object[1] = 0; } },
    { "point", [](Frame& f) { f.point[2] = 7; } },
    { "margin", [](Frame& f) { f.margin[2] = 1; } },
    { "depthCued", [](Frame& f) { f.depthCued = false; } },
    { "cueRange", [](Frame& f) { f.cueRange[1].hi = 57.0; } },
    { "cueSlot", [](Frame& f) { f.cueSlot[1] = 0; } },
  };
  const Frame f = FullFrame();
  for (const auto& [what, change] : changes)
  {
    Frame changed = f;
    change(changed);
    EXPECT_FALSE(test::SameFrame(f, changed)) << "a change in " << what << " went unseen";
    EXPECT_FALSE(test::SameFrame(changed, f)) << what;
  }
}
