"""One scenario flown by each controller and written as a run folder: what `ppc-drake simulate`
writes (README, "What simulate writes"). Its own module, not the command line's, so that the
folder's metrics.json records the sources that made it (output/provenance.py) and not every
module of the package."""

import numpy as np

from ppc_drake.output.files import write_atomic, write_json, write_text
from ppc_drake.output.plots import plot_planar_path, plot_tracking_error
from ppc_drake.output.provenance import versions
from ppc_drake.scenario import dump_scenario
from ppc_drake.simulation.metrics import run_metrics
from ppc_drake.simulation.simulator import simulate


def fly(scenario, controllers, *, progress_for=lambda name: None, flown=lambda name, r, p: None):
    """Each controller (simulation/controllers.Controller) on the scenario, in order:
    ({name: RunResult}, {name: metrics entry}). progress_for(name) gives a run's progress
    callback (or None); flown(name, result, progress) is called after each run."""
    results, runs = {}, {}
    for controller in controllers:
        name = controller.name
        progress = progress_for(name)
        result = simulate(scenario, controller.spec, progress=progress)
        flown(name, result, progress)
        results[name] = result
        runs[name] = run_metrics(result, scenario)
        if controller.is_plugin:
            runs[name]["plugin"] = {"spec": controller.spec, "sha256": controller.source_sha256}
    return results, runs


def write_run_folder(out, scenario, results, runs):
    """scenario.yaml (reruns the folder), one .npz of series per controller, metrics.json with
    the versions and sources that made it, tracking_error.png and, on the table,
    planar_path.png, into the folder `out` (pathlib.Path)."""
    out.mkdir(parents=True, exist_ok=True)
    write_text(out / "scenario.yaml", dump_scenario(scenario))
    for controller, result in results.items():
        write_atomic(
            out / f"{controller}.npz",
            lambda p, r=result: np.savez_compressed(
                p, axes=np.array(scenario.axis_names()), **r.series
            ),
        )
    write_json(
        out / "metrics.json",
        {"scenario": scenario.name, "versions": versions(__name__), "runs": runs},
    )
    title = f"{scenario.name}, seed {scenario.random_seed}"
    write_atomic(
        out / "tracking_error.png",
        lambda p: plot_tracking_error(results, p, scenario=scenario, title=title),
    )
    if scenario.table is not None:
        write_atomic(out / "planar_path.png", lambda p: plot_planar_path(results, p, title=title))
