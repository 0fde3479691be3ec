// segrc_viewer: a host viewer. It loads modules from the module path, opens a window, gives each
// module the renderer and interactor, and hands each the command-line options it says are its
// own (a study, or nothing for its example data); or runs the modules' self-tests (exit code =
// the result). It knows the modules' interface only: it links VTK, the module loader and the
// project's option parser (the programs' own), never the logic.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <vtkCamera.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>

#include "HostCommandLine.h"
#include "ModuleLoader.h"
#include "OptionParser.h"

namespace
{
const char* const kUsage =
  R"(usage: segrc_viewer [--module-path DIR[:DIR...]] [study options] [--size WxH]
                    [--self-test] [--list-modules] [--screenshot FILE.png] [--version]

  --module-path   where to look for modules (default: $SEGRC_MODULE_PATH, then ../lib/segrc-modules)
  --self-test     run every module's self-tests and exit (0: all passed, 1: a test failed)
  --list-modules  print each module's name, version, help and acknowledgement, and exit
  --screenshot    render once offscreen, write the picture and exit (Debian's VTK renders
                  through X only: without a desktop, run it under xvfb-run -a)
  --version       the viewer's and the modules' versions
  Keys in the window: h shows them all (f frames the object under the mouse, r frames all).
  With no study options the built-in phantom (256x256x100) is shown.

Options of the modules:
)";

// What AnswerWithoutWindow returns when the request needs the window.
constexpr int kOpenWindow = -1;

using segrc::ModuleLoader;
using segrc::host::CommandLine;
using segrc::plugin::Module;

// Loads the modules of the search path, saying on stderr which were refused; returns the path.
// --module-path is read before the rest of the command line, whose options may be the modules'.
std::vector<std::string> LoadModules(int argc, char** argv, ModuleLoader& loader)
{
  std::vector<std::string> messages;
  const std::string modulePath = segrc::options::FindValue(argc, argv, "module-path");
  const std::vector<std::string> path = ModuleLoader::SearchPath(modulePath, argv[0]);
  loader.LoadFrom(path, messages);
  for (const std::string& m : messages)
  {
    std::cerr << "segrc_viewer: " << m << "\n";
  }
  return path;
}

int PrintVersions(const ModuleLoader& loader)
{
  std::cout << "segrc_viewer " << SEGRC_VERSION << "\n";
  for (Module* m : loader.Modules())
    std::cout << "  module " << m->Name() << " " << m->Version() << "\n";
  return 0;
}

int PrintHelp(const ModuleLoader& loader)
{
  std::cout << kUsage;
  for (Module* m : loader.Modules())
    std::cout << m->OptionsHelp();
  return 0;
}

void RequireModules(const ModuleLoader& loader, const std::vector<std::string>& path)
{
  if (loader.Modules().empty())
  {
    std::string where;
    for (const std::string& f : path)
      where += (where.empty() ? "" : ":") + f;
    throw std::runtime_error("no module could be loaded from " +
                             (where.empty() ? std::string("(empty module path)") : where));
  }
}

int ListModules(const ModuleLoader& loader)
{
  for (Module* m : loader.Modules())
  {
    std::cout << m->Name() << " " << m->Version() << ": " << m->Title() << "\n  " << m->Help()
              << "\n  " << m->Acknowledgement() << "\n";
  }
  return 0;
}

int RunSelfTests(const ModuleLoader& loader)
{
  int failures = 0;
  for (Module* m : loader.Modules())
  {
    std::cout << "self-tests of " << m->Name() << ":\n";
    failures += m->RunSelfTests(std::cout);
  }
  std::cout << (failures ? "FAILED: " + std::to_string(failures) + " self-test(s)\n"
                         : "all self-tests passed\n");
  return failures ? 1 : 0;
}

// The requests answered without a window: the versions, the help (both even with no module),
// the modules' list and their self-tests. Returns the exit code, or kOpenWindow.
int AnswerWithoutWindow(const CommandLine& args,
                        const ModuleLoader& loader,
                        const std::vector<std::string>& path)
{
  if (args.Has("version"))
    return PrintVersions(loader);
  if (args.Has("help"))
    return PrintHelp(loader);
  RequireModules(loader, path);
  if (args.Has("list-modules"))
    return ListModules(loader);
  if (args.Has("self-test"))
    return RunSelfTests(loader);
  return kOpenWindow;
}

// The window's size (--size, refused when a module cannot draw it), checked with what else the
// window needs before it opens: a folder for the screenshot, and a display.
std::pair<int, int> CheckWindowRequest(const CommandLine& args, const ModuleLoader& loader)
{
  const std::pair<int, int> size = segrc::host::ParseSize(args.Get("size", "900x700"), "size");
  for (Module* m : loader.Modules())
  {
    const std::string refusal = m->CheckViewportSize(size.first, size.second);
    if (!refusal.empty())
      throw segrc::options::UsageError("--size " + args.Get("size") + ": " + refusal);
  }
  if (args.Has("screenshot"))
  {
    const std::filesystem::path folder =
      std::filesystem::absolute(args.Get("screenshot")).parent_path();
    if (!std::filesystem::is_directory(folder))
    {
      throw std::runtime_error(args.Get("screenshot") +
                               ": cannot write the screenshot: the folder " + folder.string() +
                               " does not exist");
    }
  }
  // VTK's X window crashes without a display; say so instead (xvfb-run gives one).
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
  {
    throw std::runtime_error(
      "no display: DISPLAY is not set. Run the viewer in a desktop session, or "
      "without one under xvfb-run -a (which --screenshot and --self-test also need)");
  }
  return size;
}

// The viewer's window with its renderer and a trackball interactor; offscreen for a screenshot.
struct ViewerWindow
{
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;

  ViewerWindow(int width, int height, bool offscreen)
  {
    renderer->SetBackground(0.05, 0.05, 0.08);
    window->SetSize(width, height);
    window->SetWindowName("SegmentedRayCast viewer");
    window->AddRenderer(renderer);
    window->SetMultiSamples(0);
    window->SetOffScreenRendering(offscreen ? 1 : 0);
    interactor->SetInteractorStyle(style);
    interactor->SetRenderWindow(window);
    interactor->Initialize();
  }
};

// Gives each module the window and loads what its options name.
void ShowModulesInWindow(const ModuleLoader& loader, const CommandLine& args, ViewerWindow& viewer)
{
  for (Module* m : loader.Modules())
  {
    m->AddToViewer(viewer.renderer, viewer.interactor);
    std::string message;
    const int status = m->Load(args.ModuleOptions(m), message);
    if (status == 2)
      throw segrc::options::UsageError(message);
    if (status != 0)
      throw std::runtime_error(message);
    for (const std::string& w : m->Warnings())
      std::cerr << "segrc_viewer: warning: " << w << "\n";
  }
}

// Takes the modules out of the window however the viewer leaves it, a refused load too, while
// the window is still there: a module left in a window that is gone would disable its widgets
// on a deleted interactor and, when the loader destroys it, reach a deleted renderer.
struct ModulesLeaveWindow
{
  const ModuleLoader& loader;
  ~ModulesLeaveWindow()
  {
    for (Module* m : loader.Modules())
      m->RemoveFromViewer();
  }
};

// An anterior view: patient's right on the left, superior up.
void ShowAnteriorView(vtkRenderer* renderer)
{
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(0, 0, 0);
  camera->SetPosition(0, -1, 0);
  camera->SetViewUp(0, 0, 1);
  renderer->ResetCamera();
}

void WriteScreenshot(vtkRenderWindow* window, const std::string& file)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputConnection(grab->GetOutputPort());
  writer->SetFileName(file.c_str());
  writer->Write();
  if (writer->GetErrorCode() != 0 || !std::filesystem::is_regular_file(file))
  {
    throw std::runtime_error(file + ": writing the screenshot failed (disk full, or no "
                                    "permission?)");
  }
  std::cout << "wrote " << file << "\n";
}

// Opens the window, shows the modules' data in it, and writes the screenshot or lets the user
// interact until the window closes.
int ShowModules(const CommandLine& args, const ModuleLoader& loader)
{
  const auto [width, height] = CheckWindowRequest(args, loader);
  const bool screenshot = args.Has("screenshot");
  ViewerWindow viewer(width, height, screenshot);
  const ModulesLeaveWindow leave{ loader };
  ShowModulesInWindow(loader, args, viewer);
  ShowAnteriorView(viewer.renderer);
  viewer.window->Render();
  if (screenshot)
    WriteScreenshot(viewer.window, args.Get("screenshot"));
  else
    viewer.interactor->Start();
  return 0;
}

// Loads the modules, reads the command line (the host's own options, then whatever each module
// says is its own), and answers it.
int RunViewer(int argc, char** argv)
{
  ModuleLoader loader;
  const std::vector<std::string> path = LoadModules(argc, argv, loader);
  const CommandLine args(argc,
                         argv,
                         { "module-path", "size", "screenshot" },
                         { "help", "version", "self-test", "list-modules" },
                         loader.Modules());
  const int answer = AnswerWithoutWindow(args, loader, path);
  return answer != kOpenWindow ? answer : ShowModules(args, loader);
}
} // namespace

int main(int argc, char** argv)
{
  return segrc::host::RunHost("segrc_viewer", [&] { return RunViewer(argc, argv); });
}
