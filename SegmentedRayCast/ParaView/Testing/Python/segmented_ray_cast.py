"""The plugin from ParaView's Python, as pvpython and pvbatch --symmetric run it: load the plugin,
open a .segrc study, show it with the Segmented Ray Cast representation, set the mode, margin,
hidden labels and subtrees, save a screenshot and compare it, pixel by pixel, with segrc_render's
frame for the same camera and options (the C++ renderer, one process). On several ranks
(mpirun ... pvbatch --symmetric) every rank runs this script; rank 0 checks.

    segmented_ray_cast.py --paraview-python DIST_PACKAGES --plugin SegmentedRayCast.so
        --study phantom.segrc --segrc-render segrc_render --out DIR

Prints "ok:" or "FAILED:" a case, and exits 1 on any failure.
"""
import argparse
import os
import re
import subprocess
import sys


def parse_arguments():
    parser = argparse.ArgumentParser()
    for name in ("--paraview-python", "--plugin", "--study", "--segrc-render", "--out"):
        parser.add_argument(name, required=True)
    return parser.parse_args()


ARGS = parse_arguments()
# ParaView's own vtkmodules must come before the system's (python3-vtk9's, VTK 9.1). PYTHONPATH
# does that for python3 and, here, for pvbatch too; the script does it itself so that mpirun
# needs to pass it no environment.
if not os.path.isfile(os.path.join(ARGS.paraview_python, "paraview", "simple.py")):
    print("FAILED: no unpacked python3-paraview in %s (build the target segrc_python3_paraview)"
          % ARGS.paraview_python)
    sys.exit(1)
sys.path.insert(0, ARGS.paraview_python)

from paraview import servermanager  # noqa: E402
from paraview.simple import (GetActiveCamera, GetRenderView, LoadPlugin, OpenDataFile,  # noqa: E402
                             Render, ResetCamera, SaveScreenshot, Show)
from paraview.vtk.vtkIOImage import vtkPNGReader  # noqa: E402

SIZE = (240, 200)
# name, ParaView mode, segrc_render mode, margin (mm), hidden labels, hidden subtrees, window
CASES = [
    ("deep-data-window", "Deep", "deep", 0.0, [], [], None),
    ("superficial-3mm-hidden-kidney", "Superficial", "superficial", 3.0, [2], [], None),
    ("deep-3mm-hidden-label-and-subtree", "Deep", "deep", 3.0, [3], [3], None),
    ("block-data-window", "Block", "block", 0.0, [], [], None),
    ("block-window-700-350", "Block", "block", 0.0, [], [], (700.0, 350.0)),
]


def rank():
    return servermanager.vtkProcessModule.GetProcessModule().GetPartitionId()


def ranks():
    return servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()


def show_study():
    LoadPlugin(ARGS.plugin, remote=False, ns=globals())
    study = OpenDataFile(ARGS.study)  # the plugin reads .segrc files
    view = GetRenderView()
    view.ViewSize = list(SIZE)
    view.OrientationAxesVisibility = 0
    if view.GetProperty("UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [0, 0, 0]
    # ParaView's Python turns FXAA on; on several ranks it then smooths the composited picture's
    # edges (one process draws after it), so the frames differ at every silhouette.
    view.UseFXAA = 0
    display = Show(study, view)
    display.Representation = "Segmented Ray Cast"
    display.SegmentedSampling = "Exact"
    # Looking at the study from the front (anterior: from -y in LPS), head up (+z).
    Render(view)
    camera = GetActiveCamera()
    camera.SetFocalPoint(0, 0, 0)
    camera.SetPosition(0, -1, 0)
    camera.SetViewUp(0, 0, 1)
    camera.SetViewAngle(30)
    ResetCamera(view)
    return display, view


def data_window(display):
    """The representation's own data window (its information properties, this rank's)."""
    display.UpdatePropertyInformation()
    return display.GetPropertyValue("DataWindow"), display.GetPropertyValue("DataLevel")


def study_options(path):
    """segrc_render's options for a .segrc file: one option a line, paths from its folder."""
    folder = os.path.dirname(os.path.abspath(path))
    options = []
    for line in open(path):
        words = line.split(None, 1)
        if words:
            value = words[1].strip() if len(words) > 1 else ""
            relative = os.path.join(folder, value)
            options += ["--" + words[0], relative if value and os.path.exists(relative) else value]
    return options


def reference(case, view, png):
    """segrc_render's frame for the same study, camera and options; its printed window."""
    name, _, mode, margin, labels, subtrees, window = case
    camera = GetActiveCamera()
    vec = lambda v: ",".join(repr(float(x)) for x in v)  # noqa: E731
    command = [ARGS.segrc_render] + study_options(ARGS.study) + ["--output", png,
               "--size", "%dx%d" % SIZE, "--mode", mode, "--margin", repr(margin),
               "--sampling", "exact", "--position", vec(camera.GetPosition()),
               "--focal", vec(camera.GetFocalPoint()), "--up", vec(camera.GetViewUp()),
               "--view-angle", repr(camera.GetViewAngle())]
    if labels:
        command += ["--hide", ",".join(str(v) for v in labels)]
    if subtrees:
        command += ["--hide-subtree", ",".join(str(v) for v in subtrees)]
    if window:
        command += ["--window", repr(window[0]), "--level", repr(window[1])]
    run = subprocess.run(command, capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError("%s failed: %s" % (" ".join(command), run.stderr))
    found = re.search(r"window (\S+) level (\S+)", run.stderr)
    return (float(found.group(1)), float(found.group(2))) if found else None


def pixels(png):
    reader = vtkPNGReader()
    reader.SetFileName(png)
    reader.Update()
    image = reader.GetOutput()
    scalars = image.GetPointData().GetScalars()
    return image.GetDimensions()[:2], scalars.GetNumberOfComponents(), scalars


def compare(shot, expected):
    """Pixels whose colour differs by more than two levels in a channel, and pixels lit."""
    (size, channels, a), (size_b, channels_b, b) = pixels(shot), pixels(expected)
    if size != size_b:
        return None, 0
    off = lit = 0
    for p in range(size[0] * size[1]):
        pa = [a.GetValue(p * channels + k) for k in range(3)]
        pb = [b.GetValue(p * channels_b + k) for k in range(3)]
        off += any(abs(x - y) > 2 for x, y in zip(pa, pb))
        lit += any(pb)
    return off, lit


def check(case, display, view):
    """Sets the case's properties on every rank, renders, and (rank 0) compares. 1 on failure."""
    name, mode, _, margin, labels, subtrees, window = case
    display.SegmentedMode = mode
    display.LabelMargin = margin
    display.HiddenLabels = labels
    display.HiddenSubtrees = subtrees
    display.SegmentedWindow = window[0] if window else 0.0
    display.SegmentedLevel = window[1] if window else 0.0
    Render(view)
    shot = os.path.join(ARGS.out, "%s-%d-ranks.png" % (name, ranks()))
    SaveScreenshot(shot, view, ImageResolution=list(SIZE), TransparentBackground=0)
    ours = data_window(display)
    if rank() != 0:
        return 0
    expected = os.path.join(ARGS.out, "%s-segrc_render.png" % name)
    printed = reference(case, view, expected)
    failures = 0
    if not window:
        same = printed and all(abs(x - y) <= 1e-5 * max(1.0, abs(y)) for x, y in zip(ours, printed))
        print("%s %d ranks, %s: data window %g level %g, segrc_render printed %s"
              % ("ok:" if same else "FAILED:", ranks(), name, ours[0], ours[1], printed))
        failures += 0 if same else 1
    off, lit = compare(shot, expected)
    good = off == 0 and lit > 0
    print("%s %d ranks, %s: %d pixels lit, %s differ from segrc_render's frame"
          % ("ok:" if good else "FAILED:", ranks(), name, lit, off))
    return failures + (0 if good else 1)


def main():
    os.makedirs(ARGS.out, exist_ok=True)
    display, view = show_study()
    failures = sum(check(case, display, view) for case in CASES)
    if rank() == 0:
        print("all cases ok" if failures == 0 else "FAILED: %d checks" % failures)
        sys.stdout.flush()
    return failures


def in_pvbatch():
    module = servermanager.vtkProcessModule
    return module.GetProcessModule().GetProcessType() == module.PROCESS_BATCH


if __name__ == "__main__":
    failed = main() != 0
    # In pvbatch, sys.exit() leaves before ParaView's own finalization, and the X server's
    # OpenGL context is then torn down under the render window: "X Error of failed request:
    # GLXBadContext", exit status 1, on every rank, even after a passing run. There the
    # "FAILED:" lines (ctest's FAIL_REGULAR_EXPRESSION) report failure instead.
    if failed and not in_pvbatch():
        sys.exit(1)
