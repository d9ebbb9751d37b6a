"""A result's source hash covers the code that can change it: the package files its producer
can import (checked against the modules a real run of the producer loads), so that editing the
report's wording leaves a campaign current while editing the plant does not."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import ppc_drake
from ppc_drake.output.provenance import PACKAGE, imported_closure, source_hash, versions
from ppc_drake.studies.report import stale_result_files

ROOT = Path(ppc_drake.__file__).resolve().parents[1]


def _names(files):
    return {
        ".".join(p.relative_to(PACKAGE.parent).with_suffix("").parts).removesuffix(".__init__")
        for p in files
    }


def test_a_campaigns_sources_are_what_it_imports_and_not_the_reports_wording():
    names = _names(imported_closure("ppc_drake.studies.campaign"))
    assert {
        "ppc_drake",
        "ppc_drake.studies.campaign",
        "ppc_drake.studies.executors",
        "ppc_drake.simulation.batch",
        "ppc_drake.simulation.simulator",
        "ppc_drake.systems.cw_plant",
        "ppc_drake.models.ppc_law",
        "ppc_drake.scenario.loading",
    } <= names
    assert (
        not {
            "ppc_drake.cli",
            "ppc_drake.studies.report",
            "ppc_drake.studies.readme",
            "ppc_drake.studies.verdicts",
            "ppc_drake.studies.alternatives",
            "ppc_drake.studies.bench",
        }
        & names
    )


def test_the_whole_package_hash_is_the_package_of_every_source_and_data_file():
    """Without a producer: every .py and .yaml file (readme.py aside), as before producers; the
    command line imports all of it, so its closure gives the same hash."""
    assert _names(imported_closure("ppc_drake.cli")) == _names(PACKAGE.rglob("*.py"))
    assert source_hash("ppc_drake.cli") == source_hash()
    v = versions("ppc_drake.studies.campaign")
    assert v["ppc_drake_producer"] == "ppc_drake.studies.campaign"
    assert v["ppc_drake_source"] == source_hash("ppc_drake.studies.campaign") != source_hash()
    assert "ppc_drake_producer" not in versions()


_HASHES = """
import json
from ppc_drake.output import provenance
from ppc_drake.output.provenance import source_hash
print(json.dumps([source_hash(), source_hash("ppc_drake.studies.campaign"), provenance.__file__]))
"""


def _hashes(package_root):
    out = subprocess.run(
        [sys.executable, "-c", _HASHES],
        env={"PYTHONPATH": str(package_root), "PATH": ""},
        cwd=package_root,  # python -c puts its working folder first on the path
        capture_output=True,
        text=True,
        check=True,
    )
    *hashes, where = json.loads(out.stdout)
    assert Path(where).is_relative_to(package_root)  # the copy's code, not the installed one
    return hashes


@pytest.mark.parametrize(
    "edited, campaign_changes",
    [
        ("studies/verdicts.py", False),  # a verdict's wording: the runs are the same
        ("studies/report.py", False),
        ("cli.py", False),
        ("systems/cw_plant.py", True),  # the plant: every run changes
        ("models/ppc_law.py", True),
        ("studies/executors.py", True),
        ("scenario/presets/paper-orbit.yaml", True),  # data: always
    ],
)
def test_an_edit_changes_the_hash_of_the_results_it_can_change(tmp_path, edited, campaign_changes):
    copy = tmp_path / "src"
    shutil.copytree(PACKAGE, copy / "ppc_drake", ignore=shutil.ignore_patterns("__pycache__"))
    before = _hashes(copy)
    with open(copy / "ppc_drake" / edited, "a") as f:
        f.write("\n# an edit\n")
    after = _hashes(copy)
    assert after[0] != before[0]  # the whole package's always moves
    assert (after[1] != before[1]) == campaign_changes


# Fly the producer's own work in one process (the spawned workers run the same functions) and
# list the package modules loaded: each must be in the producer's closure, or a module a run
# executes could change without its results being marked stale.
_CAMPAIGN = """
import json, sys
from pathlib import Path
from ppc_drake.scenario import load_scenario
from ppc_drake.studies.campaign import Campaign, load_campaign_config, run_campaign, run_tasks
from ppc_drake.studies.executors import Executor
out = Path(sys.argv[1])
for name, controllers in (
    ("orbit-pwm", ["ppc", "ppc-ff-bias", "mpc", "pid-cbf"]),
    ("paper-orbit", ["ppc", "ppc-ff-cbf"]),  # ppc flies as a batch
):
    scenario = load_scenario(name, assignments=["duration_s=2"])
    campaign = Campaign(out / name, scenario_name=name, runs=2, controllers=controllers,
                        config=load_campaign_config(None, scenario))
    run_campaign(campaign, Executor(workers=1), log=lambda *a: None)  # this process's part
    run_tasks(list(campaign.tasks(pending_only=False)))  # the workers' part, here
print(json.dumps(sorted(m for m in sys.modules if m.split(".")[0] == "ppc_drake")))
"""


_TOWING = """
import json, sys
from pathlib import Path
from ppc_drake.scenario import load_scenario
from ppc_drake.studies.towing import (
    run_towing_task, summarize_study, towing_tasks, write_study, run_study
)
from ppc_drake.studies.executors import Executor
out = Path(sys.argv[1])
scenario = load_scenario("towing", assignments=["duration_s=2", "truss_spread.count=1"])
tasks = towing_tasks(scenario, ["ppc-ff", "mpc"], out / "series")
(out / "series").mkdir(parents=True)
rows = [run_towing_task(t) for t in tasks]  # the workers' part, here
write_study(out, scenario=scenario, rows=rows, summary=summarize_study(rows))
print(json.dumps(sorted(m for m in sys.modules if m.split(".")[0] == "ppc_drake")))
"""


def test_the_towing_studys_runs_load_no_module_outside_its_closure(tmp_path):
    out = subprocess.run(
        [sys.executable, "-c", _TOWING, str(tmp_path)], capture_output=True, text=True, cwd=ROOT
    )
    assert out.returncode == 0, out.stderr[-2000:]
    loaded = set(json.loads(out.stdout.splitlines()[-1]))
    assert "ppc_drake.systems.truss_plant" in loaded  # the runs did fly
    assert loaded <= _names(imported_closure("ppc_drake.studies.towing"))


def test_a_campaigns_runs_load_no_module_outside_its_closure(tmp_path):
    """The runs a campaign flies (the PWM preset, the PPC law, the MPC and a barrier filter:
    the widest set of systems) load only modules of studies.campaign's closure."""
    out = subprocess.run(
        [sys.executable, "-c", _CAMPAIGN, str(tmp_path)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    loaded = set(json.loads(out.stdout.splitlines()[-1]))
    assert "ppc_drake.systems.corridor_mpc" in loaded  # the runs did fly
    assert loaded <= _names(imported_closure("ppc_drake.studies.campaign"))


def test_report_check_reads_each_files_producer(tmp_path):
    """A campaign summary made at this code's campaign sources is current though the whole
    package's hash differs; one naming a producer the package lacks is stale, not a crash."""
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "summary.json").write_text(
        json.dumps({"versions": versions("ppc_drake.studies.campaign")})
    )
    assert stale_result_files(tmp_path, ["a/summary.json"]) == []
    for producer in ("ppc_drake.studies.gone", "os", ["ppc_drake.cli"]):
        (tmp_path / "a" / "summary.json").write_text(
            json.dumps({"versions": {"ppc_drake_source": "x", "ppc_drake_producer": producer}})
        )
        (problem,) = stale_result_files(tmp_path, ["a/summary.json"])
        assert "a/summary.json: made by other code" in problem


def test_a_bench_records_the_sources_it_timed_not_the_reports():
    """bench.json's machine names the bench's module: current though the report's wording
    changes, stale once a timed module does (its closure holds the simulator, not verdicts)."""
    names = _names(imported_closure("ppc_drake.studies.bench"))
    assert "ppc_drake.simulation.simulator" in names and "ppc_drake.studies.verdicts" not in names


def test_report_check_reads_a_benchs_producer(tmp_path):
    from ppc_drake.studies.bench import timed_machine

    m = timed_machine()
    assert m["ppc_drake_producer"] == "ppc_drake.studies.bench"
    assert m["ppc_drake_source"] == source_hash("ppc_drake.studies.bench") != source_hash()
    (tmp_path / "bench.json").write_text(json.dumps({"machine": m}))
    assert stale_result_files(tmp_path, ["bench.json"]) == []


_EDITED_DURING_THE_REPORT = """
import sys
from pathlib import Path
from ppc_drake.studies.executors import CodeChanged
from ppc_drake.studies.report import provenance, refuse_if_code_changed
made = provenance()
refuse_if_code_changed(made)  # the same code: nothing said
with open(Path(sys.argv[1]) / "ppc_drake" / "studies" / "verdicts.py", "a") as f:
    f.write("\\n# an edit while the report runs\\n")
try:
    refuse_if_code_changed(made)
except CodeChanged as err:
    print("refused:", err)
"""


def test_a_report_whose_package_changed_while_it_ran_is_refused(tmp_path):
    """On a copy of the package: the end-of-run check passes on unchanged code and refuses an
    edit made since the start, though the hash was computed (and cached) before it."""
    copy = tmp_path / "src"
    shutil.copytree(PACKAGE, copy / "ppc_drake", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(PACKAGE.parent / "examples", copy / "examples")  # the report's plug-in
    out = subprocess.run(
        [sys.executable, "-c", _EDITED_DURING_THE_REPORT, str(copy)],
        env={**os.environ, "PYTHONPATH": str(copy)},
        cwd=copy,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert out.startswith("refused: the package changed while the report ran"), out
