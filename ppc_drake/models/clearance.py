"""The assembly site: neighbouring structures as boxes, and the clearance the towed truss keeps
to them (docs/model.md §9), in numpy.

The clearance map (the paper's future work): every truss point sits at its planned place plus
the tug's tracking error e plus its bending deflection w, and a distance is 1-Lipschitz in the
point's position, so
    clearance(t) >= nominal_clearance(t) - |e(t)| - max|w|
                 >= nominal_clearance(t) - sqrt(N) e_h(t) - W,
with nominal_clearance that of the undeformed truss on the planned path, sqrt(N) e_h the
corridor's half-diagonal (|e_j| < e_h on each of N axes) and W a bound of the deflection. It
assumes the tug's attitude is held exactly (an error d_theta adds up to L d_theta at the tip).
Against axis-aligned boxes box_corridor_clearance_bound is tighter and still exact in the
corridor's term: the boxes grown by e_h per axis instead of the sqrt(N) e_h sphere. The
towing study reports that one; clearance_lower_bound holds for any obstacle shape.
"""

import dataclasses as dc

import numpy as np


@dc.dataclass
class SiteBox:
    """A neighbouring structure as an axis-aligned box in the orbit frame."""

    name: str = "truss"
    center_m: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    size_m: list[float] = dc.field(default_factory=lambda: [1.0, 1.0, 1.0])


@dc.dataclass
class Site:
    """The structures the towed truss must clear, and how finely the truss is sampled for it."""

    boxes: list[SiteBox] = dc.field(default_factory=list)
    # Points along the truss (root and tip included); the clearance is that of the polyline
    # through them, which follows the bending shape to within a chord's sag.
    truss_points: int = 31


GOLDEN_SECTION_STEPS = 32  # shrinks a segment's search interval to 0.618^32 = 2e-7 of it


def _box_arrays(boxes):
    return (
        np.array([b.center_m for b in boxes], dtype=float),
        0.5 * np.array([b.size_m for b in boxes], dtype=float),
    )


def _signed_distance(points, centers, halves):
    d = np.abs(points - centers) - halves
    return np.linalg.norm(np.maximum(d, 0.0), axis=-1) + np.minimum(d.max(axis=-1), 0.0)


def _grown(halves, grow_m):
    """Half-sizes (..., n_boxes, 3) of the boxes grown by grow_m (...) on every axis."""
    return halves if grow_m is None else halves + np.asarray(grow_m, dtype=float)[..., None, None]


def signed_distance(points, boxes, grow_m=None):
    """Signed distance (m) of each point (..., 3) to each box: (..., n_boxes), negative inside;
    grow_m (...), if given, grows every box by that much on every axis, per point."""
    centers, halves = _box_arrays(boxes)
    return _signed_distance(
        np.asarray(points, dtype=float)[..., None, :], centers, _grown(halves, grow_m)
    )


def segment_distance(a, b, boxes, *, grow_m=None):
    """Least signed distance (m) of the segments from a to b (..., 3) to each box: (..., n_boxes).

    A convex set's signed distance is convex, so along a segment it has one minimum: a golden-
    section search finds it, vectorised over all segments and boxes. grow_m as in signed_distance.
    """
    centers, halves = _box_arrays(boxes)
    halves = _grown(halves, grow_m)
    a = np.asarray(a, dtype=float)[..., None, :]
    ab = np.asarray(b, dtype=float)[..., None, :] - a
    f = lambda s: _signed_distance(a + s[..., None] * ab, centers, halves)  # noqa: E731
    ratio = (np.sqrt(5.0) - 1.0) / 2.0
    lo = np.zeros(a.shape[:-2] + (len(boxes),))
    hi = np.ones_like(lo)
    s1, s2 = hi - ratio, lo + ratio
    f1, f2 = f(s1), f(s2)
    for _ in range(GOLDEN_SECTION_STEPS):
        left = f1 < f2  # the minimum lies in [lo, s2]
        hi = np.where(left, s2, hi)
        lo = np.where(left, lo, s1)
        s1, s2 = (
            np.where(left, hi - ratio * (hi - lo), s2),
            np.where(left, s1, lo + ratio * (hi - lo)),
        )
        fresh = f(np.where(left, s1, s2))
        f1, f2 = np.where(left, fresh, f2), np.where(left, f1, fresh)
    ends = np.minimum(f(np.zeros_like(lo)), f(np.ones_like(lo)))
    return np.minimum(np.minimum(f1, f2), ends)


def truss_clearance(points, boxes, radius_m, *, grow_m=None):
    """Clearance (m) of the truss to the site per instant, and the nearest box's index.

    points: (n_times, n_points, 3) positions along the truss, root to tip. The truss is the
    polyline through them inflated by radius_m (its cross-section's half-width); its distance to
    each box is that of the polyline (to 2e-7 of a segment), not only of the points. grow_m
    (n_times,), if given, grows every box by that much on every axis at each instant.
    """
    points = np.asarray(points, dtype=float)
    grow = None if grow_m is None else np.asarray(grow_m, dtype=float)
    at_points = signed_distance(
        points, boxes, None if grow is None else grow[:, None]
    )  # (n_times, n_points, n_boxes)
    best = at_points.min(axis=(1, 2))
    # A segment can come closer than its ends by at most half its length (the distance is
    # 1-Lipschitz): search only the segments that might beat the nearest point.
    half = 0.5 * np.linalg.norm(np.diff(points, axis=1), axis=-1)[..., None]
    ends = np.minimum(at_points[:, :-1], at_points[:, 1:])
    t, k, box = np.nonzero(ends - half < best[:, None, None])
    per_box = at_points.min(axis=1)  # (n_times, n_boxes)
    if t.size:
        for j in range(len(boxes)):
            mine = box == j
            d = segment_distance(
                points[t[mine], k[mine]],
                points[t[mine], k[mine] + 1],
                boxes[j : j + 1],
                grow_m=None if grow is None else grow[t[mine]],
            )[:, 0]
            np.minimum.at(per_box[:, j], t[mine], d)
    per_box -= radius_m
    return per_box.min(axis=1), per_box.argmin(axis=1)


def clearance_lower_bound(nominal_clearance_m, *, bound_m, n_axes, deflection_bound_m):
    """The clearance guaranteed while the tug is inside its corridor, any obstacle shape (m)."""
    return (
        np.asarray(nominal_clearance_m) - np.sqrt(n_axes) * np.asarray(bound_m) - deflection_bound_m
    )


def box_corridor_clearance_bound(planned_points, boxes, *, radius_m, bound_m, deflection_bound_m):
    """The clearance guaranteed while the tug is inside its corridor, for axis-aligned boxes (m):
    the undeformed truss on the plan against the boxes grown by e_h on every axis, less W.

    A box grown by e_h is the set of points a corridor offset |e_j| <= e_h can move into the box,
    and a box's signed distance only grows with each |x_j - c_j|, so this is exact in the
    corridor's term, where the sqrt(N) e_h of clearance_lower_bound is exact only at a corner.
    """
    grown, _ = truss_clearance(planned_points, boxes, radius_m, grow_m=bound_m)
    return grown - deflection_bound_m
