"""Validation of the towing scenario's fields: each bad value named in one line."""

import pytest

from ppc_drake.scenario import ScenarioError, load_scenario

VALIDATION = [
    ("towing", ["truss.modes=0"], "truss.modes"),
    ("towing", ["truss.damping_ratio=0"], "truss.damping_ratio"),
    ("towing", ["truss.axis=[0, 0, 0]"], "truss.axis"),
    ("towing", ["truss=null", "truss_spread=null"], "site"),
    ("paper-orbit", ["site={boxes: []}"], "site"),
    ("air-bearing", ["truss={}"], "truss"),
    ("towing", ["path.times_s=[0, 300, 200]"], "path.times_s"),
    ("towing", ["path.times_s=[0, 30, 90]"], "path"),  # 92 N needed, 2 N per side
    ("towing", ["truss_spread.mass_ratio=[3, 1]"], "truss_spread.mass_ratio"),
    ("towing", ["site=null"], "truss_spread"),  # the study needs the site
    ("towing", ["site.boxes=[]"], "site.boxes"),
    (
        "towing",
        ["path=null", "reference.offset_m=[-12, -45, 4]", "reference.amplitude_m=[0, 0, 0]"],
        "site",
    ),
    # (A mass above 1/phi_low_2 is not refused: it breaks the guarantee's premise, which the
    # run's assumptions report; tests/test_assumptions.py.)
]


@pytest.mark.parametrize(
    "name, assignments, field", VALIDATION, ids=[f"{n}:{','.join(a)}" for n, a, _ in VALIDATION]
)
def test_validation_names_the_field_in_one_line(name, assignments, field):
    """A bad towing field gives one ScenarioError line starting with the field's name."""
    with pytest.raises(ScenarioError) as err:
        load_scenario(name, assignments=assignments)
    message = str(err.value)
    assert "\n" not in message
    assert message.startswith(f"{field}: "), message


def test_path_just_within_the_thrust_is_accepted():
    """The feasibility check's edge: the towing path's x peak is 7.7e-4 m/s^2 for the heaviest
    (300 kg tug + 3 x 300 kg truss) = 0.92 N of 2 N; halving the first segment's duration
    quadruples it to 3.7 N (refused), while 1.3x faster (1.56 N) is still accepted."""
    load_scenario("towing", assignments=["path.times_s=[0, 230, 900]"])
    with pytest.raises(ScenarioError, match="^path: "):
        load_scenario("towing", assignments=["path.times_s=[0, 150, 900]"])
