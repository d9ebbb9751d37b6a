"""The planned paths y_r(t) with y_r' and y_r'' (docs/model.md §9, §12): the paper's per-axis
sinusoid and the towing mission's minimum-jerk transfer through waypoints."""

import dataclasses as dc

import numpy as np

MINIMUM_JERK_PEAK = 10.0 / np.sqrt(3.0)  # max |s''| of s = 10 u^3 - 15 u^4 + 6 u^5 on [0, 1]


@dc.dataclass
class SinusoidReference:
    """Planned path y_r = amplitude sin(2 pi t / period + phase) + offset, per axis."""

    amplitude_m: list[float] = dc.field(default_factory=lambda: [10.0, 10.0, 10.0])
    period_s: list[float] = dc.field(default_factory=lambda: [100.0, 100.0, 100.0])
    phase_deg: list[float] = dc.field(default_factory=lambda: [0.0, 90.0, 0.0])
    offset_m: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])


def sinusoid_at(config, t):
    """(y_r, y_r', y_r'') at time t (s) for a SinusoidReference config: m, m/s, m/s^2."""
    amp = np.asarray(config.amplitude_m, dtype=float)
    w = 2.0 * np.pi / np.asarray(config.period_s, dtype=float)
    arg = w * t + np.deg2rad(config.phase_deg)
    return (
        amp * np.sin(arg) + np.asarray(config.offset_m, dtype=float),
        amp * w * np.cos(arg),
        -amp * w**2 * np.sin(arg),
    )


def sinusoid_peak_acceleration_m_s2(config):
    """Largest |y_r''| per axis of a SinusoidReference config, in m/s^2."""
    w = 2.0 * np.pi / np.asarray(config.period_s, dtype=float)
    return np.abs(np.asarray(config.amplitude_m, dtype=float)) * w**2


@dc.dataclass
class TransferPath:
    """The planned path of the truss root: rest-to-rest minimum-jerk segments through waypoints
    (zero velocity and acceleration at each), then held at the last one."""

    waypoints_m: list[list[float]] = dc.field(
        default_factory=lambda: [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]
    )
    times_s: list[float] = dc.field(default_factory=lambda: [0.0, 100.0])


def minimum_jerk_segments(path):
    """(start (m), move (m), start time (s), duration (s)) of each segment, arrays over segments."""
    p = np.asarray(path.waypoints_m, dtype=float)
    t = np.asarray(path.times_s, dtype=float)
    return p[:-1], np.diff(p, axis=0), t[:-1], np.diff(t)


def path_at(path, t):
    """(y_r, y_r', y_r'') of the path at time t (s): m, m/s, m/s^2."""
    starts, moves, t0, durations = minimum_jerk_segments(path)
    k = int(np.clip(np.searchsorted(path.times_s, t, side="right") - 1, 0, len(durations) - 1))
    u = float(np.clip((t - t0[k]) / durations[k], 0.0, 1.0))
    s = (
        10 * u**3 - 15 * u**4 + 6 * u**5,
        (30 * u**2 - 60 * u**3 + 30 * u**4) / durations[k],
        (60 * u - 180 * u**2 + 120 * u**3) / durations[k] ** 2,
    )
    inside = 0.0 < (t - t0[k]) / durations[k] < 1.0
    return (starts[k] + moves[k] * s[0], moves[k] * s[1] * inside, moves[k] * s[2] * inside)


def peak_acceleration_m_s2(path):
    """Largest |y_r''| per axis over the path, in m/s^2."""
    _, moves, _, durations = minimum_jerk_segments(path)
    return (MINIMUM_JERK_PEAK * np.abs(moves) / durations[:, None] ** 2).max(axis=0)
