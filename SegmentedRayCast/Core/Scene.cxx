#include "Scene.h"

#include <algorithm>
#include <atomic>
#include <map>

#include "Error.h"
#include "Parallel.h"

namespace segrc
{

void Scene::Touch()
{
  static std::atomic<std::uint64_t> counter{ 0 };
  serial_ = ++counter;
}

Scene::Scene(Volume image)
  : image_(std::move(image))
  , imageRange_(image_.Empty() ? Volume::Range{} : image_.ComputeRange())
  , bricks_(BrickExtremes::Compute(image_))
{
  labelGrid_ = image_.GetGrid();
  Touch();
}

void Scene::SetLabels(const LabelMap& labels, BoundaryVoxels boundary)
{
  SetLabels(labels.GetGrid(), labels.Objects(), std::move(boundary));
  layers_ = { labels };
}

void Scene::SetLabelLayers(std::vector<LabelMap> layers)
{
  for (const LabelMap& layer : layers)
  {
    if (layer.Empty() || layer.GetGrid().dims != labelGrid_.dims)
    {
      throw Error("scene: a label layer must lie on the label objects' grid");
    }
  }
  layers_ = std::move(layers);
  Touch();
}

void Scene::SetLabels(const Grid& grid,
                      const std::vector<LabelObject>& labelObjects,
                      BoundaryVoxels boundary)
{
  if (!grid.SameGeometry(image_.GetGrid()))
  {
    throw Error("scene: the label map must lie on the image grid (resample it first)");
  }
  if (boundary.objects.size() != labelObjects.size())
  {
    throw Error("scene: the boundary voxels do not belong to this label map");
  }
  labelGrid_ = grid;
  boundary_ = std::move(boundary);
  layers_.clear();
  Touch();
  neighbours_ = BoundaryNeighbours(labelGrid_, boundary_);
  touching_ = BoundaryNeighboursOfOtherObjects(labelGrid_, boundary_);
  // Label objects go first; keep any tube objects after them.
  std::vector<SceneObject> tubes;
  for (const SceneObject& o : objects_)
  {
    if (o.kind == ObjectKind::Tube)
    {
      tubes.push_back(o);
    }
  }
  objects_.clear();
  for (std::size_t i = 0; i < labelObjects.size(); ++i)
  {
    const LabelObject& l = labelObjects[i];
    SceneObject o;
    o.kind = ObjectKind::Label;
    o.label = l.label;
    o.name = l.name;
    o.color = l.color;
    objects_.push_back(o);
  }
  objects_.insert(objects_.end(), tubes.begin(), tubes.end());
}

void Scene::SetTubes(VesselTree tree)
{
  tree_ = std::move(tree);
  Touch();
  std::vector<SceneObject> kept;
  for (std::size_t i = 0; i < objects_.size(); ++i)
  {
    if (objects_[i].kind == ObjectKind::Label)
    {
      kept.push_back(objects_[i]);
    }
  }
  objects_ = std::move(kept);
  for (const Tube& t : tree_.Tubes())
  {
    SceneObject o;
    o.kind = ObjectKind::Tube;
    o.tubeId = t.id;
    o.name = t.name.empty() ? "tube " + std::to_string(t.id) : t.name;
    o.color = t.color;
    objects_.push_back(o);
  }
}

glm::ivec3 NeighbourOffset(int k)
{
  // The 27 offsets of a 3x3x3 block in x-fastest order, the centre (13) left out.
  const int n = k < 13 ? k : k + 1;
  return { n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1 };
}

namespace
{
// For each boundary voxel of `object` (in parallel, in chunks of 4096 voxels), the 26-bit mask
// of its neighbours inside the grid for which counts(chunk, bit, linear index) is true.
template<typename Counts>
void NeighbourMasks(const Grid& grid,
                    const BoundaryVoxels& boundary,
                    const BoundaryObject& object,
                    std::vector<std::uint32_t>& masks,
                    Counts&& counts)
{
  ParallelFor((object.count + 4095) / 4096,
              [&](std::size_t chunk)
              {
                const std::uint32_t k0 = object.first + static_cast<std::uint32_t>(chunk * 4096);
                const std::uint32_t k1 = std::min(object.first + object.count, k0 + 4096u);
                for (std::uint32_t k = k0; k < k1; ++k)
                {
                  const glm::ivec3 v = grid.IndexFromLinear(boundary.indices[k]);
                  std::uint32_t mask = 0;
                  for (int n = 0; n < 26; ++n)
                  {
                    const glm::ivec3 w = v + NeighbourOffset(n);
                    if (w.x < 0 || w.y < 0 || w.z < 0 || w.x >= grid.dims.x || w.y >= grid.dims.y ||
                        w.z >= grid.dims.z)
                    {
                      continue;
                    }
                    const auto linear = static_cast<std::uint32_t>(grid.LinearIndex(w.x, w.y, w.z));
                    if (counts(chunk, linear))
                    {
                      mask |= 1u << n;
                    }
                  }
                  masks[k] = mask;
                }
              });
}
} // namespace

std::vector<std::uint32_t> BoundaryNeighbours(const Grid& grid, const BoundaryVoxels& boundary)
{
  std::vector<std::uint32_t> masks(boundary.indices.size(), 0);
  for (const BoundaryObject& object : boundary.objects)
  {
    const auto begin = boundary.indices.begin() + object.first;
    const auto end = begin + object.count;
    NeighbourMasks(grid,
                   boundary,
                   object,
                   masks,
                   [&](std::size_t, std::uint32_t linear)
                   { return std::binary_search(begin, end, linear); });
  }
  return masks;
}

namespace
{
// The boundary voxels' owners by voxel: each voxel that is on some object's boundary, the
// objects it is on the boundary of, and which set of objects that is (voxels with the same set
// share an id), so that a search meets a set once however often its voxels come up.
struct VoxelOwners
{
  std::vector<std::uint32_t> voxels; // sorted linear indices
  std::vector<std::uint32_t> start;  // voxels.size() + 1 offsets into objects
  std::vector<std::uint32_t> objects;
  std::vector<std::uint32_t> set; // per voxel
  std::uint32_t sets = 0;
};

VoxelOwners FindVoxelOwners(const BoundaryVoxels& boundary)
{
  std::vector<std::pair<std::uint32_t, std::uint32_t>> owners;
  owners.reserve(boundary.indices.size());
  for (std::size_t o = 0; o < boundary.objects.size(); ++o)
  {
    const BoundaryObject& object = boundary.objects[o];
    for (std::uint32_t k = object.first; k < object.first + object.count; ++k)
    {
      owners.emplace_back(boundary.indices[k], static_cast<std::uint32_t>(o));
    }
  }
  std::sort(owners.begin(), owners.end());
  VoxelOwners v;
  std::map<std::vector<std::uint32_t>, std::uint32_t> ids;
  for (std::size_t a = 0; a < owners.size();)
  {
    std::size_t b = a;
    while (b < owners.size() && owners[b].first == owners[a].first)
    {
      ++b;
    }
    v.voxels.push_back(owners[a].first);
    v.start.push_back(static_cast<std::uint32_t>(v.objects.size()));
    std::vector<std::uint32_t> set;
    for (std::size_t k = a; k < b; ++k)
    {
      set.push_back(owners[k].second);
    }
    v.objects.insert(v.objects.end(), set.begin(), set.end());
    v.set.push_back(ids.emplace(std::move(set), v.sets).first->second);
    v.sets = static_cast<std::uint32_t>(ids.size());
    a = b;
  }
  v.start.push_back(static_cast<std::uint32_t>(v.objects.size()));
  return v;
}
} // namespace

TouchingObjects BoundaryNeighboursOfOtherObjects(const Grid& grid, const BoundaryVoxels& boundary)
{
  const VoxelOwners owners = FindVoxelOwners(boundary);
  TouchingObjects result;
  result.masks.assign(boundary.indices.size(), 0);
  result.touching.resize(boundary.objects.size());
  for (std::size_t o = 0; o < boundary.objects.size(); ++o)
  {
    const BoundaryObject& object = boundary.objects[o];
    // The other objects each chunk met, merged after. Where layers overlap every neighbour voxel
    // holds many objects; each chunk reads a set of them once, so the work does not grow with
    // the square of the layers.
    const std::size_t chunks = (object.count + 4095) / 4096;
    std::vector<std::vector<std::uint32_t>> found(chunks);
    std::vector<std::vector<bool>> metSet(chunks);
    std::vector<std::size_t> work(chunks, 0);
    NeighbourMasks(grid,
                   boundary,
                   object,
                   result.masks,
                   [&](std::size_t chunk, std::uint32_t linear)
                   {
                     ++work[chunk];
                     const auto at =
                       std::lower_bound(owners.voxels.begin(), owners.voxels.end(), linear);
                     if (at == owners.voxels.end() || *at != linear)
                     {
                       return false;
                     }
                     const auto g = static_cast<std::size_t>(at - owners.voxels.begin());
                     const std::uint32_t first = owners.start[g];
                     const std::uint32_t count = owners.start[g + 1] - first;
                     // (An object is on a voxel's list at most once.)
                     if (count == 1 && owners.objects[first] == o)
                     {
                       return false;
                     }
                     std::vector<bool>& seen = metSet[chunk];
                     seen.resize(owners.sets, false);
                     if (!seen[owners.set[g]])
                     {
                       seen[owners.set[g]] = true;
                       work[chunk] += count;
                       for (std::uint32_t k = first; k < first + count; ++k)
                       {
                         if (owners.objects[k] != o)
                         {
                           found[chunk].push_back(owners.objects[k]);
                         }
                       }
                     }
                     return true;
                   });
    for (const std::size_t w : work)
    {
      result.work += w;
    }
    std::vector<std::uint32_t>& all = result.touching[o];
    for (const std::vector<std::uint32_t>& f : found)
    {
      all.insert(all.end(), f.begin(), f.end());
    }
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
  }
  return result;
}

int Scene::FindLabelObject(std::uint16_t label) const
{
  for (std::size_t i = 0; i < objects_.size(); ++i)
  {
    if (objects_[i].kind == ObjectKind::Label && objects_[i].label == label)
    {
      return static_cast<int>(i);
    }
  }
  return -1;
}

int Scene::FindTubeObject(int tubeId) const
{
  for (std::size_t i = 0; i < objects_.size(); ++i)
  {
    if (objects_[i].kind == ObjectKind::Tube && objects_[i].tubeId == tubeId)
    {
      return static_cast<int>(i);
    }
  }
  return -1;
}

bool Scene::IsDrawn(std::size_t object) const
{
  const SceneObject& o = objects_.at(object);
  return o.visible && (o.kind == ObjectKind::Label || tree_.IsTubeVisible(o.tubeId));
}

void Scene::GatherSpheres(const DisplayState& display, std::vector<Sphere>& spheres) const
{
  spheres.clear();
  const double voxelRadius = VoxelSphereRadius();
  // Label objects come first, in the boundary voxels' own order.
  for (std::size_t i = 0; i < objects_.size(); ++i)
  {
    const SceneObject& o = objects_[i];
    const double r = voxelRadius + display.LabelMarginOf(i);
    if (o.kind != ObjectKind::Label || !IsDrawn(i) || !(r > 0.0))
    {
      continue;
    }
    // The spheres of touching objects bound this one's fronts too, when every such object is
    // drawn with the same radius (the cap's bounds assume one radius).
    bool touchingAlike = true;
    for (const std::uint32_t j : touching_.touching[i])
    {
      touchingAlike = touchingAlike && IsDrawn(j) && objects_[j].kind == ObjectKind::Label &&
                      voxelRadius + display.LabelMarginOf(j) == r;
    }
    const BoundaryObject& b = boundary_.objects[i];
    const auto object = static_cast<std::uint32_t>(i);
    for (std::uint32_t k = b.first; k < b.first + b.count; ++k)
    {
      const std::uint32_t v = boundary_.indices[k];
      spheres.push_back({ labelGrid_.WorldFromIndex(glm::dvec3(labelGrid_.IndexFromLinear(v))),
                          r,
                          object,
                          v,
                          neighbours_[k],
                          neighbours_[k] | (touchingAlike ? touching_.masks[k] : 0u) });
    }
  }
  AppendTubeSpheres(display, spheres);
}

void Scene::AppendTubeSpheres(const DisplayState& display, std::vector<Sphere>& spheres) const
{
  for (std::size_t i = 0; i < objects_.size(); ++i)
  {
    const SceneObject& o = objects_[i];
    if (o.kind != ObjectKind::Tube || !IsDrawn(i))
    {
      continue;
    }
    const Tube& t = *tree_.FindTube(o.tubeId);
    const double factor = display.TubeFactorOf(i);
    for (std::size_t p = 0; p < t.points.size(); ++p)
    {
      const double r = t.points[p].radiusInMm * factor;
      if (r > 0.0)
      {
        spheres.push_back({ t.points[p].positionInWorld,
                            r,
                            static_cast<std::uint32_t>(i),
                            static_cast<std::uint32_t>(p) });
      }
    }
  }
}

Bounds Scene::DrawnBounds(const DisplayState& display, int object) const
{
  Bounds bounds;
  const double voxelRadius = VoxelSphereRadius();
  for (std::size_t i = 0; i < objects_.size(); ++i)
  {
    if (object >= 0 ? i != static_cast<std::size_t>(object) : !IsDrawn(i))
    {
      continue;
    }
    const SceneObject& o = objects_[i];
    if (o.kind == ObjectKind::Label)
    {
      // The index box of the object's voxels holds all its boundary spheres' centres.
      const BoundaryObject& b = boundary_.objects[i];
      const double r = voxelRadius + display.LabelMarginOf(i);
      if (b.count == 0 || !(r > 0.0))
      {
        continue;
      }
      for (int c = 0; c < 8; ++c)
      {
        const glm::dvec3 corner((c & 1) ? b.boundsMax.x : b.boundsMin.x,
                                (c & 2) ? b.boundsMax.y : b.boundsMin.y,
                                (c & 4) ? b.boundsMax.z : b.boundsMin.z);
        bounds.Add(labelGrid_.WorldFromIndex(corner), r);
      }
    }
    else
    {
      const double factor = display.TubeFactorOf(i);
      for (const TubePoint& p : tree_.FindTube(o.tubeId)->points)
      {
        if (p.radiusInMm * factor > 0.0)
        {
          bounds.Add(p.positionInWorld, p.radiusInMm * factor);
        }
      }
    }
  }
  return bounds;
}

Sphere Scene::PointSphere(std::uint32_t object, std::uint32_t point) const
{
  const SceneObject& o = objects_.at(object);
  if (o.kind == ObjectKind::Label)
  {
    return { labelGrid_.WorldFromIndex(glm::dvec3(labelGrid_.IndexFromLinear(point))),
             VoxelSphereRadius(),
             object,
             point };
  }
  const TubePoint& p = tree_.FindTube(o.tubeId)->points.at(point);
  return { p.positionInWorld, p.radiusInMm, object, point };
}

} // namespace segrc
