"""docs/tutorial.ipynb: committed without outputs, and it runs top to bottom in a fresh kernel.

The notebook is executed with nbclient in memory: its kernel works in a temporary folder (the
kernel's working directory and TMPDIR), and the repository's root reaches it through
PPC_DRAKE_REPO, so nothing is written into the repository.
"""

import shutil
import sys
from pathlib import Path

import nbformat
from jupyter_client.kernelspec import KernelSpecManager
from jupyter_client.manager import KernelManager
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "docs" / "tutorial.ipynb"
CELL_TIMEOUT_S = 300  # the whole notebook takes well under a minute on 2 cores


def test_tutorial_is_committed_without_outputs():
    """The committed notebook is valid nbformat 4 and no code cell has an output or an
    execution count: an executed copy (figures, a Meshcat page of a few MB) is never committed."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    dirty = [
        i
        for i, cell in enumerate(nb.cells)
        if cell.cell_type == "code" and (cell.outputs or cell.execution_count is not None)
    ]
    assert not dirty, f"{NOTEBOOK.name}: cells {dirty} have outputs; clear them before committing"


def _kernel_manager():
    """A python3 kernel of this interpreter, whatever kernel specs are installed.

    With no kernel folders searched, jupyter_client falls back to ipykernel's own spec, whose
    command is sys.executable -m ipykernel_launcher: the kernel sees the same environment (the
    venv with this package installed) as the test, and a python3 spec registered elsewhere (a
    user's ~/.local/share/jupyter, another interpreter's) cannot take its place.
    """
    return KernelManager(
        kernel_name="python3", kernel_spec_manager=KernelSpecManager(kernel_dirs=[])
    )


def test_tutorial_runs_top_to_bottom(tmp_path, monkeypatch):
    """Every cell of docs/tutorial.ipynb runs without an error in a fresh python3 kernel, each
    within CELL_TIMEOUT_S, with the kernel working in a temporary folder. Its outputs include the
    Diagram as SVG (or, without Graphviz's dot, the notice and the dot text), the figures as PNG,
    the run table as Markdown and the Meshcat recording as HTML."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    km = _kernel_manager()
    assert km.kernel_spec.argv[0] == sys.executable, km.kernel_spec.argv
    work = tmp_path / "cwd"
    work.mkdir()
    (tmp_path / "tmp").mkdir()
    monkeypatch.setenv("PPC_DRAKE_REPO", str(ROOT))
    monkeypatch.setenv("TMPDIR", str(tmp_path / "tmp"))  # what the kernel's tempfile uses
    client = NotebookClient(
        nb,
        km=km,
        kernel_name="python3",
        timeout=CELL_TIMEOUT_S,
        startup_timeout=120,
        resources={"metadata": {"path": str(work)}},
    )
    client.execute()  # raises CellExecutionError, with the cell and its traceback, on an error

    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    kinds = {kind for o in outputs for kind in o.get("data", {})}
    assert {"image/png", "text/markdown", "text/html"} <= kinds, kinds
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    if shutil.which("dot"):
        assert "image/svg+xml" in kinds, "dot is installed, but the Diagram was not drawn as SVG"
    else:
        assert "`dot` program is not installed" in text and "digraph" in text
    assert "this notebook ran in" in text
    assert not list(work.iterdir()), "the notebook wrote into its working folder"
