// The real-data section of segrc_bench_render: each data set of ../shared/data in the view the
// programs' first picture takes (the drawn objects framed), each mode, without and with
// dilation, at 512^2 and 1024^2, against VTK's block MIP of the same image and view.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "BenchSections.h"
#include "BoundaryVoxels.h"
#include "Error.h"
#include "ImageIO.h"
#include "StandardViews.h"
#include "Study.h"
#include "Threshold.h"

using namespace segrc;

namespace bench
{

namespace
{
RealData Aorta(const std::string& folder)
{
  // The CT with VMTK's final level set as its label: inside where the level set is <= 0.
  RealData r{ "aorta CT, level set", StandardView::Superior, false, nullptr, nullptr };
  r.study = std::make_shared<Study>();
  r.study->image = ReadVolume(folder + "/aorta.mha");
  ThresholdSpec inside;
  inside.low = -1e30;
  inside.high = 0.0;
  r.study->labels = ThresholdImage(ReadVolume(folder + "/aorta-final-levelset.mha"), inside);
  r.scene = std::make_shared<Scene>(r.study->image);
  r.scene->SetLabels(r.study->labels, ExtractBoundaryVoxels(r.study->labels));
  return r;
}

} // namespace

RealData MrCrop(const std::string& folder)
{
  RealData r{ "MR crop, 8 labels", StandardView::Anterior, false, nullptr, nullptr };
  StudyFiles files;
  files.image = folder + "/MRIcrop-orig.gipl.gz";
  files.labels = folder + "/MRIcrop-seg.gipl.gz";
  files.labelDescriptions = folder + "/MRIcrop-seg.label";
  r.study = std::make_shared<Study>(LoadStudy(files));
  r.scene = std::make_shared<Scene>(MakeScene(*r.study));
  return r;
}

RealData Unc(const std::string& folder, const std::string& id)
{
  // The networks come with vessel masks, not the MRA: the grey volume is made from the mask.
  RealData r{ "UNC " + id + " network", StandardView::Anterior, true, nullptr, nullptr };
  StudyFiles files;
  files.image = folder + "/labels-" + id + ".nii.gz";
  files.tubes = folder + "/VascularNetworkFixed-" + id + ".vtp";
  files.tubeOptions.radiusUnit = RadiusUnit::Voxel;
  r.study = std::make_shared<Study>(LoadStudy(files));
  const Grid& g = r.study->image.GetGrid();
  auto grey = std::make_shared<std::vector<std::int16_t>>(g.VoxelCount());
  r.study->image.Visit(
    [&](const auto* mask)
    {
      for (std::size_t v = 0; v < grey->size(); ++v)
        (*grey)[v] = static_cast<std::int16_t>(mask[v] > 0 ? 700 : 60);
    });
  r.study->image = Volume::FromVector(g, grey);
  r.scene = std::make_shared<Scene>(r.study->image);
  r.scene->SetTubes(r.study->tubes);
  return r;
}

namespace
{
void TimeOne(const RealData& data, const Options& options, Ratios& ratios)
{
  const Scene& scene = *data.scene;
  const double step = DefaultSampleStep(scene.Image());
  VtkBlockMip vtk(scene.Image(), step);
  const Grid& g = scene.Image().GetGrid();
  std::printf("  %s: %dx%dx%d %s, %zu boundary voxels, %zu tube points, step %.3f mm\n",
              data.name.c_str(),
              g.dims.x,
              g.dims.y,
              g.dims.z,
              ScalarTypeName(scene.Image().GetScalarType()),
              scene.Boundary().indices.size(),
              scene.Tubes().PointCount(),
              step);
  for (const int size : { 512, 1024 })
  {
    DisplayState plain;
    const Camera camera = MakeStandardView(scene.DrawnBounds(plain), data.view, size, size);
    const double vtkMs = vtk.Render(camera, options.frames);
    for (const RenderMode mode : { RenderMode::Superficial, RenderMode::Deep })
      for (const int dilated : { 0, 1 })
      {
        DisplayState d;
        d.mode = mode;
        d.sampling = Sampling::Step;
        d.sampleStepMm = step;
        d.labelMarginMm = dilated ? 3.0 : 0.0;
        d.tubeFactor = dilated ? 2.0 : 1.0;
        const std::string modeName = mode == RenderMode::Deep ? "deep" : "superficial";
        const std::string name = modeName + " " + data.name +
                                 (dilated ? (data.tubes ? " x2 " : " +3mm ") : " ") +
                                 std::to_string(size) + "^2";
        PrintRow(name, modeName, TimeFrames(scene, camera, d, options), vtkMs, ratios);
      }
  }
}
} // namespace

void TimeRealData(const Options& options, Ratios& ratios)
{
  if (options.quick)
  {
    return;
  }
  PrintHeader("real data (../shared/data), objects framed");
  using Loader = std::function<RealData()>;
  const std::string d = options.shared;
  const std::vector<std::pair<std::string, Loader>> sets = {
    { d + "/vmtk_aorta/aorta.mha", [&] { return Aorta(d + "/vmtk_aorta"); } },
    { d + "/itksnap_mricrop/MRIcrop-orig.gipl.gz", [&] { return MrCrop(d + "/itksnap_mricrop"); } },
    { d + "/tubetk_unc_mra/labels-002.nii.gz", [&] { return Unc(d + "/tubetk_unc_mra", "002"); } },
    { d + "/tubetk_unc_mra/labels-003.nii.gz", [&] { return Unc(d + "/tubetk_unc_mra", "003"); } },
    { d + "/tubetk_unc_mra/labels-004.nii.gz", [&] { return Unc(d + "/tubetk_unc_mra", "004"); } },
  };
  for (const auto& [file, load] : sets)
  {
    if (!std::filesystem::exists(file))
    {
      std::printf("  skipped, not found: %s\n", file.c_str());
      continue;
    }
    try
    {
      TimeOne(load(), options, ratios);
    }
    catch (const Error& e)
    {
      std::printf("  skipped, %s\n", e.what());
    }
  }
}

} // namespace bench
