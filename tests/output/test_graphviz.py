"""The committed Graphviz diagrams are what the code builds."""

from pathlib import Path

import pytest

from ppc_drake.output.graphviz import stable_graphviz
from ppc_drake.scenario import load_scenario, preset_names
from ppc_drake.simulation.closed_loop import DIAGRAM_CONTROLLERS, build_closed_loop

DIAGRAMS = Path(__file__).resolve().parents[2] / "diagrams"


@pytest.mark.parametrize("controller", DIAGRAM_CONTROLLERS)
@pytest.mark.parametrize("name", preset_names())
def test_committed_diagram_matches_the_built_one(name, controller):
    committed = DIAGRAMS / f"{name}-{controller}.dot"
    assert committed.exists(), f"missing {committed}: run `ppc-drake diagram {name}`"
    built = stable_graphviz(build_closed_loop(load_scenario(name), controller).diagram)
    assert built == committed.read_text(), (
        f"{committed.name} is stale: run `ppc-drake diagram {name}`"
    )


def test_diagram_shows_the_loop_structure():
    text = stable_graphviz(build_closed_loop(load_scenario("paper-orbit"), "ppc").diagram)
    for name in (
        "clohessy_wiltshire",
        "ppc_rbfnn_law",
        "adaptive_law",
        "corridor",
        "disturbance_noise",
        "reference",
    ):
        assert f"name={name}" in text
    # Independent of what was built before in this process.
    build_closed_loop(load_scenario("paper-orbit"), "pid")
    assert stable_graphviz(build_closed_loop(load_scenario("paper-orbit"), "ppc").diagram) == text


def test_diagram_without_dot_says_the_svg_was_skipped(tmp_path, capsys, monkeypatch):
    import shutil

    monkeypatch.setattr(shutil, "which", lambda name: None)
    from ppc_drake.cli import main

    assert main(["diagram", "paper-orbit", "--out", str(tmp_path)]) == 0
    assert sorted(p.suffix for p in tmp_path.iterdir()) == [".dot"] * len(DIAGRAM_CONTROLLERS)
    assert "no .svg" in capsys.readouterr().err
