"""The filter inside a controller's sample: it sees the errors and the path's acceleration, and
records [active, infeasible, nominal saturated] in that order."""

import numpy as np

from ppc_drake.models.safety_filter import FilteredForce
from ppc_drake.systems.safety_filter_state import SafetyFilterState


class _Barrier:
    def __init__(self):
        self.seen = {}

    def apply(self, t, force, e, e_dot, y_r_ddot):
        self.seen = dict(e=e, e_dot=e_dot, y_r_ddot=y_r_ddot)
        return FilteredForce(force - 1.0, np.array([True]), np.array([False]), np.array([True]))


class _System:
    def DeclareDiscreteState(self, size):
        return 7

    def DeclareStateOutputPort(self, name, index):
        assert (name, index) == ("safety_filter", 7)


class _State:
    def set_value(self, index, value):
        self.record = (index, value)


def test_the_filter_sees_errors_and_the_paths_acceleration_and_records_in_order():
    barrier, state = _Barrier(), _State()
    force = SafetyFilterState(_System(), barrier, 1).apply(
        state, 0.0, np.array([1.0]), np.array([3.0, 5.0]), np.array([1.0, 2.0, 7.0])
    )
    assert force == [0.0]
    assert barrier.seen == dict(e=[2.0], e_dot=[3.0], y_r_ddot=[7.0])
    index, record = state.record
    assert index == 7
    np.testing.assert_array_equal(record, [1.0, 0.0, 1.0])
