"""The World: start pose, continuous heading, reset, contacts with obstacles, warnings, zones."""

from __future__ import annotations

import math

import numpy as np
import pytest

from omnisim.core.obstacles import Circle
from omnisim.core.rotation import yaw_of
from omnisim.errors import ParameterError
from omnisim.physics.world import World


def test_start_pose_and_heading_beyond_pi():
    world = World("omni3", q0=(2.0, -1.0, 7.0))
    np.testing.assert_allclose(world.pose(), [2.0, -1.0, 7.0], atol=1e-9)
    world.step(50)
    np.testing.assert_allclose(world.pose(), [2.0, -1.0, 7.0], atol=1e-5)  # at rest, it stays


def test_heading_is_unwrapped_across_turns_and_reset():
    """docs/paper.md, erratum 4: θ ∈ ℝ; two full turns give θ0 + 4π, not a value in (-π, π]."""
    world = World("omni3", q0=(0.0, 0.0, 3.0))
    g = world.geometry
    world.set_rim_speeds(g.wheel_matrix_body() @ np.array([0.0, 0.0, 1.4]))
    thetas, rates = [], []
    for _ in range(1000):  # 10 s at 100 Hz
        world.step(5)
        thetas.append(world.pose()[2])
        rates.append(world.pose_rate()[2])
    thetas = np.array(thetas)
    assert np.all(np.diff(thetas) > 0)  # no 2π jumps
    assert thetas[-1] - 3.0 > 4 * math.pi  # more than two turns
    assert np.mean(rates[100:]) == pytest.approx(1.4, rel=0.01)
    # the heading is consistent with the quaternion
    assert math.remainder(thetas[-1] - yaw_of(world.data.qpos[3:7]), 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    world.reset()
    np.testing.assert_allclose(world.pose(), [0.0, 0.0, 3.0], atol=1e-9)
    assert world.time == 0.0 and np.all(world.data.ctrl == 0)


def test_pose_rate_is_world_frame():
    world = World("omni4", q0=(0.0, 0.0, math.pi / 2))
    g = world.geometry
    world.set_rim_speeds(g.wheel_matrix_body() @ np.array([0.5, 0.0, 0.0]))  # body +x = world +y here
    world.step(500)
    np.testing.assert_allclose(world.pose_rate(), [0.0, 0.5, 0.0], atol=5e-3)
    # read in one go (the physics loop's), the same pose and rate as read apart
    world.set_rim_speeds(g.wheel_matrix_body() @ np.array([0.2, -0.3, 1.1]))
    for _ in range(20):
        world.step(7)
        expected_rate = world.pose_rate()
        pose, rate = world.pose_and_rate()
        np.testing.assert_array_equal(rate, expected_rate)
        np.testing.assert_array_equal(pose[:2], world.root_qpos[:2])
    assert pose[2] == world.pose()[2] and pose[2] > math.pi / 2 + 0.1  # unwrapped alike, turning


def test_contact_with_an_obstacle_is_reported():
    """Driving at 0.5 m/s into a cylinder: the first contact seen (checked every 10 ms) is a roller of the leading
    wheel 1 (mounting angle 0, facing +x) on the cylinder's surface, at most one period's travel (5 mm) deep."""
    center, radius = (2.0, 0.0), 0.5
    world = World("omni3", [Circle(center, radius)], epsilon=0.5)
    assert not world.obstacle_contact() and world.obstacle_contact().depth == 0.0
    world.set_rim_speeds(world.geometry.wheel_matrix_body() @ np.array([0.5, 0.0, 0.0]))
    hit = None
    for _ in range(400):  # 4 s: wheel 1 at x = 1 + 0.1 reaches the cylinder at x = 1.5 within about 1 s
        world.step(5)
        contact = world.obstacle_contact()
        if contact:
            hit = contact
            break
    assert hit is not None and hit.contact
    assert 0.0 < hit.depth <= 0.5 * 0.01  # penetrating (MuJoCo's margin is 0), by less than one period's travel
    m, d = world.model, world.data
    ob = int(world.obstacle_geoms[0])
    touching = [c for c in d.contact[: d.ncon] if ob in (c.geom1, c.geom2)]
    assert touching and max(-c.dist for c in touching) == pytest.approx(hit.depth, abs=1e-12)
    for c in touching:
        other = m.geom(int(c.geom2 if c.geom1 == ob else c.geom1)).name
        assert other.startswith("wheel1_roller_"), other
        assert math.hypot(c.pos[0] - center[0], c.pos[1] - center[1]) == pytest.approx(radius, abs=hit.depth)
    assert world.pose()[0] < 0.6


def test_obstacles_and_zones():
    world = World("omni3", [Circle((5.0, 1.0), 0.7), Circle((-5.0, 0.0), 0.2)], epsilon=1.0)
    m = world.model
    assert len(world.obstacle_geoms) == 2 and len(world.zone_geoms) == 2
    zone = m.geom("obstacle1_zone")
    assert zone.size[0] == pytest.approx(1.7) and zone.contype[0] == 0 and zone.conaffinity[0] == 0
    ob = m.geom("obstacle1")
    assert ob.size[0] == pytest.approx(0.7) and ob.size[1] == pytest.approx(1.7)  # half-height r + 1 m
    assert m.body("obstacle2").pos[0] == pytest.approx(-5.0)
    assert len(World("omni3", [Circle((5.0, 1.0), 0.7)]).zone_geoms) == 0


def test_warnings_are_counted_and_bad_arguments_rejected(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo appends its warnings to ./MUJOCO_LOG.TXT
    world = World("omni3")
    w = world.warnings()
    assert "mjWARN_BADQACC" in w and all(v == 0 for v in w.values())
    world.data.qvel[0] = math.nan
    world.step(1)
    assert world.warnings()["mjWARN_BADQVEL"] > 0
    with pytest.raises(ParameterError, match="q0"):
        World("omni3", q0=(0.0, math.nan, 0.0))
    with pytest.raises(ParameterError, match="timestep"):
        World("omni3", timestep=0.0)
    with pytest.raises(ParameterError, match="Circle"):
        World("omni3", [(1.0, 2.0)])  # not a Circle


def test_set_rim_speeds_converts_with_the_rolling_radius():
    world = World("omni4", timestep=0.001)
    assert world.model.opt.timestep == 0.001
    world.set_rim_speeds([0.1, -0.2, 0.3, 1.5])
    np.testing.assert_allclose(
        world.data.ctrl[world.wheel_actuators], np.array([0.1, -0.2, 0.3, 1.5]) / world.geometry.wheel_radius
    )
