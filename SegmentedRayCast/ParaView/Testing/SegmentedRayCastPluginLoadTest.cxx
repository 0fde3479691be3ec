// Loads the plugin into ParaView's server manager (a built-in session, as the paraview client
// and pvserver load it), makes the study reader's proxy, reads the phantom through it and checks
// what ParaView learns about its outputs; then gives it a missing file and checks that ParaView
// reports it and keeps going. Exits 1 on any failure.
#include <cstdio>
#include <fstream>
#include <string>

#include <vtkInitializationHelper.h>
#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkPVArrayInformation.h>
#include <vtkPVDataInformation.h>
#include <vtkPVDataSetAttributesInformation.h>
#include <vtkProcessModule.h>
#include <vtkSMPluginManager.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxyManager.h>
#include <vtkSMSession.h>
#include <vtkSMSessionProxyManager.h>
#include <vtkSMSourceProxy.h>
#include <vtkSmartPointer.h>
#include <vtkStringOutputWindow.h>

#include <segrc/Study.h>

namespace
{
int failures = 0;

void Check(bool ok, const std::string& what)
{
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  failures += ok ? 0 : 1;
}

vtkSmartPointer<vtkSMSourceProxy> Reader(vtkSMSessionProxyManager* proxies,
                                         const segrc::StudyFiles& files)
{
  vtkSmartPointer<vtkSMSourceProxy> reader;
  reader.TakeReference(
    vtkSMSourceProxy::SafeDownCast(proxies->NewProxy("sources", "SegmentedRayCastStudyReader")));
  if (reader)
  {
    vtkSMPropertyHelper(reader, "FileName").Set(files.image.c_str());
    vtkSMPropertyHelper(reader, "LabelFileName").Set(files.labels.c_str());
    vtkSMPropertyHelper(reader, "LabelNamesFileName").Set(files.labelDescriptions.c_str());
    vtkSMPropertyHelper(reader, "TubeFileName").Set(files.tubes.c_str());
    reader->UpdateVTKObjects();
    reader->UpdatePipeline();
  }
  return reader;
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc != 3)
  {
    std::fprintf(stderr, "usage: segrc_pv_plugin_load PLUGIN.so PHANTOM_DIR\n");
    return 2;
  }
  vtkInitializationHelper::Initialize(argv[0], vtkProcessModule::PROCESS_CLIENT);
  {
    vtkNew<vtkSMSession> session;
    vtkProcessModule::GetProcessModule()->RegisterSession(session);
    vtkSMProxyManager* manager = vtkSMProxyManager::GetProxyManager();
    manager->SetActiveSession(session);
    Check(manager->GetPluginManager()->LoadLocalPlugin(argv[1]),
          std::string("the plugin loads: ") + argv[1]);
    vtkSMSessionProxyManager* proxies = manager->GetActiveSessionProxyManager();

    const segrc::StudyFiles files = segrc::PhantomFiles(argv[2]);
    const segrc::Study study = segrc::LoadStudy(files);
    const segrc::Grid& grid = study.image.GetGrid();
    vtkSmartPointer<vtkSMSourceProxy> reader = Reader(proxies, files);
    Check(reader != nullptr, "the server manager makes the SegmentedRayCastStudyReader proxy");
    if (reader)
    {
      vtkPVDataInformation* image = reader->GetDataInformation(0);
      Check(image->GetNumberOfPoints() == static_cast<vtkIdType>(grid.VoxelCount()),
            "the image output has every voxel (" + std::to_string(image->GetNumberOfPoints()) +
              ")");
      vtkPVDataSetAttributesInformation* points = image->GetPointDataInformation();
      vtkPVArrayInformation* labels = points->GetArrayInformation("Labels");
      Check(points->GetArrayInformation("Image") != nullptr, "it has the Image array");
      Check(labels != nullptr &&
              labels->GetComponentRange(0)[1] == study.labels.Objects().back().label,
            "it has the Labels array, up to the last label");
      vtkPVDataInformation* tubes = reader->GetDataInformation(1);
      Check(tubes->GetNumberOfCells() == static_cast<vtkIdType>(study.tubes.Tubes().size()),
            "the tubes output has one polyline per tube (" +
              std::to_string(tubes->GetNumberOfCells()) + ")");
      Check(tubes->GetNumberOfPoints() == static_cast<vtkIdType>(study.tubes.PointCount()),
            "and every tube point");
    }
    // A study file: "phantom ." in the phantom's folder names all four files.
    {
      const std::string studyFile = std::string(argv[2]) + "/phantom.segrc";
      std::ofstream(studyFile) << "# the built-in phantom\nphantom .\n";
      segrc::StudyFiles one;
      one.image = studyFile;
      vtkSmartPointer<vtkSMSourceProxy> fromFile = Reader(proxies, one);
      Check(fromFile != nullptr &&
              fromFile->GetDataInformation(0)->GetNumberOfPoints() ==
                static_cast<vtkIdType>(grid.VoxelCount()) &&
              fromFile->GetDataInformation(1)->GetNumberOfCells() ==
                static_cast<vtkIdType>(study.tubes.Tubes().size()),
            "a .segrc study file opens the whole study (image, labels, names, tubes)");
    }
    segrc::StudyFiles missing = files;
    missing.image = std::string(argv[2]) + "/no-such-image.mha";
    // The reader's error, as ParaView's output window receives it.
    vtkNew<vtkStringOutputWindow> messages;
    vtkSmartPointer<vtkOutputWindow> previous = vtkOutputWindow::GetInstance();
    vtkOutputWindow::SetInstance(messages);
    vtkSmartPointer<vtkSMSourceProxy> bad = Reader(proxies, missing);
    vtkOutputWindow::SetInstance(previous);
    Check(bad != nullptr && bad->GetDataInformation(0)->GetNumberOfPoints() == 0,
          "a missing image gives an empty output, not a crash");
    Check(messages->GetOutput().find("no-such-image.mha: no such file") != std::string::npos,
          "and an error that names the file: " + messages->GetOutput().substr(0, 200));
    reader = nullptr;
    bad = nullptr;
    vtkProcessModule::GetProcessModule()->UnRegisterSession(session);
  }
  vtkInitializationHelper::Finalize();
  return failures == 0 ? 0 : 1;
}
