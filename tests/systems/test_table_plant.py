"""The air-bearing table plant against the closed-form motion with slope and drag."""

import numpy as np
from numpy.testing import assert_allclose
from pydrake.systems.analysis import Simulator

from ppc_drake.models.constants import STANDARD_GRAVITY_M_S2
from ppc_drake.scenario.schema import TablePlant
from ppc_drake.systems.table_plant import AirBearingTablePlant


def test_table_plant_matches_the_closed_form_with_slope_and_drag():
    """m v' = F - c v - m g sin(slope): v = (F_net / c)(1 - exp(-c t / m)), x its integral."""
    config = TablePlant(mass_kg=300.0, slope_rad=[2e-5, -1e-5], drag_n_s_m=0.2)
    plant = AirBearingTablePlant(config)
    context = plant.CreateDefaultContext()
    force = np.array([0.03, -0.01])
    plant.GetInputPort("thrust_force").FixValue(context, force)
    plant.GetInputPort("disturbance_force").FixValue(context, np.zeros(2))
    simulator = Simulator(plant, context)
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    t = 900.0  # about 0.6 of the drag time constant m / c = 1500 s
    simulator.AdvanceTo(t)
    m, c = config.mass_kg, config.drag_n_s_m
    net = force - m * STANDARD_GRAVITY_M_S2 * np.sin(config.slope_rad)
    tau = m / c
    v = net / c * (1 - np.exp(-t / tau))
    x = net / c * (t - tau * (1 - np.exp(-t / tau)))
    # Accuracy 1e-10 on an exponential: relative 1e-7 is generous and still 1e4 below a 1e-3
    # sign slip.
    assert_allclose(
        context.get_continuous_state_vector().CopyToVector(), np.concatenate([x, v]), rtol=1e-7
    )
