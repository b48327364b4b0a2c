"""``python -m flexjoint execute``: notebooks saved with outputs and nothing that changes per run."""

from __future__ import annotations

import nbformat
import pytest

from flexjoint.cli import main


def _notebook(path, *sources):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(s) for s in sources])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, path)
    return path


@pytest.mark.slow
def test_a_notebook_is_saved_with_its_outputs_and_no_timings(tmp_path, capsys):
    (tmp_path / "data.txt").write_text("beside the notebook\n")
    path = _notebook(tmp_path / "one.ipynb", "print(open('data.txt').read().strip())",
                     "import ipywidgets; ipywidgets.IntSlider(3)")
    assert main(["execute", str(tmp_path)]) == 0
    nb = nbformat.read(path, as_version=4)
    assert nb.cells[0].outputs[0]["text"] == "beside the notebook\n"   # ran in its own folder
    assert "application/vnd.jupyter.widget-view+json" in nb.cells[1].outputs[0]["data"]
    assert all("execution" not in cell.metadata for cell in nb.cells)
    assert "widgets" not in nb.metadata
    assert capsys.readouterr().out == "executed one.ipynb\n"


@pytest.mark.slow
def test_a_failing_notebook_is_named_and_left_as_it_was(tmp_path, capsys):
    bad = _notebook(tmp_path / "bad.ipynb", "raise ValueError('k (N m/rad) must be positive')")
    before = bad.read_bytes()
    good = _notebook(tmp_path / "good.ipynb", "1 + 1")
    assert main(["execute", str(bad), str(good)]) == 1
    out = capsys.readouterr().out
    assert "FAILED bad.ipynb: ValueError: k (N m/rad) must be positive" in out
    assert "executed good.ipynb" in out and bad.read_bytes() == before


@pytest.mark.parametrize("argv, names", [
    (["execute", "nowhere.ipynb"], "PATH: nowhere.ipynb is not a notebook"),
    (["execute", "--jobs", "0", "."], "--jobs must be at least 1"),
    (["execute", "--timeout", "-1", "."], "--timeout (s) must be positive"),
])
def test_bad_input_is_one_line(tmp_path, monkeypatch, capsys, argv, names):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert names in err and err.count("\n") == 1
