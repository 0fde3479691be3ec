#include "MarginQa.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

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

// What one object's shell holds, from its distance map.
template<typename T>
ObjectQa InspectObject(const T* image,
                       const Scene& scene,
                       const LabelVoxels& labels,
                       std::size_t object,
                       const QaOptions& options,
                       std::size_t& workingBytes)
{
  const SceneObject& so = scene.Object(object);
  const Grid& grid = scene.LabelGrid();
  ObjectQa qa;
  qa.object = object;
  qa.label = so.label;
  qa.name = so.name;
  const double r0 = scene.VoxelSphereRadius();
  const double largest = options.marginsMm.back();
  // What the buffers below will need, at most: per box voxel the distance (4), the component (4),
  // the tube mask (1), a shell entry (8) and its value in one margin's list (4); per object
  // voxel its value (4).
  const std::size_t boxVoxels = ObjectDistance::GrownBox(scene, so.label, largest).Count();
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
  const ObjectDistance distance(scene, so.label, largest);
  const BoxIndex& box = distance.Box();
  const std::size_t count = box.Count();

  std::vector<double> reach2;
  for (double m : options.marginsMm)
  {
    reach2.push_back((r0 + m) * (r0 + m));
  }
  // Pass 1: the object's own values, and every left-out shell voxel's value with the first
  // margin whose shell holds it. NaN-marked voxels (float images) have no value to count.
  std::vector<float> inside;
  std::vector<std::pair<std::uint8_t, float>> shell;
  for (std::size_t b = 0; b < count; ++b)
  {
    const std::size_t v = box.Linear(b);
    if (!(image[v] == image[v]))
    {
      continue;
    }
    if (labels.Has(v, so.label))
    {
      inside.push_back(static_cast<float>(image[v]));
      continue;
    }
    const double d2 = distance.Squared(b);
    if (d2 > reach2.back() || labels.Any(v))
    {
      continue;
    }
    const std::uint8_t bucket = static_cast<std::uint8_t>(
      std::lower_bound(reach2.begin(), reach2.end(), d2) - reach2.begin());
    shell.emplace_back(bucket, static_cast<float>(image[v]));
  }
  workingBytes = distance.MemoryBytes() + inside.capacity() * sizeof(float) +
                 shell.capacity() * sizeof(shell[0]);
  qa.inside = Summarise(inside);
  const float threshold = qa.inside.p95;
  std::vector<float> values;
  for (std::size_t i = 0; i < reach2.size(); ++i)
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
    stats.marginMm = options.marginsMm[i];
    stats.brightShare =
      values.empty() ? 0.0 : static_cast<double>(bright) / static_cast<double>(values.size());
    stats.stats = Summarise(values);
    qa.shells.push_back(stats);
  }
  workingBytes += values.capacity() * sizeof(float);
  if (qa.inside.voxels == 0)
  {
    qa.reason = "no voxels";
    return qa;
  }

  // The search is for bright misses (contrast-filled vessels, enhancing tissue): an object no
  // brighter than what surrounds it (a ventricle in T1, fat) has bright surroundings by nature.
  const float around = qa.shells.back().stats.median;
  if (qa.shells.back().stats.voxels > 0 && !(qa.inside.median > around))
  {
    std::ostringstream out;
    out.precision(4);
    out << "not searched: the " << qa.name << " is no brighter than its surroundings (median "
        << qa.inside.median << " inside, " << around << " in its " << Mm(largest)
        << " mm margin), so bright structures there are what surrounds it";
    qa.reason = out.str();
    return qa;
  }

  // A label drawn inside the object's edge: its first shell still looks like the object.
  const float inner = qa.shells.front().stats.median;
  const float spread = qa.inside.p95 - qa.inside.median;
  qa.edgeOutside = qa.shells.front().stats.voxels > 0 &&
                   qa.inside.median - around >= 2.0f * spread &&
                   inner > 0.5f * (qa.inside.median + around);

  // Pass 2: bright left-out shell voxels, joined into 26-connected structures.
  std::vector<std::int32_t> component(count, 0);
  for (std::size_t b = 0; b < count; ++b)
  {
    const std::size_t v = box.Linear(b);
    if (distance.Squared(b) <= reach2.back() && !labels.Has(v, so.label) && !labels.Any(v) &&
        static_cast<float>(image[v]) > threshold)
    {
      component[b] = -1;
    }
  }
  workingBytes += count * sizeof(std::int32_t);
  const glm::dvec3 spacing = grid.spacing;
  const double voxelMm3 = spacing.x * spacing.y * spacing.z;
  std::vector<std::size_t> queue;
  std::vector<double> nearest2;
  for (std::size_t seed = 0; seed < count; ++seed)
  {
    if (component[seed] != -1)
    {
      continue;
    }
    const std::int32_t id = static_cast<std::int32_t>(qa.structures.size()) + 1;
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
      const glm::ivec3 p = box.Index(b);
      const std::size_t v = box.Linear(b);
      const glm::dvec3 world = grid.WorldFromIndex(glm::dvec3(p));
      ++st.voxels;
      sum += world;
      st.bounds.Add(world, 0.5 * glm::length(spacing));
      st.peak = std::max(st.peak, static_cast<float>(image[v]));
      total += static_cast<double>(image[v]);
      best2 = std::min(best2, distance.Squared(b));
      worst2 = std::max(worst2, distance.Squared(b));
      st.voxelIndices.push_back(static_cast<std::uint32_t>(v));
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
          {
            const glm::ivec3 q = p + glm::ivec3(dx, dy, dz);
            if (!grid.ContainsIndex(q))
            {
              continue;
            }
            const std::size_t w = grid.LinearIndex(q.x, q.y, q.z);
            labels.Collect(w, so.label, touches);
            if (box.Contains(q))
            {
              const std::size_t c = box.FromIndex(q);
              if (component[c] == -1)
              {
                component[c] = id;
                queue.push_back(c);
              }
            }
          }
    }
    st.volumeMm3 = static_cast<double>(st.voxels) * voxelMm3;
    st.centroidLps = sum / static_cast<double>(st.voxels);
    st.mean = static_cast<float>(total / static_cast<double>(st.voxels));
    st.nearestMm = std::sqrt(best2) - r0;
    // The shell of margin i holds a voxel whose squared distance is at most reach2[i].
    auto margin = [&](double d2)
    {
      const std::size_t i = static_cast<std::size_t>(
        std::lower_bound(reach2.begin(), reach2.end(), d2) - reach2.begin());
      return options.marginsMm[std::min(i, reach2.size() - 1)];
    };
    st.firstMarginMm = margin(best2);
    st.wholeMarginMm = margin(worst2);
    st.touchesLabels.assign(touches.begin(), touches.end());
    std::sort(st.voxelIndices.begin(), st.voxelIndices.end());
    qa.structures.push_back(std::move(st));
  }

  // Which tubes reach each structure: every tube sphere (its radius plus half a voxel's
  // diagonal, for the partial-volume rim) scanned over the box.
  if (!qa.structures.empty())
  {
    std::vector<std::uint8_t> inTube(count, 0);
    std::vector<std::set<int>> tubes(qa.structures.size());
    for (const Tube& tube : scene.Tubes().Tubes())
    {
      for (const TubePoint& point : tube.points)
      {
        const double r = point.radiusInMm + r0;
        const glm::dvec3 c = grid.IndexFromWorld(point.positionInWorld);
        const glm::ivec3 lo = glm::max(glm::ivec3(glm::floor(c - r / spacing)), box.lo);
        const glm::ivec3 hi = glm::min(glm::ivec3(glm::ceil(c + r / spacing)), box.hi);
        for (int k = lo.z; k <= hi.z; ++k)
          for (int j = lo.y; j <= hi.y; ++j)
            for (int i = lo.x; i <= hi.x; ++i)
            {
              const std::size_t b = box.FromIndex({ i, j, k });
              if (component[b] <= 0 || inTube[b])
              {
                continue;
              }
              const glm::dvec3 world = grid.WorldFromIndex(glm::dvec3(i, j, k));
              if (glm::distance(world, point.positionInWorld) <= r)
              {
                inTube[b] = 1;
                tubes[static_cast<std::size_t>(component[b] - 1)].insert(tube.id);
              }
            }
      }
    }
    std::vector<std::uint64_t> tubeVoxels(qa.structures.size(), 0);
    for (std::size_t b = 0; b < count; ++b)
    {
      if (inTube[b])
      {
        ++tubeVoxels[static_cast<std::size_t>(component[b] - 1)];
      }
    }
    workingBytes += count;
    for (std::size_t s = 0; s < qa.structures.size(); ++s)
    {
      ShellStructure& st = qa.structures[s];
      st.touchesTubes.assign(tubes[s].begin(), tubes[s].end());
      st.shareInTubes = static_cast<double>(tubeVoxels[s]) / static_cast<double>(st.voxels);
    }
  }
  std::stable_sort(qa.structures.begin(),
                   qa.structures.end(),
                   [](const ShellStructure& a, const ShellStructure& b)
                   { return a.voxels > b.voxels; });

  // On which of the 6 axis directions from each structure's centroid the object lies.
  const BoundaryObject* bounds = scene.Boundary().FindObject(so.label);
  for (ShellStructure& st : qa.structures)
  {
    const glm::ivec3 c = glm::ivec3(glm::round(grid.IndexFromWorld(st.centroidLps)));
    for (int a = 0; a < 3; ++a)
      for (int sign = -1; sign <= 1; sign += 2)
      {
        for (glm::ivec3 p = c; p[a] >= bounds->boundsMin[a] && p[a] <= bounds->boundsMax[a];
             p[a] += sign)
        {
          if (grid.ContainsIndex(p) && labels.Has(grid.LinearIndex(p.x, p.y, p.z), so.label))
          {
            ++st.enclosedSides;
            break;
          }
        }
      }
  }

  // The verdicts, in plain words.
  std::size_t flagged = 0;
  std::size_t noise = 0;
  std::size_t explained = 0;
  const float clear = threshold + (threshold - qa.inside.median);
  for (ShellStructure& st : qa.structures)
  {
    std::ostringstream why;
    why.precision(4); // intensities to 4 significant digits
    const bool inTube = st.shareInTubes >= 0.5 && !st.touchesTubes.empty();
    const bool notch = st.enclosedSides >= 4;
    if (st.volumeMm3 < options.minStructureMm3)
    {
      why << "smaller than " << Mm(options.minStructureMm3) << " mm3: noise or partial volume";
      ++noise;
    }
    else if (!(st.mean >= clear))
    {
      why << "mean " << st.mean << " is not clearly brighter than the " << qa.name << " (under "
          << clear << "): noise at its own brightness";
      ++noise;
    }
    else if (inTube && !notch)
    {
      why << "tube " << st.touchesTubes.front() << " holds "
          << static_cast<int>(std::round(100.0 * st.shareInTubes))
          << "% of it: a segmented vessel passing the " << qa.name;
      ++explained;
    }
    else
    {
      st.flagged = true;
      ++flagged;
      why << Mm(st.volumeMm3) << " mm3 brighter than 95% of the " << qa.name << " (mean " << st.mean
          << ", peak " << st.peak << ", its p95 " << threshold << "), in no object, from the "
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
    if (!st.flagged)
    {
      st.voxelIndices.clear();
      st.voxelIndices.shrink_to_fit();
    }
    st.reason = why.str();
  }
  qa.flagged = flagged > 0 || qa.edgeOutside;
  std::ostringstream summary;
  summary.precision(4);
  if (qa.edgeOutside)
  {
    summary << "likely under-segmented all round: its " << Mm(options.marginsMm.front())
            << " mm shell (median " << inner << ") is nearer its own brightness ("
            << qa.inside.median << ") than its surroundings' (" << around
            << "); the edge lies outside the label";
    if (flagged > 0)
      summary << "; and ";
  }
  else if (flagged > 0)
  {
    summary << "likely under-segmented: ";
  }
  if (flagged > 0)
  {
    summary << flagged << " bright structure" << (flagged > 1 ? "s" : "") << " in its "
            << Mm(largest) << " mm margin that no object holds";
  }
  else if (qa.edgeOutside)
  {
  }
  else if (noise + explained > 0)
  {
    summary << "complete: in its margin only";
    if (explained > 0)
      summary << " " << explained << " segmented vessel" << (explained > 1 ? "s" : "");
    if (explained > 0 && noise > 0)
      summary << " and";
    if (noise > 0)
      summary << " " << noise << " noise-sized bright spot" << (noise > 1 ? "s" : "");
  }
  else
  {
    summary << "complete: nothing in its " << Mm(largest)
            << " mm margin is brighter than its own 95th percentile";
  }
  qa.reason = summary.str();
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
