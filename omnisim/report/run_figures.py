"""The paper's figures of one run, physics beside the twin (Galicki 2009, figures of simulations 1-5).

Each function returns ``(caption, data URI)`` or None when the run lacks what it draws (no obstacles, no tracking):
the trajectory among the obstacles with their ε safety zones and the platform's outline at intervals; e_1, e_2, e_3;
u_i against ±u_max; V_c, U and N'; the clearance against ε and ε/10; the tracking error. Lines are thinned to the
screen (:mod:`omnisim.report.decimate`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from omnisim.report.decimate import envelope, stride
from omnisim.report.figures import COLORS, LABELS, STYLES, WIDTH, pyplot, svg_uri
from omnisim.report.sources import Run

Figure = tuple[str, str]
#: The most outline snapshots of one trace on the trajectory.
SNAPSHOTS = 12


def placed(outline: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The outline (M, 2) [m] at pose q (3,) [m, m, rad], closed: (M + 1, 2) [m]."""
    c, s = np.cos(q[2]), np.sin(q[2])
    pts = outline @ np.array([[c, s], [-s, c]]) + q[:2]
    return np.vstack([pts, pts[:1]])


def _series(run: Run, mode: str, name: str) -> tuple[np.ndarray, np.ndarray]:
    return run.arrays[f"{mode}.t"], run.arrays[f"{mode}.{name}"]


def _legend(ax: Any) -> None:
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", frameon=False, fontsize=7)


def trajectory(run: Run) -> Figure:
    """The path of each trace among the obstacles (grey), their ε safety zones (dashed), the outline at intervals."""
    plt = pyplot()
    a = run.arrays
    fig, ax = plt.subplots(figsize=(WIDTH, WIDTH * 0.8))
    eps = run.meta.get("epsilon")
    for x, y, r in a["obstacles"]:
        ax.add_patch(plt.Circle((x, y), r, color="0.55", alpha=0.8, lw=0))
        if eps:
            ax.add_patch(plt.Circle((x, y), r + eps, fill=False, ls="--", lw=0.8, color="0.35"))
    outline = a["outline"]
    interval = 0.0
    for mode in run.modes():
        q = a[f"{mode}.q"]
        path = stride(q[:, :2])
        ax.plot(path[:, 0], path[:, 1], STYLES[mode], color=COLORS[mode], label=LABELS[mode])
        every = max(1, int(np.ceil(q.shape[0] / SNAPSHOTS)))
        times = a[f"{mode}.t"]
        interval = float(times[min(every, len(times) - 1)] - times[0])
        for pose in q[::every]:
            if np.isfinite(pose).all():
                loop = placed(outline, pose)
                ax.plot(loop[:, 0], loop[:, 1], color=COLORS[mode], lw=0.6, alpha=0.55)
    for pose, label in ((a["start"], "start"), (a["goal"], "goal q_f")):
        loop = placed(outline, pose)
        ax.plot(loop[:, 0], loop[:, 1], color="k", lw=1.0, ls="-" if label == "start" else ":", label=label)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    zones = f", safety zones r + ε (ε = {eps:g} m) dashed" if eps else ""
    ax.set_title(f"{run.title}: trajectory, outline every {interval:.2g} s")
    _legend(ax)
    caption = f"Trajectory among the obstacles (grey){zones}; the platform outline at intervals."
    return caption, svg_uri(fig)


def _stacked(run: Run, rows: list[tuple[str, str, Callable[[np.ndarray], np.ndarray]]], title: str) -> Any:
    plt = pyplot()
    fig, axes = plt.subplots(len(rows), 1, figsize=(WIDTH, 1.55 * len(rows) + 0.5), sharex=True, squeeze=False)
    for ax, (label, name, pick) in zip(axes[:, 0], rows, strict=True):
        for mode in run.modes():
            t, y = _series(run, mode, name)
            tt, yy = envelope(t, pick(y))
            ax.plot(tt, yy, STYLES[mode], color=COLORS[mode], label=LABELS[mode])
        ax.set_ylabel(label)
    axes[0, 0].set_title(f"{run.title}: {title}")
    axes[-1, 0].set_xlabel("t [s]")
    _legend(axes[0, 0])
    return fig


def errors(run: Run) -> Figure:
    """e = q − q_f: e_1, e_2 [m] and e_3 [rad] against t."""
    goal = run.arrays["goal"]
    rows = [(f"e{i + 1} [{'rad' if i == 2 else 'm'}]", "q", lambda q, i=i: q[:, i] - goal[i]) for i in range(3)]
    return "Pose errors e1, e2 [m] and e3 [rad] against time.", svg_uri(_stacked(run, rows, "errors e = q − q_f"))


def controls(run: Run) -> Figure:
    """u_i of each trace, one panel per trace, against ±u_max."""
    plt = pyplot()
    modes = run.modes()
    fig, axes = plt.subplots(len(modes), 1, figsize=(WIDTH, 1.9 * len(modes) + 0.5), sharex=True, squeeze=False)
    for ax, mode in zip(axes[:, 0], modes, strict=True):
        t, u = _series(run, mode, "u")
        u_max = float(run.arrays[f"{mode}.u_max"])
        for i in range(u.shape[1]):
            tt, uu = envelope(t, u[:, i])
            ax.plot(tt, uu, label=f"u{i + 1}")
        for sign in (1, -1):
            ax.axhline(sign * u_max, color="k", ls="--", lw=0.8)
        ax.set_ylabel(f"{LABELS[mode]} u [m/s]")
        ax.legend(loc="upper right", frameon=False, ncol=u.shape[1])
    axes[0, 0].set_title(f"{run.title}: rim speeds u_i, bounds ±u_max dashed")
    axes[-1, 0].set_xlabel("t [s]")
    return "Commanded rim speeds u_i [m/s] of each trace against ±u_max (dashed).", svg_uri(fig)


def lyapunov(run: Run) -> Figure:
    """V_c (13), the penalty U (6) and N' (the active constraints)."""
    rows = [("V_c", "V", lambda v: v), ("U", "U", lambda v: v), ("N'", "n_active", lambda v: v.astype(float))]
    fig = _stacked(run, rows, "Lyapunov function V_c, penalty U, active constraints N'")
    return "V_c (13), which must not rise; the penalty U (6); N', the constraints within ε.", svg_uri(fig)


def clearance(run: Run) -> Figure | None:
    """The smallest outline-obstacle distance [m] against ε, ε/10 and 0; None without obstacles."""
    if run.arrays["obstacles"].shape[0] == 0:
        return None
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(WIDTH, 2.6))
    eps = run.meta.get("epsilon")
    low = []
    for mode in run.modes():
        t, c = _series(run, mode, "clearance")
        if np.isfinite(c).any():
            tt, cc = envelope(t, c)
            ax.plot(tt, cc, STYLES[mode], color=COLORS[mode], label=LABELS[mode])
            low.append(float(np.nanmin(c)))
    if eps:
        ax.axhline(eps, color="0.3", ls="--", lw=0.8, label=f"ε = {eps:g} m")
        ax.axhline(eps / 10, color="0.3", ls=":", lw=0.8, label=f"ε/10 = {eps / 10:g} m")
    ax.axhline(0.0, color="#d62728", lw=0.8, label="contact")
    top = max(3 * (eps or 0.0), 2 * max(low, default=0.1), 0.05)
    ax.set_ylim(min(0.0, *low) - 0.02 * top, top)
    ax.set_ylabel("clearance [m]")
    ax.set_xlabel("t [s]")
    ax.set_title(f"{run.title}: clearance to the nearest obstacle (axis clipped at {top:.2g} m)")
    _legend(ax)
    return "Smallest outline-obstacle distance [m] against ε (dashed) and ε/10 (dotted).", svg_uri(fig)


def tracking(run: Run) -> Figure | None:
    """‖p_phys − p_tracked‖ [m] and |θ_phys − θ_tracked| [rad]; None unless physics and its tracked trace ran."""
    a = run.arrays
    if "tracking.t" not in a:
        return None
    plt = pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(WIDTH, 3.6), sharex=True)
    for ax, name, label in ((axes[0], "position", "position [m]"), (axes[1], "heading", "heading [rad]")):
        tt, yy = envelope(a["tracking.t"], a[f"tracking.{name}"])
        ax.plot(tt, yy, color=COLORS["physics"])
        ax.set_ylabel(label)
    against = "the plan tracked" if "reference" in run.modes() else "the twin"
    axes[0].set_title(f"{run.title}: tracking error, physics against {against}")
    axes[1].set_xlabel("t [s]")
    return f"Tracking error of the physics against {against}: position [m], heading [rad].", svg_uri(fig)


def run_figures(run: Run) -> list[Figure]:
    """Every figure of a run, in the paper's order."""
    drawn = [trajectory(run), errors(run), controls(run), lyapunov(run), clearance(run), tracking(run)]
    return [f for f in drawn if f is not None]


def fleet_trajectory(runs: list[Run], title: str) -> Figure:
    """Every vehicle of a run with several on one floor: each one's physics path (solid) and twin path (dashed) in
    its own colour, its outline at the start (solid) and at the goal (dotted), the obstacles (grey)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(WIDTH, WIDTH * 0.8))
    first = runs[0].arrays
    for x, y, r in first["obstacles"]:
        ax.add_patch(plt.Circle((x, y), r, color="0.55", alpha=0.8, lw=0))
    palette = plt.get_cmap("tab10")
    for i, run in enumerate(runs):
        a, color = run.arrays, palette(i % 10)
        for mode in run.modes():
            path = stride(a[f"{mode}.q"][:, :2])
            label = f"{run.controller} ({LABELS[mode]})"
            ax.plot(path[:, 0], path[:, 1], STYLES[mode], color=color, lw=1.2, label=label)
        for pose, ls in ((a["start"], "-"), (a["goal"], ":")):
            loop = placed(a["outline"], pose)
            ax.plot(loop[:, 0], loop[:, 1], color=color, lw=0.9, ls=ls)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{title}: every vehicle")
    _legend(ax)
    caption = (
        "Every vehicle's path, physics solid and twin dashed; its outline at the start (solid) and the goal (dotted)."
    )
    return caption, svg_uri(fig)
