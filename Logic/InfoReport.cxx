#include "InfoReport.h"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <limits>
#include <ostream>

#include "BoundaryVoxels.h"
#include "DataWindow.h"
#include "PrintableText.h"

namespace segrc
{

namespace
{
double MiB(std::size_t bytes)
{
  return static_cast<double>(bytes) / (1024.0 * 1024.0);
}

// -0 prints as "-0"; a direction matrix's zeros are plain zeros to a reader.
double NoNegativeZero(double v)
{
  return v == 0.0 ? 0.0 : v;
}

void WriteGeometry(const Grid& g, std::ostream& out)
{
  out << "  dimensions   " << g.dims.x << " x " << g.dims.y << " x " << g.dims.z << " ("
      << g.VoxelCount() << " voxels)\n"
      << "  spacing (mm) " << g.spacing.x << " x " << g.spacing.y << " x " << g.spacing.z << "\n"
      << "  origin (LPS) " << g.origin.x << ", " << g.origin.y << ", " << g.origin.z << "\n"
      << "  direction    ";
  for (int r = 0; r < 3; ++r)
  {
    out << (r ? " | " : "") << NoNegativeZero(g.direction[0][r]) << " "
        << NoNegativeZero(g.direction[1][r]) << " " << NoNegativeZero(g.direction[2][r]);
  }
  glm::dvec3 lo(std::numeric_limits<double>::infinity());
  glm::dvec3 hi(-std::numeric_limits<double>::infinity());
  for (int c = 0; c < 8; ++c)
  {
    const glm::dvec3 corner = g.WorldFromIndex(
      { (c & 1) ? g.dims.x - 1 : 0, (c & 2) ? g.dims.y - 1 : 0, (c & 4) ? g.dims.z - 1 : 0 });
    lo = glm::min(lo, corner);
    hi = glm::max(hi, corner);
  }
  out << "\n  voxel centres span (LPS mm) x [" << lo.x << ", " << hi.x << "] y [" << lo.y << ", "
      << hi.y << "] z [" << lo.z << ", " << hi.z << "]\n";
}

void WriteLabels(const Study& study, const LabelMap& labels, std::size_t layer, std::ostream& out)
{
  out << "\nLabel map: " << study.files.labels;
  if (!study.moreLayers.empty())
  {
    out << ", layer " << layer + 1 << " of " << study.moreLayers.size() + 1
        << " (segments of different layers may overlap)";
  }
  out << "\n";
  const auto start = std::chrono::steady_clock::now();
  const BoundaryVoxels boundary = ExtractBoundaryVoxels(labels);
  const double ms =
    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  out << "  " << labels.Objects().size() << " objects; labels take 2 bytes/voxel ("
      << MiB(labels.MemoryBytes()) << " MiB); " << boundary.indices.size()
      << " boundary voxels at 4 bytes each (" << MiB(boundary.MemoryBytes())
      << " MiB), extracted in " << ms << " ms\n";
  out << "  " << std::setw(6) << "label"
      << "  " << std::left << std::setw(20) << "name" << std::right << std::setw(10) << "voxels"
      << std::setw(10) << "boundary"
      << "  index bounds (i, j, k)      world bounds (LPS mm)\n";
  const Grid& g = labels.GetGrid();
  for (std::size_t o = 0; o < boundary.objects.size(); ++o)
  {
    const BoundaryObject& b = boundary.objects[o];
    const glm::dvec3 w0 = g.WorldFromIndex(glm::dvec3(b.boundsMin));
    const glm::dvec3 w1 = g.WorldFromIndex(glm::dvec3(b.boundsMax));
    const glm::dvec3 lo = glm::min(w0, w1);
    const glm::dvec3 hi = glm::max(w0, w1);
    out << "  " << std::setw(6) << b.label << "  " << std::left << std::setw(20)
        << PrintableText(labels.Objects()[o].name) << std::right << std::setw(10) << b.voxelCount
        << std::setw(10) << b.count << "  [" << b.boundsMin.x << ".." << b.boundsMax.x << ", "
        << b.boundsMin.y << ".." << b.boundsMax.y << ", " << b.boundsMin.z << ".." << b.boundsMax.z
        << "]  (" << lo.x << ", " << lo.y << ", " << lo.z << ") .. (" << hi.x << ", " << hi.y
        << ", " << hi.z << ")\n";
  }
}

struct TubeStats
{
  std::size_t tubes = 0;
  std::size_t points = 0;
  double minRadius = std::numeric_limits<double>::infinity();
  double maxRadius = 0.0;
  void Add(const Tube& t)
  {
    ++tubes;
    points += t.points.size();
    for (const TubePoint& p : t.points)
    {
      minRadius = std::min(minRadius, p.radiusInMm);
      maxRadius = std::max(maxRadius, p.radiusInMm);
    }
  }
};

void WriteTubes(const Study& study, std::ostream& out)
{
  const VesselTree& tree = study.tubes;
  TubeStats all;
  for (const Tube& t : tree.Tubes())
  {
    all.Add(t);
  }
  const std::vector<int> roots = tree.Roots();
  out << "\nVessel tubes: " << study.files.tubes << "\n  " << all.tubes << " tubes, " << all.points
      << " points, radius " << all.minRadius << " .. " << all.maxRadius << " mm, " << roots.size()
      << " trees (roots:";
  for (std::size_t r = 0; r < roots.size() && r < 20; ++r)
  {
    out << " " << roots[r];
  }
  out << (roots.size() > 20 ? " ...)\n" : ")\n");
  std::size_t shown = 0;
  for (const int root : roots)
  {
    if (++shown > 20)
    {
      out << "  ... " << roots.size() - 20 << " more trees\n";
      break;
    }
    TubeStats s;
    for (const int id : tree.Subtree(root))
    {
      s.Add(*tree.FindTube(id));
    }
    const Tube& r = *tree.FindTube(root);
    out << "  tree at tube " << root
        << (r.name.empty() ? "" : " (\"" + PrintableText(r.name) + "\")") << ": " << s.tubes
        << " tubes, " << s.points << " points, radius " << s.minRadius << " .. " << s.maxRadius
        << " mm\n";
  }
}
} // namespace

void WriteInfoReport(const Study& study, std::ostream& out)
{
  out << std::setprecision(6);
  const Volume& image = study.image;
  out << "Image: " << study.files.image << "\n";
  WriteGeometry(image.GetGrid(), out);
  const Volume::Range range = image.ComputeRange();
  out << "  pixel type   " << ScalarTypeName(image.GetScalarType()) << " ("
      << BytesPerVoxel(image.GetScalarType()) << " bytes/voxel, " << MiB(image.MemoryBytes())
      << " MiB)\n"
      << "  intensities  " << range.min << " .. " << range.max << "\n";
  const std::vector<const LabelMap*> layers = LabelLayers(study);
  for (std::size_t l = 0; l < layers.size(); ++l)
  {
    WriteLabels(study, *layers[l], l, out);
  }
  if (!study.tubes.Empty())
  {
    WriteTubes(study, out);
  }
  // What a first picture will use: the grey mapping from the objects' intensities, or, for an
  // image alone (drawn in block mode), from the block MIP's rays.
  const Scene scene = MakeScene(study);
  const bool block = scene.Objects().empty();
  const DataWindow data = block ? ComputeBlockWindow(scene, Compositing::MaximumIntensity)
                                : ComputeDataWindow(scene, LabelLayers(study));
  out << "\nDefault grey mapping: window " << data.window << " level " << data.level << " ("
      << data.low << ".." << data.high;
  if (block)
  {
    out << ", the 1st..99th percentile of " << data.samples
        << " MIP values of the block's rays along the three axes: there are no objects; block "
           "mode)\n";
  }
  else if (data.objectsAlike)
  {
    out << ": the " << data.alikeSamples << " intensities inside the objects are all about "
        << data.alikeValue << ", too alike to set a window; the width of the 1st..99th "
        << "percentile of " << data.samples << " image voxels, centred on them)\n";
  }
  else
  {
    out << ", the 1st..99th percentile of " << data.samples
        << (data.fromObjects ? " intensities inside the objects)\n"
                             : " image voxels: the objects hold no voxels of the image)\n");
  }
  if (!study.warnings.empty())
  {
    out << "\nWarnings:\n";
    for (const std::string& w : study.warnings)
    {
      out << "  warning: " << PrintableText(w) << "\n";
    }
  }
}

} // namespace segrc
