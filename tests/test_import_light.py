"""``import flexjoint`` stays light: numpy only, heavy libraries load when used."""

import json
import subprocess
import sys

HEAVY = ("matplotlib", "ipywidgets", "scipy", "nbclient", "IPython", "pandas")


def loaded_after(code):
    """Top-level packages of HEAVY (and numpy) in sys.modules after running `code` afresh."""
    probe = (f"{code}\nimport sys, json\n"
             f"print(json.dumps(sorted(m for m in {('numpy',) + HEAVY!r} if m in sys.modules)))")
    proc = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.splitlines()[-1])


def test_import_flexjoint_loads_numpy_only():
    assert loaded_after("import flexjoint") == ["numpy"]


def test_core_api_use_stays_light():
    code = ("import flexjoint as fj\n"
            "r = fj.preset('damped').solve([0.0, 0.1])\n"
            "r.damper_loss, r.damper_loss_exact, fj.readouts(r(0.1)), fj.simulate(fj.Joint(8), 0.01)")
    assert loaded_after(code) == ["numpy"]


def test_readouts_command_stays_light():
    code = ("import contextlib, io\nfrom flexjoint.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    assert main(['readouts', '--json']) == 0")
    assert loaded_after(code) == ["numpy"]


def test_core_modules_import_light():
    core = ("core.model", "core.exact", "core.energy", "core.numeric", "core.presets",
            "core.readouts", "core.frequency", "core.identify", "core.shaping", "core.servo",
            "core.control", "core.stability", "core.loop_response", "core.expm",
            "cli", "view.style", "checks")
    assert loaded_after("\n".join(f"import flexjoint.{m}" for m in core)) == ["numpy"]
