"""Validation of the towing scenario's fields: each bad value named in one line."""

import pytest

from ppc_drake.scenario import ScenarioError, load_scenario
from tests.cases import one_newton_thrusters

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


THRUSTER_REFUSALS = [
    # The path's x peak for the heaviest (1200 kg) is 0.92 N (the preset's comment): 2 N toward
    # +x, but a single 0.5 N thruster toward -x, which brakes the lining-up: refused on x.
    (
        [
            one_newton_thrusters([(0, 2), (2, 2), (2, 2)])[:-1]
            + ", {direction: [-1.0, 0.0, 0.0], thrust_n: 0.5}]"
        ],
        "path",
        "N on x for 1200 kg; the thrusters give 0.5 N",
    ),
    # Nothing pushes -y (two toward +y).
    ([one_newton_thrusters([(2, 2), (0, 2), (2, 2)])], "thrusters.thrusters", "-y"),
    # A PWM period of 0.15 s is not a whole number of the 0.1 s control periods.
    (["thrusters.pwm_period_s=0.15"], "thrusters.pwm_period_s", "control_period_s"),
]


@pytest.mark.parametrize(
    "assignments, field, words", THRUSTER_REFUSALS, ids=["weaker side", "no -y", "pwm period"]
)
def test_thrusters_the_towing_cannot_use_exit_2_naming_the_field_and_write_nothing(
    tmp_path, capsys, assignments, field, words
):
    """`simulate towing` with the thrusters changed: exit 2 before any work, one line on stderr
    that starts with the field (after the CLI's prefix, if any) and says why, no output folder."""
    from ppc_drake.cli import main

    out = tmp_path / "towing"
    argv = ["simulate", "towing", "--controller", "pid", "--duration", "10", "--out", str(out)]
    code = main([*argv, *sum((["--set", a] for a in assignments), [])])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and f"{field}: " in err and words in err, err
    assert not out.exists()
    with pytest.raises(ScenarioError, match=f"^{field}: "):
        load_scenario("towing", assignments=assignments)
