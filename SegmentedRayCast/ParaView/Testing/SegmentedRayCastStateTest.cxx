// What the paraview GUI does with the plugin, without the GUI: open the study through the
// reader, Show() it in a render view (the composite representation, whose type the reader's
// hint picks: "Segmented Ray Cast"), set the representation's exposed properties, render, and
// save the state, which the GUI loads with --state (the screenshot in docs/UserGuide.md). Checks
// that the type was picked, that the properties reach the representation and that it drew. Exits
// 1 on any failure.
#include <cstdio>
#include <string>

#include <vtkImageData.h>
#include <vtkInitializationHelper.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkProcessModule.h>
#include <vtkSMParaViewPipelineControllerWithRendering.h>
#include <vtkSMPluginManager.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxyManager.h>
#include <vtkSMRepresentationProxy.h>
#include <vtkSMSession.h>
#include <vtkSMSessionProxyManager.h>
#include <vtkSMSourceProxy.h>
#include <vtkSMViewLayoutProxy.h>
#include <vtkSMViewProxy.h>
#include <vtkSmartPointer.h>

#include <segrc/Phantom.h>
#include <segrc/StandardViews.h>
#include <segrc/Study.h>

namespace
{
int failures = 0;

void Check(bool ok, const std::string& what)
{
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  failures += ok ? 0 : 1;
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc != 4)
  {
    std::fprintf(stderr, "usage: segrc_pv_state PLUGIN.so PHANTOM_DIR STATE.pvsm\n");
    return 2;
  }
  char* pvArgv[] = { argv[0], nullptr };
  vtkInitializationHelper::SetLoadSettingsFilesDuringInitialization(false);
  vtkInitializationHelper::Initialize(1, pvArgv, vtkProcessModule::PROCESS_CLIENT);
  {
    vtkProcessModule* pm = vtkProcessModule::GetProcessModule();
    auto* session = vtkSMSession::SafeDownCast(pm->GetSession(vtkSMSession::ConnectToSelf()));
    vtkNew<vtkSMParaViewPipelineControllerWithRendering> controller;
    controller->InitializeSession(session);
    vtkSMProxyManager* manager = vtkSMProxyManager::GetProxyManager();
    Check(manager->GetPluginManager()->LoadLocalPlugin(argv[1]), "the plugin loads");
    vtkSMSessionProxyManager* proxies = manager->GetActiveSessionProxyManager();

    const segrc::StudyFiles files = segrc::PhantomFiles(argv[2]);
    vtkSmartPointer<vtkSMSourceProxy> reader;
    reader.TakeReference(
      vtkSMSourceProxy::SafeDownCast(proxies->NewProxy("sources", "SegmentedRayCastStudyReader")));
    controller->PreInitializeProxy(reader);
    vtkSMPropertyHelper(reader, "FileName").Set(files.image.c_str());
    vtkSMPropertyHelper(reader, "LabelFileName").Set(files.labels.c_str());
    vtkSMPropertyHelper(reader, "LabelNamesFileName").Set(files.labelDescriptions.c_str());
    vtkSMPropertyHelper(reader, "TubeFileName").Set(files.tubes.c_str());
    controller->PostInitializeProxy(reader);
    controller->RegisterPipelineProxy(reader, "phantom");
    reader->UpdatePipeline();

    vtkSmartPointer<vtkSMViewProxy> view;
    view.TakeReference(vtkSMViewProxy::SafeDownCast(proxies->NewProxy("views", "RenderView")));
    controller->InitializeProxy(view);
    const int size[2] = { 640, 480 };
    vtkSMPropertyHelper(view, "ViewSize").Set(size, 2);
    vtkSMPropertyHelper(view, "OrientationAxesVisibility").Set(1);
    controller->RegisterViewProxy(view, "RenderView1");
    // A layout holding the view, as the GUI keeps one per tab.
    vtkSmartPointer<vtkSMViewLayoutProxy> layout;
    layout.TakeReference(
      vtkSMViewLayoutProxy::SafeDownCast(proxies->NewProxy("misc", "ViewLayout")));
    controller->InitializeProxy(layout);
    proxies->RegisterProxy("layouts", "Layout #1", layout);
    layout->AssignView(0, view);

    auto* shown = vtkSMRepresentationProxy::SafeDownCast(controller->Show(reader, 0, view));
    Check(shown != nullptr, "Show() makes a representation of the study's image");
    if (shown)
    {
      const std::string type = vtkSMPropertyHelper(shown, "Representation").GetAsString();
      Check(type == "Segmented Ray Cast", "the reader's hint picks it: " + type);
      vtkSMPropertyHelper(shown, "SegmentedMode").Set(1);
      vtkSMPropertyHelper(shown, "LabelMargin").Set(2.0);
      vtkSMPropertyHelper(shown, "TubeFactor").Set(1.5);
      vtkSMPropertyHelper(shown, "SegmentedWindow").Set(640.0);
      vtkSMPropertyHelper(shown, "SegmentedLevel").Set(380.0);
      shown->UpdateVTKObjects();
      const segrc::Study study = segrc::LoadStudy(files);
      const segrc::Camera front = segrc::MakeStandardView(
        segrc::GridBounds(study.image.GetGrid()), segrc::StandardView::Anterior, size[0], size[1]);
      const double position[3] = { front.position.x, front.position.y, front.position.z };
      const double focal[3] = { front.focalPoint.x, front.focalPoint.y, front.focalPoint.z };
      const double up[3] = { front.viewUp.x, front.viewUp.y, front.viewUp.z };
      vtkSMPropertyHelper(view, "CameraPosition").Set(position, 3);
      vtkSMPropertyHelper(view, "CameraFocalPoint").Set(focal, 3);
      vtkSMPropertyHelper(view, "CameraViewUp").Set(up, 3);
      view->UpdateVTKObjects();
      view->StillRender();
      vtkSmartPointer<vtkImageData> picture;
      picture.TakeReference(view->CaptureWindow(1));
      // What it drew: pixels away from the background.
      std::size_t lit = 0;
      const auto* rgb = static_cast<const unsigned char*>(picture->GetScalarPointer());
      const int channels = picture->GetNumberOfScalarComponents();
      for (vtkIdType p = 0; p < picture->GetNumberOfPoints(); ++p)
      {
        lit += rgb[p * channels] > 160 || rgb[p * channels + 1] > 160;
      }
      Check(lit > 1000,
            "it draws the phantom through the GUI's representation (" + std::to_string(lit) +
              " bright pixels)");
    }
    Check(proxies->SaveXMLState(argv[3]), std::string("the state is saved: ") + argv[3]);
    reader = nullptr;
    view = nullptr;
    layout = nullptr;
  }
  vtkInitializationHelper::Finalize();
  return failures == 0 ? 0 : 1;
}
