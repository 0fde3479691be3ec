#pragma once
// Scenes several core tests share: the phantom, built once per test program, and two label
// shapes (a torus and a box) on a grid of any spacing, direction and size.
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "BoundaryVoxels.h"
#include "Phantom.h"
#include "Scene.h"

namespace segrc::test
{

struct PhantomScene
{
  Phantom phantom;
  Scene scene;
};

// The 96x96x40 phantom's labels (and, with `tubes`, its vessel tree), each built once, when a
// test first asks for it.
inline const PhantomScene& SharedPhantom(bool tubes = false)
{
  auto make = [](bool withTubes)
  {
    auto* s = new PhantomScene{ MakePhantom({ 96, 96, 40 }), Scene() };
    s->scene = Scene(s->phantom.image);
    s->scene.SetLabels(s->phantom.labels, ExtractBoundaryVoxels(s->phantom.labels));
    if (withTubes)
      s->scene.SetTubes(s->phantom.tubes);
    return s;
  };
  if (tubes)
  {
    static const PhantomScene* withTubes = make(true);
    return *withTubes;
  }
  static const PhantomScene* labelsOnly = make(false);
  return *labelsOnly;
}

struct ShapeScene
{
  LabelMap labels;
  Scene scene;
};

// A torus (label 1: concave, with a hole) and a box (label 2, voxels boxLo < index < boxHi) on
// a grid of `dims` with the given spacing and direction, centred on the origin.
inline std::unique_ptr<ShapeScene> Shapes(const glm::dvec3& spacing,
                                          const glm::dmat3& direction,
                                          const glm::ivec3& dims = { 48, 44, 30 },
                                          const glm::ivec3& boxHi = { 44, 36, 24 })
{
  const glm::ivec3 boxLo(32, 8, 6);
  Grid g;
  g.dims = dims;
  g.spacing = spacing;
  g.direction = direction;
  g.origin = -(direction * (spacing * (glm::dvec3(g.dims) * 0.5)));
  auto grey = std::make_shared<std::vector<std::int16_t>>(g.VoxelCount());
  auto labels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount(), 0);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
      {
        const std::size_t v = g.LinearIndex(i, j, k);
        const glm::dvec3 p(i - 16.0, j - 22.0, k - 15.0);
        const bool inBox =
          i > boxLo.x && i < boxHi.x && j > boxLo.y && j < boxHi.y && k > boxLo.z && k < boxHi.z;
        if (std::hypot(std::hypot(p.x, p.y) - 9.0, p.z) < 4.0)
          (*labels)[v] = 1;
        else if (inBox)
          (*labels)[v] = 2;
        (*grey)[v] = static_cast<std::int16_t>(100 + 7 * ((i * 13 + j * 7 + k * 3) % 50));
      }
  auto s = std::make_unique<ShapeScene>();
  s->labels = LabelMap::FromVector(g, labels);
  s->labels.DiscoverObjects();
  s->scene = Scene(Volume::FromVector(g, grey));
  s->scene.SetLabels(s->labels, ExtractBoundaryVoxels(s->labels));
  return s;
}

} // namespace segrc::test
