"""The Python module as a user scripts it: the phantom through a vtkRenderWindow with a vtkVolume
using the mapper; hide a subtree, change the margin, pick a pixel; the window's pixels must be
the C++ frame's (vtkSegmentedRayCastStudy.RenderImage renders it headless through the logic).

Run with Debian's /usr/bin/python3 (python3-vtk9), PYTHONPATH naming the package's folder, under
xvfb-run. Exits non-zero on the first failure."""
import sys

import vtk
import segmentedraycast

SIZE = 160


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        sys.exit(1)


def window_pixels(window):
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.ReadFrontBufferOff()
    grab.SetInputBufferTypeToRGB()
    grab.Update()
    image = grab.GetOutput()
    scalars = image.GetPointData().GetScalars()
    return [scalars.GetValue(i) for i in range(scalars.GetNumberOfValues())]


def frame_pixels(study, camera, size=SIZE):
    image = vtk.vtkImageData()
    check(study.RenderImage(camera, size, size, image), "RenderImage: " + study.GetErrorMessage())
    scalars = image.GetPointData().GetScalars()
    rgba = [scalars.GetValue(i) for i in range(scalars.GetNumberOfValues())]
    # Premultiplied over the black background: the colour channels are the picture.
    return [rgba[4 * p + k] for p in range(size * size) for k in range(3)]


def same_picture(window, study, camera, what):
    window.Render()
    seen = window_pixels(window)
    expected = frame_pixels(study, camera)
    worst = max(abs(a - b) for a, b in zip(seen, expected))
    check(len(seen) == len(expected) and worst <= 1,
          what + ": the window shows the C++ frame (largest difference %d)" % worst)
    return seen


def lit(pixels):
    return sum(1 for p in range(SIZE * SIZE) if any(pixels[3 * p:3 * p + 3]))


def drawn(study):
    # Pixels some object owns in the last frame (a dilated shell over dark background owns
    # pixels that the data's window maps to black).
    return sum(1 for y in range(0, SIZE, 2) for x in range(0, SIZE, 2) if study.PickObject(x, y) >= 0)


study = segmentedraycast.vtkSegmentedRayCastStudy()
check(not study.Load("/nowhere/mra.nrrd", "", ""), "a missing file is refused")
check("/nowhere/mra.nrrd" in study.GetErrorMessage(), "the error names the file")
check(study.LoadPhantom(96, 96, 48), "the phantom loads")
check(study.GetNumberOfObjects() == 10, "3 label objects and 7 tubes")
check(study.GetObjectName(study.FindObject("2")) == "kidney", "objects are found by label")

renderer = vtk.vtkRenderer()
renderer.SetBackground(0, 0, 0)
window = vtk.vtkRenderWindow()
window.SetOffScreenRendering(1)
window.SetMultiSamples(0)
window.SetSize(SIZE, SIZE)
window.AddRenderer(renderer)
volume = vtk.vtkVolume()
volume.SetMapper(study.GetMapper())
renderer.AddVolume(volume)
camera = renderer.GetActiveCamera()
camera.SetFocalPoint(0, 0, 0)
camera.SetPosition(0, -1, 0)
camera.SetViewUp(0, 0, 1)
renderer.ResetCamera()
camera.Zoom(1.5)
renderer.ResetCameraClippingRange()

everything = same_picture(window, study, camera, "deep MIP")

# Pick: find a pixel of the vessel trunk, by what the mapper's last frame holds there.
trunk = study.FindObject("tube:1")
hit = next(((x, y) for y in range(SIZE) for x in range(SIZE) if study.PickObject(x, y) == trunk),
           None)
check(hit is not None, "the trunk is drawn and picked")
check("tube 1" in study.DescribePick(*hit), "the pick describes the trunk")

check(study.SetSubtreeVisible(1, False), "hiding the trunk's subtree")
hidden = same_picture(window, study, camera, "subtree hidden")
hidden_drawn = drawn(study)
tubes = range(3, 10)
check(all(study.PickObject(x, y) not in tubes for y in range(0, SIZE, 2) for x in range(0, SIZE, 2)),
      "no tube is drawn once the tree is hidden")
check(lit(hidden) < lit(everything), "fewer pixels are lit")

check(not study.SetLabelMargin(-1.0), "a negative margin is refused")
check(study.SetLabelMargin(3.0), "a 3 mm margin")
dilated = same_picture(window, study, camera, "margin 3 mm")
check(drawn(study) > hidden_drawn, "the margin covers more pixels")

check(study.GetSampling() == "exact", "exact MIP by default")
check(study.SetSampling("step") and study.GetSampling() == "step", "stepped MIP")
same_picture(window, study, camera, "stepped MIP")
check(not study.SetSampling("fast") and "exact or step" in study.GetErrorMessage(), "a bad sampling is refused")
check(study.SetSampling("exact"), "exact again")
check(study.GetDeepRays() == "span", "span deep rays by default")
check(study.SetDeepRays("gated") and study.GetDeepRays() == "gated", "gated deep rays")
same_picture(window, study, camera, "gated deep rays")
check(not study.SetDeepRays("narrow") and "span or gated" in study.GetErrorMessage(),
      "a bad deep-ray name is refused")
check(study.SetDeepRays("span"), "span again")
check(not study.GetDepthCue() and study.SetDepthCue(True) and study.GetDepthCue(), "depth cue on")
same_picture(window, study, camera, "depth-cued MIP")
check(study.SetDepthCue(False), "depth cue off")
check(study.SetCompositing("alpha") and study.SetTransferPreset("bright"), "alpha, bright preset")
same_picture(window, study, camera, "alpha compositing")
check(study.UndoVisibility() and study.GetObjectVisible(trunk), "undo brings the tree back")

# The frame budget, with VTK's names: at the interactive rate the mapper casts one ray per k x k
# pixels, at rest every pixel.
check(study.SetCompositing("mip"), "MIP again")
mapper = study.GetMapper()
check(mapper.GetAutoAdjustSampleDistances() == 1 and mapper.GetImageSampleDistance() == 1.0
      and mapper.GetMinimumImageSampleDistance() == 1.0
      and mapper.GetMaximumImageSampleDistance() == 10.0, "the budget's defaults are VTK's")
mapper.AutoAdjustSampleDistancesOff()
mapper.SetImageSampleDistance(2.0)
window.SetDesiredUpdateRate(15.0)
window.Render()
check(mapper.GetLastGridSize() == (SIZE // 2, SIZE // 2), "a set distance of 2 casts a half-size grid")
seen = window_pixels(window)
half = frame_pixels(study, camera, SIZE // 2)
worst = max(abs(seen[3 * (y * SIZE + x) + k] - half[3 * ((y // 2) * (SIZE // 2) + x // 2) + k])
            for y in range(SIZE) for x in range(SIZE) for k in range(3))
check(worst <= 1, "each pixel shows its grid pixel of the C++ frame (largest difference %d)" % worst)
mapper.AutoAdjustSampleDistancesOn()
mapper.SetMaximumImageSampleDistance(4.0)
window.SetDesiredUpdateRate(1e6)  # no frame can meet a microsecond
window.Render()
window.Render()
check(mapper.GetImageSampleDistance() == 4.0 and mapper.GetLastGridSize() == (SIZE // 4, SIZE // 4),
      "an allocation no frame meets casts the coarsest grid allowed")
window.SetDesiredUpdateRate(0.0001)
same_picture(window, study, camera, "the still frame after moving")
check(mapper.GetImageSampleDistance() == 1.0 and mapper.GetLastGridSize() == (SIZE, SIZE),
      "a still frame casts every pixel")
print("all Python checks passed")
