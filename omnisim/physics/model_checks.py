"""What loading a platform notices, one line each, with the reason (the author's names in the messages).

Problems (``error``: the platform cannot move as the kinematic model says; ``check-model`` fails on them):

- rollers held: a roller hinge with ``frictionloss`` or ``damping``, and what sets it (the joint or a class default);
- wheels without rollers: a rigid wheel cannot slide along its axle;
- rollers that cannot touch the floor: a colliding geom of the wheel body itself reaches lower than its rollers;
- a position servo where a velocity actuator is needed.

Notes (``note``): a chassis origin off the axle plane (as a height), no torque limit on a wheel (slip will be
unrealistic), roller armature far above the roller's own inertia.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from omnisim.core.vehicle import VehicleGeometry
from omnisim.physics.adapter import Adaptation
from omnisim.physics.elements import Elements
from omnisim.physics.geometry import geom_support, roller_joints
from omnisim.physics.subtree import subtree_bodies

_OBJ = mujoco.mjtObj

#: A roller hinge's frictionloss [N·m] or damping [N·m·s/rad] above this holds it.
HOLD_LIMIT = 1e-9
#: Roller armature this many times the roller's own axial inertia is noted.
ARMATURE_RATIO = 100.0
#: A chassis origin this far off the axle plane is noted [m].
HEIGHT_NOTE = 1e-4


@dataclass(frozen=True)
class Finding:
    """One thing loading noticed.

    Attributes:
        severity: ``error`` (the platform cannot move as the model says) or ``note``.
        kind: ``rollers_held``, ``no_rollers``, ``rollers_off_floor``, ``position_servo``, ``origin_height``,
            ``no_torque_limit`` or ``roller_armature``.
        message: one line naming the elements (the author's names) and why.
    """

    severity: str
    kind: str
    message: str

    def __post_init__(self) -> None:
        if self.severity not in ("error", "note"):
            raise ValueError(f"Finding: severity must be 'error' or 'note', got {self.severity!r}")

    def __str__(self) -> str:
        return f"{'problem' if self.severity == 'error' else 'note'}: {self.message}"


_KINDS = {_OBJ.mjOBJ_JOINT: "joint", _OBJ.mjOBJ_ACTUATOR: "actuator", _OBJ.mjOBJ_GEOM: "geom"}


def _name(model: mujoco.MjModel, obj: mujoco.mjtObj, i: int, adaptation: Adaptation) -> str:
    return adaptation.author_name(_KINDS[obj], mujoco.mj_id2name(model, obj, i) or f"#{i}")


def _setter(spec: mujoco.MjSpec, joint_name: str, attr: str, value: float) -> str:
    """Who sets a joint's attribute: its default class when the class gives the same value, else the joint."""
    joint = spec.joint(joint_name)
    cls = getattr(getattr(joint, "classname", None), "name", "") if joint is not None else ""
    default = spec.find_default(cls) if cls else None
    # MuJoCo 4 gives a joint's damping as an array (the linear coefficient first); frictionloss is a number
    given = float(np.ravel(getattr(default.joint, attr))[0]) if default is not None else math.nan
    if abs(given - value) <= 1e-15:
        return f"set by default class '{cls}'"
    return "set on the joint"


def model_findings(
    spec: mujoco.MjSpec, model: mujoco.MjModel, e: Elements, geometry: VehicleGeometry, adaptation: Adaptation
) -> tuple[Finding, ...]:
    """The findings of a compiled, validated platform (module docstring); ``spec`` the adapted spec it came from."""
    out: list[Finding] = []
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    held: dict[tuple[str, str, str], list[str]] = {}
    for i, (body, joint, act) in enumerate(zip(e.wheel_bodies, e.wheel_joints, e.wheel_actuators, strict=True), 1):
        wname = _name(model, _OBJ.mjOBJ_JOINT, joint, adaptation)
        rollers = roller_joints(model, joint, body)
        if not rollers:
            out.append(
                Finding(
                    "error",
                    "no_rollers",
                    f"wheel {wname}: no roller hinges under it; a rigid wheel "
                    "cannot slide along its axle, so the platform is not holonomic",
                )
            )
        for j in rollers:
            for attr, field, unit in (
                ("frictionloss", model.dof_frictionloss, "N·m"),
                ("damping", model.dof_damping, "N·m·s/rad"),
            ):
                value = float(field[model.jnt_dofadr[j]])
                if value > HOLD_LIMIT:
                    jname = mujoco.mj_id2name(model, _OBJ.mjOBJ_JOINT, j) or ""
                    key = (attr, f"{value:g} {unit}", _setter(spec, jname, attr, value))
                    held.setdefault(key, []).append(_name(model, _OBJ.mjOBJ_JOINT, j, adaptation))
        if rollers:
            arm = max(float(model.dof_armature[model.jnt_dofadr[j]]) for j in rollers)
            own = max(float(np.max(model.body_inertia[model.jnt_bodyid[j]])) for j in rollers)
            if own > 0 and arm > ARMATURE_RATIO * own:
                out.append(
                    Finding(
                        "note",
                        "roller_armature",
                        f"wheel {wname}: roller armature {arm:.3g} kg·m² is "
                        f"{arm / own:.3g} times the rollers' own inertia; they spin up slowly",
                    )
                )
            roller_bodies = {int(model.jnt_bodyid[j]) for j in rollers}
            under = set()
            for rb in roller_bodies:
                under |= set(subtree_bodies(model, rb))
            hub = [g for g in e.rollers[i - 1] if int(model.geom_bodyid[g]) not in under]
            rolls = [g for g in e.rollers[i - 1] if int(model.geom_bodyid[g]) in under]
            if hub and rolls and _lowest(model, data, hub) <= _lowest(model, data, rolls) + 1e-4:
                gname = _name(model, _OBJ.mjOBJ_GEOM, hub[0], adaptation)
                out.append(
                    Finding(
                        "error",
                        "rollers_off_floor",
                        f"wheel {wname}: its own colliding geom {gname} "
                        "reaches the floor before its rollers; the rollers cannot touch it",
                    )
                )
            elif not rolls:
                out.append(
                    Finding(
                        "error",
                        "rollers_off_floor",
                        f"wheel {wname}: its roller bodies carry no colliding geom; the rollers cannot touch the floor",
                    )
                )
        if model.actuator_biasprm[act, 1] != 0.0:
            aname = _name(model, _OBJ.mjOBJ_ACTUATOR, act, adaptation)
            out.append(
                Finding(
                    "error",
                    "position_servo",
                    f"actuator {aname}: a position servo "
                    f"(kp = {-float(model.actuator_biasprm[act, 1]):g}) where a velocity actuator is "
                    "needed (omnisim commands wheel speeds)",
                )
            )
        if not model.actuator_forcelimited[act]:
            aname = _name(model, _OBJ.mjOBJ_ACTUATOR, act, adaptation)
            out.append(
                Finding(
                    "note",
                    "no_torque_limit",
                    f"actuator {aname}: no forcerange; the wheel torque is "
                    "unlimited, so wheel slip will be unrealistic",
                )
            )
    for (attr, value, who), names in held.items():
        shown = ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")
        out.append(
            Finding(
                "error",
                "rollers_held",
                f"rollers held: {attr} {value} ({who}) on {len(names)} roller "
                f"hinges ({shown}); free rollers need frictionloss 0 and damping 0",
            )
        )
    cmat, cpos = data.xmat[e.chassis].reshape(3, 3), data.xpos[e.chassis]
    heights = [float((cmat.T @ (data.site_xpos[s] - cpos))[2]) for s in e.wheel_sites]
    h = float(np.mean(heights))
    if abs(h) > HEIGHT_NOTE:
        out.append(
            Finding(
                "note",
                "origin_height",
                f"the chassis origin is {1e3 * abs(h):.1f} mm "
                f"{'below' if h > 0 else 'above'} the axle plane (harmless: the kinematics use the "
                "floor-plane projection)",
            )
        )
    return tuple(out)


def _lowest(model: mujoco.MjModel, data: mujoco.MjData, geoms: list[int]) -> float:
    """The lowest point of these geoms at qpos0 (world z) [m]."""
    down = np.array([[0.0, 0.0, -1.0]])
    low = np.inf
    for g in geoms:
        if int(model.geom_type[g]) == mujoco.mjtGeom.mjGEOM_MESH:
            from omnisim.physics.outline import footprint_points

            low = min(low, float(np.min(footprint_points(model, data, g)[:, 2])))
        else:
            gmat = data.geom_xmat[g].reshape(3, 3)
            low = min(low, float(data.geom_xpos[g, 2] - geom_support(model, g, down @ gmat)[0]))
    return low
