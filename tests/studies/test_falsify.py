"""Falsification (`ppc-drake falsify`): CMA-ES finds a breach region that a random search of a
tiny budget misses, robustness is the logged margin, the worst case reruns to the same number,
a resumed search is the one run whole, and a range the scenario refuses is refused."""

import csv
import json

import numpy as np
import pytest

from ppc_drake.cli import main
from ppc_drake.scenario import ScenarioError, load_scenario
from ppc_drake.simulation.metrics import robustness, run_metrics, run_row
from ppc_drake.simulation.simulator import simulate
from ppc_drake.studies.executors import Executor
from ppc_drake.studies.falsify import Falsification, load_search_config, run_falsification

# paper-orbit for 30 s, started on the planned path inside a constant 0.5 m corridor: the PID's
# peak |e|/e_h is 0.155 + 0.0139 x the bias (N) on x (measured at 5-40 N), so a bias above
# about 61 N breaches: the top 5 % of [0, 64] N.
SEARCH = """\
scenario:
  duration_s: 30.0
  orbit:
    initial_position_m: [0.0, 10.0, 0.0]
    initial_velocity_m_s: [0.6283185307179586, 0.0, 0.6283185307179586]
  bound: {a: 0.0, b: 0.5}
  perturbation: {bias_n: [0.0, 0.0, 0.0]}
parameters:
  perturbation.bias_n: !UniformVector {min: [0.0, -0.01, -0.01], max: [64.0, 0.01, 0.01]}
  orbit.mass_kg: !Uniform {min: 250.0, max: 300.0}
population: 6
"""


def _search(tmp_path, text=SEARCH, budget=12, methods=("cma", "random"), folder="search"):
    path = tmp_path / "search.yaml"
    path.write_text(text)
    config = load_search_config(path, load_scenario("paper-orbit"))
    return Falsification(
        tmp_path / folder,
        scenario_name="paper-orbit",
        controller="pid",
        config=config,
        budget=budget,
        methods=methods,
    )


@pytest.fixture(scope="module")
def searched(tmp_path_factory):
    """CMA-ES alone, 4 generations of 6."""
    tmp_path = tmp_path_factory.mktemp("falsify")
    search = _search(tmp_path, budget=24, methods=("cma",))
    return search, run_falsification(search, Executor(workers=2), log=lambda *a: None)


def test_the_search_finds_the_breach_region_within_its_budget_and_random_search_at_4_misses(
    searched, tmp_path
):
    """The issue's test: CMA-ES finds a violation within 24 evaluations, a random search of a
    tiny budget (4) finds none. It is not a comparison at equal budgets: at 24 random draws,
    the top 5 % is hit with probability 71 %."""
    search, summary = searched
    cma = summary["methods"]["cma"]
    assert cma["violations"] > 0 and cma["best_robustness"] < 0.0
    random = _search(tmp_path, budget=4, methods=("random",))
    random = run_falsification(random, Executor(workers=2), log=lambda *a: None)
    assert random["methods"]["random"]["violations"] == 0
    assert random["methods"]["random"]["best_robustness"] > 0.0
    worst = summary["worst"]
    assert worst["method"] == "cma" and worst["status"] == "breached"
    # The bias that breached is above the threshold the comment above measured, at its edge.
    assert worst["parameters"]["perturbation.bias_n[0]"] > 58.0
    assert any(e.startswith("perturbation.bias_n[0] at its max") for e in worst["at_edge"])
    near = {
        c.label
        for c in search.coords
        if min(worst["unit"][c.label], 1 - worst["unit"][c.label]) < 0.01
    }
    assert {e.split(" at its ")[0] for e in worst["at_edge"]} == near


def test_the_worst_case_file_reruns_to_the_same_robustness(searched, tmp_path):
    search, summary = searched
    out = tmp_path / "rerun"
    code = main(
        [
            "simulate",
            "paper-orbit",
            "--controller",
            "pid",
            "--config",
            str(search.out / "worst.yaml"),
            "--out",
            str(out),
        ]
    )
    assert code == 0  # a breach is a result (README: exit codes)
    m = json.loads((out / "metrics.json").read_text())["runs"]["pid"]
    assert robustness(run_row(m)) == summary["worst"]["robustness"]  # bit for bit


def test_robustness_is_the_least_normalised_margin_of_the_logged_samples():
    scenario = load_scenario("paper-orbit", assignments=["duration_s=60"])
    result = simulate(scenario, "pid")
    margin = 1.0 - np.abs(result.series["error"]) / result.series["bound"]
    assert robustness(run_row(run_metrics(result, scenario))) == pytest.approx(
        margin.min(), abs=1e-12
    )


@pytest.mark.parametrize(
    "row, expected",
    [
        ({"status": "ok", "max_bound_ratio": "0.25"}, 0.75),
        ({"status": "breached", "breach_t_s": "25.0", "duration_s": "100.0"}, -0.75),
        ({"status": "stalled", "completed_s": "90.0", "duration_s": "100.0"}, -0.1),
        ({"status": "failed", "completed_s": "0.0", "duration_s": "100.0"}, -1.0),
        ({"status": "failed", "completed_s": "", "duration_s": ""}, -1.0),  # never flew
        ({"status": "invalid"}, None),
    ],
)
def test_a_violation_scores_below_zero_and_the_earlier_the_lower(row, expected):
    assert robustness(row) == (pytest.approx(expected) if expected is not None else None)


def test_a_resumed_search_is_the_search_run_whole(searched, tmp_path):
    """Half the budget, then the whole: the same evaluations, bit for bit, as one run of it."""
    whole, _ = searched
    part = _search(tmp_path, budget=12, methods=("cma",))
    run_falsification(part, Executor(workers=2), log=lambda *a: None)
    resumed = _search(tmp_path, budget=24, methods=("cma",))
    flown = []
    run_falsification(resumed, Executor(workers=2), log=flown.append)

    def rows(search):
        with open(search.csv_path) as f:
            return [
                {k: v for k, v in r.items() if k != "wall_time_s"}
                for r in csv.DictReader(f)
                if r["method"] == "cma"
            ]

    assert rows(resumed) == rows(whole)
    assert sum(line.startswith("  cma ") for line in flown) == 12  # only the second half flew


def _rows_without_wall_time(text):
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in csv.DictReader(text)]


def test_a_torn_last_line_is_cut_before_the_search_appends(tmp_path):
    search = _search(tmp_path, budget=2, methods=("random",))
    run_falsification(search, Executor(workers=1), log=lambda *a: None)
    whole = search.csv_path.read_text().splitlines(keepends=True)
    search.csv_path.write_text("".join(whole[:-1]) + whole[-1][:20])  # killed mid-row
    run_falsification(search, Executor(workers=1), log=lambda *a: None)
    resumed = search.csv_path.read_text().splitlines(keepends=True)
    assert _rows_without_wall_time(resumed) == _rows_without_wall_time(whole)


def test_a_smaller_budget_keeps_the_rows_of_a_larger_one(tmp_path):
    run_falsification(_search(tmp_path, budget=3, methods=("random",)), log=lambda *a: None)
    small = _search(tmp_path, budget=1, methods=("random",))
    summary = run_falsification(small, log=lambda *a: None)
    assert len(small.read_rows()) == 3 and summary["methods"]["random"]["evaluations"] == 1


def test_an_invalid_point_is_told_as_worse_than_any_run_and_an_edited_row_is_refused(tmp_path):
    from ppc_drake.studies.falsify import _columns, _evaluate

    search = _search(tmp_path)
    unit = [0.5] * len(search.coords)
    invalid = {**_columns(search, unit), "robustness": "", "status": "invalid"}
    done = {("cma", 0): invalid}
    assert _evaluate(search, "cma", 0, 0, [unit], done, Executor(), print) == [2.0]
    edited = {**invalid, "orbit.mass_kg": "251.0"}
    with pytest.raises(ScenarioError, match="is not the point this search draws"):
        _evaluate(search, "cma", 0, 0, [unit], {("cma", 0): edited}, Executor(), print)


def test_a_set_on_a_searched_field_is_refused_and_the_box_is_checked_after_the_set(tmp_path):
    path = tmp_path / "search.yaml"
    path.write_text(SEARCH)
    with pytest.raises(ScenarioError, match="orbit.mass_kg is searched"):
        load_search_config(path, load_scenario("paper-orbit"), ["orbit.mass_kg=260"])
    # Initial offsets up to 0.2 m fit the file's 0.5 m corridor, not the 0.1 m one of the --set.
    text = SEARCH.split("parameters:")[0] + "parameters:\n"
    text += (
        "  orbit.initial_position_m: !UniformVector {min: [0, 10, 0], max: [0.01, 10.2, 0.01]}\n"
    )
    path.write_text(text)
    assert load_search_config(path, load_scenario("paper-orbit"))
    with pytest.raises(ScenarioError, match=r"initial_position_m\[1\]: its max is outside"):
        load_search_config(path, load_scenario("paper-orbit"), ["bound.b=0.1"])


def test_an_integer_field_is_refused_as_such(tmp_path):
    text = SEARCH.split("parameters:")[0] + "parameters:\n"
    text += "  mpc.horizon_steps: !Uniform {min: 10, max: 40}\n"
    with pytest.raises(ScenarioError, match="an integer field"):
        _search(tmp_path, text)


def test_a_folder_made_by_another_search_is_refused(tmp_path):
    _search(tmp_path, budget=2, methods=("random",)).prepare()
    other = SEARCH.replace("population: 6", "population: 4")
    with pytest.raises(ScenarioError, match="made with other search"):
        _search(tmp_path, other, budget=2, methods=("random",)).prepare()


@pytest.mark.parametrize(
    "parameters, message",
    [
        (
            "  orbit.initial_position_m: !UniformVector {min: [0, 9.8, 0], max: [0.1, 10.6, 0.1]}",
            r"orbit.initial_position_m\[1\]: its max is outside what the scenario allows",
        ),
        (
            "  orbit.initial_position_m: !UniformVector {min: [0, 20, 0], max: [0.1, 21, 0.1]}",
            "the box's centre is outside what the scenario allows",
        ),
        ("  orbit.mass_kg: !Uniform {min: 300.0, max: 200.0}", "need min < max"),
        ("  orbit.mass_kg: !UniformVector {min: [1], max: [2]}", "a number !Uniform"),
        ("  orbit.massk: !Uniform {min: 1, max: 2}", "not a scenario field"),
        ("  perturbation.step_n: !UniformVector {min: [0, 0, 0], max: [1, 1, 1]}", "is null"),
        ("  perturbation.bias_n: !UniformVector {min: [0, 0], max: [1, 1]}", "need 3 entries"),
    ],
)
def test_a_range_the_scenario_does_not_allow_is_refused(tmp_path, parameters, message):
    text = SEARCH.split("parameters:")[0] + "parameters:\n" + parameters + "\n"
    with pytest.raises(ScenarioError, match=message):
        _search(tmp_path, text)


def test_the_command_line_refuses_bad_input_with_exit_2_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "f"
    assert main(["falsify", "--controller", "pid", "--budget", "0", "--out", str(out)]) == 2
    assert main(["falsify", "towing", "--controller", "pid", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--budget: must be in 1..100000" in err and "towing has no default search file" in err
    assert not out.exists()


@pytest.mark.parametrize("scenario", ["paper-orbit", "air-bearing", "orbit-pwm"])
def test_each_presets_default_search_file_is_admissible(scenario):
    from ppc_drake.scenario import package_file
    from ppc_drake.studies.falsify import coordinates

    config = load_search_config(package_file("search", f"{scenario}.yaml"), load_scenario(scenario))
    labels = [c.label for c in coordinates(config)]
    assert "perturbation.side_scale[0]" in labels and len(labels) == len(set(labels))


def test_process_and_dask_executors_give_the_same_search(tmp_path):
    pytest.importorskip("dask.distributed")
    (tmp_path / "search.yaml").write_text(SEARCH)
    rows = {}
    for executor in ("process", "dask"):
        out = tmp_path / executor
        argv = ["falsify", "--controller", "pid", "--budget", "6", "--out", str(out)]
        argv += ["--config", str(tmp_path / "search.yaml"), "--workers", "2"]
        assert main([*argv, "--executor", executor]) == 0
        with open(out / "evaluations.csv") as f:
            rows[executor] = [
                {k: v for k, v in r.items() if k != "wall_time_s"} for r in csv.DictReader(f)
            ]
    assert len(rows["process"]) == 12  # CMA-ES's generation of 6 and the random search's 6
    assert rows["process"] == rows["dask"]
