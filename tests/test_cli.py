"""``python -m flexjoint readouts``: the table, the JSON object, overrides and one-line errors.

Most cases call :func:`flexjoint.cli.main` in process (fast); a few run the
real entry point with the venv's Python in a subprocess.
"""

import json
import subprocess
import sys

import pytest

import flexjoint as fj
from flexjoint.cli import main

#: The issue's key set for ``--json``, verbatim, plus issue 11's damped frequency.
JSON_KEYS = {
    "theta", "q", "theta_dot", "q_dot", "twist", "twist_rate", "transmitted_torque",
    "spring_torque", "damper_torque", "relative_equilibrium_twist", "common_acceleration",
    "mean_angle", "natural_frequency_rad_s", "natural_frequency_hz", "damped_frequency_hz",
    "damping_ratio", "critical_damping", "regime", "kinetic_energy", "spring_energy",
    "stored_energy", "initial_energy", "motor_work", "load_work", "damper_loss",
    "damper_loss_exact", "energy_residual", "status",
}


def run_main(capsys, *argv):
    code = main(["readouts", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def as_json(capsys, *argv):
    code, out, err = run_main(capsys, *argv, "--json")
    assert code == 0 and err == ""

    def no_constants(name):  # NaN / Infinity are not numbers
        raise AssertionError(f"non-finite number {name} in JSON")

    return json.loads(out, parse_constant=no_constants)


def run_module(*argv):
    return subprocess.run([sys.executable, "-m", "flexjoint", *argv],
                          capture_output=True, text=True, timeout=60)


# -- the default table ------------------------------------------------------------------------------
def test_default_table_shows_the_seed_readouts(capsys):
    code, out, err = run_main(capsys)
    assert code == 0 and err == ""
    assert out.splitlines()[0] == "Readouts at t = 0.100 s"
    for figure in ("-0.029382", "0.032345", "-0.061727", "-0.493818", "3.558813",
                   "22.360680", "0.715542", "0.040000", "0.024759", "0.015241", "undamped"):
        assert figure in out, figure
    assert "-0.000000" not in out


def test_entry_point_runs_as_a_module():
    proc = run_module("readouts")
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert "-0.061727" in proc.stdout and "-0.493818" in proc.stdout


# -- JSON ------------------------------------------------------------------------------------------
def test_json_has_exactly_the_issue_keys(capsys):
    values = as_json(capsys)
    assert set(values) == JSON_KEYS
    for key, v in values.items():
        if key in ("regime", "status"):
            assert isinstance(v, str) and v
        else:
            assert isinstance(v, (int, float)) and not isinstance(v, bool), key
    assert fj.fmt(values["twist"]) == "-0.061727"
    assert values["regime"] == "undamped"


@pytest.mark.parametrize("name, key, expected", [
    ("damped", "twist", "-0.016094"), ("damped", "damper_loss", "0.030222"),
    ("damped", "damping_ratio", "0.279508"), ("balanced", "transmitted_torque", "0.711138"),
    ("held", "stored_energy", "0.015625"), ("accelerate", "theta", "2.540056"),
    ("accelerate", "q", "2.489986"), ("accelerate", "stored_energy", "1.260028"),
])
def test_presets_from_the_command_line(capsys, name, key, expected):
    assert fj.fmt(as_json(capsys, "--preset", name)[key]) == expected


def test_damped_frequency_in_json_and_table(capsys):
    # issue 11: the course joint with c = 0.2 rings at 3.417 Hz; with c = 0 at the
    # natural frequency; a joint that does not oscillate has none (JSON null, text "—")
    assert fj.fmt(as_json(capsys, "--preset", "damped")["damped_frequency_hz"], 3) == "3.417"
    assert as_json(capsys)["damped_frequency_hz"] == as_json(capsys)["natural_frequency_hz"]
    over = as_json(capsys, "--c", "2")  # zeta = 2.80
    assert over["damped_frequency_hz"] is None and over["regime"] == "overdamped"
    code, out, err = run_main(capsys, "--c", "2")
    assert code == 0 and err == ""
    line = next(x for x in out.splitlines() if "Damped frequency (Hz)" in x)
    assert line.split()[-1] == "\N{EM DASH}"
    assert "nan" not in out.lower().split()
    code, out, _ = run_main(capsys, "--c", "2", "--json")
    assert '"damped_frequency_hz": null' in out


def test_json_matches_readouts(capsys):
    values = as_json(capsys, "--preset", "balanced")
    assert values == json.loads(json.dumps(fj.readouts(fj.preset("balanced").solve())))


# -- overrides -------------------------------------------------------------------------------------
def test_explicit_options_override_the_preset(capsys):
    # damped with c = 0 is the free release again
    assert fj.fmt(as_json(capsys, "--preset", "damped", "--c", "0")["twist"]) == "-0.061727"
    v = as_json(capsys, "--preset", "accelerate", "--time", "0.1", "--k", "16")
    r = fj.solve(fj.Joint(k=16.0, c=0.2), 0.1, u=0.5)
    assert v["twist"] == float(r.twist)
    assert v["natural_frequency_rad_s"] == fj.Joint(k=16.0).natural_frequency


def test_every_numeric_option_reaches_the_solver(capsys):
    v = as_json(capsys, "--k", "5", "--c", "0.3", "--jm", "0.04", "--jl", "0.06",
                "--theta0", "0.2", "--q0", "-0.1", "--theta-dot0", "1", "--q-dot0", "-2",
                "--u", "0.25", "--load", "-0.5", "--time", "0.37", "--quadrature-step", "0.001")
    r = fj.solve(fj.Joint(k=5.0, c=0.3, Jm=0.04, Jl=0.06), 0.37, theta0=0.2, q0=-0.1,
                 theta_dot0=1.0, q_dot0=-2.0, u=0.25, load=-0.5, quadrature_step=0.001)
    expected = fj.readouts(r)
    for key in JSON_KEYS - {"regime", "status"}:
        assert v[key] == expected[key], key
    assert v["status"] == expected["status"]


def test_twist_sets_theta0_from_q0(capsys):
    v = as_json(capsys, "--twist", "0.05", "--q0", "0.01", "--time", "0")
    assert v["theta"] == pytest.approx(0.06, abs=1e-15)
    assert v["q"] == 0.01
    assert v["twist"] == pytest.approx(0.05, abs=1e-15)


def test_preset_twist_keeps_q0_offset(capsys):
    # held starts at twist 0.0625; moving q0 moves theta0 with it
    v = as_json(capsys, "--preset", "held", "--q0", "1", "--time", "0")
    assert v["twist"] == pytest.approx(0.0625, abs=1e-15)
    assert v["theta"] == pytest.approx(1.0625, abs=1e-15)


@pytest.mark.parametrize("value", ["-1e-3", "-2.5E-1", "-.5", "-3", "-1.e2"])
def test_negative_numbers_in_any_notation_are_values(capsys, value):
    # argparse alone reads "-1e-3" as an option name ("expected one argument")
    v = as_json(capsys, "--u", value, "--load", value)
    assert v == as_json(capsys, f"--u={value}", f"--load={value}")
    assert v["common_acceleration"] == 0.0
    assert v["relative_equilibrium_twist"] == pytest.approx(float(value) / 8.0, rel=1e-14, abs=0)


# -- errors ----------------------------------------------------------------------------------------
BAD = [
    (["--k", "0"], "--k (N m/rad)"),
    (["--k", "-1"], "--k (N m/rad)"),
    (["--k", "nan"], "--k (N m/rad)"),
    (["--k", "inf"], "--k (N m/rad)"),
    (["--k", "abc"], "--k (N m/rad)"),
    (["--c", "-0.2"], "--c (N m s/rad)"),
    (["--jm", "0"], "--jm (kg m^2)"),
    (["--jl", "-0.08"], "--jl (kg m^2)"),
    (["--theta0", "nan"], "--theta0 (rad)"),
    (["--twist", "inf"], "--twist (rad)"),
    (["--theta-dot0", "x"], "--theta-dot0 (rad/s)"),
    (["--q-dot0", "-inf"], "--q-dot0 (rad/s)"),
    (["--u", "nan"], "--u (N m)"),
    (["--load", "1e999"], "--load (N m)"),
    (["--time", "-1"], "--time (s)"),
    (["--time", "nan"], "--time (s)"),
    (["--quadrature-step", "0"], "--quadrature-step (s)"),
    (["--quadrature-step", "-0.002"], "--quadrature-step (s)"),
    (["--preset", "x"], "preset"),
    (["--twist", "0.1", "--theta0", "0.1"], "--twist"),
    (["--k"], "--k"),
    (["--bogus", "1"], "--bogus"),
]


@pytest.mark.parametrize("argv, names", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_is_one_line_exit_2(capsys, argv, names):
    code, out, err = run_main(capsys, *argv)
    assert code == 2
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert names in lines[0]
    assert "Traceback" not in err


@pytest.mark.parametrize("argv, names", [
    (["--k", "0"], "--k (N m/rad)"), (["--k", "abc"], "--k (N m/rad)"),
    (["--preset", "x"], "preset"), (["--time", "-1"], "--time (s)"),
    (["--quadrature-step", "0"], "--quadrature-step (s)"), (["--c", "-1"], "--c (N m s/rad)"),
])
def test_bad_input_through_the_real_entry_point(argv, names):
    proc = run_module("readouts", *argv)
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert len(proc.stderr.splitlines()) == 1, proc.stderr
    assert names in proc.stderr and "Traceback" not in proc.stderr


def test_no_command_prints_help_and_exits_2(capsys):
    assert main([]) == 2
    assert "readouts" in capsys.readouterr().out


def test_unknown_command_is_one_line(capsys):
    assert main(["nope"]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "nope" in err


@pytest.mark.parametrize("argv, status", [
    (["readouts", "--json"], 1), (["readouts"], 1),
    (["--help"], 0),       # argparse itself ignores a failed write of its help
])
def test_a_reader_that_stops_early_gets_no_traceback(argv, status, tmp_path):
    # The reading end is closed before the command writes anything, so its
    # output always meets a broken pipe (as with ``... | head -1`` on a long
    # output): it must end quietly with status 1, as the Python docs advise.
    err = tmp_path / "stderr.txt"
    with open(err, "wb") as fh:
        proc = subprocess.Popen([sys.executable, "-m", "flexjoint", *argv],
                                stdout=subprocess.PIPE, stderr=fh)
        proc.stdout.close()
        code = proc.wait(timeout=60)
    assert err.read_text() == ""
    assert code == status


def test_head_of_the_json_output_is_its_first_line():
    proc = subprocess.run(f'"{sys.executable}" -m flexjoint readouts --json | head -1',
                          shell=True, capture_output=True, text=True, timeout=60)
    assert proc.stdout == "{\n"
    assert proc.stderr == ""
