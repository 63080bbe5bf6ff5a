"""examples/notebooks/mj_ilc.ipynb, run top to bottom as a user would, and what it prints."""

import os
import pathlib
import re

import nbformat
import pytest
from nbclient import NotebookClient

REPO = pathlib.Path(__file__).resolve().parents[2]
NOTEBOOK = REPO / "examples" / "notebooks" / "mj_ilc.ipynb"
STATUSES = {"completed", "diverging", "diverged"}


@pytest.fixture(scope="module")
def executed():
    """The notebook after a run from the repository's root; any cell's error fails here."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    client = NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(REPO)}}
    )
    # The notebook draws inline; Agg keeps any other plotting off the screen.
    client.execute(env={**os.environ, "MPLBACKEND": "Agg"})
    return nb


def stdout(nb):
    return "".join(
        out["text"]
        for cell in nb.cells
        if cell.cell_type == "code"
        for out in cell.get("outputs", [])
        if out["output_type"] == "stream" and out["name"] == "stdout"
    )


def number(pattern, text):
    found = re.search(pattern, text)
    assert found, f"the notebook printed nothing matching {pattern!r}:\n{text}"
    return float(found.group(1))


def test_the_committed_notebook_has_no_outputs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    assert nb.metadata["kernelspec"]["name"] == "python3"
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, cell.source[:60]


def test_the_papers_run_learns(executed):
    text = stdout(executed)
    first = number(r"RMS error at k = 1: (\S+) rad", text)
    last = number(r"RMS error at k = 20: (\S+) rad", text)
    # The paper's scenario: about 7.85e-3 rad at k = 1, falling to about 1.37e-3 by k = 20.
    assert first == pytest.approx(7.85e-3, rel=0.01)
    assert last < 0.25 * first


def test_the_numpy_law_equals_the_built_in_law(executed):
    diff = number(r"numpy law vs built-in: (\S+)", stdout(executed))
    assert diff <= 1e-12


def test_the_variants_are_printed_and_the_decreasing_gain_learns_more_slowly(executed):
    text = stdout(executed)
    built_in = number(r"law \(17\), built in .*k = 20: (\S+)", text)
    decreasing = number(r"eta / sqrt\(k\) .*k = 20: (\S+)", text)
    assert decreasing > built_in


def test_the_sweep_has_one_row_or_one_skip_per_plant(executed):
    text = stdout(executed)
    plants = sorted(p.stem for p in (REPO / "models" / "plants").glob("*.xml"))
    assert plants
    rows = {}
    for line in text.splitlines():
        fields = line.split()
        if len(fields) == 5 and fields[0] in plants:
            rows[fields[0]] = (float(fields[2]), float(fields[3]), fields[4])
    skipped = set(re.findall(r"^(\S+)\.xml: skipped \(", text, flags=re.M))
    assert sorted(set(rows) | skipped) == plants
    assert not set(rows) & skipped
    # The table is in the sorted order of the files.
    assert list(rows) == sorted(rows)
    assert f"plants run: {len(rows)}, skipped: {len(skipped)}" in text
    for name, (first, last, status) in rows.items():
        assert status in STATUSES, name
        assert first > 0 and last > 0, name


def test_every_figure_is_drawn(executed):
    images = [
        out
        for cell in executed.cells
        if cell.cell_type == "code"
        for out in cell.get("outputs", [])
        if out["output_type"] == "display_data" and "image/png" in out.get("data", {})
    ]
    # RMS per iteration; q1 and e at k = 1 and 20; the laws' convergence; the sweep.
    assert len(images) == 4
