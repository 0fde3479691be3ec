#pragma once
// What the tests of exact shortcuts (brick skipping, cap culling) share: two frames compared
// bit for bit, and one scene rendered with a shortcut on and off.
#include <cstring>
#include <vector>

#include "Renderer.h"

namespace segrc::test
{

/// Value, object, point and depth images equal bit for bit.
inline bool SameFrame(const Frame& a, const Frame& b)
{
  auto same = [](const auto& x, const auto& y)
  {
    return x.size() == y.size() &&
           (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
  };
  return same(a.value, b.value) && same(a.object, b.object) && same(a.point, b.point) &&
         same(a.viewDepth, b.viewDepth) && same(a.sampleDepth, b.sampleDepth);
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
