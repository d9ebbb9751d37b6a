"""The package's layers: imports run one way, top to bottom, and the numpy models never import
pydrake. ALLOWED below is the rule (README, "Layout"): each layer and the layers it may import."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "ppc_drake"
ALLOWED = {
    "models": {"models"},
    "scenario": {"scenario", "models"},
    "output": {"output", "models"},
    "systems": {"systems", "models"},
    "simulation": {"simulation", "systems", "scenario", "models"},
    "studies": {"studies", "simulation", "scenario", "output", "models"},
    "cli": {"cli", "package", "studies", "simulation", "scenario", "output", "models"},
    "package": set(),  # ppc_drake/__init__.py
}


def layer_of(relative):
    """The layer of a module path relative to ppc_drake/ ("models/rbf.py" -> "models")."""
    parts = Path(relative).parts
    if len(parts) == 1:
        return "package" if parts[0] == "__init__.py" else Path(parts[0]).stem
    return parts[0]


def imported(source):
    """Every module an import statement names, at any depth (function-level imports too)."""
    names = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom) and node.module:
            names.append(node.module)
        elif isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
    return names


def violations(relative, source):
    """The imports of one module that run against the layers, as messages."""
    mine = layer_of(relative)
    found = []
    for name in imported(source):
        parts = name.split(".")
        if parts[0] == "pydrake" and mine == "models":
            found.append(f"{relative} imports {name}: models/ is numpy only")
        if parts[0] != "ppc_drake" or len(parts) == 1:
            continue
        theirs = layer_of(parts[1] + ("" if len(parts) > 2 else ".py"))
        if theirs not in ALLOWED[mine]:
            found.append(f"{relative} ({mine}) imports {name} ({theirs})")
    return found


MODULES = sorted(p.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*.py"))


def test_every_module_is_in_a_known_layer():
    unknown = [m for m in MODULES if layer_of(m) not in ALLOWED]
    assert not unknown, f"modules outside the layers: {unknown}"


@pytest.mark.parametrize("module", MODULES)
def test_imports_run_down_the_layers(module):
    assert violations(module, (PACKAGE / module).read_text()) == []


@pytest.mark.parametrize(
    "module, source",
    [
        ("models/rbf.py", "def f():\n    from pydrake.systems.framework import LeafSystem\n"),
        ("models/rbf.py", "from ppc_drake.scenario import Scenario\n"),
        ("systems/cw_plant.py", "import ppc_drake.simulation.run_status\n"),
        ("scenario/schema.py", "from ppc_drake.output.files import write_text\n"),
        ("simulation/metrics.py", "from ppc_drake.studies.campaign import Campaign\n"),
        ("output/plots.py", "from ppc_drake.simulation.closed_loop import CONTROLLERS\n"),
    ],
)
def test_the_check_sees_an_import_against_the_layers(module, source):
    """The checker itself: each of these would be a violation, so the test above can fail."""
    assert violations(module, source)


def test_importing_every_model_loads_no_pydrake():
    """At run time too (a lazy or indirect import would escape the source check)."""
    models = [f"ppc_drake.models.{p.stem}" for p in sorted((PACKAGE / "models").glob("*.py"))]
    code = (
        f"import sys\nfor m in {models!r}: __import__(m)\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'pydrake'))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
