"""A Meshcat recording of one towing run (tug, bending truss, site boxes, the corridor tube along
the path and the corridor box moving with the plan), exported as one self-contained HTML file
that plays offline."""

import numpy as np
from pydrake.geometry import Box, Cylinder, Meshcat, Rgba
from pydrake.math import RigidTransform, RotationMatrix

from ppc_drake.models.truss import towed_truss

TRUSS_SEGMENTS = 12
TUBE_STEP_S = 10.0
_GREY, _TUG, _TRUSS = (
    Rgba(0.55, 0.55, 0.6, 1.0),
    Rgba(0.9, 0.7, 0.2, 1.0),
    Rgba(0.6, 0.35, 0.2, 1.0),
)
_CORRIDOR = Rgba(0.2, 0.5, 1.0, 0.4)
_TUBE = Rgba(0.2, 0.5, 1.0, 0.08)


def _segment_pose(a, b):
    """Pose of a z-axis cylinder spanning the points a and b."""
    axis = b - a
    return RigidTransform(
        RotationMatrix.MakeFromOneVector(axis / np.linalg.norm(axis), 2), 0.5 * (a + b)
    )


def record_towing(
    meshcat, scenario, result, *, frame_step_s=1.0, playback_speed=30.0, deflection_scale=1.0
):
    """Draw the site and record the run: one frame per frame_step_s of simulated time, played
    back playback_speed times faster than real time; bending drawn deflection_scale times."""
    truss = scenario.truss
    model = towed_truss(truss, scenario.orbit.mass_kg, scenario.orbit.mean_motion_rad_s())
    for box in scenario.site.boxes:
        meshcat.SetObject(f"site/{box.name}", Box(*box.size_m), _GREY)
        meshcat.SetTransform(
            f"site/{box.name}", RigidTransform(np.asarray(box.center_m, dtype=float))
        )
    s = result.series
    meshcat.SetLine("path", s["reference"][:, :3].T.copy(), 2.0, Rgba(0.1, 0.1, 0.1, 1.0))
    meshcat.SetObject("tug", Box(1.0, 1.0, 1.0), _TUG)
    meshcat.SetObject("corridor", Box(1.0, 1.0, 1.0), _CORRIDOR)  # scaled to 2 e_h per frame
    # The tube: the corridor where the plan puts the root every TUBE_STEP_S, at its width then
    # (the corridor is |e_j| < e_h per axis, a cube around the planned point).
    tube_step = max(1, int(round(TUBE_STEP_S / scenario.control_period_s)))
    for k in range(0, s["t"].size, tube_step):
        width = 2.0 * s["bound"][k, 0]
        meshcat.SetObject(f"tube/{k}", Box(width, width, width), _TUBE)
        meshcat.SetTransform(f"tube/{k}", RigidTransform(s["reference"][k, :3]))
    x = np.linspace(0.0, truss.length_m, TRUSS_SEGMENTS + 1)
    segment_length = truss.length_m / TRUSS_SEGMENTS
    for i in range(TRUSS_SEGMENTS):
        meshcat.SetObject(f"truss/{i}", Cylinder(truss.radius_m, segment_length), _TRUSS)
    meshcat.SetProperty("/Grid", "visible", False)  # a 10 m grid at z = 0 would cut the site
    meshcat.SetProperty("/Axes", "visible", False)
    meshcat.SetCameraPose(np.array([24.0, -64.0, -26.0]), np.array([0.0, -8.0, 0.0]))
    # Seen from -Z, away from Meshcat's default lights: more ambient light, or all is dark.
    meshcat.SetProperty("/Lights/AmbientLight/<object>", "intensity", 2.0)

    size = model.mass.shape[0]
    step = max(1, int(round(frame_step_s / scenario.control_period_s)))
    frames = range(0, s["t"].size, step)
    animation = meshcat.StartRecording(
        frames_per_second=playback_speed / frame_step_s, set_visualizations_while_recording=False
    )
    for k in frames:
        t_play = s["t"][k] / playback_speed
        g = s["truss_state"][k, :size].copy()
        g[3:] *= deflection_scale
        points = model.points(g, x)
        meshcat.SetTransform("tug", RigidTransform(points[0]), t_play)
        for i in range(TRUSS_SEGMENTS):
            meshcat.SetTransform(f"truss/{i}", _segment_pose(points[i], points[i + 1]), t_play)
        meshcat.SetTransform("corridor", RigidTransform(s["reference"][k, :3]), t_play)
        meshcat.SetProperty("corridor", "scale", [2.0 * s["bound"][k, 0]] * 3, t_play)
    meshcat.StopRecording()
    meshcat.PublishRecording()
    return animation


def animation_html(scenario, result, **options):
    """The run's recording as one self-contained HTML page (str); options are record_towing's
    (frame_step_s in s, playback_speed, deflection_scale)."""
    meshcat = Meshcat()
    record_towing(meshcat, scenario, result, **options)
    return meshcat.StaticHtml()
