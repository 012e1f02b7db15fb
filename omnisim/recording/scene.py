"""The static scene of a recording: the floor, the obstacles and their zones (their centres over time when they
move), and each vehicle's goal (the outline at the goal pose, the goal heading). See :mod:`omnisim.recording.log`
for the entity paths.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from omnisim.recording import style
from omnisim.recording.columns import time_index
from omnisim.recording.data import RecordingData
from omnisim.recording.geometry import outlines_at, reach, scene_bounds


def log_scene(rec: Any, data: RecordingData) -> None:
    import rerun as rr

    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    lo, hi = scene_bounds(data)
    rec.log(
        "world/floor",
        rr.Boxes3D(
            centers=[[(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, style.FLOOR_Z]],
            half_sizes=[[(hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2, style.FLOOR_HALF_THICKNESS]],
            colors=[style.FLOOR_COLOR],
            fill_mode="solid",
        ),
        static=True,
    )
    if data.obstacles.size:
        k = data.obstacles.shape[0]
        moving = data.motion_centers is not None
        centers = np.column_stack([data.obstacles[:, :2], np.full(k, style.OBSTACLE_HEIGHT / 2)])
        cylinders = rr.Cylinders3D.from_fields if moving else rr.Cylinders3D  # moving: the centres over time below
        rec.log(
            "world/obstacles",
            cylinders(
                lengths=np.full(k, style.OBSTACLE_HEIGHT),
                radii=data.obstacles[:, 2],
                **({} if moving else {"centers": centers}),
                colors=[style.OBSTACLE_COLOR],
                fill_mode="solid",
                labels=[f"obstacle{i + 1}" for i in range(k)],
                show_labels=False,
            ),
            static=True,
        )
        if data.epsilon:
            zone_centers = np.column_stack([data.obstacles[:, :2], np.full(k, style.ZONE_HEIGHT / 2)])
            rec.log(
                "world/zones",
                cylinders(
                    lengths=np.full(k, style.ZONE_HEIGHT),
                    radii=data.obstacles[:, 2] + data.epsilon,
                    **({} if moving else {"centers": zone_centers}),
                    colors=[style.ZONE_COLOR],
                    fill_mode="solid",
                    labels=[f"obstacle{i + 1}_zone (ε = {data.epsilon:g} m)" for i in range(k)],
                    show_labels=False,
                ),
                static=True,
            )
        if moving:
            _log_motion(rec, data)


def log_goal(rec: Any, data: RecordingData, path: str) -> None:
    """The platform's outline at its goal pose, and the goal heading."""
    import rerun as rr

    z_sides = data.platform.rest_height
    goal_loop = outlines_at(data.outline, data.goal[None], z_sides)[0]
    rec.log(
        path,
        rr.LineStrips3D([goal_loop], colors=[style.GOAL_COLOR], radii=style.GOAL_RADIUS, labels=["goal"]),
        static=True,
    )
    heading = style.HEADING_LENGTH * reach(data.outline)
    rec.log(
        f"{path}/heading",
        rr.Arrows3D(
            origins=[[data.goal[0], data.goal[1], z_sides]],
            vectors=[[heading * math.cos(data.goal[2]), heading * math.sin(data.goal[2]), 0.0]],
            colors=[style.GOAL_COLOR],
            radii=style.GOAL_RADIUS,
        ),
        static=True,
    )


def _log_motion(rec: Any, data: RecordingData) -> None:
    """Moving obstacles: every obstacle's cylinder (and zone) centre at each instant."""
    import rerun as rr

    assert data.motion_t is not None and data.motion_centers is not None
    t, xy = data.motion_t, data.motion_centers
    n, k = xy.shape[0], xy.shape[1]
    flat = xy.reshape(-1, 2)
    for path, z in (("world/obstacles", style.OBSTACLE_HEIGHT / 2), ("world/zones", style.ZONE_HEIGHT / 2)):
        if path == "world/zones" and not data.epsilon:
            continue
        centers = np.column_stack([flat, np.full(flat.shape[0], z)])
        rec.send_columns(
            path, indexes=time_index(t), columns=rr.Cylinders3D.columns(centers=centers).partition([k] * n)
        )
