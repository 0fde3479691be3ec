// The plugin in a ParaView render view, as pvbatch --symmetric runs it: every rank makes the
// same proxies (study reader, render view, the SegmentedRayCast representation) and renders;
// ParaView composites the ranks' windows (IceT) and rank 0 checks the captured picture against
// the single-process renderer's frame for the same camera, pixel by pixel. Run it on one rank
// and under mpirun on several. Writes each picture as a PNG when given a folder. Exits 1 on any
// difference beyond two levels in a channel (one grey level and the blend's rounding).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <vtkCamera.h>
#include <vtkCommunicator.h>
#include <vtkImageData.h>
#include <vtkInitializationHelper.h>
#include <vtkMultiProcessController.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPVRenderView.h>
#include <vtkPointData.h>
#include <vtkProcessModule.h>
#include <vtkProcessModuleConfiguration.h>
#include <vtkSMParaViewPipelineController.h>
#include <vtkSMPluginManager.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxyManager.h>
#include <vtkSMSession.h>
#include <vtkSMSessionProxyManager.h>
#include <vtkSMSourceProxy.h>
#include <vtkSMViewProxy.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <segrc/DataWindow.h>
#include <segrc/Phantom.h>
#include <segrc/Renderer.h>
#include <segrc/StandardViews.h>
#include <segrc/Study.h>

#include "vtkSegmentedRayCastConversions.h"
#include "vtkSegmentedRayCastRepresentation.h"

namespace
{
struct Case
{
  std::string name;
  int mode;
  int sampling;
  double margin;
  double factor;
  int hiddenSubtree;
  bool dataWindow = false; // the representation's default: the data's window and level
  int compositing = 0;     // 0 MIP, 2 alpha
  int deepRays = 0;        // 0 span, 1 gated
};

vtkSmartPointer<vtkSMProxy> NewProxy(vtkSMSessionProxyManager* proxies,
                                     const char* group,
                                     const char* name)
{
  vtkSmartPointer<vtkSMProxy> proxy;
  proxy.TakeReference(proxies->NewProxy(group, name));
  if (!proxy)
  {
    std::fprintf(stderr, "no proxy %s/%s (is the plugin loaded?)\n", group, name);
    std::exit(1);
  }
  return proxy;
}
// The representation's data window on every rank against the programs' for the whole study
// (segrc::ComputeDataWindow over the study's label layers, what segrc_render prints; rank 0
// holds the study). 1 when any rank's differs.
int CheckDataWindow(vtkSMProxy* representation,
                    const segrc::Study* study,
                    const segrc::Scene& whole,
                    int ranks)
{
  double expected[2] = { 0.0, 0.0 };
  if (study)
  {
    const segrc::DataWindow data = segrc::ComputeDataWindow(whole, segrc::LabelLayers(*study));
    expected[0] = data.window;
    expected[1] = data.level;
  }
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  controller->Broadcast(expected, 2, 0);
  auto* object =
    vtkSegmentedRayCastRepresentation::SafeDownCast(representation->GetClientSideObject());
  const double got[2] = { object->GetDataWindow(), object->GetDataLevel() };
  const int rank = controller->GetLocalProcessId();
  const bool ok = std::abs(got[0] - expected[0]) <= 1e-9 * std::abs(expected[0]) &&
                  std::abs(got[1] - expected[1]) <= 1e-9 * std::abs(expected[1]) + 1e-9;
  std::printf("%s %d rank%s, rank %d: data window %g level %g, the programs' %g level %g\n",
              ok ? "ok:" : "FAILED:",
              ranks,
              ranks == 1 ? "" : "s",
              rank,
              got[0],
              got[1],
              expected[0],
              expected[1]);
  int bad = ok ? 0 : 1;
  int any = 0;
  controller->AllReduce(&bad, &any, 1, vtkCommunicator::MAX_OP);
  return rank == 0 ? any : 0;
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc < 3)
  {
    std::fprintf(stderr, "usage: segrc_pv_render_view PLUGIN.so PHANTOM_DIR [PNG_DIR]\n");
    return 2;
  }
  const std::string plugin = argv[1];
  const std::string phantomDir = argv[2];
  // --lose-rank R: rank R is given a file that does not exist, as when a node cannot see the
  // data; every rank must then draw nothing (and none may wait for it in a reduction).
  std::string pngDir;
  int losing = -1;
  for (int i = 3; i < argc; ++i)
  {
    if (std::string(argv[i]) == "--lose-rank" && i + 1 < argc)
    {
      losing = std::atoi(argv[++i]);
    }
    else
    {
      pngDir = argv[i];
    }
  }
  char* pvArgv[] = { argv[0], nullptr };
  vtkInitializationHelper::SetLoadSettingsFilesDuringInitialization(false);
  vtkProcessModuleConfiguration::GetInstance()->SetSymmetricMPIMode(true);
  vtkInitializationHelper::Initialize(1, pvArgv, vtkProcessModule::PROCESS_BATCH);
  int failures = 0;
  {
    vtkProcessModule* pm = vtkProcessModule::GetProcessModule();
    const int rank = pm->GetPartitionId();
    const int ranks = pm->GetNumberOfLocalPartitions();
    const vtkIdType connection = vtkSMSession::ConnectToSelf();
    auto* session = vtkSMSession::SafeDownCast(pm->GetSession(connection));
    vtkNew<vtkSMParaViewPipelineController> pipeline;
    pipeline->InitializeSession(session);
    vtkSMProxyManager* manager = vtkSMProxyManager::GetProxyManager();
    if (!manager->GetPluginManager()->LoadLocalPlugin(plugin.c_str()))
    {
      std::fprintf(stderr, "the plugin did not load: %s\n", plugin.c_str());
      std::exit(1);
    }
    vtkSMSessionProxyManager* proxies = manager->GetActiveSessionProxyManager();

    const segrc::StudyFiles files = segrc::PhantomFiles(phantomDir);
    auto reader = NewProxy(proxies, "sources", "SegmentedRayCastStudyReader");
    const std::string image = rank == losing ? phantomDir + "/not-on-this-node.mha" : files.image;
    vtkSMPropertyHelper(reader, "FileName").Set(image.c_str());
    vtkSMPropertyHelper(reader, "LabelFileName").Set(files.labels.c_str());
    vtkSMPropertyHelper(reader, "LabelNamesFileName").Set(files.labelDescriptions.c_str());
    vtkSMPropertyHelper(reader, "TubeFileName").Set(files.tubes.c_str());
    reader->UpdateVTKObjects();
    vtkSMSourceProxy::SafeDownCast(reader)->UpdatePipeline();

    const int size[2] = { 240, 200 };
    auto view = NewProxy(proxies, "views", "RenderView");
    vtkSMPropertyHelper(view, "ViewSize").Set(size, 2);
    if (view->GetProperty("UseColorPaletteForBackground"))
    {
      vtkSMPropertyHelper(view, "UseColorPaletteForBackground").Set(0);
    }
    const double black[3] = { 0, 0, 0 };
    vtkSMPropertyHelper(view, "Background").Set(black, 3);
    vtkSMPropertyHelper(view, "OrientationAxesVisibility").Set(0);
    view->UpdateVTKObjects();
    auto representation = NewProxy(proxies, "representations", "SegmentedRayCastRepresentation");
    vtkSMPropertyHelper(representation, "Input").Set(reader, 0);
    representation->UpdateVTKObjects();
    vtkSMPropertyHelper(view, "Representations").Add(representation);
    view->UpdateVTKObjects();

    // One process's frames of the whole study, for the check.
    segrc::Scene whole;
    segrc::Study study;
    if (rank == 0)
    {
      study = segrc::LoadStudy(files);
      whole = segrc::MakeScene(study);
    }
    const segrc::Camera front =
      segrc::MakeStandardView(study.image.Empty() ? segrc::Grid{} : study.image.GetGrid(),
                              segrc::StandardView::Anterior,
                              size[0],
                              size[1]);
    // The data's window first (the properties' defaults), then the user's 700/350 over it.
    const std::vector<Case> cases = {
      { "deep-data-window", 1, 1, 0.0, 1.0, 0, true },
      { "superficial", 0, 0, 0.0, 1.0, 0 },
      { "superficial-3mm", 0, 0, 3.0, 2.0, 0 },
      { "deep", 1, 1, 0.0, 1.0, 0 },
      { "deep-3mm", 1, 1, 3.0, 2.0, 0 },
      { "deep-3mm-hidden-right-branch", 1, 1, 3.0, 2.0, segrc::PhantomTube::RightBranch },
      { "block", 2, 1, 0.0, 1.0, 0 },
      { "alpha-deep-1.5mm", 1, 0, 1.5, 2.0, 0, false, 2 },
      { "alpha-superficial", 0, 0, 0.0, 1.0, 0, false, 2 },
      { "alpha-block", 2, 0, 0.0, 1.0, 0, false, 2 },
      { "gated-deep-3mm", 1, 0, 3.0, 2.0, 0, false, 0, 1 },
      { "gated-alpha-2mm", 1, 0, 2.0, 2.0, 0, false, 2, 1 },
      // Above the reader's TubeReach (4) a rank of several lacks tube points the gate needs:
      // the representation says so and draws span rays, one process's span frame.
      { "gated-beyond-tube-reach", 1, 0, 1.0, 6.0, 0, false, 0, 1 },
    };
    // The camera: the anterior standard view of the whole block (rank 0 knows it; every rank
    // sets the same, as a symmetric script would).
    double position[3];
    double focal[3];
    double up[3];
    double angle = 30.0;
    if (rank == 0)
    {
      for (int a = 0; a < 3; ++a)
      {
        position[a] = front.position[a];
        focal[a] = front.focalPoint[a];
        up[a] = front.viewUp[a];
      }
      angle = front.viewAngle;
    }
    vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
    controller->Broadcast(position, 3, 0);
    controller->Broadcast(focal, 3, 0);
    controller->Broadcast(up, 3, 0);
    controller->Broadcast(&angle, 1, 0);
    vtkSMPropertyHelper(view, "CameraPosition").Set(position, 3);
    vtkSMPropertyHelper(view, "CameraFocalPoint").Set(focal, 3);
    vtkSMPropertyHelper(view, "CameraViewUp").Set(up, 3);
    vtkSMPropertyHelper(view, "CameraViewAngle").Set(angle);
    view->UpdateVTKObjects();

    if (losing >= 0)
    {
      // One frame: ParaView's picture must be the background alone, on every rank.
      vtkSMViewProxy::SafeDownCast(view)->StillRender();
      vtkSmartPointer<vtkImageData> picture;
      picture.TakeReference(vtkSMViewProxy::SafeDownCast(view)->CaptureWindow(1));
      if (rank == 0)
      {
        const auto* rgb = static_cast<const unsigned char*>(picture->GetScalarPointer());
        const int channels = picture->GetNumberOfScalarComponents();
        std::size_t lit = 0;
        for (vtkIdType p = 0; p < picture->GetNumberOfPoints(); ++p)
        {
          lit += rgb[p * channels] != 0 || rgb[p * channels + 1] != 0 || rgb[p * channels + 2] != 0;
        }
        const bool ok = lit == 0;
        std::printf("%s %d ranks, rank %d without its piece: %zu pixels drawn\n",
                    ok ? "ok:" : "FAILED:",
                    ranks,
                    losing,
                    lit);
        failures += ok ? 0 : 1;
      }
    }
    for (const Case& c : losing >= 0 ? std::vector<Case>{} : cases)
    {
      vtkSMPropertyHelper(representation, "SegmentedMode").Set(c.mode);
      vtkSMPropertyHelper(representation, "SegmentedSampling").Set(c.sampling);
      vtkSMPropertyHelper(representation, "SegmentedCompositing").Set(c.compositing);
      vtkSMPropertyHelper(representation, "SegmentedDeepRays").Set(c.deepRays);
      vtkSMPropertyHelper(representation, "LabelMargin").Set(c.margin);
      vtkSMPropertyHelper(representation, "TubeFactor").Set(c.factor);
      vtkSMPropertyHelper hidden(representation, "HiddenSubtrees");
      hidden.SetNumberOfElements(0);
      if (c.hiddenSubtree > 0)
      {
        hidden.Set(0, c.hiddenSubtree);
      }
      vtkSMPropertyHelper(representation, "SegmentedWindow").Set(c.dataWindow ? 0.0 : 700.0);
      vtkSMPropertyHelper(representation, "SegmentedLevel").Set(c.dataWindow ? 0.0 : 350.0);
      representation->UpdateVTKObjects();
      vtkSMViewProxy::SafeDownCast(view)->StillRender();
      vtkSmartPointer<vtkImageData> picture;
      picture.TakeReference(vtkSMViewProxy::SafeDownCast(view)->CaptureWindow(1));
      if (c.dataWindow)
      {
        failures += CheckDataWindow(representation, rank == 0 ? &study : nullptr, whole, ranks);
      }
      if (rank != 0)
      {
        continue;
      }
      auto* pv = vtkPVRenderView::SafeDownCast(view->GetClientSideObject());
      const segrc::Camera camera = segrc::CameraFromVtk(pv->GetActiveCamera(), size[0], size[1]);
      segrc::DisplayState display;
      display.mode = static_cast<segrc::RenderMode>(c.mode);
      display.sampling = c.sampling ? segrc::Sampling::Exact : segrc::Sampling::Step;
      display.compositing = static_cast<segrc::Compositing>(c.compositing);
      display.deepRays = c.deepRays ? segrc::DeepRays::Gated : segrc::DeepRays::Span;
      if (ranks > 1 && c.deepRays && c.factor > 4.0)
      {
        display.deepRays = segrc::DeepRays::Span;
      }
      display.labelMarginMm = c.margin;
      display.tubeFactor = c.factor;
      display.window = 700.0;
      display.level = 350.0;
      if (c.dataWindow)
      {
        const segrc::DataWindow data = segrc::ComputeDataWindow(whole, segrc::LabelLayers(study));
        display.window = data.window;
        display.level = data.level;
      }
      whole.Tubes().ShowAll();
      if (c.hiddenSubtree > 0)
      {
        whole.Tubes().SetSubtreeVisible(c.hiddenSubtree, false);
      }
      const segrc::Frame frame = segrc::Render(whole, { camera, display });
      const std::vector<std::uint8_t> rgba =
        segrc::ToRgba8(frame, whole, display.window, display.level);
      int dims[3];
      picture->GetDimensions(dims);
      vtkUnsignedCharArray* pixels =
        vtkUnsignedCharArray::SafeDownCast(picture->GetPointData()->GetScalars());
      std::size_t off = 0;
      std::size_t lit = 0;
      if (dims[0] != size[0] || dims[1] != size[1] || !pixels)
      {
        std::printf("FAILED %s: the captured picture is %dx%d, not %dx%d\n",
                    c.name.c_str(),
                    dims[0],
                    dims[1],
                    size[0],
                    size[1]);
        ++failures;
        continue;
      }
      const int channels = pixels->GetNumberOfComponents();
      for (std::size_t p = 0; p < frame.object.size(); ++p)
      {
        bool same = true;
        for (int k = 0; k < 3; ++k)
        {
          same = same && std::abs(int(pixels->GetValue(static_cast<vtkIdType>(p * channels + k))) -
                                  int(rgba[4 * p + k])) <= 2;
        }
        off += same ? 0 : 1;
        lit += frame.object[p] != segrc::kNoObject;
      }
      const bool ok = off == 0 && lit > 0;
      std::printf("%s %d rank%s, %-30s %zu pixels drawn, %zu differ from one process's frame\n",
                  ok ? "ok:" : "FAILED:",
                  ranks,
                  ranks == 1 ? "" : "s",
                  (c.name + ":").c_str(),
                  lit,
                  off);
      failures += ok ? 0 : 1;
      if (!pngDir.empty())
      {
        vtkNew<vtkPNGWriter> png;
        png->SetInputData(picture);
        png->SetFileName(
          (pngDir + "/" + c.name + "-" + std::to_string(ranks) + "-ranks.png").c_str());
        png->Write();
      }
    }
    representation = nullptr;
    view = nullptr;
    reader = nullptr;
    controller->Broadcast(&failures, 1, 0);
  }
  vtkInitializationHelper::Finalize();
  return failures == 0 ? 0 : 1;
}
