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
}

int main(int argc, char** argv)
{
  using namespace segrc;
  return host::RunHost(
    "segrc_viewer",
    [&]
    {
      ModuleLoader loader;
      std::vector<std::string> messages;
      const std::string modulePath = options::FindValue(argc, argv, "module-path");
      const std::vector<std::string> path = ModuleLoader::SearchPath(modulePath, argv[0]);
      loader.LoadFrom(path, messages);
      for (const std::string& m : messages)
      {
        std::cerr << "segrc_viewer: " << m << "\n";
      }
      // The host's own options, then whatever each module says is its own.
      const host::CommandLine args(argc,
                                   argv,
                                   { "module-path", "size", "screenshot" },
                                   { "help", "version", "self-test", "list-modules" },
                                   loader.Modules());
      if (args.Has("version"))
      {
        std::cout << "segrc_viewer " << SEGRC_VERSION << "\n";
        for (plugin::Module* m : loader.Modules())
          std::cout << "  module " << m->Name() << " " << m->Version() << "\n";
        return 0;
      }
      if (args.Has("help"))
      {
        std::cout << kUsage;
        for (plugin::Module* m : loader.Modules())
          std::cout << m->OptionsHelp();
        return 0;
      }
      if (loader.Modules().empty())
      {
        std::string where;
        for (const std::string& f : path)
          where += (where.empty() ? "" : ":") + f;
        throw std::runtime_error("no module could be loaded from " +
                                 (where.empty() ? std::string("(empty module path)") : where));
      }
      if (args.Has("list-modules"))
      {
        for (plugin::Module* m : loader.Modules())
        {
          std::cout << m->Name() << " " << m->Version() << ": " << m->Title() << "\n  " << m->Help()
                    << "\n  " << m->Acknowledgement() << "\n";
        }
        return 0;
      }
      if (args.Has("self-test"))
      {
        int failures = 0;
        for (plugin::Module* m : loader.Modules())
        {
          std::cout << "self-tests of " << m->Name() << ":\n";
          failures += m->RunSelfTests(std::cout);
        }
        std::cout << (failures ? "FAILED: " + std::to_string(failures) + " self-test(s)\n"
                               : "all self-tests passed\n");
        return failures ? 1 : 0;
      }

      const auto [width, height] = host::ParseSize(args.Get("size", "900x700"), "size");
      for (plugin::Module* m : loader.Modules())
      {
        const std::string refusal = m->CheckViewportSize(width, height);
        if (!refusal.empty())
          throw options::UsageError("--size " + args.Get("size") + ": " + refusal);
      }
      const bool screenshot = args.Has("screenshot");
      if (screenshot)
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
      vtkNew<vtkRenderer> renderer;
      renderer->SetBackground(0.05, 0.05, 0.08);
      vtkNew<vtkRenderWindow> window;
      window->SetSize(width, height);
      window->SetWindowName("SegmentedRayCast viewer");
      window->AddRenderer(renderer);
      window->SetMultiSamples(0);
      window->SetOffScreenRendering(screenshot ? 1 : 0);
      vtkNew<vtkRenderWindowInteractor> interactor;
      vtkNew<vtkInteractorStyleTrackballCamera> style;
      interactor->SetInteractorStyle(style);
      interactor->SetRenderWindow(window);
      interactor->Initialize();

      for (plugin::Module* m : loader.Modules())
      {
        m->AddToViewer(renderer, interactor);
        std::string message;
        const int status = m->Load(args.ModuleOptions(m), message);
        if (status == 2)
          throw options::UsageError(message);
        if (status != 0)
          throw std::runtime_error(message);
        for (const std::string& w : m->Warnings())
          std::cerr << "segrc_viewer: warning: " << w << "\n";
      }
      // An anterior view: patient's right on the left, superior up.
      vtkCamera* camera = renderer->GetActiveCamera();
      camera->SetFocalPoint(0, 0, 0);
      camera->SetPosition(0, -1, 0);
      camera->SetViewUp(0, 0, 1);
      renderer->ResetCamera();
      window->Render();
      if (screenshot)
      {
        vtkNew<vtkWindowToImageFilter> grab;
        grab->SetInput(window);
        grab->ReadFrontBufferOff();
        vtkNew<vtkPNGWriter> writer;
        writer->SetInputConnection(grab->GetOutputPort());
        writer->SetFileName(args.Get("screenshot").c_str());
        writer->Write();
        if (writer->GetErrorCode() != 0 ||
            !std::filesystem::is_regular_file(args.Get("screenshot")))
        {
          throw std::runtime_error(args.Get("screenshot") +
                                   ": writing the screenshot failed (disk full, or no "
                                   "permission?)");
        }
        std::cout << "wrote " << args.Get("screenshot") << "\n";
      }
      else
      {
        interactor->Start();
      }
      for (plugin::Module* m : loader.Modules())
      {
        m->RemoveFromViewer();
      }
      return 0;
    });
}
