#pragma once
// What the tests of exact shortcuts (brick skipping, cap culling) share: two frames compared
// bit for bit, and one scene rendered with a shortcut on and off.
#include <cstring>
#include <vector>

#include "Renderer.h"

namespace segrc::test
{

/// Every per-pixel buffer of the frames (value, rgba, view depth, sample depth, object, point,
/// margin),
/// their size and their depth cue (whether cued, each object's slot and each slot's range) equal
/// bit for bit. The stats are not compared: they are what a shortcut changes.
inline bool SameFrame(const Frame& a, const Frame& b)
{
  auto same = [](const auto& x, const auto& y)
  {
    return x.size() == y.size() &&
           (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
  };
  return a.width == b.width && a.height == b.height && same(a.value, b.value) &&
         same(a.rgba, b.rgba) && same(a.viewDepth, b.viewDepth) &&
         same(a.sampleDepth, b.sampleDepth) && same(a.object, b.object) && same(a.point, b.point) &&
         same(a.margin, b.margin) && a.depthCued == b.depthCued && same(a.cueRange, b.cueRange) &&
         same(a.cueSlot, b.cueSlot);
}

/// A frame with the renderer as it comes (every shortcut on), then with one shortcut turned off
/// by `setter` (FrameRenderer::SetBrickSkipping, SetCapCulling).
struct FramePair
{
  Frame on;
  Frame off;
};

inline FramePair RenderOnAndOff(void (FrameRenderer::*setter)(bool),
                                const Scene& scene,
                                const Camera& camera,
                                const DisplayState& display,
                                const std::vector<float>* opaque = nullptr)
{
  FrameRenderer renderer;
  FramePair p;
  p.on = renderer.Render(scene, camera, display, opaque);
  (renderer.*setter)(false);
  p.off = renderer.Render(scene, camera, display, opaque);
  return p;
}

} // namespace segrc::test
