"""Box distances and the truss's clearance (models/clearance.py), against distances worked
by hand."""

import numpy as np
from numpy.testing import assert_allclose

from ppc_drake.models.clearance import (
    SiteBox,
    signed_distance,
    truss_clearance,
)


def test_signed_distance_hand_values():
    """Box centred at (1, 2, 3) of half-sizes (1, 2, 3): a point 0.5 m off a face, (0.3, 0.4) off
    an edge (0.5 m), (1, 2, 2) off a corner (3 m), the centre (-1: the nearest face is 1 m
    away) and 0.5 m inside the +z face. Exact arithmetic on small numbers: 1e-15."""
    box = SiteBox(name="b", center_m=[1.0, 2.0, 3.0], size_m=[2.0, 4.0, 6.0])
    far = SiteBox(name="far", center_m=[100.0, 0.0, 0.0], size_m=[1.0, 1.0, 1.0])
    points = np.array(
        [
            [1.0, 2.0, 6.5],  # face
            [2.3, 4.4, 3.0],  # edge
            [3.0, 6.0, 8.0],  # corner
            [1.0, 2.0, 3.0],  # centre
            [1.0, 2.0, 5.5],
        ]
    )  # inside, near the +z face
    expected = np.array([0.5, 0.5, 3.0, -1.0, -0.5])
    d = signed_distance(points, [box, far])
    assert d.shape == (5, 2)
    assert_allclose(d[:, 0], expected, rtol=0, atol=1e-15)
    assert_allclose(d[0, 1], np.linalg.norm([99.5 - 1.0, 1.5, 6.0]), rtol=1e-15)
    # Leading dimensions pass through (times x points x boxes).
    assert signed_distance(points.reshape(1, 5, 3), [box, far]).shape == (1, 5, 2)


def test_truss_clearance_takes_the_radius_off_and_names_the_nearest_box():
    """Per instant: the smallest distance over points and boxes, minus the radius, and the box
    it belongs to. Boxes occupy z in [9, 11] and [-6, -4]; distances worked by hand; 1e-15."""
    boxes = [
        SiteBox(name="up", center_m=[0.0, 0.0, 10.0], size_m=[2.0, 2.0, 2.0]),
        SiteBox(name="down", center_m=[0.0, 0.0, -5.0], size_m=[2.0, 2.0, 2.0]),
    ]
    points = np.array(
        [
            [[0.0, 0.0, 0.0], [0.0, 0.0, 2.0]],  # up: 9, 7; down: 4, 6
            [[0.0, 0.0, -2.5], [0.0, 0.0, 6.0]],  # up: 12.5, 3; down: 1.5, 10
            [[0.0, 0.0, -2.5], [0.0, 0.0, 8.5]],
        ]
    )  # up: 12.5, 0.5; down: 1.5, 14.5
    clearance, nearest = truss_clearance(points, boxes, 0.5)
    assert_allclose(clearance, [4.0 - 0.5, 1.5 - 0.5, 0.5 - 0.5], rtol=0, atol=1e-15)
    assert nearest.tolist() == [1, 1, 0]


def test_box_corridor_map_is_exact_in_the_corridor_term():
    """Against a box face, the worst corridor offset moves the truss e_h toward it (not
    sqrt(3) e_h); at a box corner the worst offset is the cube's diagonal, sqrt(3) e_h. Hand
    values; the grown-box distance is exact arithmetic here (1e-12)."""
    from ppc_drake.models.clearance import box_corridor_clearance_bound

    truss = np.array([[[0.0, 0.0, 0.0], [0.0, 10.0, 0.0]]])
    face = SiteBox(center_m=[3.0, 5.0, 0.0], size_m=[2.0, 20.0, 20.0])  # face at x = 2
    assert_allclose(
        box_corridor_clearance_bound(
            truss, [face], radius_m=0.0, bound_m=[0.3], deflection_bound_m=0.1
        ),
        [2.0 - 0.3 - 0.1],
        atol=1e-12,
    )
    point = np.array([[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]])
    corner = SiteBox(center_m=[2.0, 2.0, 2.0], size_m=[2.0, 2.0, 2.0])  # nearest corner (1, 1, 1)
    assert_allclose(
        box_corridor_clearance_bound(
            point, [corner], radius_m=0.0, bound_m=[0.3], deflection_bound_m=0.0
        ),
        [np.sqrt(3.0) * (1.0 - 0.3)],
        atol=1e-12,
    )


def test_truss_clearance_is_that_of_the_polyline_between_the_points():
    """A thin box edge 0.5 m beside the truss, midway between two points 1 m apart: points alone
    would say sqrt(0.5^2 + 0.5^2) = 0.707 m; the segment between them passes at 0.5 m. And a
    skew segment against a box corner: the least distance, by hand, is at its middle."""
    y = np.linspace(0.0, 30.0, 31)
    truss = np.stack([np.zeros(31), y, np.zeros(31)], axis=1)[None]
    edge = SiteBox(center_m=[1.0, 10.5, 0.0], size_m=[1.0, 1e-9, 4.0])
    clearance, _ = truss_clearance(truss, [edge], 0.0)
    assert_allclose(clearance, [0.5], atol=1e-6)  # the search resolves 2e-7 of the 1 m segment
    # Segment from (-1, 2, 0) to (1, 2, 0) against the unit cube at the origin (corner region
    # above its top face y = 0.5): the nearest point is (0, 2, 0), at 1.5 m from the face.
    segment = np.array([[[-1.0, 2.0, 0.0], [1.0, 2.0, 0.0]]])
    cube = SiteBox(center_m=[0.0, 0.0, 0.0], size_m=[1.0, 1.0, 1.0])
    assert_allclose(truss_clearance(segment, [cube], 0.0)[0], [1.5], atol=1e-12)
    # And a segment that crosses the cube diagonally from corner region to corner region.
    skew = np.array([[[-2.0, 1.0, 0.0], [1.0, -2.0, 0.0]]])  # passes (-0.5, -0.5, 0): a cube edge
    assert_allclose(truss_clearance(skew, [cube], 0.0)[0], [0.0], atol=1e-6)


def test_boxes_grown_per_instant_are_grown_between_the_points_too():
    """The thin edge beside the truss of the polyline test, x in [0.5, 1.5], y at 10.5, between
    the points y = 10 and 11: grown by g = 0.2 m it spans x from 0.3 and y in [10.3, 10.7], so
    the segment passes 0.3 m from it (0.5 - g: the box map's exact corridor term) while the
    points are sqrt(0.3^2 + 0.3^2) = 0.42 m away. Per instant: g = 0 gives 0.5, g = 0.2 gives
    0.3, both less the 0.1 m radius. The search resolves 2e-7 of the 1 m segment: 1e-6."""
    from ppc_drake.models.clearance import box_corridor_clearance_bound

    y = np.linspace(0.0, 30.0, 31)
    truss = np.stack([np.zeros(31), y, np.zeros(31)], axis=1)[None].repeat(2, axis=0)
    edge = SiteBox(center_m=[1.0, 10.5, 0.0], size_m=[1.0, 1e-9, 4.0])
    clearance, nearest = truss_clearance(truss, [edge], 0.1, grow_m=[0.0, 0.2])
    assert_allclose(clearance, [0.5 - 0.1, 0.3 - 0.1], atol=1e-6)
    assert nearest.tolist() == [0, 0]
    bound = box_corridor_clearance_bound(
        truss[1:], [edge], radius_m=0.1, bound_m=[0.2], deflection_bound_m=0.05
    )
    assert_allclose(bound, [0.3 - 0.1 - 0.05], atol=1e-6)
