"""The transfer-path source is models/paths.path_at, and holds the last waypoint after the end."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppc_drake.models.paths import path_at
from ppc_drake.systems.transfer_path_reference import TransferPathSource
from tests.cases import MIXED_PATH, TOWING_PATH


@pytest.mark.parametrize("path", [TOWING_PATH, MIXED_PATH], ids=["towing", "mixed"])
def test_path_reference_system_holds_last_waypoint_beyond_end(path):
    """The simulated reference (TrajectorySource, zero derivatives beyond its limits): inside the
    path it equals path_at (1e-9 as above); after the end it stays at the last waypoint with
    zero velocity and acceleration, as path_at does."""
    reference = TransferPathSource(path)
    context = reference.CreateDefaultContext()
    port = reference.GetOutputPort("reference")
    end = path.times_s[-1]
    for t in np.linspace(0.0, end, 97):
        context.SetTime(t)
        assert_allclose(port.Eval(context), np.concatenate(path_at(path, t)), rtol=0, atol=1e-9)
    last = np.concatenate([path.waypoints_m[-1], np.zeros(6)])
    for t in (end + 1e-6, end + 1.0, 2.0 * end, 1e6):
        context.SetTime(t)
        assert_allclose(port.Eval(context), last, rtol=0, atol=1e-12)
        assert_allclose(np.concatenate(path_at(path, t)), last, rtol=0, atol=1e-12)
