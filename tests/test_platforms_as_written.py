"""Platforms as their authors wrote them, on physics: the measured body twist against W⁺u (check-model) for 3 to 6
omniwheels, mecanum wheels and unequal wheel distances; the Robot Soccer Kit with its own names; findings that say
why (locked rollers and what sets them, rigid wheels, a position servo); collision whatever the author's bits."""

from __future__ import annotations

import math
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from omnisim.core.vehicle import VehicleGeometry
from omnisim.core.wheels import mecanum_rows
from omnisim.physics.builder import write_vehicle
from omnisim.physics.fidelity import Motion, check_model
from omnisim.physics.mecanum import MecanumParams, mecanum_xml
from omnisim.physics.model import MODELS_DIR
from omnisim.physics.platform import load_platform
from omnisim.physics.platform_params import PlatformParams
from omnisim.physics.world import World

SOCCER_KIT = MODELS_DIR / "robot_soccer_kit" / "robot_soccer_kit.xml"
#: Short motions (settle 0.3 s, measure 0.3 s): a translation off the axes and a combined twist.
SHORT = {"settle": 0.3, "duration": 0.3}
TOLERANCE = 0.03


def _motions(scale: float, d: float) -> tuple[Motion, ...]:
    return (
        Motion("trans", (0.6 * scale, 0.3 * scale, 0.0)),
        Motion("arc", (0.4 * scale, -0.2 * scale, 0.3 * scale / d)),
    )


def _assert_twist_is_w_plus_u(report, geometry: VehicleGeometry) -> None:
    """The measured body twist equals W⁺u for the commanded rim speeds u, within the tolerance of check-model."""
    for r in report.results:
        predicted = geometry.body_jacobian @ np.asarray(r.rim_speeds)
        s = max(math.hypot(*predicted[:2]), geometry.d * abs(predicted[2]))
        err = np.abs(np.asarray(r.measured) - predicted) * np.array([1.0, 1.0, geometry.d]) / s
        assert np.all(err < TOLERANCE), f"{r.name}: measured {r.measured}, W⁺u {predicted.tolist()}"
        assert r.passed


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_omniwheel_platforms_move_as_w_plus_u(tmp_path: Path, n: int) -> None:
    path = tmp_path / f"omni{n}.xml"
    write_vehicle(PlatformParams(name=f"o{n}", n_wheels=n, d=0.6, wheel_radius=0.08), path)
    g = load_platform(path).geometry
    report = check_model(path, motions=_motions(0.8, g.d), **SHORT)
    _assert_twist_is_w_plus_u(report, g)
    if n == 3:  # three wheels always stand (a plane through three points), and both roller rows keep one touching
        assert all(r.off_floor == (0.0, 0.0, 0.0) for r in report.results)


def test_mecanum_platform_moves_as_w_plus_u(tmp_path: Path) -> None:
    p = MecanumParams(half_length=0.25, half_width=0.2, wheel_radius=0.06, name="mec", rollers=24)
    path = tmp_path / "mec.xml"
    path.write_text(mecanum_xml(p, "test"))
    g = load_platform(path).geometry
    assert g.wheels is not None
    np.testing.assert_allclose(g.wheel_matrix_body(), mecanum_rows(0.25, 0.2), atol=1e-5)  # read from the model
    report = check_model(path, motions=_motions(0.6, 0.45), **SHORT)
    _assert_twist_is_w_plus_u(report, g)


def test_unequal_wheel_distances_give_the_rate_w_predicts(tmp_path: Path) -> None:
    """omni3 with wheel 2 moved 10 % farther out: a pure spin's rim speeds from the per-wheel W turn the platform in
    place; the paper's W with the mean distance would predict a drift the measurement does not show."""
    text = (MODELS_DIR / "omni3.xml").read_text()
    old, new = '<body name="wheel2" pos="-0.5 0.866025404 0"', '<body name="wheel2" pos="-0.55 0.952627944 0"'
    moved = text.replace(old, new)
    assert moved != text
    path = tmp_path / "wider.xml"
    path.write_text(moved)
    g = load_platform(path).geometry
    assert g.wheels is not None
    dists = np.hypot(*g.wheel_positions.T)
    assert dists[1] == pytest.approx(1.1, abs=1e-6) and dists[0] == pytest.approx(1.0, abs=1e-6)
    report = check_model(path, motions=(Motion("spin", (0.0, 0.0, 0.8)), Motion("side", (0.0, 0.7, 0.0))), **SHORT)
    _assert_twist_is_w_plus_u(report, g)
    paper = VehicleGeometry(g.mounting_angles, g.d, g.wheel_radius, g.outline)
    spin = report.results[0]
    measured, u = np.asarray(spin.measured), np.asarray(spin.rim_speeds)
    wrong = math.hypot(*(paper.body_jacobian @ u - measured)[:2])  # the paper's model with the mean distance
    right = math.hypot(*(g.body_jacobian @ u - measured)[:2])
    assert wrong > 2 * TOLERANCE * g.d * 0.8 and wrong > 5 * right


def test_soccer_kit_loads_with_its_own_names() -> None:
    p = load_platform(SOCCER_KIT)
    names = dict(p.adaptation.aliases)
    assert names["body:chassis"] == "base" and names["joint:root"] == "base_freejoint"
    assert [names[f"actuator:wheel{i}"] for i in (1, 2, 3)] == ["wheel1_speed", "wheel2_speed", "wheel3_speed"]
    assert p.adaptation.held == ("kicker",) and p.adaptation.hull_outline
    assert p.adaptation.lift == pytest.approx(0.0175, abs=5e-4)  # the file puts the wheels 17.5 mm into the floor
    g = p.geometry
    assert g.n_wheels == 3 and np.allclose(np.hypot(*g.wheel_positions.T), 0.0572, atol=1e-4)
    assert np.allclose(g.wheel_radii, 0.0345, atol=2e-4) and all(w.roller_angle == 0.0 for w in g.wheels or ())
    kinds = {f.kind for f in p.findings}
    assert not [f for f in p.findings if f.severity == "error"]
    assert {"no_torque_limit", "origin_height"} <= kinds
    assert any("17.0 mm" in f.message for f in p.findings if f.kind == "origin_height")
    # the outline (hull of the rollers) encloses every wheel contact
    assert not set(range(3)) - set(g.enclosed(np.zeros(3), g.wheel_positions * 0.999))


def test_soccer_kit_moves_as_w_plus_u_and_holds_its_kicker() -> None:
    g = load_platform(SOCCER_KIT).geometry
    report = check_model(SOCCER_KIT, motions=_motions(0.2, g.d), **SHORT)
    _assert_twist_is_w_plus_u(report, g)
    world = World(SOCCER_KIT)
    kicker = world.model.actuator("kicker").id
    world.step(200)
    assert (
        world.data.ctrl[kicker] == 0.0
        and abs(world.data.qpos[world.model.jnt_qposadr[world.model.joint("kicker").id]]) < 1e-3
    )


def _variant(tmp_path: Path, name: str, old: str, new: str, *, regex: bool = False) -> Path:
    text = SOCCER_KIT.read_text()
    changed = re.sub(old, new, text) if regex else text.replace(old, new)
    assert changed != text
    path = tmp_path / f"{name}.xml"
    path.write_text(changed)
    return path


def test_locked_rollers_fail_check_model_and_say_what_holds_them(tmp_path: Path) -> None:
    locked = _variant(tmp_path, "locked", ' type="hinge" class="roller_free"', ' type="hinge"')  # as in the file
    report = check_model(locked, motions=(Motion("side", (0.0, 0.1, 0.0)),), **SHORT)
    assert not report.passed
    (problem,) = report.problems
    assert "rollers held: frictionloss 0.1 N·m" in problem and "default class 'robot_soccer_kit'" in problem
    assert "60 roller hinges" in problem and "wheel1_passive_1" in problem
    assert "problem: rollers held" in report.table()


def test_rigid_wheels_and_position_servos_are_named(tmp_path: Path) -> None:
    rigid = _variant(
        tmp_path, "rigid", r'\s*<joint name="wheel\d_passive_?\d+" type="hinge" class="roller_free"/>', "", regex=True
    )
    kinds = {(f.kind, f.severity) for f in load_platform(rigid).findings}
    assert ("no_rollers", "error") in kinds
    servo = _variant(
        tmp_path,
        "servo",
        '<velocity class="robot_soccer_kit" name="wheel1_speed" joint="wheel1_speed" kv="5.0"',
        '<position class="robot_soccer_kit" name="wheel1_speed" joint="wheel1_speed" kp="5.0"',
    )
    (found,) = [f for f in load_platform(servo).findings if f.kind == "position_servo"]
    assert found.severity == "error" and "wheel1_speed" in found.message and "kp = 5" in found.message


def test_floor_and_obstacles_touch_geoms_whatever_their_bits(tmp_path: Path) -> None:
    """Collision geoms with contype 1 / conaffinity 0 (a common choice) stand on the floor and meet obstacles; the
    platform's own geoms keep the author's bits among themselves (none of these collide with each other)."""
    odd = _variant(tmp_path, "odd", '<geom group="3"/>', '<geom group="3" contype="1" conaffinity="0"/>')
    from omnisim.core.obstacles import Circle

    world = World(odd, [Circle((0.3, 0.0), 0.05)])
    m = world.model
    floor, obstacle = m.geom("floor").id, m.geom("obstacle1").id
    rollers = [g for g in range(m.ngeom) if m.geom_contype[g] and g not in (floor, obstacle)]

    def collide(a: int, b: int) -> bool:
        return bool(m.geom_contype[a] & m.geom_conaffinity[b] or m.geom_contype[b] & m.geom_conaffinity[a])

    assert len(rollers) == 60 and all(collide(r, floor) and collide(r, obstacle) for r in rollers)
    assert not any(collide(a, b) for a in rollers for b in rollers)
    z0 = world.height()
    world.step(250)
    assert world.data.ncon > 0 and abs(world.height() - z0) < 2e-3  # standing, not falling through


def test_no_platform_is_one_line(tmp_path: Path) -> None:
    path = tmp_path / "box.xml"
    path.write_text('<mujoco><worldbody><body name="b"><freejoint/><geom size="0.1"/></body></worldbody></mujoco>')
    with pytest.raises(ValueError, match=r"no platform found: needs a free-jointed body with at least 3 hinges"):
        load_platform(path)
    assert mujoco.mj_versionString()


def test_the_shipped_mecanum_model_is_what_make_model_writes(tmp_path: Path) -> None:
    from omnisim.cli import main

    out = tmp_path / "mecanum4.xml"
    assert main(["make-model", "--type", "mecanum", "--d", "0.5", "--wheel-radius", "0.1", "-o", str(out), "-q"]) == 0
    assert out.read_text() == (MODELS_DIR / "mecanum4" / "mecanum4.xml").read_text(), (
        "models/mecanum4/mecanum4.xml is out of date: rerun the command in models/mecanum4/README.md"
    )


def test_check_model_scales_to_the_actuators_reach() -> None:
    """1 for the built-in models (their check-model motions are the standard ones); for the Soccer Kit half its rim
    reach ctrlrange × r over the fastest wheel of a 1 m/s translation (max |t_i · v| = 1 for three omniwheels)."""
    from omnisim.physics.fidelity import reach_scale

    assert reach_scale(World("omni3")) == 1.0 and reach_scale(World("omni4")) == 1.0
    kit = World(SOCCER_KIT)
    r = float(np.min(kit.geometry.wheel_radii))
    assert reach_scale(kit) == pytest.approx(0.5 * 16.0 * r, rel=1e-3)


SUMMIT = MODELS_DIR / "summit_xls" / "summit_xls.xml"


def test_summit_xls_mecanum_loads_as_its_author_wrote_it() -> None:
    """JunHeonYoon/mujoco_mecanum's Summit XL Steel: 4 wheels found by structure, their roller angle read from the
    author's roller axes (0.0435 along the axle, 0.0243 along the tangent: atan(0.0435 / 0.0243) = 60.8°), the
    author's contact bits (contype 1, conaffinity 0) kept among the platform's geoms, the floor touching them."""
    p = load_platform(SUMMIT)
    names = dict(p.adaptation.aliases)
    assert names["body:chassis"] == "base_footprint"
    assert [names[f"joint:wheel{i}"] for i in (1, 2, 3, 4)] == [
        f"{w}_wheel_rolling_joint" for w in ("front_right", "front_left", "back_right", "back_left")
    ]
    assert p.adaptation.hull_outline and p.adaptation.held == ()
    assert not [f for f in p.findings if f.severity == "error"]
    g = p.geometry
    assert g.wheels is not None
    np.testing.assert_allclose(np.abs(g.wheel_positions), [[0.2225, 0.2045]] * 4, atol=1e-9)
    gamma = math.atan2(0.0435, math.hypot(0.0235, 0.0062968))
    assert sorted(w.roller_angle for w in g.wheels) == pytest.approx([-gamma] * 2 + [gamma] * 2, abs=1e-6)
    # the mean of max over rollers of (c cos φ + R): spheres of R = 0.08 m on a ring of c = 0.0454 m, 12 per turn
    c = math.hypot(0.0438516, 0.01175)
    phi = np.linspace(-math.pi / 12, math.pi / 12, 2001)
    assert g.wheel_radii == pytest.approx([float(np.mean(c * np.cos(phi))) + 0.08] * 4, abs=1e-4)
    world = World(SUMMIT)
    m = world.model
    floor = m.geom("floor").id
    mine = [k for k in range(m.ngeom) if k != floor and (m.geom_contype[k] or m.geom_conaffinity[k])]
    assert len(mine) == 1 + 4 * 13 and all(m.geom_contype[k] == 1 for k in mine)
    assert all(m.geom_contype[floor] & m.geom_conaffinity[k] for k in mine)
    assert not any(m.geom_contype[a] & m.geom_conaffinity[b] for a in mine for b in mine)


def test_summit_xls_mecanum_moves_as_w_plus_u() -> None:
    """The measured body twist against W⁺u on physics, for a translation off the axes and a combined twist within
    the wheels' 10 N·m (check-model raises on any MuJoCo warning or a non-finite state)."""
    g = load_platform(SUMMIT).geometry
    report = check_model(SUMMIT, motions=_motions(0.4, g.d), **SHORT)
    _assert_twist_is_w_plus_u(report, g)


def test_summit_xls_arc_that_fails_rocks_on_three_wheels() -> None:
    """check-model's failing motion on this model (arc right) and why: its rolling radius ripples by 1.5 mm (sphere
    rollers on a ring), more than the contacts sink, so the rigid chassis stands on three wheels; the report gives
    each wheel's share of the samples off the floor and the table names them with the author's joint names."""
    from omnisim.physics.fidelity import reach_scale, standard_motions

    world = World(SUMMIT)
    (arc,) = [m for m in standard_motions(world.geometry, reach_scale(world)) if m.name == "arc right"]
    report = check_model(SUMMIT, motions=(arc,))
    (r,) = report.results
    assert not r.passed and max(r.off_floor) > 0.1 and min(r.off_floor) < 0.01
    worst = ("front_right", "front_left", "back_right", "back_left")[int(np.argmax(r.off_floor))]
    assert "arc right: wheels off the floor (share of the samples): " in report.table()
    assert f"{worst}_wheel_rolling_joint {100 * max(r.off_floor):.0f}%" in report.table()


def test_summit_xls_rollers_as_published_are_named_held(tmp_path: Path) -> None:
    """The author's roller damping (0.1 N·m·s/rad on each of the 48 roller hinges) is found and named."""
    text = SUMMIT.read_text()
    damped = text.replace('damping="0" limited', 'damping="0.1" limited')
    assert damped.count('damping="0.1"') == 48
    path = tmp_path / "damped.xml"
    path.write_text(damped)
    (held,) = [f for f in load_platform(path).findings if f.kind == "rollers_held"]
    assert held.severity == "error" and "damping 0.1 N·m·s/rad (set on the joint) on 48 roller hinges" in held.message
    assert "front_right_slipping_0_joint" in held.message


@pytest.mark.parametrize("name", ["summit-xls-free", "summit-xls-cluttered"])
def test_summit_xls_reaches_the_goal_with_laws_7_and_11(name: str) -> None:
    """Law (7) in free space and law (11) among three circles, physics beside the twin: both reach the goal, V never
    rises, neither touches an obstacle, and no wheel is commanded beyond u_max."""
    import omnisim

    result = omnisim.run_scenario(f"examples/{name}", mode="both")
    for mode in ("physics", "kinematic"):
        block = result.metrics[mode]
        assert block["reached_goal"] and block["lyapunov_monotone"] and not block["collided"], (mode, block)
        assert block["max_abs_u"] <= block["u_max"] + 1e-9
        if name.endswith("cluttered"):
            assert block["min_clearance"] > 0.0 and block["max_active_constraints"] > 0
