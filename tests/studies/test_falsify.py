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


def _search(
    tmp_path,
    text=SEARCH,
    budget=12,
    methods=("cma", "random"),
    folder="search",
    controller="pid",
    assignments=(),
):
    path = tmp_path / "search.yaml"
    path.write_text(text)
    config = load_search_config(path, load_scenario("paper-orbit"), assignments)
    return Falsification(
        tmp_path / folder,
        scenario_name="paper-orbit",
        controller=controller,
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


def test_a_folder_made_with_another_numba_is_refused(tmp_path, monkeypatch):
    """numba compiles the law: a search made with another version is not resumed under this
    one's name (its summary would be restamped with today's versions)."""
    from ppc_drake.studies import falsify

    real = falsify.versions
    monkeypatch.setattr(falsify, "versions", lambda *a: {**real(*a), "numba": "0.0.1"})
    _search(tmp_path, budget=2, methods=("random",)).prepare()
    monkeypatch.setattr(falsify, "versions", real)
    with pytest.raises(ScenarioError, match="made with other code"):
        _search(tmp_path, budget=2, methods=("random",)).prepare()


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
        ("  orbit.mass_kg: !Uniform {min: -.inf, max: 300.0}", r"need min < max, got \[-inf, "),
        ("  orbit.mass_kg: !Uniform {min: 250.0, max: .inf}", r"need min < max, got \[250.0, inf"),
        ("  orbit.mass_kg: !Uniform {min: .nan, max: 300.0}", r"need min < max, got \[nan, "),
        (
            "  orbit.mass_kg: !Uniform {min: 250.0, max: 300.0}\npopulation: 1",
            "population: need at least 2, got 1",
        ),
        (
            "  orbit.mass_kg: !Uniform {min: 250.0, max: 300.0}\ninitial_step: 0.0",
            "initial_step: need 0 < initial_step <= 1, got 0.0",
        ),
        (
            "  orbit.mass_kg: !Uniform {min: 250.0, max: 300.0}\ninitial_step: 1.5",
            "initial_step: need 0 < initial_step <= 1, got 1.5",
        ),
        (
            "  orbit.mass_kg: !Uniform {min: 250.0, max: 300.0}\ninitial_step: -0.3",
            "initial_step: need 0 < initial_step <= 1, got -0.3",
        ),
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


def test_the_least_population_and_the_largest_initial_step_are_accepted(tmp_path):
    text = SEARCH.replace("population: 6", "population: 2\ninitial_step: 1.0")
    search = _search(tmp_path, text)
    assert search.config.population == 2 and search.config.initial_step == 1.0


# The literal box of SEARCH, per column of evaluations.csv.
BOX = {
    "orbit.mass_kg": (250.0, 300.0),
    "perturbation.bias_n[0]": (0.0, 64.0),
    "perturbation.bias_n[1]": (-0.01, 0.01),
    "perturbation.bias_n[2]": (-0.01, 0.01),
}


def _row(method, evaluation, status, robustness, **columns):
    """A row of evaluations.csv as read_rows reads it back (text), at the box's centre."""
    row = dict.fromkeys(["max_bound_ratio", "breach_t_s", "max_bound_ratio_t_s", "completed_s"], "")
    row.update({label: repr((low + high) / 2) for label, (low, high) in BOX.items()})
    row.update(method=method, evaluation=str(evaluation), generation="0", status=status)
    row.update(robustness=robustness, duration_s="30.0", **columns)
    return row


def test_the_summary_of_hand_made_rows(tmp_path):
    """cma: ok 0.3 at 0, invalid at 1, breached -0.2 at 2 (3 of the budget of 4); random: ok
    0.4 at 0, breached -0.5 at 1, ok 0.1 at 2, stalled -0.3 at 3 (the whole budget)."""
    search = _search(tmp_path, budget=4)
    rows = [
        _row("cma", 0, "ok", "0.3", max_bound_ratio="0.7"),
        _row("cma", 1, "invalid", ""),
        _row("cma", 2, "breached", "-0.2", breach_t_s="24.0"),
        _row("random", 0, "ok", "0.4", max_bound_ratio="0.6"),
        _row("random", 1, "breached", "-0.5", breach_t_s="15.0", max_bound_ratio_t_s="15.0"),
        _row("random", 2, "ok", "0.1", max_bound_ratio="0.9"),
        _row("random", 3, "stalled", "-0.3", completed_s="21.0"),
    ]
    from ppc_drake.studies.falsify import summarize

    summary = summarize(search, rows)
    assert summary["methods"] == {
        "cma": {
            "evaluations": 3,
            "complete": False,  # 3 of 4, and CMA-ES did not stop
            "stopped": None,
            "invalid": 1,
            "violations": 1,
            "first_violation": 2,
            "best_robustness": -0.2,
            "best_evaluation": 2,
        },
        "random": {
            "evaluations": 4,
            "complete": True,
            "stopped": None,
            "invalid": 0,
            "violations": 2,
            "first_violation": 1,  # not 3, the last
            "best_robustness": -0.5,
            "best_evaluation": 1,
        },
    }
    # The lowest so far, at each scored evaluation (cma's invalid 1 has no score).
    assert summary["convergence"] == {
        "cma": [(0, 0.3), (2, -0.2)],
        "random": [(0, 0.4), (1, -0.5), (2, -0.5), (3, -0.5)],
    }
    worst = summary["worst"]  # random's -0.5 is below cma's -0.2
    assert {k: worst[k] for k in ("method", "evaluation", "robustness", "status")} == {
        "method": "random",
        "evaluation": 1,
        "robustness": -0.5,
        "status": "breached",
    }
    assert worst["breach_t_s"] == 15.0 and worst["max_bound_ratio_t_s"] == 15.0
    assert worst["parameters"] == {
        "orbit.mass_kg": 275.0,
        "perturbation.bias_n[0]": 32.0,
        "perturbation.bias_n[1]": 0.0,
        "perturbation.bias_n[2]": 0.0,
    }
    assert worst["at_edge"] == []  # the box's centre
    assert worst["rerun"] == (
        f"ppc-drake simulate paper-orbit --controller pid --config {search.out / 'worst.yaml'}"
    )
    assert (summary["scenario"], summary["controller"], summary["budget"]) == (
        "paper-orbit",
        "pid",
        4,
    )
    # cma's rows reach the budget: complete.
    summary = summarize(search, [*rows, _row("cma", 3, "ok", "0.5", max_bound_ratio="0.5")])
    assert summary["methods"]["cma"]["complete"] is True
    assert summary["methods"]["cma"]["evaluations"] == 4
    # Only cma's rows: its -0.2 is the worst.
    summary = summarize(search, rows[:3])
    assert (summary["worst"]["method"], summary["worst"]["evaluation"]) == ("cma", 2)
    assert summary["methods"]["random"]["best_robustness"] is None
    assert summary["convergence"]["random"] == []


def test_the_worst_entry_names_each_value_within_1_percent_of_a_ranges_end(tmp_path):
    """mass 250.1 is 0.2 % above its min, bias[0] 0.32 is 0.5 % above its min, bias[2] 0.0099
    is 0.5 % below its max; bias[1] -0.0097 is 1.5 % above its min: not at the edge."""
    from ppc_drake.studies.falsify import _worst_entry

    search = _search(tmp_path)
    row = _row(
        "cma",
        5,
        "ok",
        "0.25",
        max_bound_ratio="0.75",
        max_bound_ratio_t_s="3.5",
        **{
            "orbit.mass_kg": "250.1",
            "perturbation.bias_n[0]": "0.32",
            "perturbation.bias_n[1]": "-0.0097",
            "perturbation.bias_n[2]": "0.0099",
        },
    )
    worst = _worst_entry(search, "cma", row)
    assert worst["at_edge"] == [
        "orbit.mass_kg at its min (250.1)",
        "perturbation.bias_n[0] at its min (0.32)",
        "perturbation.bias_n[2] at its max (0.0099)",
    ]
    assert worst["unit"] == pytest.approx(
        {
            "orbit.mass_kg": 0.1 / 50,
            "perturbation.bias_n[0]": 0.32 / 64,
            "perturbation.bias_n[1]": 0.0003 / 0.02,
            "perturbation.bias_n[2]": 0.0199 / 0.02,
        }
    )
    assert worst["breach_t_s"] is None and worst["max_bound_ratio_t_s"] == 3.5
    assert (worst["evaluation"], worst["robustness"], worst["status"]) == (5, 0.25, "ok")


def test_the_worst_cases_unit_position_is_its_place_in_the_literal_box(searched):
    """From the worst case's raw values and SEARCH's literal bounds: where it sits in each
    range, and the ranges whose end it is within 1 % of."""
    search, summary = searched
    worst = summary["worst"]
    assert set(worst["parameters"]) == set(BOX)
    expected = {
        label: (worst["parameters"][label] - low) / (high - low)
        for label, (low, high) in BOX.items()
    }
    assert worst["unit"] == pytest.approx(expected, abs=1e-12)
    edges = [
        f"{label} at its {'min' if u < 0.5 else 'max'} ({worst['parameters'][label]:g})"
        for label, u in expected.items()
        if u < 0.01 or u > 0.99
    ]
    assert worst["at_edge"] == edges
    # The values are the evaluated ones: the worst's row of evaluations.csv.
    with open(search.csv_path) as f:
        (row,) = [
            r
            for r in csv.DictReader(f)
            if (r["method"], r["evaluation"]) == (worst["method"], str(worst["evaluation"]))
        ]
    assert {label: float(row[label]) for label in BOX} == worst["parameters"]


def _refusal(tmp_path, **kwargs):
    """Prepare a folder for SEARCH with pid, then for the search `kwargs` change: the refusal."""
    _search(tmp_path, budget=2, methods=("random",)).prepare()
    _search(tmp_path, budget=5, methods=("random",)).prepare()  # the same search: accepted
    with pytest.raises(ScenarioError) as err:
        _search(tmp_path, budget=2, methods=("random",), **kwargs).prepare()
    return str(err.value)


REFUSED = "(see its search.yaml); use another folder, or delete it"


def test_a_folder_made_for_another_controller_is_refused(tmp_path):
    assert _refusal(tmp_path, controller="ppc") == (
        f"--out {tmp_path / 'search'}: its evaluations were made with other controller {REFUSED}"
    )


def test_a_folder_made_with_another_scenario_field_is_refused(tmp_path):
    assert _refusal(tmp_path, assignments=["duration_s=20"]) == (
        f"--out {tmp_path / 'search'}: its evaluations were made with other scenario {REFUSED}"
    )


def test_evaluations_without_their_search_file_are_refused(tmp_path):
    lone = tmp_path / "lone"
    lone.mkdir()
    (lone / "evaluations.csv").write_text("method,evaluation\ncma,0\n")
    with pytest.raises(ScenarioError) as err:
        _search(tmp_path, budget=2, folder="lone").prepare()
    assert str(err.value) == f"--out {lone}: evaluations.csv without its search.yaml"
    assert sorted(p.name for p in lone.iterdir()) == ["evaluations.csv"]  # nothing written


def _fake_map_runs(calls, score=None):
    """map_runs that flies nothing: each run keeps the corridor with |e|/e_h rising with the
    mass and bias[0] (or `score`'s robustness for every run); `calls` gets each task's index."""

    def map_runs(tasks, on_result, executor=None, **kwargs):
        for task in tasks:
            calls.append(task.index)
            values = dict(a.split("=", 1) for a in task.assignments)
            mass = float(values["orbit.mass_kg"])
            bias = json.loads(values["perturbation.bias_n"])
            ratio = 0.1 + 0.4 * (mass - 250.0) / 50.0 + 0.4 * bias[0] / 64.0
            if score is not None:
                ratio = 1.0 - score
            on_result(task, {"status": "ok", "max_bound_ratio": ratio, "duration_s": 30.0})

    return map_runs


def _csv_rows(search):
    with open(search.csv_path) as f:
        return list(csv.DictReader(f))


def test_a_budget_that_is_not_a_multiple_of_the_population(tmp_path, monkeypatch):
    """Population 6, budget 7: the second generation is cut to 1 (and not told); resumed to
    12, the rows are those of one search of 12, and only the 5 + 5 missing ones fly."""
    import cma

    import ppc_drake.studies.falsify as falsify

    calls, told = [], []
    monkeypatch.setattr(falsify, "map_runs", _fake_map_runs(calls))
    tell = cma.CMAEvolutionStrategy.tell

    def counted_tell(es, solutions, *args, **kwargs):
        told.append(len(solutions))
        return tell(es, solutions, *args, **kwargs)

    monkeypatch.setattr(cma.CMAEvolutionStrategy, "tell", counted_tell)
    quiet = dict(executor=Executor(workers=1), log=lambda *a: None)
    short = _search(tmp_path, budget=7, folder="resumed")
    summary = run_falsification(short, **quiet)
    rows = _csv_rows(short)
    assert [(r["method"], r["evaluation"], r["generation"]) for r in rows] == [
        *(("cma", str(i), "0" if i < 6 else "1") for i in range(7)),
        *(("random", str(i), "0") for i in range(7)),
    ]
    assert summary["methods"]["cma"]["evaluations"] == 7
    assert told == [6]  # the generation of 1 is not told
    assert summary["methods"]["cma"]["complete"] and summary["methods"]["cma"]["stopped"] is None
    calls.clear()
    run_falsification(_search(tmp_path, budget=12, folder="resumed"), **quiet)
    assert calls == [7, 8, 9, 10, 11, 7, 8, 9, 10, 11]  # cma's, then random's
    whole = _search(tmp_path, budget=12, folder="whole")
    run_falsification(whole, **quiet)
    resumed = _csv_rows(_search(tmp_path, budget=12, folder="resumed"))
    assert len(resumed) == 24 and resumed == _csv_rows(whole)
    assert [r["generation"] for r in resumed[:12]] == ["0"] * 6 + ["1"] * 6


def test_cma_stops_early_on_a_flat_robustness_and_says_why(tmp_path, monkeypatch):
    import ppc_drake.studies.falsify as falsify

    calls, lines = [], []
    monkeypatch.setattr(falsify, "map_runs", _fake_map_runs(calls, score=0.75))
    search = _search(tmp_path, budget=30, methods=("cma",))
    summary = run_falsification(search, Executor(workers=1), log=lines.append)
    cma = summary["methods"]["cma"]
    assert len(calls) == cma["evaluations"] == len(_csv_rows(search))
    assert cma["evaluations"] < 30 and cma["evaluations"] % 6 == 0  # whole generations
    stopped = cma["stopped"]
    assert stopped and all(isinstance(k, str) and isinstance(v, str) for k, v in stopped.items())
    assert cma["complete"] is True  # stopped, not cut short
    assert f"  cma: stopped after {cma['evaluations']} evaluations ({', '.join(stopped)})" in lines
    assert json.loads((search.out / "summary.json").read_text())["methods"]["cma"] == cma
    assert cma["best_robustness"] == 0.75 and summary["convergence"]["cma"][-1][1] == 0.75


def test_the_command_line_search_writes_both_methods_in_one_folder(tmp_path, capsys):
    """Population 2 from the file, budget 3: CMA-ES's generations 0, 0, 1, and the random
    search's 3, in one evaluations.csv, with the summary, the worst case and the plot."""
    (tmp_path / "search.yaml").write_text(SEARCH.replace("population: 6", "population: 2"))
    out = tmp_path / "out"
    argv = ["falsify", "--controller", "pid", "--budget", "3", "--out", str(out)]
    argv += ["--config", str(tmp_path / "search.yaml"), "--workers", "2"]
    assert main([*argv, "--executor", "process"]) == 0
    with open(out / "evaluations.csv") as f:
        rows = list(csv.DictReader(f))
    assert [(r["method"], r["evaluation"], r["generation"]) for r in rows] == [
        ("cma", "0", "0"),
        ("cma", "1", "0"),
        ("cma", "2", "1"),
        ("random", "0", "0"),
        ("random", "1", "0"),
        ("random", "2", "0"),
    ]
    for r in rows:
        assert all(BOX[k][0] <= float(r[k]) <= BOX[k][1] for k in BOX)
        assert r["status"] in ("ok", "breached") and r["robustness"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["budget"] == 3 and set(summary["methods"]) == {"cma", "random"}
    assert all(m["evaluations"] == 3 and m["complete"] for m in summary["methods"].values())
    assert {"search.yaml", "worst.yaml", "convergence.png"} <= {p.name for p in out.iterdir()}
    assert "population: 2" in (out / "search.yaml").read_text()
    printed = capsys.readouterr().out
    assert "falsify paper-orbit pid cma: 3 evaluations" in printed
    assert "falsify paper-orbit pid random: 3 evaluations" in printed
