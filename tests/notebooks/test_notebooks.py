"""Execute every notebook (jupytext percent-format sources in ``notebooks/``) top to bottom.

Each source is converted to ``.ipynb`` in a temporary folder and run by nbclient in a kernel
of this interpreter (the project's ``.venv``), with the notebooks folder as working
directory (as Jupyter runs them) and matplotlib's non-interactive Agg backend. Warnings are
errors in the kernel, so a warning fails the cell that caused it, with its traceback. A
notebook also fails when a cell writes to stderr (e.g. a progress bar) or when it draws
fewer figures than expected.

The Jupyter libraries are imported where used, not at collection: importing nbformat
(through jsonschema's format checkers) takes seconds, in every test worker.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any

import pytest

NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"

#: Fewest figures each notebook must draw (it may draw more).
MIN_FIGURES = {
    "01_quick_start": 2,
    "02_decisions": 3,
    "03_movement": 5,
    "04_your_own_data": 3,
    "05_the_model": 4,
    "06_calibrate": 2,
}

#: Seconds any one cell may take.
CELL_TIMEOUT_S = 300

KERNEL = "papa-analysis-test"

SETUP = """\
import sys, warnings
_filters = warnings.filters[:]
warnings.simplefilter("error")
print(sys.prefix)
"""

# Restores the warning filters first: the kernel's own shutdown may warn.
FIGURE_CHECK = """\
warnings.filters[:] = _filters
import matplotlib, matplotlib.pyplot as plt
from pathlib import Path
for n in plt.get_fignums():
    plt.figure(n).savefig(Path({out!r}) / f"figure-{{n}}.png")
print(matplotlib.get_backend(), len(plt.get_fignums()))
"""


def _kernel_specs(tmp_path: Path) -> Any:
    """A private kernel spec running ipykernel in this interpreter.

    Private, so that no user- or system-wide "python3" kernel of another environment is used.
    """
    from jupyter_client.kernelspec import KernelSpecManager

    folder = tmp_path / "kernels" / KERNEL
    folder.mkdir(parents=True)
    spec = {
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": KERNEL,
        "language": "python",
    }
    (folder / "kernel.json").write_text(json.dumps(spec))
    return KernelSpecManager(kernel_dirs=[str(folder.parent)])


def _stderr(cell: Any) -> str:
    return "".join(
        o.get("text", "")
        for o in cell.get("outputs", [])
        if o.get("output_type") == "stream" and o.get("name") == "stderr"
    )


def run_notebook(source: Path, tmp_path: Path) -> tuple[list[Any], int]:
    """Convert ``source``, execute it; return its executed cells and the figures it left.

    Raises ``CellExecutionError`` when a cell raises (warnings included) and fails the test
    when the kernel is not this interpreter or a cell wrote to stderr.
    """
    import jupytext
    import nbformat
    from jupyter_client.manager import KernelManager
    from nbclient import NotebookClient

    nb = jupytext.read(source)
    nb.cells.insert(0, nbformat.v4.new_code_cell(SETUP))
    nb.cells.append(nbformat.v4.new_code_cell(FIGURE_CHECK.format(out=str(tmp_path))))
    converted = tmp_path / f"{source.stem}.ipynb"
    nbformat.write(nb, converted)
    nb = nbformat.read(converted, as_version=4)
    km = KernelManager(kernel_name=KERNEL, kernel_spec_manager=_kernel_specs(tmp_path))
    client = NotebookClient(
        nb,
        km=km,
        timeout=CELL_TIMEOUT_S,
        allow_errors=False,
        resources={"metadata": {"path": str(NOTEBOOKS)}},
        shutdown_kernel="immediate",
    )
    start = time.perf_counter()
    try:
        # nbclient leaves a kernel manager it was given running: each notebook's kernel
        # would stay alive, holding its memory, until the test worker exits
        client.execute(cleanup_kc=True)
    finally:
        assert not km.is_alive(), f"{source.name}: its kernel is still running"
    print(f"{source.stem}: {time.perf_counter() - start:.1f} s")

    setup, *cells, check = nb.cells
    assert setup.outputs[0]["text"].strip() == sys.prefix, "kernel of another environment"
    noisy = {i: _stderr(c) for i, c in enumerate(cells) if _stderr(c)}
    assert not noisy, f"{source.name}: cells wrote to stderr: {noisy}"
    backend, n_figures = check.outputs[0]["text"].split()
    assert backend.lower() == "agg"
    assert len(list(tmp_path.glob("figure-*.png"))) == int(n_figures)
    return cells, int(n_figures)


def test_every_notebook_is_listed():
    assert sorted(p.stem for p in NOTEBOOKS.glob("[0-9][0-9]_*.py")) == sorted(MIN_FIGURES)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(MIN_FIGURES))
def test_notebook_runs_cleanly(name, tmp_path, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    # What a notebook writes to its temporary folders stays under pytest's tmp_path.
    (tmp_path / "tmp").mkdir()
    monkeypatch.setenv("TMPDIR", str(tmp_path / "tmp"))
    import jupytext

    cells, n_figures = run_notebook(NOTEBOOKS / f"{name}.py", tmp_path)
    assert len(cells) == len(jupytext.read(NOTEBOOKS / f"{name}.py").cells)
    assert n_figures >= MIN_FIGURES[name], f"{name}: {n_figures} figures"


CHECKS = """\
# %%
import sys
import warnings

import matplotlib.pyplot as plt

plt.plot([0, 1])

# %%
{line}
"""


@pytest.mark.slow
@pytest.mark.parametrize(
    ("line", "error"),
    [
        ("warnings.warn('deprecated thing', FutureWarning)", "CellExecutionError"),
        ("print('progress 10%', file=sys.stderr)", "AssertionError"),
        ("1 / 0", "CellExecutionError"),
    ],
)
def test_a_notebook_that_warns_or_fails_is_caught(line, error, tmp_path, monkeypatch):
    from nbclient.exceptions import CellExecutionError

    error = {"CellExecutionError": CellExecutionError, "AssertionError": AssertionError}[error]
    monkeypatch.setenv("MPLBACKEND", "Agg")
    source = tmp_path / "bad.py"
    source.write_text(CHECKS.format(line=line))
    with pytest.raises(error):
        run_notebook(source, tmp_path)


@pytest.mark.slow
def test_a_clean_notebook_passes_and_counts_its_figures(tmp_path, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    source = tmp_path / "good.py"
    source.write_text(CHECKS.format(line="plt.figure()"))
    _, n_figures = run_notebook(source, tmp_path)
    assert n_figures == 2
