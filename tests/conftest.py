"""Shared fixtures: simulated runs are cached per session because each takes a few seconds."""

import functools

import pytest

from ppc_drake.scenario import load_scenario
from ppc_drake.simulation.simulator import simulate


@functools.cache
def cached_run(name, controller, assignments=()):
    """One simulated run of a preset with --set style assignments, simulated once per session."""
    scenario = load_scenario(name, assignments=assignments)
    return scenario, simulate(scenario, controller)


@pytest.fixture
def run():
    return cached_run
