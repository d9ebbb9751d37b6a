"""Scenarios: a written scenario.yaml reruns bit for bit over any preset, any duration works,
and a mistyped field name is answered with the nearest real one."""

import json
from pathlib import Path

import numpy as np
import pytest

from ppc_drake.cli import main
from ppc_drake.scenario import ScenarioError, dump_scenario, load_scenario, preset_names

PRESETS = preset_names()


@pytest.mark.parametrize("name", PRESETS)
@pytest.mark.parametrize(
    "assignments",
    [
        (),
        ("steady_from_s=null", "duration_s=300"),
        ("steady_from_s=12.5", "orbit.disturbance_std_n=0.0"),
    ],
)
def test_a_dumped_scenario_laid_over_any_preset_is_the_same_scenario(tmp_path, name, assignments):
    """Every field is written (None as null): nothing of the preset underneath survives."""
    if name == "air-bearing":
        assignments = tuple(a.replace("orbit.", "table.") for a in assignments)
    scenario = load_scenario(name, assignments=assignments)
    path = tmp_path / "scenario.yaml"
    path.write_text(dump_scenario(scenario))
    for under in PRESETS:
        assert dump_scenario(load_scenario(under, [path])) == path.read_text(), under
    assert load_scenario("paper-orbit", [path]).name == name


def _series(folder):
    """{relative path: {array name: array}} of every npz below a results folder."""
    out = {}
    for path in sorted(Path(folder).rglob("*.npz")):
        with np.load(path) as data:
            out[str(path.relative_to(folder))] = {k: data[k] for k in data.files}
    return out


# The towing preset flies a spread of 8 trusses x 3 controllers; one truss keeps this fast
# (the spread's draw is the same code whatever its count).
FAST = {"towing": ["--set", "truss_spread.count=1"]}


@pytest.mark.parametrize("name", PRESETS)
def test_every_preset_runs_300_s_and_its_scenario_yaml_reruns_bit_for_bit(tmp_path, name):
    """--duration 300 works on every preset (the steady window follows the duration), and the
    written scenario.yaml, laid over the default preset, gives identical series."""
    first, again = tmp_path / "first", tmp_path / "again"
    assert (
        main(
            [
                "simulate",
                name,
                "--duration",
                "300",
                "--set",
                "steady_from_s=null",
                *FAST.get(name, []),
                "--out",
                str(first),
            ]
        )
        == 0
    )
    assert main(["simulate", "--config", str(first / "scenario.yaml"), "--out", str(again)]) == 0
    a, b = _series(first), _series(again)
    assert a and a.keys() == b.keys()
    for path in a:
        for key in a[path]:
            assert np.array_equal(a[path][key], b[path][key]), (path, key)
    if name != "towing":
        runs = json.loads((first / "metrics.json").read_text())["runs"]
        scenario = load_scenario(name)
        expected = scenario.steady_fraction * 300.0
        assert all(m["steady_from_s"] == expected for m in runs.values())
        assert json.loads((again / "metrics.json").read_text())["scenario"] == name


def test_a_steady_window_the_user_set_past_the_run_is_still_refused():
    with pytest.raises(ScenarioError, match="steady_from_s"):
        load_scenario("air-bearing", assignments=["duration_s=300", "steady_from_s=1000"])


@pytest.mark.parametrize(
    "name, start",
    [("air-bearing", 1000.0), ("orbit-pwm", 2000.0), ("towing", 900.0), ("paper-orbit", 500.0)],
)
def test_the_presets_steady_windows_at_their_own_durations(name, start):
    """The windows the claims are judged on: after 1000 s on the table (paper 6), the second
    half in orbit, the hold at the assembly point when towing."""
    assert load_scenario(name).steady_from() == start


@pytest.mark.parametrize(
    "key, hint",
    [
        ("ppc.k11", "K11"),
        ("ppc.rbf_widht", "rbf_width"),
        ("orbitt.mass_kg", "orbit"),
        ("simulator_config.acuracy", "accuracy"),
    ],
)
def test_an_unknown_field_suggests_the_nearest(key, hint):
    with pytest.raises(ScenarioError, match=f"did you mean '{hint}'"):
        load_scenario("paper-orbit", assignments=[f"{key}=1"])


def test_a_field_of_another_group_is_not_suggested_as_itself():
    """cbf.mass_kg (a field of orbit, not of cbf): no "did you mean 'mass_kg'"."""
    with pytest.raises(ScenarioError) as raised:
        load_scenario("paper-orbit", assignments=["cbf.mass_kg=1"])
    assert "mass_kg" in str(raised.value) and "did you mean" not in str(raised.value)


def test_field_value_reads_dotted_keys_and_refuses_what_is_not_a_field():
    """The one dotted-key lookup (campaign dispersions, tune ranges): groups are dataclasses or
    pydrake schema classes; a number has no fields, whatever attributes Python gives it."""
    from ppc_drake.scenario import field_value

    scenario = load_scenario("paper-orbit")
    assert field_value(scenario, "ppc.K11") == scenario.ppc.K11
    assert field_value(scenario, "simulator_config.accuracy") == 1e-4
    for key in ("ppc.K11.real", "ppc.nope", "nope", "simulator_config.accuracy.imag"):
        with pytest.raises(ScenarioError, match="is not a scenario field"):
            field_value(scenario, key)


def test_assignment_writes_a_float_to_its_last_bit():
    """KEY=VALUE text of a drawn value: loading it back gives the same float, bit for bit."""
    from ppc_drake.scenario import apply_assignments, assignment

    assert assignment("k", 0.1 + 0.2) == "k=0.30000000000000004"
    assert assignment("k", 1 / 3) == "k=0.3333333333333333"
    assert assignment("ppc.l1", 27) == "ppc.l1=27"
    drawn = 200.0 + 1 / 3  # a drawn mass: every bit of it reaches the scenario
    scenario = apply_assignments(load_scenario("paper-orbit"), [assignment("orbit.mass_kg", drawn)])
    assert scenario.orbit.mass_kg == drawn


def test_controller_gains_are_fields_of_the_scenario():
    from ppc_drake.scenario import field_value

    s = load_scenario("paper-orbit", assignments=["controller_gains.k=4.0"])
    assert s.controller_gains == {"k": 4.0} and field_value(s, "controller_gains.k") == 4.0
    # An overlay merges into the map; the dump reruns it.
    s = load_scenario(
        "paper-orbit", overlay_text=dump_scenario(s), assignments=["controller_gains.m=2"]
    )
    assert s.controller_gains == {"k": 4.0, "m": 2.0}
    with pytest.raises(ScenarioError, match="'controller_gains.nope' is not a scenario field"):
        field_value(s, "controller_gains.nope")
    with pytest.raises(ScenarioError, match=r"controller_gains\.k: must be finite"):
        load_scenario("paper-orbit", assignments=["controller_gains.k=nan"])


def test_config_files_are_laid_in_order_and_set_comes_last(tmp_path):
    """--config a --config b: b's values win where both give a field, a's survive where b is
    silent, the preset's where neither speaks; --set then wins over both. The other order
    turns K11 around. Values by hand from the two files and presets/paper-orbit.yaml."""
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text("ppc: {K11: 3.0, K21: 2.5}\npid: {kp: 0.25}\n")
    b.write_text("ppc: {K11: 4.0}\nduration_s: 300.0\n")
    s = load_scenario("paper-orbit", [a, b], ["ppc.K21=7.5"])
    assert (s.ppc.K11, s.ppc.K21, s.pid.kp, s.duration_s) == (4.0, 7.5, 0.25, 300.0)
    assert (s.ppc.K12, s.orbit.mass_kg) == (1.0e-4, 300.0)  # the preset's, untouched
    s = load_scenario("paper-orbit", [b, a])
    assert (s.ppc.K11, s.ppc.K21, s.pid.kp, s.duration_s) == (3.0, 2.5, 0.25, 300.0)
    # --set over a file's value of the same field.
    assert load_scenario("paper-orbit", [a, b], ["ppc.K11=6.0"]).ppc.K11 == 6.0


def test_set_values_parse_as_yaml_lists_nulls_and_numbers():
    """What a user types after KEY= on air-bearing (camera and fans in its preset): a flow
    list, null for a group and for a number, an integer for a float field, an exponent,
    spaces around the '=', a later --set over an earlier one, and an empty value (refused,
    naming the field)."""
    s = load_scenario(
        "air-bearing",
        assignments=[
            "steady_from_s=12.5",
            "table.initial_position_m=[0.25, -1e-3]",
            "camera=null",
            "servo_fans=null",
            "ppc.K11=6",
            " ppc.K21 = 2.5e1 ",
            "ppc.l1=27",
            "steady_from_s=null",
        ],
    )
    assert s.table.initial_position_m == [0.25, -0.001]
    assert s.camera is None and s.servo_fans is None
    # null: the rule, half of the preset's 2000 s (steady_fraction 0.5), not the 12.5 s before.
    assert s.steady_from_s is None and s.steady_from() == 1000.0
    assert (s.ppc.K11, s.ppc.K21, s.ppc.l1) == (6.0, 25.0, 27)
    assert isinstance(s.ppc.K11, float) and isinstance(s.ppc.l1, int)
    with pytest.raises(ScenarioError, match="steady_from_s"):
        load_scenario("air-bearing", assignments=["steady_from_s="])
