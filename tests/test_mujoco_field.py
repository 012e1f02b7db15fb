"""The MuJoCo obstacle field against the analytic CircleField: distances, gradients, ordering, reach, sign."""

from __future__ import annotations

import math

import numpy as np
import pytest

from omnisim.core.obstacles import Circle, CircleField, ObstacleField
from omnisim.errors import ParameterError
from omnisim.physics.field import MujocoObstacleField
from omnisim.physics.world import World

OBSTACLES = (Circle((3.0, 1.0), 1.0), Circle((-2.0, 2.5), 0.5), Circle((0.5, -3.0), 1.5))
REACH = 1.0


def _fields(name: str, obstacles=OBSTACLES, reach=REACH):
    world = World(name, obstacles, epsilon=reach, q0=(0.0, 0.0, 0.3))
    return world, MujocoObstacleField(world, reach=reach), CircleField(world.geometry, obstacles, reach=reach)


@pytest.mark.parametrize("name", ["omni3", "omni4"])
def test_agrees_with_the_analytic_field_on_random_poses(name):
    world, mj, exact = _fields(name)
    assert isinstance(mj, ObstacleField)
    assert mj.n_constraints == exact.n_constraints == world.geometry.n_sides * len(OBSTACLES)
    rng = np.random.default_rng(7)
    active = penetrating = 0
    worst_d = worst_g = 0.0
    radii = np.repeat([c.radius for c in OBSTACLES], world.geometry.n_sides)
    for _ in range(1500):
        q = np.array([rng.uniform(-4.0, 5.0), rng.uniform(-5.0, 4.0), rng.uniform(-4 * math.pi, 4 * math.pi)])
        a, b = mj.evaluate(q), exact.evaluate(q)
        fa, fb = np.isfinite(a.distance), np.isfinite(b.distance)
        edge = np.abs(np.where(fb, b.distance, a.distance) - REACH) < 1e-6
        assert np.array_equal(fa | edge, fb | edge), (q, a.distance, b.distance)
        assert np.all(a.gradient[~fa] == 0) and np.all(np.isnan(a.platform_point[~fa]))
        both = fa & fb
        # a side within 0.1 m of an obstacle's axis has an ill-defined normal in both fields: leave those out
        ok = both & (b.distance > -(radii - 0.1))
        active += int(ok.sum())
        penetrating += int((ok & (b.distance < 0)).sum())
        if ok.any():
            worst_d = max(worst_d, float(np.max(np.abs(a.distance[ok] - b.distance[ok]))))
            worst_g = max(worst_g, float(np.max(np.abs(a.gradient[ok] - b.gradient[ok]))))
            np.testing.assert_allclose(a.obstacle_point[ok], b.obstacle_point[ok], atol=1e-3)
            np.testing.assert_allclose(a.platform_point[ok], b.platform_point[ok], atol=2e-3)
    assert active > 1000 and penetrating > 300
    h = float(np.max(world.side_radius))
    assert worst_d <= 1e-6 < h + 1e-6, worst_d  # the capsule radius is added back: the segment's distance
    assert worst_g <= 1e-3, worst_g


def test_penetration_is_negative_and_its_gradient_points_out():
    _, mj, exact = _fields("omni3", obstacles=(Circle((0.0, 0.0), 0.4),))
    # side 2 of omni3 runs along x = -0.5 at heading 0; the circle of radius 0.4 at (-0.3, 0) overlaps it by 0.2
    q = np.array([0.3, 0.0, 0.0])
    a, b = mj.evaluate(q), exact.evaluate(q)
    assert a.distance[1] == pytest.approx(-0.2, abs=1e-6) and b.distance[1] == pytest.approx(-0.2, abs=1e-9)
    # the side lies on the far side (-x) of the obstacle's centre: moving in -x gets it out
    np.testing.assert_allclose(a.gradient[1], [-1.0, 0.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(a.gradient[1], b.gradient[1], atol=1e-6)
    np.testing.assert_allclose(a.platform_point[1], [-0.2, 0.0], atol=1e-4)


def test_order_is_obstacle_major_and_far_pairs_are_inactive():
    obstacles = (Circle((-5.0, 0.0), 0.3), Circle((-1.0, 0.0), 0.3))
    world, mj, _ = _fields("omni3", obstacles=obstacles, reach=0.5)
    c = mj.evaluate(np.array([0.0, 0.0, 0.0]))
    # obstacle 2 (k = 1) is 0.2 m from side 2 (i = 1) only: j = 1 * 3 + 1 = 4; obstacle 1 is out of reach
    assert np.isfinite(c.distance).tolist() == [False, False, False, False, True, False]
    assert c.distance[4] == pytest.approx(0.2, abs=1e-6)
    assert np.all(c.gradient[[0, 1, 2, 3, 5]] == 0)
    assert np.all(np.isnan(c.platform_point[[0, 1, 2, 3, 5]])) and np.all(np.isnan(c.obstacle_point[[0, 1, 2]]))
    np.testing.assert_allclose(c.gradient[4], [1.0, 0.0, 0.0], atol=1e-9)
    far = mj.evaluate(np.array([40.0, 40.0, 1.0]))
    assert np.all(np.isinf(far.distance)) and far.min_distance() == math.inf
    # the arrays handed to controllers are read-only, the shared "nothing in reach" value too
    for value in (c, far):
        for arr in (value.distance, value.gradient, value.platform_point, value.obstacle_point):
            with pytest.raises(ValueError, match="read-only"):
                arr[0] = 0.0
    assert mj.evaluate(np.array([30.0, 30.0, 0.0])).distance[0] == math.inf
    with pytest.raises(ParameterError, match="reach"):
        MujocoObstacleField(world, reach=0.0)


def test_empty_world_has_no_constraints():
    world = World("omni3")
    c = MujocoObstacleField(world, reach=1.0).evaluate(world.pose())
    assert c.n == 0


def test_live_state_is_measured_without_touching_the_world():
    """At the simulated pose the field measures the simulated chassis (tilt and height included)."""
    obstacles = (Circle((2.3, 0.0), 0.5),)
    world, mj, exact = _fields("omni3", obstacles=obstacles)
    g = world.geometry
    world.set_rim_speeds(g.wheel_matrix_body() @ np.array([0.8, 0.0, 0.0]))
    world.step(500)  # one second towards the obstacle
    xpos = world.data.geom_xpos.copy()
    q = world.pose()
    live = mj.evaluate(q)
    np.testing.assert_array_equal(world.data.geom_xpos, xpos)  # the world's data is left as it was
    ref = exact.evaluate(q)
    fin = np.isfinite(ref.distance)
    assert fin.any()
    np.testing.assert_allclose(live.distance[fin], ref.distance[fin], atol=1e-4)
    np.testing.assert_allclose(live.gradient[fin], ref.gradient[fin], atol=1e-3)
    # a different pose is placed upright at rest instead: exact agreement again
    q2 = q + np.array([0.01, 0.0, 0.0])
    np.testing.assert_allclose(mj.evaluate(q2).distance[fin], exact.evaluate(q2).distance[fin], atol=1e-6)
