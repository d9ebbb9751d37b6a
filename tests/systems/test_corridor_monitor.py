"""The corridor monitor finds the first crossing |e_j| = e_h(t) in time, on its axis."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Integrator

from ppc_drake.scenario.schema import Bound
from ppc_drake.systems.corridor_monitor import CorridorMonitor

BOUND = Bound(a=1.0, T=1.0, b=0.5)
ERROR = [0.1, -0.8, 0.2]  # axis 1 is the first to meet e_h(t) = exp(-t) + 0.5, at t = ln(1/0.3)
CROSSING_S = BOUND.T * math.log(BOUND.a / (0.8 - BOUND.b))


def run(stop_on_breach, duration_s=5.0):
    builder = DiagramBuilder()
    error = builder.AddSystem(ConstantVectorSource(ERROR))
    corridor = builder.AddSystem(CorridorMonitor(BOUND, 3, stop_on_breach=stop_on_breach))
    builder.Connect(error.get_output_port(), corridor.GetInputPort("error"))
    # A continuous state, so that the integrator takes steps and evaluates the witness.
    clock = builder.AddSystem(Integrator(1))
    builder.Connect(
        builder.AddSystem(ConstantVectorSource([1.0])).get_output_port(), clock.get_input_port()
    )
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.get_mutable_context().SetAccuracy(1e-8)
    simulator.AdvanceTo(duration_s)
    context = simulator.get_context()
    return context.get_time(), corridor.breach_record(corridor.GetMyContextFromRoot(context))


@pytest.mark.parametrize("stop_on_breach", [True, False])
def test_first_crossing_is_found_on_its_axis_at_its_time(stop_on_breach):
    """t* = T ln(a / (|e| - b)) in closed form; the witness isolates it to 1e-4 s at accuracy
    1e-8. The run stops there, or goes on with the first record kept."""
    t_end, record = run(stop_on_breach)
    assert record.breached == 1.0
    assert record.axis == 1
    assert record.t_s == pytest.approx(CROSSING_S, abs=1e-4)
    assert record.error_m == pytest.approx(0.8)
    assert record.bound_m == pytest.approx(0.8, abs=1e-4)
    assert t_end == (pytest.approx(CROSSING_S, abs=1e-4) if stop_on_breach else 5.0)


def test_no_crossing_no_record():
    _, record = run(True, duration_s=1.0)  # e_h(1) = 0.87 > 0.8: still inside
    assert record.breached == 0.0 and np.all(record[:] == 0.0)
