"""Runs the ParaView Python example of docs/UserGuide.md as written: the block after the
<!-- paraview-python-example --> marker, saved as example.py and run from a folder laid out as
the guide's (build-paraview: the plugin's build; build/phantom: the phantom with its .segrc),
with the system's python3 and with pvbatch. Fails unless each run saves its screenshot.

    run_docs_example.py GUIDE.md PLUGIN_BUILD PHANTOM_DIR WORK_DIR PVBATCH
"""
import os
import re
import subprocess
import sys

guide, build, phantom, work, pvbatch = sys.argv[1:6]
text = open(guide).read()
found = re.search(r"<!-- paraview-python-example -->\s*```python\n(.*?)```", text, re.S)
if not found:
    print("FAILED: %s has no ```python block after <!-- paraview-python-example -->" % guide)
    sys.exit(1)
os.makedirs(os.path.join(work, "build"), exist_ok=True)
for link, target in (("build-paraview", build), (os.path.join("build", "phantom"), phantom)):
    path = os.path.join(work, link)
    if os.path.islink(path):
        os.remove(path)
    os.symlink(os.path.abspath(target), path)
with open(os.path.join(work, "build", "phantom", "phantom.segrc"), "w") as segrc:
    segrc.write("phantom .\n")  # as the guide writes it
with open(os.path.join(work, "example.py"), "w") as script:
    script.write(found.group(1))
failures = 0
for name, command in (("python3", ["/usr/bin/python3", "example.py"]),
                      ("pvbatch", [pvbatch, "--symmetric", "example.py"])):
    shot = os.path.join(work, "phantom-deep.png")
    if os.path.exists(shot):
        os.remove(shot)
    run = subprocess.run(command, cwd=work, capture_output=True, text=True)
    saved = os.path.exists(shot) and os.path.getsize(shot) > 0
    ok = run.returncode == 0 and saved
    print("%s the guide's example under %s: exit %d, %s" % (
        "ok:" if ok else "FAILED:", name, run.returncode,
        "phantom-deep.png saved" if saved else "no phantom-deep.png"))
    if not ok:
        print(run.stdout + run.stderr)
    failures += 0 if ok else 1
sys.exit(1 if failures else 0)
