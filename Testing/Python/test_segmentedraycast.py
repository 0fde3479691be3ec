"""The Python module as a user scripts it: the phantom through a vtkRenderWindow with a vtkVolume
using the mapper; hide a subtree, change the margin, pick a pixel; the window's pixels must be
the C++ frame's (vtkSegmentedRayCastStudy.RenderImage renders it headless through the logic).
Then what the programs do, from Python, against the programs themselves (segrc_render, segrc_qa
from the bin folder beside the package's prefix, or SEGRC_BIN): framed views, the margin QA,
exports and thresholds on the phantom and on ../shared/data (SEGRC_SHARED_DATA; skipped where
absent), and the README's "segment, then verify" script as written.

Run with Debian's /usr/bin/python3 (python3-vtk9), PYTHONPATH naming the package's folder, under
xvfb-run. Exits non-zero on the first failure."""
import json
import os
import subprocess
import sys
import tempfile

import numpy
import vtk
from vtk.util.numpy_support import vtk_to_numpy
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
check(study.GetTint() == 1.0 and study.SetTint(0.5) and study.GetTint() == 0.5, "tint 0.5")
same_picture(window, study, camera, "half-tinted MIP")
check(not study.SetTint(2.0) and "the tint must be 0 (grey) to 1" in study.GetErrorMessage()
      and study.GetTint() == 0.5, "a tint above 1 is refused")
check(study.SetTint(1.0), "full tint again")
plain_frame = frame_pixels(study, camera)
check(not study.GetShowMargin() and study.SetShowMargin(True) and study.GetShowMargin(),
      "margin shell hatched")
same_picture(window, study, camera, "the margin shell hatched")
check(frame_pixels(study, camera) != plain_frame, "at a 3 mm margin the hatch changes some pixels")
check(study.SetShowMargin(False) and not study.GetShowMargin(), "margin shell not hatched")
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
# Moving stepped rays take twice the still step (0), VTK's ratio, or the distance set.
check(mapper.GetInteractiveSampleDistance() == 0.0, "moving rays step twice as far by default")
mapper.SetInteractiveSampleDistance(1.5)
check(mapper.GetInteractiveSampleDistance() == 1.5, "an interactive sample distance is kept")
mapper.SetInteractiveSampleDistance(0.0)
# Moving deep frames draw the label objects' 2x2x2 cells (on by default); off here, so the moving
# frame below is the C++ frame of the voxels at half size.
check(mapper.GetCoarseSpheresWhileMoving() == 1, "moving frames draw cells by default")
mapper.CoarseSpheresWhileMovingOff()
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
mapper.CoarseSpheresWhileMovingOn()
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


# ---- What the programs do, from Python ----
HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
# The package lies in PREFIX/lib/python3/dist-packages/segmentedraycast, the programs in PREFIX/bin.
PREFIX = os.path.abspath(os.path.join(os.path.dirname(segmentedraycast.__file__), "..", "..", "..", ".."))
BIN = os.environ.get("SEGRC_BIN") or os.path.join(PREFIX, "bin")
DATA = os.environ.get("SEGRC_SHARED_DATA") or os.path.join(REPO, "..", "shared", "data")
WORK = tempfile.mkdtemp(prefix="segrc-python-")


def program(name, *args, status=0):
    run = subprocess.run([os.path.join(BIN, name)] + [str(a) for a in args],
                         capture_output=True, text=True)
    check(run.returncode == status, "%s %s exits %d (%s)" % (name, " ".join(map(str, args[:4])),
                                                           status, run.stderr.strip()[-300:]))
    return run


def drawn_fraction(alpha):
    return float(numpy.count_nonzero(alpha)) / alpha.size


def image_array(image):
    dims = image.GetDimensions()
    return vtk_to_numpy(image.GetPointData().GetScalars()).reshape(dims[1], dims[0], -1)


def png_array(path):
    reader = vtk.vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    return image_array(reader.GetOutput())


def framed_picture(study, width, height, parallel=False):
    camera = vtk.vtkCamera()
    camera.SetParallelProjection(1 if parallel else 0)
    check(study.FrameCamera(camera, width / height), "FrameCamera: " + study.GetErrorMessage())
    picture = vtk.vtkImageData()
    check(study.RenderImage(camera, width, height, picture), "RenderImage: " + study.GetErrorMessage())
    return image_array(picture), camera


def same_framing(study, options, what, view="anterior", focus="", size=(160, 128)):
    """The study's framed picture and segrc_render's of the same view draw the same share of
    the picture (the framing is the programs')."""
    check(study.SetView(view) and study.Focus(focus), what + ": view " + view)
    mine, camera = framed_picture(study, *size)
    png = os.path.join(WORK, "render.png")
    focus_option = ["--focus", focus] if focus else []
    program("segrc_render", *options, "--view", view, *focus_option, "--margin",
            repr(study.GetLabelMargin()), "--size", "%dx%d" % size, "--transparent", "--output", png)
    theirs = png_array(png)
    a, b = drawn_fraction(mine[:, :, 3]), drawn_fraction(theirs[:, :, 3])
    check(abs(a - b) <= 0.002, "%s: %s drawn fraction %.4f, segrc_render's %.4f" % (what, view, a, b))
    return a, camera


def same_report(study, margins, options, what):
    """RunMarginQa's JSON is segrc_qa --json's, and each shell table holds the JSON's shells."""
    mine = study.RunMarginQa(margins)
    check(mine != "", what + ": RunMarginQa: " + study.GetErrorMessage())
    path = os.path.join(WORK, "qa.json")
    program("segrc_qa", *options, *(["--margins", margins] if margins else []), "--json", path)
    with open(path) as f:
        theirs = json.load(f)
    check(json.loads(mine) == theirs, what + ": the report is segrc_qa --json's")
    for o in theirs["objects"]:
        table = study.GetQaShellTable(o["sceneObject"])
        rows = [(table.GetValueByName(r, "MarginMm").ToDouble(), table.GetValueByName(r, "Voxels").ToDouble())
                for r in range(table.GetNumberOfRows())]
        check(rows == [(s["marginMm"], s["voxels"]) for s in o["shells"]],
              what + ": the shells of %s as a vtkTable" % o["name"])
    return theirs


def exported_counts(study):
    return [(study.GetExportedLabel(i), int(study.GetExportedVoxels(i)))
            for i in range(study.GetNumberOfExportedLabels())]


def same_export(study, options, name, margin, what):
    """ExportDilatedObject writes what segrc_qa --export writes; read back, the file holds the
    voxels it reports."""
    path = os.path.join(WORK, "export.mha")
    check(study.ExportDilatedObject(path, name, margin), what + ": export: " + study.GetErrorMessage())
    mine = exported_counts(study)
    out = program("segrc_qa", *options, "--export", os.path.join(WORK, "program.mha"), "--object", name,
                  "--margin", repr(margin)).stdout
    line = next(l for l in out.splitlines() if l.startswith("exported "))
    theirs = [(int(p.split()[1]), int(p.split()[2])) for p in line.split(":", 1)[1].split(";") if p.strip()]
    check(mine == theirs, what + ": the voxels segrc_qa --export reports %s" % theirs)
    reader = vtk.vtkMetaImageReader()
    reader.SetFileName(path)
    reader.Update()
    labels, counts = numpy.unique(vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars()),
                                  return_counts=True)
    read = [(int(l), int(c)) for l, c in zip(labels, counts) if l != 0]
    check(read == mine, what + ": the file read back holds those voxels %s" % read)


def same_flag_picture(study, report, options, what):
    """ApplyQaView shows each object's first flag as segrc_qa --pictures draws it."""
    folder = os.path.join(WORK, "pictures")
    program("segrc_qa", *options, "--pictures", folder)
    flagged = [o for o in report["objects"] if any(s["flagged"] for s in o["structures"])]
    check(len(flagged) > 0, what + ": the report flags something")
    for o in flagged:
        check(study.GetNumberOfQaFlags(o["sceneObject"]) == sum(s["flagged"] for s in o["structures"]),
              what + ": %s's flags" % o["name"])
        for side, name in ((False, "qa-%d-1.png"), (True, "qa-%d-1-b.png")):
            camera = vtk.vtkCamera()
            check(study.ApplyQaView(o["sceneObject"], 0, camera, side),
                  what + ": ApplyQaView " + study.GetErrorMessage())
            picture = vtk.vtkImageData()
            check(study.RenderImage(camera, 512, 512, picture), what + ": the flag's picture")
            check(study.DrawQaMarks(o["sceneObject"], 0, camera, picture),
                  what + ": DrawQaMarks " + study.GetErrorMessage())
            mine = image_array(picture)[:, :, :3].astype(int)
            theirs = png_array(os.path.join(folder, name % o["label"]))[:, :, :3].astype(int)
            worst = numpy.abs(mine - theirs).max()
            check(worst <= 1, what + ": %s's first flag is segrc_qa's %s (largest difference %d)"
                  % (o["name"], name % o["label"], worst))
        study.ShowAll()


def same_refusals(study, phantom):
    """The calls refuse what the options refuse, in the options' words."""
    check(not study.SetView("sideways"), "an unknown view is refused")
    said = program("segrc_render", "--phantom", phantom, "--view", "sideways", "--output",
                   os.path.join(WORK, "x.png"), status=2).stderr
    check(study.GetErrorMessage() in said, "in segrc_render's words: " + study.GetErrorMessage())
    check(not study.RunMarginQa("1,two") and "--margins: 'two' is not a number" in study.GetErrorMessage(),
          "bad margins are refused as --margins refuses them")
    check(not study.ExportDilatedObject(os.path.join(WORK, "t.mha"), "tube:1", 2.0)
          and "tube:1 is a tube, not a label object" in study.GetErrorMessage(), "a tube has no export")
    check(not study.SetThreshold(600, 900, "most") and "--threshold-keep must be all or largest"
          in study.GetErrorMessage(), "a bad --threshold-keep is refused")
    check(not study.Focus("spleen") and "spleen" in study.GetErrorMessage(), "an unknown --focus is refused")


def phantom_checks():
    folder = os.path.join(WORK, "phantom")
    program("segrc_phantom", "--output", folder, "--size", "96x96x48", "--seed", "3")
    files = [os.path.join(folder, "phantom-" + f)
             for f in ("image.mha", "labels.nrrd", "vessels.tre")]
    options = ["--image", files[0], "--labels", files[1], "--tubes", files[2]]
    study = segmentedraycast.vtkSegmentedRayCastStudy()
    check(study.Load(*files), "the phantom's files load: " + study.GetErrorMessage())
    check(study.SetLabelMargin(3.0), "a 3 mm margin")
    for view, focus in (("anterior", ""), ("left", "2"), ("superior", "tube:1"), ("p", "")):
        same_framing(study, options, "phantom", view, focus)
    check(study.SetView("anterior") and study.Focus(""), "anterior, everything")
    parallel, _ = framed_picture(study, 128, 128, parallel=True)
    png = os.path.join(WORK, "parallel.png")
    program("segrc_render", *options, "--margin", "3", "--parallel", "--size", "128x128",
            "--transparent", "--output", png)
    a, b = drawn_fraction(parallel[:, :, 3]), drawn_fraction(png_array(png)[:, :, 3])
    check(abs(a - b) <= 0.002, "a parallel camera is framed as --parallel (%.4f, %.4f)" % (a, b))
    window = study.GetWindow()
    check(study.SetWindowLevel(50, 25) and study.ResetWindowLevel() and study.GetWindow() == window,
          "ResetWindowLevel goes back to the data's window")
    same_report(study, "1,2,4", options, "phantom, 1,2,4 mm")
    report = same_report(study, "", options, "phantom, default margins")
    same_flag_picture(study, report, options, "phantom")
    same_export(study, options, "2", 3.0, "phantom kidney")
    same_refusals(study, folder)
    # A threshold stands in for the label map, as --threshold and --threshold-keep do.
    check(study.SetThreshold(600, float("inf"), "largest"), "threshold 600 and above, largest")
    check(study.Load(files[0], "", ""), "the thresholded phantom loads: " + study.GetErrorMessage())
    check(study.GetNumberOfObjects() == 1, "one object from the threshold")
    study.SetLabelMargin(0.0)
    same_framing(study, ["--image", files[0], "--threshold", "600", "--threshold-keep", "largest"],
                 "phantom threshold")
    study.ClearThreshold()


phantom_checks()


def shared(folder):
    path = os.path.join(DATA, folder)
    if not os.path.isdir(path):
        print("SKIP %s: %s is not there" % (folder, path))
        return None
    return path


def mr_crop_checks():
    """ITK-SNAP's MR crop (8 labels): framing, the QA report, its flags' pictures and an export."""
    folder = shared("itksnap_mricrop")
    if not folder:
        return
    files = [os.path.join(folder, "MRIcrop-orig.gipl.gz"), os.path.join(folder, "MRIcrop-seg.gipl.gz")]
    options = ["--image", files[0], "--labels", files[1]]
    study = segmentedraycast.vtkSegmentedRayCastStudy()
    check(study.Load(files[0], files[1], ""), "the MR crop loads: " + study.GetErrorMessage())
    for view, focus in (("anterior", ""), ("right", "1"), ("inferior", "")):
        same_framing(study, options, "MR crop", view, focus, size=(160, 160))
    check(study.SetLabelMargin(2.0), "a 2 mm margin")
    same_framing(study, options, "MR crop, 2 mm", "left", "", size=(160, 160))
    report = same_report(study, "", options, "MR crop")
    if any(s["flagged"] for o in report["objects"] for s in o["structures"]):
        same_flag_picture(study, report, options, "MR crop")
    same_export(study, options, str(report["objects"][0]["label"]), 2.0, "MR crop")


def aorta_checks():
    """VMTK's aorta, segmented by thresholds: the image's intensities, and its level set's."""
    folder = shared("vmtk_aorta")
    if not folder:
        return
    image = os.path.join(folder, "aorta.mha")
    levelset = os.path.join(folder, "aorta-final-levelset.mha")
    study = segmentedraycast.vtkSegmentedRayCastStudy()
    check(study.SetThreshold(1300, float("inf"), "largest") and study.Load(image, "", ""),
          "the aorta above 1300, largest component: " + study.GetErrorMessage())
    same_framing(study, ["--image", image, "--threshold", "1300", "--threshold-keep", "largest"],
                 "aorta threshold", "left")
    check(study.SetThreshold(-1e9, 0, "") and study.SetThresholdOf(levelset) and study.Load(image, "", ""),
          "the aorta's level set at or below 0: " + study.GetErrorMessage())
    options = ["--image", image, "--threshold-of", levelset, "--threshold", "-1e9:0"]
    same_framing(study, options, "aorta level set", "anterior")
    same_report(study, "1,2,3", options, "aorta level set")


def readme_script():
    """The README's "segment, then verify" script runs as written."""
    with open(os.path.join(REPO, "README.md")) as f:
        text = f.read()
    marker = "<!-- python: segment, then verify -->\n```python\n"
    check(marker in text, "the README has the segment-then-verify script")
    script = text.split(marker, 1)[1].split("\n```", 1)[0]
    check(len(script.splitlines()) <= 12, "the script is about ten lines")
    folder = os.path.join(WORK, "readme")
    os.makedirs(folder)
    here = os.getcwd()
    os.chdir(folder)
    try:
        exec(compile(script, "README.md", "exec"), {})
    finally:
        os.chdir(here)
    picture = png_array(os.path.join(folder, "flag.png"))
    check(drawn_fraction(picture[:, :, 3]) > 0.05, "the script saved the flag's picture")
    check(os.path.getsize(os.path.join(folder, "dilated.seg.nrrd")) > 0, "and exported the object")


mr_crop_checks()
aorta_checks()
readme_script()
print("all Python checks passed")
