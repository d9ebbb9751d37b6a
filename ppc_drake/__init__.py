"""ppc-drake: prescribed performance control of spacecraft proximity operations, on Drake.

The public API, what a script or notebook needs (docs/tutorial.ipynb walks through it):

    import ppc_drake as pd
    scenario = pd.load_scenario("paper-orbit", assignments=["duration_s=200"])
    result = pd.simulate(scenario, "ppc")          # or "pid", or "my/file.py:make"
    metrics = pd.run_metrics(result, scenario)     # status, steady max|e| (m), impulse (N s)
    pd.plot_tracking_error({"ppc": result}, "fig9.png", scenario=scenario, title="paper-orbit")

The names load on first use: `import ppc_drake.models` stays numpy only, without pydrake.
"""

import importlib

__version__ = "0.1.0"

# Public name -> the module that defines it. The command line reads its core from here too.
_API = {
    # Scenarios: presets, overlays and KEY=VALUE overrides, validated.
    "Scenario": "ppc_drake.scenario",
    "ScenarioError": "ppc_drake.scenario",
    "load_scenario": "ppc_drake.scenario",
    "apply_assignments": "ppc_drake.scenario",
    "dump_scenario": "ppc_drake.scenario",
    "preset_names": "ppc_drake.scenario",
    # Controllers: built-in names and plug-ins (docs/plugins.md).
    "CONTROLLERS": "ppc_drake.simulation.controllers",
    "Controller": "ppc_drake.simulation.controllers",
    "resolve_controller": "ppc_drake.simulation.controllers",
    "PluginError": "ppc_drake.simulation.controllers",
    "PLUGIN_INPUTS": "ppc_drake.simulation.controllers",
    # One run: the closed-loop Diagram, its simulation, its metrics and statuses.
    "ClosedLoop": "ppc_drake.simulation.closed_loop",
    "build_closed_loop": "ppc_drake.simulation.closed_loop",
    "RunResult": "ppc_drake.simulation.simulator",
    "simulate": "ppc_drake.simulation.simulator",
    "run_metrics": "ppc_drake.simulation.metrics",
    "RUN_STATUSES": "ppc_drake.simulation.run_status",
    # Figures and pictures.
    "plot_tracking_error": "ppc_drake.output.plots",
    "plot_planar_path": "ppc_drake.output.plots",
    "plot_campaign": "ppc_drake.output.plots",
    "stable_graphviz": "ppc_drake.output.graphviz",
    "animation_html": "ppc_drake.output.meshcat_recording",
    # Studies: campaigns, the towing study and the gain search, on processes or Dask.
    "Executor": "ppc_drake.studies.executors",
    "Campaign": "ppc_drake.studies.campaign",
    "load_campaign_config": "ppc_drake.studies.campaign",
    "run_campaign": "ppc_drake.studies.campaign",
    "format_summary": "ppc_drake.studies.campaign",
    "truss_scenarios": "ppc_drake.studies.towing",
    "run_study": "ppc_drake.studies.towing",
    "run_search": "ppc_drake.studies.tune",
    # Falsification: CMA-ES and random search for the corridor's breach (docs/falsify.md).
    "Falsification": "ppc_drake.studies.falsify",
    "load_search_config": "ppc_drake.studies.falsify",
    "run_falsification": "ppc_drake.studies.falsify",
}
__all__ = sorted(_API)


def __getattr__(name):
    if name not in _API:
        raise AttributeError(f"module 'ppc_drake' has no attribute {name!r}")
    value = getattr(importlib.import_module(_API[name]), name)
    globals()[name] = value  # loaded once
    return value


def __dir__():
    return sorted(list(globals()) + __all__)
