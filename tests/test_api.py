"""The public API (ppc_drake/__init__.py): every name it lists is there and documented, the CLI
is built on it, and importing the numpy models does not import pydrake."""

import inspect
import subprocess
import sys

import pytest

import ppc_drake
from ppc_drake import cli


@pytest.mark.parametrize("name", ppc_drake.__all__)
def test_every_public_name_resolves_and_has_a_docstring(name):
    value = getattr(ppc_drake, name)
    if callable(value):
        doc = inspect.getdoc(value)
        assert doc and doc.strip(), f"{name} has no docstring"


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'simulat'"):
        ppc_drake.simulat


def test_the_cli_uses_the_public_functions():
    from ppc_drake.studies import run_folder

    for name in ("load_scenario", "simulate", "run_campaign", "build_closed_loop"):
        assert getattr(cli, name) is getattr(ppc_drake, name)
    for name in ("simulate", "run_metrics"):  # `simulate`'s runs and their metrics
        assert getattr(run_folder, name) is getattr(ppc_drake, name)


def test_the_models_import_without_pydrake():
    code = (
        "import sys, ppc_drake.models.ppc_law, ppc_drake.models.rbf; "
        "print('pydrake' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
