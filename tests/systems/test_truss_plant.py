"""The towed-truss plant is its numpy model (models/truss.py) with the forces summed."""

import numpy as np
from numpy.testing import assert_allclose

from ppc_drake.models.truss import towed_truss
from ppc_drake.scenario.schema import OrbitPlant
from ppc_drake.systems.truss_plant import TowedTrussPlant
from tests.cases import coupled_truss, mixed_state


def test_towed_truss_plant_is_the_model_with_summed_forces():
    """The plant Diagram: d/dt [g, g'] = A x + B (thrust + disturbance) + f of the model, the
    `state` output is the tug's [p, p'] and `truss_state` all of [g, g']. Same matrices through
    Drake's AffineSystem and an Adder: round-off only, 1e-12 of the largest derivative."""
    orbit = OrbitPlant(mass_kg=300.0)
    truss = coupled_truss()
    model = towed_truss(truss, orbit.mass_kg, orbit.mean_motion_rad_s())
    A, B, f = model.state_space()
    size = model.mass.shape[0]
    plant = TowedTrussPlant(orbit, truss)
    context = plant.CreateDefaultContext()
    thrust, disturbance = np.array([0.3, -0.2, 0.5]), np.array([0.01, 0.02, -0.03])
    plant.GetInputPort("thrust_force").FixValue(context, thrust)
    plant.GetInputPort("disturbance_force").FixValue(context, disturbance)
    x = mixed_state(size)
    context.SetContinuousState(x)
    expected = A @ x + B @ (thrust + disturbance) + f
    derivatives = plant.EvalTimeDerivatives(context).CopyToVector()
    assert_allclose(derivatives, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
    assert_allclose(
        plant.GetOutputPort("state").Eval(context), np.r_[x[:3], x[size : size + 3]], rtol=0, atol=0
    )
    assert_allclose(plant.GetOutputPort("truss_state").Eval(context), x, rtol=0, atol=0)
