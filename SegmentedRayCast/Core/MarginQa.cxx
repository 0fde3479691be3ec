#include "MarginQa.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <glm/matrix.hpp>

#include "DisplayState.h"
#include "Error.h"
#include "ObjectDistance.h"
#include "Parallel.h"
#include "StandardViews.h"

namespace segrc
{
namespace
{

// Median, 95th percentile (nearest rank) and maximum; reorders `values`.
IntensityStats Summarise(std::vector<float>& values)
{
  IntensityStats s;
  s.voxels = values.size();
  if (values.empty())
  {
    return s;
  }
  auto rank = [&](double q)
  {
    const std::size_t k = static_cast<std::size_t>(
      std::max(0.0, std::ceil(q * static_cast<double>(values.size())) - 1.0));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    return values[k];
  };
  s.median = rank(0.5);
  s.p95 = rank(0.95);
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

std::string Mm(double v)
{
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(v < 10.0 ? 1 : 0);
  out << v;
  return out.str();
}

// The margin the object's distance map covers: the largest reported one, the trace past it that
// tells a passing structure, and a voxel's diagonal so a traced path cannot step over the
// trace's far edge.
double MapMarginMm(const Scene& scene, const QaOptions& options)
{
  return options.marginsMm.back() + std::max(0.0, options.passingTraceMm) +
         glm::length(scene.LabelGrid().spacing);
}

// Refuses an object whose report would need more than QaOptions::maxWorkingBytes, before any
// buffer is allocated. At most, per box voxel: the distance (4 bytes), the component (4), the
// tube mask (1), a shell entry (8) and its value in one margin's list (4); per object voxel its
// value (4).
void CheckWorkingBytes(const Scene& scene, const SceneObject& so, const QaOptions& options)
{
  const double largest = options.marginsMm.back();
  const std::size_t boxVoxels =
    ObjectDistance::GrownBox(scene, so.label, MapMarginMm(scene, options)).Count();
  const BoundaryObject* own = scene.Boundary().FindObject(so.label);
  const double need = 21.0 * static_cast<double>(boxVoxels) +
                      4.0 * static_cast<double>(own != nullptr ? own->voxelCount : 0);
  if (need > static_cast<double>(options.maxWorkingBytes))
  {
    std::ostringstream out;
    out.precision(3);
    out << "margin QA: the " << so.name << " grown by " << largest << " mm spans " << boxVoxels
        << " voxels; its report would need " << need / 1073741824.0 << " GiB, more than the "
        << static_cast<double>(options.maxWorkingBytes) / 1073741824.0
        << " GiB allowed: give smaller margins";
    throw Error(out.str());
  }
}

// Per margin m, the squared distance (mm^2) within which a voxel centre lies in the dilated
// spheres: (r0 + m)^2.
std::vector<double> ReachSquared(double r0, const std::vector<double>& marginsMm)
{
  std::vector<double> reach2;
  for (double m : marginsMm)
  {
    reach2.push_back((r0 + m) * (r0 + m));
  }
  return reach2;
}

// What every phase of one object's inspection reads: the image, who owns each voxel, the
// object's distance map over its box grown by the largest margin, and per margin the squared
// distance (mm^2) within which a voxel centre lies in the object's dilated spheres.
template<typename T>
struct Inspection
{
  Inspection(const T* i,
             const Scene& s,
             const LabelVoxels& l,
             const QaOptions& o,
             std::uint16_t objectLabel,
             const ObjectDistance& d)
    : image(i)
    , scene(s)
    , grid(s.LabelGrid())
    , labels(l)
    , options(o)
    , label(objectLabel)
    , distance(d)
    , box(d.Box())
    , r0(s.VoxelSphereRadius())
    , reach2(ReachSquared(r0, o.marginsMm))
    , passMm(o.marginsMm.back() + std::max(0.0, o.passingTraceMm))
    , traceReach2((r0 + MapMarginMm(s, o)) * (r0 + MapMarginMm(s, o)))
  {
  }
  const T* image;
  const Scene& scene;
  const Grid& grid;
  const LabelVoxels& labels;
  const QaOptions& options;
  std::uint16_t label;
  const ObjectDistance& distance;
  const BoxIndex& box;
  double r0; // a boundary voxel's sphere radius before dilation (mm)
  std::vector<double> reach2;
  double passMm;      // how far beyond the spheres a passing structure's traced region reaches
  double traceReach2; // the squared distance (mm^2) the trace stops at: passMm plus a diagonal

  // The smallest reported margin whose shell holds a voxel at squared distance d2 (the largest
  // for one beyond them all).
  double MarginHolding(double d2) const
  {
    const std::size_t i =
      static_cast<std::size_t>(std::lower_bound(reach2.begin(), reach2.end(), d2) - reach2.begin());
    return options.marginsMm[std::min(i, reach2.size() - 1)];
  }
  // A voxel within the largest margin that no object owns: what the segmentation left out.
  bool LeftOut(std::size_t b, std::size_t v) const
  {
    return distance.Squared(b) <= reach2.back() && !labels.Has(v, label) && !labels.Any(v);
  }
};

// Pass 1: the object's own values, and every left-out shell voxel's value with the first margin
// whose shell holds it. NaN-marked voxels (float images) have no value to count.
template<typename T>
void CollectValues(const Inspection<T>& in,
                   std::vector<float>& inside,
                   std::vector<std::pair<std::uint8_t, float>>& shell)
{
  const T* image = in.image;
  for (std::size_t b = 0; b < in.box.Count(); ++b)
  {
    const std::size_t v = in.box.Linear(b);
    if (!(image[v] == image[v]))
    {
      continue;
    }
    if (in.labels.Has(v, in.label))
    {
      inside.push_back(static_cast<float>(image[v]));
      continue;
    }
    const double d2 = in.distance.Squared(b);
    if (d2 > in.reach2.back() || in.labels.Any(v))
    {
      continue;
    }
    const std::uint8_t bucket = static_cast<std::uint8_t>(
      std::lower_bound(in.reach2.begin(), in.reach2.end(), d2) - in.reach2.begin());
    shell.emplace_back(bucket, static_cast<float>(image[v]));
  }
}

// Each margin's shell statistics, from the shell voxels' values and first margins; returns the
// bytes of the list it sorts them in.
std::size_t SummariseShells(const std::vector<std::pair<std::uint8_t, float>>& shell,
                            float threshold,
                            const std::vector<double>& marginsMm,
                            std::vector<ShellStats>& shells)
{
  std::vector<float> values;
  for (std::size_t i = 0; i < marginsMm.size(); ++i)
  {
    values.clear();
    std::size_t bright = 0;
    for (const auto& [bucket, value] : shell)
    {
      if (bucket <= i)
      {
        values.push_back(value);
        bright += value > threshold ? 1 : 0;
      }
    }
    ShellStats stats;
    stats.marginMm = marginsMm[i];
    stats.brightShare =
      values.empty() ? 0.0 : static_cast<double>(bright) / static_cast<double>(values.size());
    stats.stats = Summarise(values);
    shells.push_back(stats);
  }
  return values.capacity() * sizeof(float);
}

// The search is for bright misses (contrast-filled vessels, enhancing tissue): an object no
// brighter than what surrounds it (a ventricle in T1, fat) has bright surroundings by nature.
// Empty when the object is brighter; else why it is not searched.
std::string NotSearchedReason(const ObjectQa& qa, double largest)
{
  const float around = qa.shells.back().stats.median;
  if (!(qa.shells.back().stats.voxels > 0 && !(qa.inside.median > around)))
  {
    return {};
  }
  std::ostringstream out;
  out.precision(4);
  out << "not searched: the " << qa.name << " is no brighter than its surroundings (median "
      << qa.inside.median << " inside, " << around << " in its " << Mm(largest)
      << " mm margin), so bright structures there are what surrounds it";
  return out.str();
}

// A label drawn inside the object's edge: its first shell still looks like the object.
bool EdgeLiesOutside(const ObjectQa& qa)
{
  const float around = qa.shells.back().stats.median;
  const float inner = qa.shells.front().stats.median;
  const float spread = qa.inside.p95 - qa.inside.median;
  return qa.shells.front().stats.voxels > 0 && qa.inside.median - around >= 2.0f * spread &&
         inner > 0.5f * (qa.inside.median + around);
}

// Pass 2's seeds: per box voxel, -1 where a left-out voxel is brighter than `threshold`, else 0.
template<typename T>
std::vector<std::int32_t> MarkBrightVoxels(const Inspection<T>& in, float threshold)
{
  std::vector<std::int32_t> component(in.box.Count(), 0);
  for (std::size_t b = 0; b < component.size(); ++b)
  {
    const std::size_t v = in.box.Linear(b);
    if (in.LeftOut(b, v) && static_cast<float>(in.image[v]) > threshold)
    {
      component[b] = -1;
    }
  }
  return component;
}

// Joins the unvisited bright voxels among p's 26 neighbours to structure `id` (queued to visit),
// and collects the other labels found there.
template<typename T>
void JoinNeighbours(const Inspection<T>& in,
                    const glm::ivec3& p,
                    std::int32_t id,
                    std::vector<std::int32_t>& component,
                    std::vector<std::size_t>& queue,
                    std::set<std::uint16_t>& touches)
{
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
      {
        const glm::ivec3 q = p + glm::ivec3(dx, dy, dz);
        if (!in.grid.ContainsIndex(q))
        {
          continue;
        }
        in.labels.Collect(in.grid.LinearIndex(q.x, q.y, q.z), in.label, touches);
        if (in.box.Contains(q))
        {
          const std::size_t c = in.box.FromIndex(q);
          if (component[c] == -1)
          {
            component[c] = id;
            queue.push_back(c);
          }
        }
      }
}

// The 26-connected structure of bright voxels that holds `seed`, numbered `id` in `component`.
template<typename T>
ShellStructure GrowStructure(const Inspection<T>& in,
                             std::size_t seed,
                             std::int32_t id,
                             std::vector<std::int32_t>& component,
                             std::vector<std::size_t>& queue)
{
  const glm::dvec3 spacing = in.grid.spacing;
  ShellStructure st;
  std::set<std::uint16_t> touches;
  double best2 = std::numeric_limits<double>::infinity();
  double worst2 = 0.0;
  glm::dvec3 sum(0.0);
  double total = 0.0;
  queue.assign(1, seed);
  component[seed] = id;
  while (!queue.empty())
  {
    const std::size_t b = queue.back();
    queue.pop_back();
    const glm::ivec3 p = in.box.Index(b);
    const std::size_t v = in.box.Linear(b);
    const glm::dvec3 world = in.grid.WorldFromIndex(glm::dvec3(p));
    ++st.voxels;
    sum += world;
    st.bounds.Add(world, 0.5 * glm::length(spacing));
    st.peak = std::max(st.peak, static_cast<float>(in.image[v]));
    total += static_cast<double>(in.image[v]);
    best2 = std::min(best2, in.distance.Squared(b));
    worst2 = std::max(worst2, in.distance.Squared(b));
    st.voxelIndices.push_back(static_cast<std::uint32_t>(v));
    JoinNeighbours(in, p, id, component, queue, touches);
  }
  st.volumeMm3 = static_cast<double>(st.voxels) * (spacing.x * spacing.y * spacing.z);
  st.centroidLps = sum / static_cast<double>(st.voxels);
  st.mean = static_cast<float>(total / static_cast<double>(st.voxels));
  st.nearestMm = std::sqrt(best2) - in.r0;
  st.firstMarginMm = in.MarginHolding(best2);
  st.wholeMarginMm = in.MarginHolding(worst2);
  st.reachMm = std::sqrt(worst2) - in.r0;
  st.touchesLabels.assign(touches.begin(), touches.end());
  std::sort(st.voxelIndices.begin(), st.voxelIndices.end());
  return st;
}

// Marks the box voxels of structures that lie in a tube's spheres (its radius plus half a
// voxel's diagonal, for the partial-volume rim), scanning every tube sphere over the box, and
// collects per structure the tubes that reach it.
template<typename T>
void MarkTubeVoxels(const Inspection<T>& in,
                    const std::vector<std::int32_t>& component,
                    std::vector<std::uint8_t>& inTube,
                    std::vector<std::set<int>>& tubes)
{
  const glm::dvec3 spacing = in.grid.spacing;
  for (const Tube& tube : in.scene.Tubes().Tubes())
  {
    for (const TubePoint& point : tube.points)
    {
      const double r = point.radiusInMm + in.r0;
      const glm::dvec3 c = in.grid.IndexFromWorld(point.positionInWorld);
      const glm::ivec3 lo = glm::max(glm::ivec3(glm::floor(c - r / spacing)), in.box.lo);
      const glm::ivec3 hi = glm::min(glm::ivec3(glm::ceil(c + r / spacing)), in.box.hi);
      for (int k = lo.z; k <= hi.z; ++k)
        for (int j = lo.y; j <= hi.y; ++j)
          for (int i = lo.x; i <= hi.x; ++i)
          {
            const std::size_t b = in.box.FromIndex({ i, j, k });
            if (component[b] <= 0 || inTube[b])
            {
              continue;
            }
            const glm::dvec3 world = in.grid.WorldFromIndex(glm::dvec3(i, j, k));
            if (glm::distance(world, point.positionInWorld) <= r)
            {
              inTube[b] = 1;
              tubes[static_cast<std::size_t>(component[b] - 1)].insert(tube.id);
            }
          }
    }
  }
}

// Which tubes reach each structure, and the share of its voxels they hold; returns the bytes of
// the tube mask.
template<typename T>
std::size_t FindTubesReaching(const Inspection<T>& in,
                              const std::vector<std::int32_t>& component,
                              std::vector<ShellStructure>& structures)
{
  std::vector<std::uint8_t> inTube(component.size(), 0);
  std::vector<std::set<int>> tubes(structures.size());
  MarkTubeVoxels(in, component, inTube, tubes);
  std::vector<std::uint64_t> tubeVoxels(structures.size(), 0);
  for (std::size_t b = 0; b < component.size(); ++b)
  {
    if (inTube[b])
    {
      ++tubeVoxels[static_cast<std::size_t>(component[b] - 1)];
    }
  }
  for (std::size_t s = 0; s < structures.size(); ++s)
  {
    ShellStructure& st = structures[s];
    st.touchesTubes.assign(tubes[s].begin(), tubes[s].end());
    st.shareInTubes = static_cast<double>(tubeVoxels[s]) / static_cast<double>(st.voxels);
  }
  return component.size();
}

// Running first and second moments of voxel centres (world, mm): their principal axes.
struct Moments
{
  double n = 0.0;
  glm::dvec3 sum{ 0.0 };
  glm::dmat3 outer{ 0.0 };
  void Add(const glm::dvec3& p)
  {
    n += 1.0;
    sum += p;
    outer += glm::outerProduct(p, p);
  }
  glm::dmat3 Covariance() const
  {
    const glm::dvec3 mean = sum / n;
    return outer / n - glm::outerProduct(mean, mean);
  }
};

// The eigenvalues of a symmetric 3x3 matrix, largest first, in closed form (the trigonometric
// solution of its characteristic cubic): no iteration, so no convergence to check.
glm::dvec3 SymmetricEigenvalues(const glm::dmat3& a)
{
  const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
  const double q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
  const double p2 = (a[0][0] - q) * (a[0][0] - q) + (a[1][1] - q) * (a[1][1] - q) +
                    (a[2][2] - q) * (a[2][2] - q) + 2.0 * off;
  if (!(p2 > 1e-18))
  {
    return glm::dvec3(q); // a multiple of the identity
  }
  const double p = std::sqrt(p2 / 6.0);
  const glm::dmat3 b = (a - q * glm::dmat3(1.0)) / p;
  const double r = std::clamp(glm::determinant(b) / 2.0, -1.0, 1.0);
  const double phi = std::acos(r) / 3.0;
  const double largest = q + 2.0 * p * std::cos(phi);
  const double smallest = q + 2.0 * p * std::cos(phi + 2.0 * 3.14159265358979323846 / 3.0);
  return { largest, 3.0 * q - largest - smallest, smallest };
}

// The principal axes' spreads and the shape they give (see ShellStructure::shape).
void SetShape(const Moments& moments, ShellStructure& st)
{
  const glm::dvec3 l = glm::max(SymmetricEigenvalues(moments.Covariance()), glm::dvec3(0.0));
  st.axesMm = glm::sqrt(l);
  if (l.x > 0.0 && l.x >= 4.0 * l.y)
    st.shape = "tube";
  else if (l.y > 0.0 && l.y >= 4.0 * l.z)
    st.shape = "sheet";
  else
    st.shape = "blob";
}

// A voxel the trace past the shell may enter: beyond the largest margin's shell, within the
// trace's reach, in no object, brighter than `threshold` and not yet traced for this structure.
template<typename T>
bool Traceable(const Inspection<T>& in,
               float threshold,
               std::int32_t stamp,
               const std::vector<std::int32_t>& component,
               std::size_t b)
{
  const double d2 = in.distance.Squared(b);
  if (component[b] > 0 || component[b] == stamp || d2 <= in.reach2.back() || d2 > in.traceReach2)
  {
    return false;
  }
  const std::size_t v = in.box.Linear(b);
  return static_cast<float>(in.image[v]) > threshold && !in.labels.Has(v, in.label) &&
         !in.labels.Any(v);
}

// Queues the traceable 26-neighbours of grid voxel p, stamped as traced.
template<typename T>
void QueueTraceable(const Inspection<T>& in,
                    float threshold,
                    std::int32_t stamp,
                    const glm::ivec3& p,
                    std::vector<std::int32_t>& component,
                    std::vector<std::size_t>& queue)
{
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
      {
        const glm::ivec3 q = p + glm::ivec3(dx, dy, dz);
        if (in.box.Contains(q) && Traceable(in, threshold, stamp, component, in.box.FromIndex(q)))
        {
          component[in.box.FromIndex(q)] = stamp;
          queue.push_back(in.box.FromIndex(q));
        }
      }
}

// Follows structure `id`'s bright region out of the largest margin's shell, as far as the trace
// reaches, adding the traced voxels to `moments`; sets whether it passes through (reaches the
// trace's far edge or the image's edge) and how far it reaches. Traced voxels are stamped
// -(id + 1) in `component`, so each structure traces on its own.
template<typename T>
void TraceBeyondShell(const Inspection<T>& in,
                      float threshold,
                      std::int32_t id,
                      std::vector<std::int32_t>& component,
                      std::vector<std::size_t>& queue,
                      Moments& moments,
                      ShellStructure& st)
{
  const std::int32_t stamp = -(id + 1);
  queue.clear();
  for (std::uint32_t v : st.voxelIndices)
  {
    QueueTraceable(in, threshold, stamp, in.grid.IndexFromLinear(v), component, queue);
  }
  double far2 = 0.0;
  bool leavesImage = false;
  while (!queue.empty())
  {
    const std::size_t b = queue.back();
    queue.pop_back();
    const glm::ivec3 p = in.box.Index(b);
    far2 = std::max(far2, in.distance.Squared(b));
    leavesImage = leavesImage || glm::any(glm::equal(p, glm::ivec3(0))) ||
                  glm::any(glm::equal(p, in.grid.dims - 1));
    moments.Add(in.grid.WorldFromIndex(glm::dvec3(p)));
    QueueTraceable(in, threshold, stamp, p, component, queue);
  }
  if (far2 > 0.0)
  {
    st.reachMm = std::sqrt(far2) - in.r0;
  }
  st.passing = leavesImage || st.reachMm >= in.passMm;
}

// Each structure's shape, and for those big and bright enough to be flagged (at least
// minStructureMm3, mean at least `clear`) whether it passes through the margin.
template<typename T>
void MeasurePassing(const Inspection<T>& in,
                    float threshold,
                    float clear,
                    std::vector<std::int32_t>& component,
                    std::vector<ShellStructure>& structures)
{
  std::vector<std::size_t> queue;
  for (std::size_t s = 0; s < structures.size(); ++s)
  {
    ShellStructure& st = structures[s];
    Moments moments;
    for (std::uint32_t v : st.voxelIndices)
    {
      moments.Add(in.grid.WorldFromIndex(glm::dvec3(in.grid.IndexFromLinear(v))));
    }
    if (st.volumeMm3 >= in.options.minStructureMm3 && st.mean >= clear)
    {
      TraceBeyondShell(
        in, threshold, static_cast<std::int32_t>(s) + 1, component, queue, moments, st);
    }
    SetShape(moments, st);
  }
}

// Pass 2: the bright left-out shell voxels (brighter than `threshold`), joined into
// 26-connected structures with the tubes that reach them, their shapes and whether those at least
// `clear` on average pass through the margin, largest first. Returns the bytes of the buffers it
// used.
template<typename T>
std::size_t FindStructures(const Inspection<T>& in,
                           float threshold,
                           float clear,
                           std::vector<ShellStructure>& structures)
{
  std::vector<std::int32_t> component = MarkBrightVoxels(in, threshold);
  std::size_t bytes = component.size() * sizeof(std::int32_t);
  std::vector<std::size_t> queue;
  for (std::size_t seed = 0; seed < component.size(); ++seed)
  {
    if (component[seed] == -1)
    {
      const std::int32_t id = static_cast<std::int32_t>(structures.size()) + 1;
      structures.push_back(GrowStructure(in, seed, id, component, queue));
    }
  }
  if (!structures.empty())
  {
    bytes += FindTubesReaching(in, component, structures);
    MeasurePassing(in, threshold, clear, component, structures);
  }
  std::stable_sort(structures.begin(),
                   structures.end(),
                   [](const ShellStructure& a, const ShellStructure& b)
                   { return a.voxels > b.voxels; });
  return bytes;
}

// On how many of the 6 axis directions from a structure's centroid the object lies, within
// the object's index box.
template<typename T>
int EnclosedSides(const Inspection<T>& in, const BoundaryObject& object, const glm::dvec3& centroid)
{
  const glm::ivec3 c = glm::ivec3(glm::round(in.grid.IndexFromWorld(centroid)));
  int sides = 0;
  for (int a = 0; a < 3; ++a)
    for (int sign = -1; sign <= 1; sign += 2)
    {
      for (glm::ivec3 p = c; p[a] >= object.boundsMin[a] && p[a] <= object.boundsMax[a];
           p[a] += sign)
      {
        if (in.grid.ContainsIndex(p) && in.labels.Has(in.grid.LinearIndex(p.x, p.y, p.z), in.label))
        {
          ++sides;
          break;
        }
      }
    }
  return sides;
}

// How many of an object's structures each verdict went to.
struct VerdictCounts
{
  std::size_t flagged = 0;
  std::size_t noise = 0;
  std::size_t explained = 0;
  std::size_t passing = 0;
};

// Why a flagged structure is a likely miss, in plain words.
void DescribeMiss(const ShellStructure& st,
                  const ObjectQa& qa,
                  bool inTube,
                  bool notch,
                  std::ostream& why)
{
  why << Mm(st.volumeMm3) << " mm3 brighter than 95% of the " << qa.name << " (mean " << st.mean
      << ", peak " << st.peak << ", its p95 " << qa.inside.p95 << "), in no object, from the "
      << Mm(st.firstMarginMm) << " mm margin on";
  if (notch)
  {
    why << "; it lies in a notch of the " << qa.name << " (the object on " << st.enclosedSides
        << " of 6 sides)";
    if (inTube)
    {
      why << " where tube " << st.touchesTubes.front() << " enters";
    }
    why << ": the label may leave out a hilum or neck";
    if (st.passing)
    {
      why << " (it runs on past the margin, as a " << st.shape << ")";
    }
  }
  else if (!st.touchesTubes.empty())
  {
    why << "; it touches tube " << st.touchesTubes.front()
        << " but is mostly outside it: a likely miss";
  }
  else
  {
    why << ": in neither the label map nor the tubes, a likely miss";
  }
  if (!st.touchesLabels.empty())
  {
    why << "; it touches label " << st.touchesLabels.front();
  }
}

// A structure's verdict (noise, a segmented vessel passing the object, or flagged as a likely
// miss) and its reason; only a flagged one keeps its voxels.
void JudgeStructure(ShellStructure& st,
                    const ObjectQa& qa,
                    const QaOptions& options,
                    VerdictCounts& counts)
{
  const float threshold = qa.inside.p95;
  const float clear = threshold + (threshold - qa.inside.median);
  std::ostringstream why;
  why.precision(4); // intensities to 4 significant digits
  const bool inTube = st.shareInTubes >= 0.5 && !st.touchesTubes.empty();
  const bool notch = st.enclosedSides >= 4;
  if (st.volumeMm3 < options.minStructureMm3)
  {
    why << "smaller than " << Mm(options.minStructureMm3) << " mm3: noise or partial volume";
    ++counts.noise;
  }
  else if (!(st.mean >= clear))
  {
    why << "mean " << st.mean << " is not clearly brighter than the " << qa.name << " (under "
        << clear << "): noise at its own brightness";
    ++counts.noise;
  }
  else if (inTube && !notch)
  {
    why << "tube " << st.touchesTubes.front() << " holds "
        << static_cast<int>(std::round(100.0 * st.shareInTubes))
        << "% of it: a segmented vessel passing the " << qa.name;
    ++counts.explained;
  }
  else if (st.passing && !notch)
  {
    why << "a " << st.shape << " that runs on past the " << Mm(options.marginsMm.back())
        << " mm margin (traced to " << Mm(st.reachMm)
        << " mm or the image's edge): anatomy passing the " << qa.name
        << " (a vessel, a sinus, a membrane), not part of it";
    ++counts.passing;
  }
  else
  {
    st.flagged = true;
    ++counts.flagged;
    DescribeMiss(st, qa, inTube, notch, why);
  }
  if (!st.flagged)
  {
    st.voxelIndices.clear();
    st.voxelIndices.shrink_to_fit();
  }
  st.reason = why.str();
}

// "2 segmented vessels, 1 passing structure and 3 noise-sized bright spots": the unflagged
// verdicts that occurred.
std::string ListVerdicts(const VerdictCounts& n)
{
  std::vector<std::string> parts;
  auto add = [&](std::size_t count, const char* one, const char* many)
  {
    if (count > 0)
      parts.push_back(std::to_string(count) + " " + (count > 1 ? many : one));
  };
  add(n.explained, "segmented vessel", "segmented vessels");
  add(n.passing, "passing structure", "passing structures");
  add(n.noise, "noise-sized bright spot", "noise-sized bright spots");
  std::string text;
  for (std::size_t i = 0; i < parts.size(); ++i)
  {
    text += (i == 0 ? "" : i + 1 == parts.size() ? " and " : ", ") + parts[i];
  }
  return text;
}

// The object's summary in plain words, once its structures are judged.
std::string ObjectSummary(const ObjectQa& qa, const VerdictCounts& n, const QaOptions& options)
{
  const double largest = options.marginsMm.back();
  std::ostringstream summary;
  summary.precision(4);
  if (qa.edgeOutside)
  {
    summary << "likely under-segmented all round: its " << Mm(options.marginsMm.front())
            << " mm shell (median " << qa.shells.front().stats.median
            << ") is nearer its own brightness (" << qa.inside.median
            << ") than its surroundings' (" << qa.shells.back().stats.median
            << "); the edge lies outside the label";
    if (n.flagged > 0)
      summary << "; and ";
  }
  else if (n.flagged > 0)
  {
    summary << "likely under-segmented: ";
  }
  if (n.flagged > 0)
  {
    summary << n.flagged << " bright structure" << (n.flagged > 1 ? "s" : "") << " in its "
            << Mm(largest) << " mm margin that no object holds";
    if (n.passing > 0)
      summary << " (and " << n.passing << " passing through it, not counted)";
  }
  else if (qa.edgeOutside)
  {
    // The edge is the whole finding.
  }
  else if (n.noise + n.explained + n.passing > 0)
  {
    summary << "complete: in its margin only " << ListVerdicts(n);
  }
  else
  {
    summary << "complete: nothing in its " << Mm(largest)
            << " mm margin is brighter than its own 95th percentile";
  }
  return summary.str();
}

// What one object's shell holds, from its distance map: the object's and each margin's values,
// then the bright structures in the largest margin and the verdicts on them. `workingBytes` is
// set to the most its buffers held.
template<typename T>
ObjectQa InspectObject(const T* image,
                       const Scene& scene,
                       const LabelVoxels& labels,
                       std::size_t object,
                       const QaOptions& options,
                       std::size_t& workingBytes)
{
  const SceneObject& so = scene.Object(object);
  ObjectQa qa;
  qa.object = object;
  qa.label = so.label;
  qa.name = so.name;
  CheckWorkingBytes(scene, so, options);
  const ObjectDistance distance(scene, so.label, MapMarginMm(scene, options));
  const Inspection<T> in(image, scene, labels, options, so.label, distance);
  std::vector<float> inside;
  std::vector<std::pair<std::uint8_t, float>> shell;
  CollectValues(in, inside, shell);
  workingBytes = distance.MemoryBytes() + inside.capacity() * sizeof(float) +
                 shell.capacity() * sizeof(shell[0]);
  qa.inside = Summarise(inside);
  workingBytes += SummariseShells(shell, qa.inside.p95, options.marginsMm, qa.shells);
  if (qa.inside.voxels == 0)
  {
    qa.reason = "no voxels";
    return qa;
  }
  qa.reason = NotSearchedReason(qa, options.marginsMm.back());
  if (!qa.reason.empty())
  {
    return qa;
  }
  qa.edgeOutside = EdgeLiesOutside(qa);
  const float clear = qa.inside.p95 + (qa.inside.p95 - qa.inside.median);
  workingBytes += FindStructures(in, qa.inside.p95, clear, qa.structures);
  const BoundaryObject* bounds = scene.Boundary().FindObject(so.label);
  VerdictCounts counts;
  for (ShellStructure& st : qa.structures)
  {
    st.enclosedSides = EnclosedSides(in, *bounds, st.centroidLps);
    JudgeStructure(st, qa, options, counts);
  }
  qa.flagged = counts.flagged > 0 || qa.edgeOutside;
  qa.reason = ObjectSummary(qa, counts, options);
  return qa;
}

void CheckMargins(const std::vector<double>& margins)
{
  if (margins.empty() || margins.size() > 64)
  {
    throw Error("QA margins: give 1 to 64 margins");
  }
  for (std::size_t i = 0; i < margins.size(); ++i)
  {
    if (!(margins[i] >= 0.0) || margins[i] > DisplayLimits::kMaxLabelMarginMm ||
        (i > 0 && !(margins[i] > margins[i - 1])))
    {
      std::ostringstream out;
      out << "QA margins: " << margins[i] << " mm is not allowed (margins ascend, from 0 to "
          << DisplayLimits::kMaxLabelMarginMm << " mm)";
      throw Error(out.str());
    }
  }
}

} // namespace

QaReport MarginQa(const Scene& scene, const QaOptions& options)
{
  CheckMargins(options.marginsMm);
  QaReport report;
  report.marginsMm = options.marginsMm;
  report.minStructureMm3 = options.minStructureMm3;
  const LabelVoxels labels(scene);
  for (std::size_t o = 0; o < scene.Objects().size(); ++o)
  {
    if (scene.Object(o).kind != ObjectKind::Label)
    {
      continue;
    }
    std::size_t bytes = 0;
    report.objects.push_back(scene.Image().Visit(
      [&](const auto* image) { return InspectObject(image, scene, labels, o, options, bytes); }));
    report.peakWorkingBytes = std::max(report.peakWorkingBytes, bytes);
  }
  return report;
}

Camera SuggestedView(const Scene& scene,
                     const ObjectQa& object,
                     const ShellStructure& structure,
                     double marginMm,
                     int width,
                     int height)
{
  Bounds bounds = ObjectBounds(scene, object.label, marginMm);
  const glm::dvec3 centre = bounds.Centre();
  glm::dvec3 out = structure.centroidLps - centre;
  if (glm::length(out) < 1e-6)
  {
    out = { 0.0, -1.0, 0.0 }; // at the centre: look from the front (anterior is -y)
  }
  out = glm::normalize(out);
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.focalPoint = structure.centroidLps;
  camera.position = structure.centroidLps + 100.0 * out;
  camera.viewUp = std::abs(out.z) > 0.9 ? glm::dvec3(0.0, -1.0, 0.0) : glm::dvec3(0.0, 0.0, 1.0);
  bounds.Add(structure.bounds.lo);
  bounds.Add(structure.bounds.hi);
  return FrameBounds(camera, bounds, 0.08);
}

std::vector<std::uint32_t> DilatedObjectVoxels(const Scene& scene,
                                               std::size_t object,
                                               double marginMm)
{
  CheckMargins({ marginMm });
  const SceneObject& so = scene.Object(object);
  if (so.kind != ObjectKind::Label)
  {
    throw Error("export: " + so.name + " is a tube, not a label object");
  }
  const LabelVoxels labels(scene);
  const ObjectDistance distance(scene, so.label, marginMm);
  const double r = scene.VoxelSphereRadius() + marginMm;
  const BoxIndex& box = distance.Box();
  std::vector<std::uint32_t> voxels;
  for (std::size_t b = 0; b < box.Count(); ++b)
  {
    const std::size_t v = box.Linear(b);
    if (labels.Has(v, so.label) || (!labels.Any(v) && distance.Squared(b) <= r * r))
    {
      voxels.push_back(static_cast<std::uint32_t>(v));
    }
  }
  return voxels;
}

} // namespace segrc
