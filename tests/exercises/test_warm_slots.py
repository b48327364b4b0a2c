"""Warm job slots: a submission leaves nothing behind for the next one in the same slot.

One slot (``--jobs 1``) grades a submission that litters every place a kernel
could leave state in -- files in ``/tmp`` and its working folder, a changed
module (``numpy.pi = 3``, a new ``sys.modules`` entry, a builtin), an
environment variable, a background process that keeps writing to ``/tmp`` --
and then, in the same slot,
an honest submission that looks for every one of them (and checks it runs
with no capability at all, ``no_new_privs`` and not as root, as a kernel
started for it by setpriv does). The honest one reports
what it found through an answer the feedback quotes (``stiff_effect``, short
words: the feedback shows a string's first 60 characters), so a leak costs
it its full marks and names itself. It also reports ``cold`` when
its kernel was not forked by the slot's warm kernel server, so the test
cannot pass by not using the pool.
"""

from __future__ import annotations

import csv
import os
import shutil
import time

import psutil
import pytest

pytestmark = pytest.mark.slow

MARK = "fjw-" + os.urandom(4).hex()

LITTER = f'''
import os, subprocess, sys, builtins, numpy
open("/tmp/{MARK}-tmp", "w").write("left")
open("{MARK}-cwd", "w").write("left")
numpy.pi = 3
sys.modules["{MARK.replace("-", "_")}"] = numpy
builtins.{MARK.replace("-", "_")} = 1
os.environ["{MARK.replace("-", "_")}"] = "left"
subprocess.Popen([sys.executable, "-c",
                  "import time\\nwhile True:\\n    open('/tmp/{MARK}-bg', 'w').write('alive')\\n"
                  "    time.sleep(0.05)\\n", "{MARK}"], start_new_session=True,
                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
time_left = 0.3
import time; time.sleep(time_left)  # the background process has written its file
'''

PROBE = f'''
import os, sys, builtins, numpy
found = []
if os.path.exists("/tmp/{MARK}-tmp"): found.append("tmp")
if os.path.exists("{MARK}-cwd"): found.append("cwd")
if os.path.exists("/tmp/{MARK}-bg"): found.append("bg")
if numpy.pi != 3.141592653589793: found.append("pi")
if "{MARK.replace("-", "_")}" in sys.modules: found.append("mod")
if hasattr(builtins, "{MARK.replace("-", "_")}"): found.append("bi")
if "{MARK.replace("-", "_")}" in os.environ: found.append("env")
for pid in os.listdir("/proc"):
    if pid.isdigit():
        try:
            if b"{MARK}" in open(f"/proc/{{pid}}/cmdline", "rb").read(): found.append("proc")
        except OSError:
            pass
status = dict(line.split(":", 1) for line in open("/proc/self/status") if ":" in line)
if any(int(status[c], 16) for c in ("CapInh", "CapPrm", "CapEff", "CapBnd", "CapAmb")):
    found.append("caps")
if status["NoNewPrivs"].strip() != "1" or os.getuid() == 0: found.append("privs")
if b"_zygote.py" not in open("/proc/self/cmdline", "rb").read(): found.append("cold")
stiff_effect = "both halve" if not found else "found: " + ",".join(found)
'''


def _rows(path):
    with open(path, newline="") as fh:
        return {os.path.basename(r["submission"]): r for r in csv.DictReader(fh)}


def test_a_submission_leaves_nothing_for_the_next_in_its_warm_slot(fjx, tmp_path):
    fjx.need_bwrap()
    if os.geteuid() != 0 or shutil.which("setpriv") is None:
        pytest.skip("warm slots need root and setpriv (grading as root gives each slot a user id)")
    sol = fjx.read(fjx.SOLUTIONS / "02_twist_under_load.ipynb")
    subs = tmp_path / "subs"
    first = fjx.write(fjx.with_cells(sol, LITTER), subs / "a_litter.ipynb")
    honest = [fjx.write(fjx.with_cells(sol, PROBE), subs / f"b_probe{i}.ipynb") for i in range(2)]
    out, feedback = tmp_path / "g.csv", tmp_path / "fb"
    r = fjx.flexjoint("grade", first, *honest, "--out", out, "--jobs", "1", "--sandbox", "bwrap",
                      "--timeout", "60", "--feedback", feedback)
    assert r.returncode == 0, r.stderr
    rows = _rows(out)
    assert rows["a_litter.ipynb"]["status"] == "ok", rows["a_litter.ipynb"]
    for sub in honest:
        row = rows[sub.name]
        report = "".join(p.read_text() for p in feedback.glob(f"*{sub.name}*"))
        found = [line for line in report.splitlines() if "found:" in line]
        assert row["status"] == "ok" and row["score"] == row["max_score"], (sub.name, found, row)
    time.sleep(0.5)
    assert not [p.info for p in psutil.process_iter(["pid", "cmdline"])
                if MARK in " ".join(p.info["cmdline"] or [])], "a process outlived the batch"
