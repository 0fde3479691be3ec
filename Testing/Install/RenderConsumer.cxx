// Renders the phantom through the installed mapper (SegmentedRayCast::Rendering) in an
// offscreen VTK window, and checks the window against the installed core's own frame.
#include <cstdlib>
#include <iostream>

#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>

#include <segrc/Phantom.h>
#include <segrc/Renderer.h>
#include <segrc/Study.h>
#include <segrc/vtkSegmentedRayCastConversions.h>
#include <segrc/vtkSegmentedRayCastMapper.h>

int main()
{
  const segrc::Phantom phantom = segrc::MakePhantom({ 48, 48, 24 });
  segrc::Study study;
  study.image = phantom.image;
  study.labels = phantom.labels;
  study.tubes = phantom.tubes;
  const segrc::Scene scene = segrc::MakeScene(study);
  segrc::DisplayState display;
  const segrc::Volume::Range range = scene.ImageRange();
  display.window = range.max - range.min;
  display.level = 0.5 * (range.max + range.min);

  vtkNew<vtkSegmentedRayCastMapper> mapper;
  mapper->SetScene(&scene);
  mapper->SetDisplayState(display);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0, 0, 0);
  renderer->AddVolume(volume);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(96, 96);
  window->AddRenderer(renderer);
  renderer->GetActiveCamera()->SetPosition(0, -1, 0);
  renderer->GetActiveCamera()->SetViewUp(0, 0, 1);
  renderer->ResetCamera();
  window->Render();

  const segrc::Frame frame =
    segrc::Render(scene, { segrc::CameraFromRenderer(renderer), display, nullptr });
  const std::vector<std::uint8_t> expected =
    segrc::ToRgba8(frame, scene, display.window, display.level);
  vtkNew<vtkUnsignedCharArray> pixels;
  window->GetRGBACharPixelData(0, 0, 95, 95, 0, pixels);
  int worst = 0;
  std::size_t drawn = 0;
  for (std::size_t p = 0; p < 96u * 96u; ++p)
  {
    for (int k = 0; k < 3; ++k)
    {
      worst = std::max(worst,
                       std::abs(int(pixels->GetValue(static_cast<vtkIdType>(4 * p + k))) -
                                int(expected[4 * p + k])));
    }
    drawn += frame.object[p] >= 0 ? 1 : 0;
  }
  const bool ok = worst <= 1 && drawn > 200;
  std::cout << "render consumer: " << drawn << " pixels drawn, largest difference from the core's "
            << "frame " << worst << ": " << (ok ? "ok" : "WRONG") << "\n";
  return ok ? 0 : 1;
}
