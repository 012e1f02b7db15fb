"""The time-optimal plan in a recording: its path on the floor, its outline moving along it, its rim speeds.

======================================= =============== ======= ===============================================
entity path                             archetype       rows    what
======================================= =============== ======= ===============================================
``world/optimal/path``                  LineStrips3D    static  the plan's (x, y) at its mesh nodes, on the floor
``world/optimal/platform``              Transform3D     N + 1   the chassis frame along the plan (at rest at the
                                                                goal after T*)
``world/optimal/platform/outline``      LineStrips3D    static  the outline polygon
``plots/u/optimal``                     Scalars         N + 1   u_1 .. u_n [m/s] of the plan (``u1 optimal
                                                                [m/s]``), u[k] at its node t_k
======================================= =============== ======= ===============================================

Rows are on ``sim_time`` at the plan's own mesh-node times (0 to T*), beside the runs' samples: the plan's controls
share the view of the runs' controls. Logged only when the plan was solved (``omnisim run --optimal``,
``controller.reference: optimal``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from omnisim.core.rotation import yaw_quaternions_xyzw
from omnisim.recording import style
from omnisim.recording.columns import send_series, series_name, time_index
from omnisim.recording.data import RecordingData
from omnisim.recording.geometry import outline_loop

MODE = "optimal"


def log_optimal(rec: Any, data: RecordingData) -> None:
    """Log the run's time-optimal plan, if it has one (see the module docstring)."""
    plan = data.optimal
    if plan is None:
        return
    import rerun as rr

    z = data.platform.rest_height
    n_nodes = plan.t.shape[0]
    path = np.column_stack([plan.q[:, :2], np.full(n_nodes, style.PATH_Z)])
    rec.log(
        f"world/{MODE}/path",
        rr.LineStrips3D(
            [path], colors=[style.OPTIMAL_COLOR], radii=style.PATH_RADIUS, labels=[f"T* = {plan.time:.3f} s"]
        ),
        static=True,
    )
    trans = np.column_stack([plan.q[:, :2], np.full(n_nodes, z)])
    rec.send_columns(
        f"world/{MODE}/platform",
        indexes=time_index(plan.t),
        columns=rr.Transform3D.columns(translation=trans, quaternion=yaw_quaternions_xyzw(plan.q[:, 2])),
    )
    rec.log(
        f"world/{MODE}/platform/outline",
        rr.LineStrips3D([outline_loop(data.outline)], colors=[style.OPTIMAL_COLOR], radii=style.OUTLINE_RADIUS[MODE]),
        static=True,
    )
    n = plan.u.shape[1]
    names = [series_name(f"u{i + 1}", MODE, "m/s") for i in range(n)]
    send_series(rec, f"plots/u/{MODE}", plan.t, plan.u, names, style.u_colors(n, MODE), style.SERIES_WIDTH[MODE])
