"""The named elements of a platform model: what omnisim relies on, checked once, and their ids.

The names omnisim relies on (see ``models/README.md``):

- body ``chassis`` with the free joint ``root``; its frame origin is the platform centre;
- bodies ``wheel1`` .. ``wheelN`` with hinge joints and velocity actuators of the same names, and a site
  ``wheel{i}_center`` at each wheel centre; the rollers are the colliding geoms in each wheel's subtree;
- geoms ``side1`` .. ``sideM``, the platform's sides for the distance queries (side i from vertex i to i+1);
- sensors ``chassis_pos``, ``chassis_quat``, ``chassis_linvel``, ``chassis_angvel`` and ``wheel{i}_vel``.

:func:`validate_model` checks them all and returns their ids as :class:`Elements`; the rest of omnisim reads the
model through those ids, never by name again.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import mujoco

from omnisim.errors import ModelError
from omnisim.physics.subtree import subtree_bodies

_CHASSIS_SENSORS = ("chassis_pos", "chassis_quat", "chassis_linvel", "chassis_angvel")


@dataclass(frozen=True)
class Elements:
    """The ids of the named elements of a valid platform model.

    Attributes:
        chassis: body ``chassis``; root: its free joint ``root``.
        wheel_bodies, wheel_joints, wheel_actuators, wheel_sites: ``wheel1..N`` (bodies, hinges, velocity
            actuators) and the sites ``wheel{i}_center``.
        rollers: per wheel, the colliding geoms of its subtree.
        side_geoms: ``side1..M``.
    """

    chassis: int
    root: int
    wheel_bodies: tuple[int, ...]
    wheel_joints: tuple[int, ...]
    wheel_actuators: tuple[int, ...]
    wheel_sites: tuple[int, ...]
    rollers: tuple[tuple[int, ...], ...]
    side_geoms: tuple[int, ...]


def name_id(model: mujoco.MjModel, obj: mujoco.mjtObj, name: str) -> int:
    """The id of the element ``name`` of kind ``obj``, or -1."""
    return mujoco.mj_name2id(model, obj, name)


def count_wheels(model: mujoco.MjModel, prefix: str = "") -> int:
    """N: the number of consecutive bodies ``wheel1``, ``wheel2``, ... in the model (their names after ``prefix``)."""
    n = 0
    while name_id(model, mujoco.mjtObj.mjOBJ_BODY, f"{prefix}wheel{n + 1}") >= 0:
        n += 1
    return n


def count_sides(model: mujoco.MjModel, prefix: str = "") -> int:
    """M: the number of consecutive geoms ``side1``, ``side2``, ... in the model (their names after ``prefix``)."""
    n = 0
    while name_id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{prefix}side{n + 1}") >= 0:
        n += 1
    return n


def validate_model(model: mujoco.MjModel, label: str, prefix: str = "") -> Elements:
    """Check that a compiled platform has every named element omnisim needs; their ids.

    ``prefix``: the platform's elements are named ``<prefix><name>`` (one vehicle of several in one model,
    attached with that prefix: :mod:`omnisim.physics.fleet_world`).

    Raises:
        ModelError: naming the model and every missing or wrong element.
    """
    problems: list[str] = []

    def _id(kind: mujoco.mjtObj, name: str) -> int:
        return name_id(model, kind, prefix + name)

    obj = mujoco.mjtObj
    chassis = _id(obj.mjOBJ_BODY, "chassis")
    if chassis < 0:
        problems.append("body 'chassis'")
    root = _id(obj.mjOBJ_JOINT, "root")
    if root < 0:
        problems.append("free joint 'root'")
    elif model.jnt_type[root] != mujoco.mjtJoint.mjJNT_FREE or model.jnt_bodyid[root] != chassis:
        problems.append("joint 'root' must be the free joint of body 'chassis'")
    n = count_wheels(model, prefix)
    numbered = sorted(
        int(nm[len(prefix) + 5 :])
        for nm in (mujoco.mj_id2name(model, obj.mjOBJ_BODY, b) or "" for b in range(model.nbody))
        if nm.startswith(prefix) and re.fullmatch(r"wheel[1-9][0-9]*", nm[len(prefix) :])
    )
    if n < 3 or (numbered and numbered[-1] != n):
        found = ", ".join(f"wheel{i}" for i in numbered) or "none"
        wanted = max(3, numbered[-1] if numbered else 3)
        gaps = [f"'wheel{i}'" for i in range(1, wanted + 1) if i not in numbered]
        problems.append(
            f"wheel bodies {', '.join(gaps)} (needs wheel1..wheelN, N >= 3, numbered without gaps; found: {found})"
        )
    for i in range(1, n + 1):
        name = f"wheel{i}"
        j = _id(obj.mjOBJ_JOINT, name)
        if j < 0:
            problems.append(f"hinge joint '{name}'")
        elif model.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE or model.jnt_bodyid[j] != _id(obj.mjOBJ_BODY, name):
            problems.append(f"joint '{name}' must be a hinge of body '{name}'")
        a = _id(obj.mjOBJ_ACTUATOR, name)
        if a < 0:
            problems.append(f"velocity actuator '{name}'")
        elif (
            model.actuator_trntype[a] != mujoco.mjtTrn.mjTRN_JOINT
            or model.actuator_trnid[a, 0] != j
            or model.actuator_biastype[a] != mujoco.mjtBias.mjBIAS_AFFINE
            or model.actuator_dyntype[a] != mujoco.mjtDyn.mjDYN_NONE
            or model.actuator_gear[a, 0] != 1.0
        ):
            problems.append(f"actuator '{name}' must be a velocity actuator on joint '{name}' with gear 1")
        if _id(obj.mjOBJ_SITE, f"{name}_center") < 0:
            problems.append(f"site '{name}_center'")
        if _id(obj.mjOBJ_SENSOR, f"{name}_vel") < 0:
            problems.append(f"sensor '{name}_vel'")
        if not problems and not roller_geoms(model, _id(obj.mjOBJ_BODY, name)):
            problems.append(f"colliding roller geoms in the subtree of body '{name}'")
    m_sides = count_sides(model, prefix)
    if m_sides < 3:
        problems.append(f"geoms 'side1'..'sideM' with M >= 3 (found {m_sides})")
    for i in range(1, m_sides + 1):
        g = _id(obj.mjOBJ_GEOM, f"side{i}")
        if int(model.geom_type[g]) not in (int(mujoco.mjtGeom.mjGEOM_CAPSULE), int(mujoco.mjtGeom.mjGEOM_CYLINDER)):
            problems.append(f"geom 'side{i}' must be a capsule (or cylinder) along the side")
        elif model.geom_contype[g] or model.geom_conaffinity[g]:
            problems.append(f"geom 'side{i}' must not collide (contype = conaffinity = 0)")
        elif chassis >= 0 and model.geom_bodyid[g] != chassis:
            problems.append(f"geom 'side{i}' must belong to body 'chassis'")
    problems += [f"sensor '{s}'" for s in _CHASSIS_SENSORS if _id(obj.mjOBJ_SENSOR, s) < 0]
    if problems:
        raise ModelError(f"model {label}: missing or wrong: {'; '.join(problems)}")
    wheels = [f"wheel{i}" for i in range(1, n + 1)]
    bodies = tuple(_id(obj.mjOBJ_BODY, w) for w in wheels)
    return Elements(
        chassis=chassis,
        root=root,
        wheel_bodies=bodies,
        wheel_joints=tuple(_id(obj.mjOBJ_JOINT, w) for w in wheels),
        wheel_actuators=tuple(_id(obj.mjOBJ_ACTUATOR, w) for w in wheels),
        wheel_sites=tuple(_id(obj.mjOBJ_SITE, f"{w}_center") for w in wheels),
        rollers=tuple(tuple(roller_geoms(model, b)) for b in bodies),
        side_geoms=tuple(_id(obj.mjOBJ_GEOM, f"side{i}") for i in range(1, m_sides + 1)),
    )


def roller_geoms(model: mujoco.MjModel, wheel_body: int) -> list[int]:
    """The colliding geoms of a wheel's subtree (its rollers)."""
    bodies = set(subtree_bodies(model, wheel_body))
    return [
        g
        for g in range(model.ngeom)
        if model.geom_bodyid[g] in bodies and (model.geom_contype[g] or model.geom_conaffinity[g])
    ]
