"""The viewer layout saved in each recording: the 3D scene beside a grid laid out like the paper's figures."""

from __future__ import annotations

from typing import Any

import numpy as np

from omnisim.recording.data import MODES, TIMELINE, RecordingData
from omnisim.recording.geometry import scene_bounds, tracking_errors
from omnisim.recording.style import BACKGROUND, GRID_COLOR


def value_range(*arrays: np.ndarray | None, margin: float = 0.06, include_zero: bool = False) -> tuple[float, float]:
    """A y range that shows every finite value of the arrays, with a relative margin (a unit range if none)."""
    finite = [a[np.isfinite(a)] for a in (np.asarray(x, dtype=float).ravel() for x in arrays if x is not None)]
    finite = [a for a in finite if a.size]
    if not finite:
        return (-1.0, 1.0)
    lo = float(min(a.min() for a in finite))
    hi = float(max(a.max() for a in finite))
    if include_zero:
        lo, hi = min(lo, 0.0), max(hi, 0.0)
    pad = margin * (hi - lo) if hi > lo else max(abs(hi), 1.0) * 0.5
    return (lo - pad, hi + pad)


def _plot_ranges(data: RecordingData) -> dict[str, tuple[float, float]]:
    """The y range of each time-series view (fixed, so that a view never shows a range fitted to part of the data)."""
    traces = [t for v in (data.vehicles or (data,)) for t in (v.physics, v.twin) if t is not None]
    ranges = {
        "plots/e": value_range(*(t.e for t in traces), include_zero=True),
        "plots/u": value_range(*(t.u for t in traces), *([t.u_max, -t.u_max] for t in traces)),
        "plots/V": value_range(*(t.V for t in traces), include_zero=True),
        "plots/U": value_range(*(t.U for t in traces), include_zero=True),
        "plots/n_active": value_range(*(t.n_active for t in traces), [0.0, 1.0]),
        "plots/clearance": value_range(*(t.clearance for t in traces), include_zero=True),
    }
    if data.physics is not None and data.tracked is not None:
        ranges["plots/tracking"] = value_range(tracking_errors(data.physics, data.tracked), include_zero=True)
    if data.physics is not None and "velocity_error" in data.physics.extra:
        ranges["plots/velocity_error"] = value_range(data.physics.extra["velocity_error"], include_zero=True)
    diag = [t.extra[k] for t in traces for k in t.extra if k.startswith("diag.")]
    if diag:
        ranges["plots/diagnostics"] = value_range(*diag)
    return ranges


def scene_camera(data: RecordingData) -> tuple[np.ndarray, np.ndarray]:
    """Eye position and look target [m] of the 3D scene: beyond the goal, a little to the side, looking back.

    The platform comes towards the viewer, and the obstacles between start and goal stand in front of the start.
    """
    lo, hi = scene_bounds(data)
    target = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0])
    span = float(max(hi[0] - lo[0], hi[1] - lo[1]))
    d = data.goal[:2] - data.start[:2]
    if np.hypot(*d) < 1e-9:
        d = np.array([0.0, -1.0])
    d = d / np.hypot(*d)
    side = np.array([d[1], -d[0]])
    if side[1] > 0:  # the south side of the line, whichever way it runs
        side = -side
    horizontal = 0.85 * d + 0.5 * side
    target[:2] += 0.2 * (data.goal[:2] - target[:2])  # the goal is nearest the eye: keep it in the picture
    eye = target + np.concatenate([0.64 * span * horizontal / np.hypot(*horizontal), [0.45 * span]])
    return eye, target


def blueprint(data: RecordingData) -> Any:
    """The default layout: the 3D scene beside a grid laid out like the paper's figures.

    Left (45 %), the 3D scene: the platform among the obstacles, both trajectories, the active constraints, seen from
    beyond the goal. Right, a 3-column grid like the paper's figures: the top-view trajectory (the outline every
    second; the time-optimal path if it was solved), the errors e, the controls u with ±u_max (and the plan's); V_c,
    U, N'; the clearance, the tracking error (physics against the twin, or against the time-optimal plan it
    tracked), the velocity error and the controller's diagnostics (views without data, e.g. tracking in a one-mode
    run, are left out). Each plot's y range is fixed to its data. The time panel is collapsed to its play bar, paused
    at the start.
    """
    import rerun.blueprint as rrb

    lo, hi = scene_bounds(data)
    center = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0])
    span = float(max(hi[0] - lo[0], hi[1] - lo[1]))
    eye, target = scene_camera(data)
    scene_eye = rrb.EyeControls3D(position=eye, look_target=target, eye_up=(0.0, 0.0, 1.0))
    top_eye = rrb.EyeControls3D(
        position=center + np.array([0.0, -0.001 * span, 1.2 * span]), look_target=center, eye_up=(0.0, 1.0, 0.0)
    )
    grid = rrb.LineGrid3D(visible=True, spacing=1.0, color=GRID_COLOR)
    modes = [m for m in MODES if data.trace(m) is not None]
    top_contents = ["$origin/obstacles", "$origin/zones", "$origin/goal/**", "$origin/floor"]
    tags = [f"{v.name}/" for v in data.vehicles] if data.vehicles else [""]
    for tag in tags:
        if tag:
            top_contents.append(f"$origin/{tag}goal/**")
        for m in modes:
            top_contents += [
                f"$origin/{tag}{m}/path",
                f"$origin/{tag}{m}/snapshots",
                f"$origin/{tag}{m}/platform/outline",
            ]
    if data.optimal is not None:
        top_contents += ["$origin/optimal/path", "$origin/optimal/platform/outline"]
    scene = rrb.Spatial3DView(
        name="Scene",
        origin="world",
        contents=["+ $origin/**", *(f"- $origin/{tag}{m}/snapshots" for tag in tags for m in MODES)],
        eye_controls=scene_eye,
        line_grid=grid,
        background=BACKGROUND,
    )
    top = rrb.Spatial3DView(
        name="Top view (x, y)",
        origin="world",
        contents=top_contents,
        eye_controls=top_eye,
        line_grid=grid,
        background=BACKGROUND,
    )
    legend = rrb.PlotLegend(corner="RightTop")
    ranges = _plot_ranges(data)

    def ts(name: str, origin: str) -> Any:
        return rrb.TimeSeriesView(
            name=name, origin=origin, plot_legend=legend, axis_y=rrb.ScalarAxis(range=ranges[origin])
        )

    cells = [
        top,
        ts("Errors e = q − q_f", "plots/e"),
        ts("Controls u [m/s]", "plots/u"),
        ts("Lyapunov V_c", "plots/V"),
        ts("Penalty U", "plots/U"),
        ts("Active constraints N'", "plots/n_active"),
    ]
    if data.obstacles.size:
        cells.append(ts("Min clearance [m]", "plots/clearance"))
    if "plots/tracking" in ranges:
        cells.append(ts("Tracking error", "plots/tracking"))
    if "plots/velocity_error" in ranges:
        cells.append(ts("Velocity error q̇ − Ju", "plots/velocity_error"))
    if "plots/diagnostics" in ranges:
        cells.append(ts("Controller diagnostics", "plots/diagnostics"))
    return rrb.Blueprint(
        rrb.Horizontal(scene, rrb.Grid(*cells, grid_columns=3), column_shares=[9, 11]),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(state="collapsed", timeline=TIMELINE, play_state="paused"),
    )
