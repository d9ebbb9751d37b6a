"""Which of the corridor guarantee's assumptions a run broke, by how much, and when first.

The PPC family's guarantee (finite control keeps |e| < e_h) rests on assumptions the paper
states or implies. Each is checked from the run's logs, with the rule below (README, "The
guarantee's assumptions"); the ones that apply to the PID (saturation, sensing) are checked for
it too, so that tables compare like with like.

- mass: the control gain 1/m is at least phi_low_2, i.e. m phi_low_2 <= 1 (PPC family).
- saturation: the commanded force is delivered: no sample's command exceeds the actuators.
- rbf_boxes: the networks' inputs stay in the boxes their centres were placed in (PPC family
  with networks, i.e. not ppc-only): the fraction of samples with any input outside, per network.
- sensing: the law reads the true state: with a camera, the estimate's position error uses up
  max |x^ - x| / e_h of the corridor (held only without a camera).
- hold: the 0.1 s zero-order hold is fast against the loop it closes. Each backstepping stage,
  linearised at the sample, is a first-order loop with rate lam1 = |d alpha1 / d x1| (outer) and
  lam2 = |d u / d x2| / m (inner); under a hold of period T such a loop is monotone for
  lam T < 1 (and unstable past 2). Held while max(lam1, lam2) T < 1 at every sample checked.
"""

import warnings

import numpy as np

from ppc_drake.models.ppc_law import PPC_FAMILY, PpcRbfnnLaw
from ppc_drake.models.prescribed_performance import prescribed_bound_rate

NAMES = ("mass", "saturation", "rbf_boxes", "sensing", "hold")
HOLD_SAMPLES = 400  # samples of the run at which the hold's rates are evaluated (evenly spread)


def _entry(held, measure, limit, first_t_s, unit):
    return {
        "held": bool(held),
        "measure": float(measure),
        "limit": float(limit),
        "first_t_s": None if held or first_t_s is None else float(first_t_s),
        "unit": unit,
    }


def _first(t, mask):
    return float(t[int(np.argmax(mask))]) if mask.any() else None


def plant_mass_kg(scenario):
    """The mass the thrust moves (kg): the spacecraft or tug, plus the truss it holds."""
    mass = scenario.plant().mass_kg
    return mass + (scenario.truss.mass_kg() if scenario.truss is not None else 0.0)


def mass(scenario):
    """m phi_low_2 against 1: the law's lower bound of the control gain 1/m."""
    ratio = plant_mass_kg(scenario) * scenario.ppc.phi_low_2
    return _entry(ratio <= 1.0 + 1e-12, ratio, 1.0, 0.0, "m phi_low_2")


def _saturation_entry(over, t):
    """The entry of saturated samples `over` (bool per sample at times t)."""
    return _entry(
        not over.any(),
        over.mean() if over.size else 0.0,
        0.0,
        _first(t, over),
        "fraction of samples",
    )


def saturation(force, limits, t):
    """The fraction of commands the actuators could not deliver, or None for an ideal force.
    The force logged at t_k was commanded at t_{k-1}: paired with that time."""
    if limits is None:
        return None
    force, t = force[1:], t[:-1]
    return _saturation_entry(((force < -limits[:, 0]) | (force > limits[:, 1])).any(axis=1), t)


def nominal_saturation(record, t):
    """saturation() for a filtered controller: the fraction of samples whose nominal force was
    beyond the actuators (the record's last n columns, systems/safety_filter_state.py)."""
    n = record.shape[1] // 3
    return _saturation_entry(record[1:, 2 * n :].any(axis=1), t[:-1])


def _measured(series):
    return series["estimated_state"] if "estimated_state" in series else series["state"]


def rbf_boxes(series, scenario, controller, *, ppc):
    """Per network, the fraction of samples with an input outside its box (any axis, any input);
    ppc: the gains with the boxes resolved (Scenario.resolved_ppc)."""
    t, n = series["t"], len(scenario.axis_names())
    x = _measured(series)
    x1, x2 = x[:, :n], x[:, n : 2 * n]
    y_r, y_r_dot = series["reference"][:, :n], series["reference"][:, n : 2 * n]
    e_h = series["bound"][:, :1]
    e = x1 - y_r
    with np.errstate(all="ignore"):
        lam = (
            np.ones_like(e)
            if controller == "rbfnn-only"
            else e_h**2 * (e_h**2 + e**2) / (e_h**2 - e**2) ** 2
        )
    theta1 = series["theta_hat"][:, :n]
    out = {}
    for net, inputs in (
        ("rbf1", (x1, y_r, y_r_dot)),
        ("rbf2", (x1, x2, y_r, y_r_dot, lam, theta1)),
    ):
        low, high = getattr(ppc, f"{net}_low"), getattr(ppc, f"{net}_high")
        outside = np.zeros(len(t), dtype=bool)
        for value, lo, hi in zip(inputs, low, high):
            outside |= ~((value >= lo) & (value <= hi)).all(axis=1)
        out[net] = _entry(
            not outside.any(), outside.mean(), 0.0, _first(t, outside), "fraction of samples"
        )
    return out


def sensing(series, scenario):
    """The share of the corridor the estimate's position error uses up: max |x^ - x| / e_h."""
    if "estimated_state" not in series:
        return _entry(True, 0.0, 0.0, None, "share of e_h")
    n = len(scenario.axis_names())
    share = (
        np.abs(series["estimated_state"][:, :n] - series["state"][:, :n]).max(axis=1)
        / series["bound"][:, 0]
    )
    return _entry(False, share.max(), 0.0, _first(series["t"], share > 0), "share of e_h")


def hold_rates(series, scenario, controller, *, ppc, samples=HOLD_SAMPLES):
    """(t, max(lam1, lam2) T) at evenly spread samples of the run: the hold's rule above."""
    bound, n = scenario.bound, len(scenario.axis_names())
    law = PpcRbfnnLaw(ppc, controller)
    t = series["t"]
    pick = np.unique(np.linspace(0, len(t) - 1, min(samples, len(t))).astype(int))
    x = _measured(series)[pick]
    x1, x2 = x[:, :n], x[:, n : 2 * n]
    ref, th = series["reference"][pick], series["theta_hat"][pick]
    e_h = series["bound"][pick, :1]
    e_h_dot = prescribed_bound_rate(t[pick], bound)[:, None]

    def law_at(x1, x2):
        """The law at every picked sample and axis at once (it is elementwise over axes)."""

        def flat(a):
            return np.broadcast_to(a, x1.shape).ravel()

        sample = law.evaluate(
            x1=flat(x1),
            x2=flat(x2),
            y_r=flat(ref[:, :n]),
            y_r_dot=flat(ref[:, n : 2 * n]),
            e_h=flat(e_h),
            e_h_dot=flat(e_h_dot),
            theta1_hat=flat(th[:, :n]),
            theta2_hat=flat(th[:, n:]),
            y_r_ddot=flat(ref[:, 2 * n :]),
        )
        return sample.z2.reshape(x1.shape), sample.force_n.reshape(x1.shape)

    # Central differences with steps of 1e-5 of the smallest |e| and |z2| of each sample: the
    # square-root terms curve on the scale of the error itself, not of the corridor.
    with np.errstate(all="ignore"):
        z2 = law_at(x1, x2)[0]
    h1 = 1e-5 * np.maximum(np.abs(x1 - ref[:, :n]).min(axis=1, keepdims=True), 1e-9 * e_h)
    finite = np.isfinite(z2).all(axis=1, keepdims=True)
    smallest = np.where(finite, np.abs(np.where(finite, z2, 0.0)).min(axis=1, keepdims=True), 0.0)
    h2 = 1e-5 * np.maximum(smallest, 1e-12)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a sample whose rates are all NaN
        lam1 = np.abs((law_at(x1 + h1, x2)[0] - law_at(x1 - h1, x2)[0]) / (2 * h1))
        lam2 = np.abs((law_at(x1, x2 + h2)[1] - law_at(x1, x2 - h2)[1]) / (2 * h2)) / plant_mass_kg(
            scenario
        )
        ratio = np.nanmax(np.concatenate([lam1, lam2], axis=1), axis=1)
    return t[pick], ratio * scenario.control_period_s


def hold(series, scenario, controller, *, ppc):
    """max over the checked samples of max(lam1, lam2) T, against 1."""
    t, ratio = hold_rates(series, scenario, controller, ppc=ppc)
    known = ~np.isnan(ratio)  # an infinite rate is known, and breaks the assumption
    if not known.any():
        return _entry(False, float("inf"), 1.0, t[0] if len(t) else None, "lam T")
    broken = known & (ratio >= 1.0)
    return _entry(not broken.any(), ratio[known].max(), 1.0, _first(t, broken), "lam T")


def assess(series, scenario, controller, *, force_limits, ppc=None):
    """{name: {held, measure, limit, first_t_s, unit}} for the assumptions that apply to the
    controller flown (rbf_boxes holds one entry per network). ppc: the gains with their boxes
    resolved, if the caller has them (Scenario.resolved_ppc samples the whole plan)."""
    out = {}
    if controller in PPC_FAMILY and ppc is None:
        ppc = scenario.resolved_ppc()
    if controller in PPC_FAMILY:
        out["mass"] = mass(scenario)
    if "safety_filter" in series:  # the filter clips the nominal law's force: check what it asked
        limited = nominal_saturation(series["safety_filter"], series["t"])
    else:
        limited = saturation(series["force"], force_limits, series["t"])
    if limited is not None:
        out["saturation"] = limited
    if controller in PPC_FAMILY and controller != "ppc-only":
        out["rbf_boxes"] = rbf_boxes(series, scenario, controller, ppc=ppc)
    out["sensing"] = sensing(series, scenario)
    if controller in PPC_FAMILY:
        out["hold"] = hold(series, scenario, controller, ppc=ppc)
    return out


def broken(assumptions):
    """The names of the broken assumptions ("rbf_boxes.rbf2" for a network), in NAMES order."""
    names = []
    for name in NAMES:
        entry = assumptions.get(name)
        if entry is None:
            continue
        if name == "rbf_boxes":
            names += [f"rbf_boxes.{net}" for net, e in entry.items() if not e["held"]]
        elif not entry["held"]:
            names.append(name)
    return names


def describe(name, assumptions):
    """One line on a broken assumption: what, by how much, first when."""
    group, _, net = name.partition(".")
    entry = assumptions[group][net] if net else assumptions[group]
    first = f", first at t={entry['first_t_s']:.1f} s" if entry["first_t_s"] is not None else ""
    words = {
        "mass": f"m phi_low_2 = {entry['measure']:.3g} > 1: "
        "the mass exceeds the law's bound 1/phi_low_2",
        "saturation": "the command exceeded the actuators in "
        f"{100 * entry['measure']:.1f} % of the samples",
        "rbf_boxes": f"{net}'s inputs left their box in "
        f"{100 * entry['measure']:.1f} % of the samples",
        "sensing": "the estimate's error used up to "
        f"{100 * entry['measure']:.1f} % of the corridor "
        "(the guarantee assumes the true state)",
        "hold": "the hold is slow against the loop it closes: "
        f"max lam T = {entry['measure']:.3g} >= 1",
    }
    return words[group] + first


def table_entries(assumptions):
    """A run's checked assumptions flat, in table order: mass, saturation, rbf1, rbf2, sensing,
    hold (each its entry, or None where it does not apply)."""
    boxes = assumptions.get("rbf_boxes", {})
    return (
        assumptions.get("mass"),
        assumptions.get("saturation"),
        boxes.get("rbf1"),
        boxes.get("rbf2"),
        assumptions.get("sensing"),
        assumptions.get("hold"),
    )
