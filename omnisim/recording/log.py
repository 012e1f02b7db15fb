"""Trace → Rerun: one recording per run (``recording.rrd``), the 3D scene beside the paper's figures.

A recording has application id ``omnisim``, its own recording id (a fresh UUID), a recording name the viewer lists
it by (the scenario and the mode, ``paper-4-cluttered (both)``), Z up, metres, and one timeline, ``sim_time`` (a
duration, the trace's ``t``). Everything that changes is sent as columns, a handful
of ``send_columns`` calls per run; the default blueprint (:func:`~omnisim.recording.blueprint.blueprint`) is
saved in the file.

``<m>`` is ``physics`` or ``twin`` (the kinematic twin); an entity of a mode that did not run is absent. The
platform drawn from its MJCF geoms follows the physics trajectory (the twin's in a kinematic-only run); the twin
is drawn as its outline. ``T`` is the number of samples of that mode's trace.

====================================== =============== ======= ================================================
entity path                            archetype       rows    what
====================================== =============== ======= ================================================
``world``                              ViewCoordinates static  right-handed, Z up
``world/floor``                        Boxes3D         static  the floor under the scene, top at z = 0
``world/obstacles``                    Cylinders3D     static  obstacle k: centre (x_k, y_k), radius r_k, drawn
                                                               0.5 m tall (labels ``obstacle{k}``); with moving
                                                               obstacles the centres have T rows (where each is)
``world/zones``                        Cylinders3D     static  the ε safety zones, radius r_k + ε, translucent
                                                               (centres: T rows with moving obstacles)
``world/goal``                         LineStrips3D    static  the platform outline at the goal pose q_f
``world/goal/heading``                 Arrows3D        static  the goal heading θ_f
``world/<m>/platform``                 Transform3D     T       the chassis frame: (x, y, rest height), yaw θ
``world/<m>/platform/outline``         LineStrips3D    static  the outline polygon (the sides c^j measures)
``world/<m>/platform/<kind>``          Boxes3D, ...    static  the chassis geoms; <kind>: box, ellipsoid,
                                                               cylinder, capsule (Capsules3D), mesh (Mesh3D)
``world/<m>/platform/wheel{i}``        Transform3D     T       wheel i on the chassis, turned by ∫ω dt
``world/<m>/platform/wheel{i}/<kind>`` Ellipsoids3D,.. static  wheel i's hub and rollers
``world/<m>/path``                     LineStrips3D    static  the whole trajectory (x, y), on the floor
``world/<m>/trail``                    LineStrips3D    ≈ 250   the trajectory up to the current time
``world/<m>/constraints``              LineStrips3D    T       the active constraints' (c^j ≤ ε) nearest-point
                                                               segments, platform point → obstacle point
``world/<m>/snapshots``                LineStrips3D    static  the outline every second (for the top view)
``world/<m>/plan``                     LineStrips3D    plans   the controller's planned path, from each time it
                                                               (re)planned (a controller with ``path``)
``world/<m>/subgoal``                  Points3D        T       the controller's active sub-goal (one with
                                                               ``subgoal``; rows where it had one)
``world/physics/scan/...``, ``seen``   (see scans.py)  scans   a range scanner's beams, hits and fitted circles
                                                               (:mod:`omnisim.recording.scans`)
``plots/e/<m>``                        Scalars         T       e1, e2 [m], e3 [rad]: e = q - q_f
``plots/u/<m>``                        Scalars         T       u_1 .. u_n [m/s], the commanded rim speeds
``plots/u/limits``                     Scalars         T       +u_max, -u_max [m/s] (physics' bound if it ran)
``plots/V/<m>``                        Scalars         T       V_c, the Lyapunov function (13)
``plots/U/<m>``                        Scalars         T       U, the penalty (6)
``plots/n_active/<m>``                 Scalars         T       N', the number of active constraints
``plots/clearance/<m>``                Scalars         T       the smallest platform-obstacle distance [m]
                                                               (absent without obstacles)
``plots/tracking``                     Scalars         T_phys  physics against the twin (or the time-optimal
                                                               plan it tracked) at the same instant:
                                                               position error [m], heading error [rad]
``plots/velocity_error/physics``       Scalars         T       q̇ - J(q) u, measured minus commanded
                                                               [m/s, m/s, rad/s]
``plots/diagnostics/<m>``              Scalars         T       the controller's ``diagnostics``, one series per
                                                               name (absent when it reports none)
``world/optimal/...``, ``plots/u/...`` (see :mod:`omnisim.recording.optimal`) the time-optimal plan, if solved
====================================== =============== ======= ================================================

The recording's properties hold ``provenance`` (:mod:`omnisim.provenance`: omnisim, its git commit, MuJoCo,
NumPy, ..., the OS and the CPU that produced the run; a missing value as ``-``), beside its name.

Each ``plots/...`` entity also has a static ``SeriesLines`` (names, colours, widths): each line is named by its
symbol, the mode and its unit (``e3 physics [rad]``, ``u2 twin [m/s]``, ``θ̇ error [rad/s]``; :func:`series_name`).
``T_phys`` is the physics trace's length (it stops early if the run diverged; the twin always runs to the end).

The file is written by :func:`log_recording`, in this process or in the writer process
(:mod:`omnisim.recording.writer`, which also holds :func:`~omnisim.recording.writer.write_recording`).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from omnisim.core.rotation import yaw_quaternions_xyzw
from omnisim.core.trace import Trace
from omnisim.recording import style
from omnisim.recording.blueprint import blueprint
from omnisim.recording.columns import send_series, series_name, strip_array, time_index
from omnisim.recording.data import APPLICATION_ID, MODES, RecordingData
from omnisim.recording.geometry import (
    active_segments,
    capsule_base,
    outline_loop,
    outlines_at,
    snapshot_stride,
    tracking_errors,
    trail_rows,
    wheel_angles,
    wheel_transforms,
)
from omnisim.recording.optimal import log_optimal
from omnisim.recording.scans import log_scans
from omnisim.recording.scene import log_goal, log_scene


def log_recording(data: RecordingData, path: Path) -> None:
    """Log a run to a new recording saved at ``path``: flushed, finalised (footer) and fsync'ed when it returns."""
    import rerun as rr

    rec = rr.RecordingStream(APPLICATION_ID, recording_id=data.recording_id, make_default=False)
    if not rec.is_enabled():
        raise RuntimeError("recording: Rerun logging is disabled (is the environment variable RERUN=off?)")
    strict = rr.strict_mode()
    rr.set_strict_mode(True)  # a value Rerun cannot take is an error, not a warning and a silently missing entity
    rec.save(str(path), default_blueprint=blueprint(data))
    try:
        rec.send_recording_name(data.recording_name)  # what the viewer's list of recordings shows
        if data.provenance:  # the recording's properties name what produced it (omnisim.provenance)
            rec.send_property("provenance", rr.AnyValues(**{k: v or "-" for k, v in data.provenance.items()}))
        log_scene(rec, data)
        for vehicle in data.vehicles or (data,):  # several vehicles: each under its name
            tag = f"{vehicle.name}/" if data.vehicles else ""
            log_goal(rec, vehicle, f"world/{tag}goal")
            for mode in MODES:
                tr = vehicle.trace(mode)
                if tr is not None:
                    _log_mode(rec, vehicle, mode, tr, tag)
            _log_plots(rec, vehicle, tag)
        log_optimal(rec, data)
        rec.flush()
    finally:
        rec.disconnect()  # drops the file sink: the footer is written and the file closed
        rr.set_strict_mode(strict)
    with open(path, "rb") as fh:
        os.fsync(fh.fileno())


def _log_mode(rec: Any, data: RecordingData, mode: str, tr: Trace, tag: str = "") -> None:
    """The moving scene of one mode: the platform, its paths and its active constraints (``tag``: ``<vehicle>/``)."""
    import rerun as rr

    base = f"world/{tag}{mode}"
    z_sides = data.platform.rest_height
    q = tr.q
    trans = np.column_stack([q[:, :2], np.full(tr.n_samples, z_sides)])
    rec.send_columns(
        f"{base}/platform",
        indexes=time_index(tr.t),
        columns=rr.Transform3D.columns(translation=trans, quaternion=yaw_quaternions_xyzw(q[:, 2])),
    )
    rec.log(
        f"{base}/platform/outline",
        rr.LineStrips3D(
            [outline_loop(data.outline)], colors=[style.MODE_COLOR[mode]], radii=style.OUTLINE_RADIUS[mode]
        ),
        static=True,
    )
    if mode == data.body_mode:
        _log_platform(rec, data, f"{base}/platform", tr)

    path = np.column_stack([q[:, :2], np.full(tr.n_samples, style.PATH_Z)])
    path = path[np.isfinite(path).all(axis=1)]
    rec.log(
        f"{base}/path", rr.LineStrips3D([path], colors=[style.MODE_COLOR[mode]], radii=style.PATH_RADIUS), static=True
    )
    idx, points, lengths = trail_rows(q)
    strips = strip_array(points, lengths)
    rec.log(
        f"{base}/trail",
        rr.LineStrips3D.from_fields(colors=[style.MODE_COLOR[mode]], radii=style.TRAIL_RADIUS),
        static=True,
    )
    rec.send_columns(f"{base}/trail", indexes=time_index(tr.t[idx]), columns=rr.LineStrips3D.columns(strips=strips))

    segments, counts = active_segments(tr, tr.info.get("epsilon", data.epsilon), z_sides)  # type: ignore[arg-type]
    rec.log(
        f"{base}/constraints",
        rr.LineStrips3D.from_fields(colors=[style.CONSTRAINT_COLOR[mode]], radii=style.CONSTRAINT_RADIUS),
        static=True,
    )
    rec.send_columns(
        f"{base}/constraints",
        indexes=time_index(tr.t),
        columns=rr.LineStrips3D.columns(strips=segments).partition(counts),
    )

    _log_plan(rec, base, mode, tr, z_sides)
    log_scans(rec, base, tr, z_sides)
    if mode == data.body_mode:
        every = snapshot_stride(tr.t, style.SNAPSHOT_PERIOD)
        snaps = outlines_at(data.outline, q[::every][np.isfinite(q[::every]).all(axis=1)], style.SNAPSHOT_Z)
        rec.log(
            f"{base}/snapshots",
            rr.LineStrips3D(snaps, colors=[style.MODE_COLOR[mode]], radii=style.SNAPSHOT_RADIUS),
            static=True,
        )


def _log_plan(rec: Any, base: str, mode: str, tr: Trace, z: float) -> None:
    """A controller's planned paths (each from the time it was made) and its active sub-goal, if it had them."""
    import rerun as rr

    paths = tr.info.get("paths") or []
    if paths:
        pts = [np.asarray(p["points"], dtype=float).reshape(-1, 2) for p in paths]  # type: ignore[index]
        flat = np.concatenate([np.column_stack([p, np.full(p.shape[0], z)]) for p in pts])
        strips = strip_array(flat, np.array([p.shape[0] for p in pts]))
        rec.log(
            f"{base}/plan",
            rr.LineStrips3D.from_fields(colors=[style.PLAN_COLOR[mode]], radii=style.PLAN_RADIUS),
            static=True,
        )
        times = np.array([float(p["t"]) for p in paths])  # type: ignore[index]
        rec.send_columns(
            f"{base}/plan",
            indexes=time_index(times),
            columns=rr.LineStrips3D.columns(strips=strips).partition([1] * len(pts)),
        )
    sub = tr.extra.get("subgoal")
    if sub is not None:
        ok = np.isfinite(sub[:, :2]).all(axis=1)
        if np.any(ok):
            pos = np.column_stack([sub[ok, :2], np.full(int(ok.sum()), z)])
            rec.log(
                f"{base}/subgoal",
                rr.Points3D.from_fields(colors=[style.SUBGOAL_COLOR[mode]], radii=style.SUBGOAL_RADIUS),
                static=True,
            )
            columns = rr.Points3D.columns(positions=pos)
            rec.send_columns(f"{base}/subgoal", indexes=time_index(tr.t[ok]), columns=columns)


def diagnostics(tr: Trace) -> tuple[list[str], np.ndarray] | None:
    """The names and columns (T, k) of a trace's controller diagnostics, or None without any."""
    names = sorted(k for k in tr.extra if k.startswith("diag."))
    if not names:
        return None
    return [k.removeprefix("diag.") for k in names], np.column_stack([tr.extra[k] for k in names])


def _log_platform(rec: Any, data: RecordingData, base: str, tr: Trace) -> None:
    """The platform's geoms, static in their parts' frames, and the wheels turning."""
    import rerun as rr

    for part in data.platform.parts:
        where = base if part.parent is None else f"{base}/{part.name}"
        for batch in part.primitives:
            if batch.kind in ("box", "ellipsoid"):  # the same fields: half sizes along the part's axes
                kind = rr.Boxes3D if batch.kind == "box" else rr.Ellipsoids3D
                arch = kind(
                    half_sizes=batch.sizes,
                    centers=batch.centers,
                    quaternions=batch.quaternions,
                    colors=batch.colors,
                    fill_mode="solid",
                )
            elif batch.kind == "cylinder":
                arch = rr.Cylinders3D(
                    lengths=2.0 * batch.sizes[:, 1],
                    radii=batch.sizes[:, 0],
                    centers=batch.centers,
                    quaternions=batch.quaternions,
                    colors=batch.colors,
                    fill_mode="solid",
                )
            else:  # capsule
                arch = rr.Capsules3D(
                    lengths=2.0 * batch.sizes[:, 1],
                    radii=batch.sizes[:, 0],
                    translations=capsule_base(batch.centers, batch.quaternions, batch.sizes[:, 1]),
                    quaternions=batch.quaternions,
                    colors=batch.colors,
                )
            rec.log(f"{where}/{batch.kind}", arch, static=True)
        if part.mesh is not None:
            rec.log(
                f"{where}/mesh",
                rr.Mesh3D(
                    vertex_positions=part.mesh.positions,
                    vertex_normals=part.mesh.normals,
                    vertex_colors=part.mesh.colors,
                ),
                static=True,
            )
    wheels = data.platform.wheels
    if not wheels:
        return
    rim = tr.extra["wheel_speed"] if tr.mode == "physics" and "wheel_speed" in tr.extra else tr.u
    phi = wheel_angles(tr.t, np.nan_to_num(rim[:, : len(wheels)]) / data.wheel_radius)
    for i, part in enumerate(wheels):
        trans, quat = wheel_transforms(part, phi[:, i])
        rec.send_columns(
            f"{base}/{part.name}",
            indexes=time_index(tr.t),
            columns=rr.Transform3D.columns(translation=trans, quaternion=quat),
        )


#: The units of e = q - q_f, of the velocity error q̇ - J(q)u, per component.
E_UNITS = ("m", "m", "rad")
QDOT_UNITS = ("m/s", "m/s", "rad/s")


def _log_plots(rec: Any, data: RecordingData, tag: str = "") -> None:
    """The paper's curves on the ``sim_time`` timeline; every line named by symbol, mode and unit (``tag``:
    ``<vehicle>/``, after the kind)."""
    pre = f"{tag[:-1]}: " if tag else ""  # several vehicles: each line named by its vehicle too
    for mode in MODES:
        tr = data.trace(mode)
        if tr is None:
            continue
        width = style.SERIES_WIDTH[mode]
        color = [style.MODE_COLOR[mode]]
        e_names = [series_name(pre + f"e{i + 1}", mode, unit) for i, unit in enumerate(E_UNITS)]
        send_series(rec, f"plots/e/{tag}{mode}", tr.t, tr.e, e_names, style.E_COLORS[mode], width)
        n = tr.u.shape[1]
        u_names = [series_name(pre + f"u{i + 1}", mode, "m/s") for i in range(n)]
        send_series(rec, f"plots/u/{tag}{mode}", tr.t, tr.u, u_names, style.u_colors(n, mode), width)
        send_series(rec, f"plots/V/{tag}{mode}", tr.t, tr.V, [series_name(pre + "V_c", mode, None)], color, width)
        send_series(rec, f"plots/U/{tag}{mode}", tr.t, tr.U, [series_name(pre + "U", mode, None)], color, width)
        send_series(
            rec, f"plots/n_active/{tag}{mode}", tr.t, tr.n_active, [series_name(pre + "N'", mode, None)], color, width
        )
        if data.obstacles.size and np.isfinite(tr.clearance).any():
            names = [series_name(pre + "clearance", mode, "m")]
            send_series(rec, f"plots/clearance/{tag}{mode}", tr.t, tr.clearance, names, color, width)
        diag = diagnostics(tr)
        if diag is not None:
            names, values = diag
            colors = style.u_colors(len(names), mode)
            send_series(
                rec,
                f"plots/diagnostics/{tag}{mode}",
                tr.t,
                values,
                [series_name(pre + n, mode, None) for n in names],
                colors,
                width,
            )
        if mode == "physics" and "velocity_error" in tr.extra:
            send_series(
                rec,
                f"plots/velocity_error/{tag}physics",
                tr.t,
                tr.extra["velocity_error"],
                [
                    series_name(pre + f"{s} error", None, unit)
                    for s, unit in zip(("ẋ", "ẏ", "θ̇"), QDOT_UNITS, strict=True)
                ],
                style.E_COLORS["physics"],
                style.VELOCITY_ERROR_WIDTH,
            )
    ref = data.physics if data.physics is not None else data.twin
    if ref is not None:
        limits = np.column_stack([np.full(ref.n_samples, ref.u_max), np.full(ref.n_samples, -ref.u_max)])
        names = [series_name(pre + "+u_max", None, "m/s"), series_name(pre + "-u_max", None, "m/s")]
        send_series(rec, f"plots/u/{tag}limits", ref.t, limits, names, [style.LIMIT_COLOR] * 2, style.LIMIT_WIDTH)
    if data.physics is not None and data.tracked is not None:
        err = tracking_errors(data.physics, data.tracked)
        send_series(
            rec,
            f"plots/tracking{'/' + tag[:-1] if tag else ''}",
            data.physics.t[: err.shape[0]],
            err,
            [f"{pre}position error [m]", f"{pre}heading error [rad]"],
            list(style.TRACKING_COLORS),
            style.TRACKING_WIDTH,
        )
