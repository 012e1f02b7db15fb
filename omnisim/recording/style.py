"""How a recording looks: colours (RGB(A) bytes), heights and sizes [m], line widths, sampling of the drawings."""

from __future__ import annotations

# --- heights [m] ---------------------------------------------------------------------------------------------------
#: Height obstacles are drawn at [m] (the simulated cylinders are taller; only their footprint matters).
OBSTACLE_HEIGHT = 0.5
#: Height of the safety-zone discs [m].
ZONE_HEIGHT = 0.02
#: Height of the trajectories above the floor [m].
PATH_Z = 0.01
#: Height of the outline snapshots of the top view [m] (just above the paths).
SNAPSHOT_Z = PATH_Z + 0.005
#: The floor slab: its centre's height and half thickness [m] (its top just under z = 0).
FLOOR_Z = -0.011
FLOOR_HALF_THICKNESS = 0.01
#: Margin of the floor around everything drawn [m].
FLOOR_MARGIN = 1.5

# --- sampling ------------------------------------------------------------------------------------------------------
#: About this many rows in a trail (one every few samples).
TRAIL_ROWS = 250
#: Period of the outline snapshots of the top view [s].
SNAPSHOT_PERIOD = 1.0

# --- line radii [m] ------------------------------------------------------------------------------------------------
OUTLINE_RADIUS = {"physics": 0.01, "twin": 0.02, "optimal": 0.015}
PATH_RADIUS = 0.015
TRAIL_RADIUS = 0.04
CONSTRAINT_RADIUS = 0.05
SNAPSHOT_RADIUS = 0.012
GOAL_RADIUS = 0.03
#: A controller's planned path and its active sub-goal [m].
PLAN_RADIUS = 0.02
SUBGOAL_RADIUS = 0.12
#: Length of the goal heading arrow, relative to the platform's reach (its farthest outline vertex) [-].
HEADING_LENGTH = 0.8

# --- colours, RGB(A) bytes -----------------------------------------------------------------------------------------
OBSTACLE_COLOR = (150, 95, 65)
ZONE_COLOR = (255, 70, 55, 55)
FLOOR_COLOR = (42, 46, 54)
MODE_COLOR = {"physics": (255, 145, 40), "twin": (90, 200, 255)}  # paths, outlines, curves
GOAL_COLOR = (90, 225, 110)
CONSTRAINT_COLOR = {"physics": (255, 235, 70), "twin": (235, 100, 255)}
PLAN_COLOR = {"physics": (120, 255, 200), "twin": (120, 170, 255)}
SUBGOAL_COLOR = {"physics": (120, 255, 200), "twin": (120, 170, 255)}
#: The time-optimal plan: its path, its outline and its rim speeds' curves.
OPTIMAL_COLOR = (240, 240, 240)
E_COLORS = {
    "physics": ((240, 80, 80), (90, 210, 90), (90, 150, 255)),
    "twin": ((255, 170, 170), (170, 240, 170), (170, 200, 255)),
}
U_COLORS = ((255, 160, 60), (190, 110, 255), (60, 210, 200), (240, 220, 80), (255, 110, 170), (150, 200, 90))
LIMIT_COLOR = (150, 150, 150)
TRACKING_COLORS = ((255, 145, 40), (200, 120, 255))  # position, heading
BACKGROUND = [18, 20, 24]
GRID_COLOR = [255, 255, 255, 40]

# --- time-series line widths [ui points] ---------------------------------------------------------------------------
SERIES_WIDTH = {"physics": 2.0, "twin": 1.2, "optimal": 1.0}
LIMIT_WIDTH = 1.0
TRACKING_WIDTH = 2.0
VELOCITY_ERROR_WIDTH = 1.5


def u_colors(n: int, mode: str) -> list[tuple[int, ...]]:
    """The colours of u_1 .. u_n: the palette in turn, lightened towards white for the twin, darkened for the
    time-optimal plan."""
    colors = [U_COLORS[i % len(U_COLORS)] for i in range(n)]
    if mode == "twin":
        colors = [tuple(int(0.55 * c + 0.45 * 255) for c in col) for col in colors]
    elif mode == "optimal":
        colors = [tuple(int(0.6 * c) for c in col) for col in colors]
    return colors
