"""grade --cluster: the same jobs on a Dask LocalCluster of two worker processes, the same CSV."""

from __future__ import annotations

import csv

import pytest

from flexjoint.core.validate import UsageError

pytestmark = pytest.mark.slow


def _class(fjx, folder):
    """A small class: two full solutions, a blank sheet, a cell that raises, a file that is no notebook."""
    subs = [fjx.write(fjx.read(fjx.SOLUTIONS / "02_twist_under_load.ipynb"), folder / "ada" / "02.ipynb"),
            fjx.write(fjx.read(fjx.SOLUTIONS / "01_coupling.ipynb"), folder / "bob" / "01.ipynb"),
            fjx.write(fjx.read(fjx.EXERCISES / "02_twist_under_load.ipynb"), folder / "cy" / "02.ipynb"),
            fjx.write(fjx.with_cells(fjx.read(fjx.SOLUTIONS / "02_twist_under_load.ipynb"),
                                     "raise ValueError('mine')"), folder / "di" / "02.ipynb")]
    (folder / "ed").mkdir()
    (folder / "ed" / "notes.txt").write_text("not a notebook")
    return subs + [folder / "ed" / "notes.txt"]


def test_a_local_cluster_writes_the_csv_a_local_run_writes_and_resumes(fjx, tmp_path):
    pytest.importorskip("distributed")
    fjx.need_bwrap()
    paths = _class(fjx, tmp_path / "subs")
    local, remote = tmp_path / "local.csv", tmp_path / "cluster.csv"
    r = fjx.flexjoint("grade", *paths, "--out", local, "--jobs", "2", "--sandbox", "bwrap")
    assert r.returncode == 0, r.stderr
    # a batch that ended after two rows: the cluster run keeps them and grades the rest
    r = fjx.flexjoint("grade", *paths[:2], "--out", remote, "--cluster", "local:2",
                      "--sandbox", "bwrap")
    assert r.returncode == 0, r.stderr
    r = fjx.flexjoint("grade", *paths, "--out", remote, "--cluster", "local:2", "--sandbox", "bwrap")
    assert r.returncode == 0, r.stderr
    numbered = [line for line in r.stdout.splitlines() if line.startswith("[")]
    assert len(numbered) == len(paths) - 2, r.stdout  # the two kept rows were not graded again
    assert remote.read_bytes() == local.read_bytes()
    with open(local, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert sum(row["score"] == row["max_score"] != "" for row in rows) == 3  # what the class is
    ok = sum(row["status"] == "ok" for row in rows)
    assert f"{len(paths)} submissions, {ok} ok; grades in" in r.stdout, r.stdout


def test_bad_cluster_addresses_are_one_line_errors(fjx, tmp_path):
    from flexjoint.grading.cluster import parse_cluster

    for text in ("local:0", "local:65", "local", "http://x:1", "host", "host:99999", "a b:1"):
        with pytest.raises(UsageError, match="--cluster"):
            parse_cluster(text)
    assert parse_cluster("tls://[::1]:8786") == "tls://[::1]:8786"
    sub = fjx.write(fjx.read(fjx.SOLUTIONS / "02_twist_under_load.ipynb"), tmp_path / "s.ipynb")
    r = fjx.flexjoint("grade", sub, "--out", tmp_path / "g.csv", "--cluster", "local:x")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "--cluster" in r.stderr and "Traceback" not in r.stderr


def test_what_the_cluster_is_sent_holds_no_key(fjx, tmp_path):
    """The workers get the keyless package and the jobs' specs: no expected value, no solution."""
    from flexjoint.exercises.sheets import light_imports

    light_imports()
    from flexjoint.grading.freeze import BANK_FOLDER, KEYLESS_BANK, freeze, key_of
    from flexjoint.grading.runner import Runner
    from flexjoint.grading.submission import graded_seed, prepare

    frozen = freeze()
    files = frozen.kernel_package().files
    assert {n for n in files if n.startswith(BANK_FOLDER)} == {BANK_FOLDER + "__init__.py",
                                                               BANK_FOLDER + "bank.json"}
    assert files[BANK_FOLDER + "__init__.py"].decode() == KEYLESS_BANK
    # a job's spec: the cells and the grader's own cells (names, a function's inputs), no key
    sub = prepare(fjx.write(fjx.read(fjx.SOLUTIONS / "02_twist_under_load.ipynb"), tmp_path / "e.ipynb"))
    key_of(frozen, sub.sheet, graded_seed(sub))
    spec, _ = Runner(frozen, None, tmp_path, 60, None, warm=False).spec(sub)
    assert set(spec) == {"cells", "n_cells", "timeout", "token", "values_cell", "call_cells",
                         "grader_cell_timeout", "payload_cap"}
