"""Generate ``omni3.xml``, ``omni4.xml``, ``scene.xml`` and ``scene_omni4.xml`` from one set of parameters.

The XML files are the product (they are committed, and ``tests/test_models.py`` checks that they are what this
script writes); this script only saves typing the rollers by hand. Run it after editing a parameter::

    python models/build_models.py          # rewrite the files
    python models/build_models.py --check  # exit 1 if a file is out of date

Roller layout (see ``models/README.md``): every wheel carries two staggered rows of ``ROLLERS_PER_ROW`` passive
rollers. A roller is an ellipsoid of revolution whose long axis is tangent to the wheel's circle at distance
``c`` from the wheel centre. Its support in a direction at angle φ from its middle, inside the wheel plane, is
``h(φ) = c cos φ + sqrt(b² cos² φ + a² sin² φ)``, b the roller's radius at its middle and a its half-length. The
rolling radius at wheel angle φ is the largest support of all rollers; a roller is in contact for |φ| ≤ π/(2n)
(n rollers per row, the rows staggered by π/n), so the ellipsoid is fitted to the wheel's circle over that arc
(equal ripple, mean equal to the nominal rolling radius). The rows are offset by ±w along the axle.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent

# --- parameters (units: m, kg, s, rad, N, N·m) ---------------------------------------------------------------------
ROLLING_RADIUS = 0.10  # R: wheel centre to roller surface, mean over a wheel turn [m]
D = 1.0  # platform centre to wheel centre [m] (the paper's d)
ROLLERS_PER_ROW = 5  # n: rollers per row (two rows per wheel)
ROLLER_AXIS_RADIUS = 0.075  # c: wheel centre to roller axis [m]
ROW_OFFSET = 0.021  # w: each row's offset along the axle [m]
ROLLER_MASS = 0.03  # per roller [kg]
HUB_MASS = 0.8  # wheel hub, without rollers [kg]
HUB_RADIUS = 0.05  # visual hub disc [m]
HUB_HALF_WIDTH = 0.012  # visual hub disc half-width [m]
WHEEL_ARMATURE = 0.01  # reflected rotor inertia of the gear motor [kg·m²]
WHEEL_DAMPING = 0.0  # wheel bearing viscous friction [N·m·s/rad]
ROLLER_ARMATURE = 1e-6  # [kg·m²]: tiny, only to keep the roller's own inertia away from zero
KV = 30.0  # velocity actuator gain [N·m·s/rad]
TORQUE_LIMIT = 5.0  # |τ| ≤ this at each wheel [N·m]
CTRL_LIMIT = 20.0  # |ω| command ≤ this [rad/s] (u_max = 1.5 m/s needs 15 rad/s at R = 0.1 m)
FRICTION = 1.0  # roller sliding friction coefficient (rubber on a floor); floor and obstacles less
FLOOR_FRICTION = 0.8
OBSTACLE_FRICTION = 0.5
CONTACT_SOLREF = (0.004, 1.0)  # contact time constant [s] (2 × timestep) and damping ratio
CONTACT_SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
TIMESTEP = 0.002  # [s]
SIDE_RADIUS = 0.005  # radius of the non-colliding side capsules for the distance queries [m]
FRAME_HALF_WIDTH = 0.02  # half-width and half-height of the colliding frame beams along the sides [m]
FRAME_END_GAP = 0.14  # the frame beams stop this far from the wheel centres (the wheels sit there) [m]
PLATE_HALF_THICKNESS = 0.01  # visual deck plate [m]
PLATE_Z = 0.04  # deck plate centre above the axle height [m]
COM_Z = -0.03  # chassis centre of mass relative to the axle height [m] (batteries low)

# contype / conaffinity bits: a geom's contype is what it is, its conaffinity what it touches
BIT_FLOOR, BIT_ROLLER, BIT_CHASSIS, BIT_OBSTACLE = 1, 2, 4, 8


@dataclass(frozen=True)
class Platform:
    """One platform: its wheel count, mounting angles [rad] and chassis mass [kg]."""

    name: str
    n_wheels: int
    chassis_mass: float

    @property
    def angles(self) -> list[float]:
        return [2.0 * math.pi * i / self.n_wheels for i in range(self.n_wheels)]


PLATFORMS = (Platform("omni3", 3, 25.0), Platform("omni4", 4, 30.0))


def roller_support(phi: np.ndarray, c: float, b: float, a: float) -> np.ndarray:
    """Support of one roller ellipse in the wheel plane at angle φ from its middle [m]."""
    return c * np.cos(phi) + np.sqrt((b * np.cos(phi)) ** 2 + (a * np.sin(phi)) ** 2)


def fit_roller(radius: float, c: float, n: int) -> tuple[float, float, float]:
    """Roller radius b and half-length a [m] for the nominal rolling radius, and the ripple [m] peak to peak.

    Over the contact arc |φ| ≤ π/(2n) the support is made equal-ripple (a chosen so that h(0) = h(edge) around the
    interior extremum), then the whole profile is shifted (b) so that its mean over the arc is the radius.
    """
    phi = np.linspace(0.0, math.pi / (2 * n), 2001)

    def ripple(b: float, a: float) -> float:
        h = roller_support(phi, c, b, a)
        return float(h.max() - h.min())

    b = radius - c
    lo, hi = math.sqrt(b * radius) * 0.9, math.sqrt(b * radius) * 1.2
    for _ in range(200):  # golden-section search on a
        m1, m2 = lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo)
        if ripple(b, m1) < ripple(b, m2):
            hi = m2
        else:
            lo = m1
    a = 0.5 * (lo + hi)
    for _ in range(5):  # shift b until the mean is the radius (a tracks b: a² - b² ≈ c b keeps the shape)
        mean = float(np.mean(roller_support(phi, c, b, a)))
        b += radius - mean
    b, a = round(b, 6), round(a, 6)
    return b, a, ripple(b, a)


ROLLER_B, ROLLER_A, ROLLER_RIPPLE = fit_roller(ROLLING_RADIUS, ROLLER_AXIS_RADIUS, ROLLERS_PER_ROW)
#: The chassis origin (axle height) above the floor at qpos0, roller a1 straight down: touching, no drop [m].
REST_HEIGHT = ROLLER_AXIS_RADIUS + ROLLER_B


def fmt(*values: float) -> str:
    """Numbers for XML attributes: 9 decimals, no trailing zeros, no negative zero."""
    out = []
    for v in values:
        s = f"{v:.9f}".rstrip("0").rstrip(".")
        out.append("0" if s in ("-0", "") else s)
    return " ".join(out)


def plate_vertices(p: Platform) -> list[float]:
    """The visual deck: the platform polygon shrunk towards the wheels' inner faces, as a prism [m]."""
    verts: list[float] = []
    r = D - 0.06
    for z in (-PLATE_HALF_THICKNESS, PLATE_HALF_THICKNESS):
        for a in p.angles:
            # cut each corner so that the wheel has room: two vertices per corner
            for da in (-0.09, 0.09):
                verts += [r * math.cos(a + da), r * math.sin(a + da), z]
    return verts


def chassis_inertia(p: Platform) -> tuple[float, float, float]:
    """Diagonal inertia of the chassis [kg·m²]: a uniform regular polygon plate of circumradius d."""
    n = p.n_wheels
    # polar moment of a regular n-gon of circumradius R about its centre: m R² (1 + 2 cos²(π/n)) / 6
    iz = p.chassis_mass * D**2 * (1 + 2 * math.cos(math.pi / n) ** 2) / 6
    return iz / 2, iz / 2, iz


def wheel_inertia() -> tuple[float, float, float]:
    """Hub inertia [kg·m²] in the wheel frame (x = axle): a disc of radius HUB_RADIUS + the roller pins' ring."""
    ring = 0.25 * HUB_MASS * ROLLER_AXIS_RADIUS**2  # part of the hub mass sits in the roller brackets
    ix = 0.5 * HUB_MASS * HUB_RADIUS**2 + ring
    iyz = 0.25 * HUB_MASS * HUB_RADIUS**2 + ring / 2
    return ix, iyz, iyz


def rollers(wheel: int) -> list[str]:
    """The XML of one wheel's rollers: rows a (axle offset +w) and b (-w), staggered by π/n."""
    n = ROLLERS_PER_ROW
    lines = []
    for row, offset, phase in (("a", ROW_OFFSET, 0.0), ("b", -ROW_OFFSET, math.pi / n)):
        for k in range(n):
            phi = phase + 2.0 * math.pi * k / n  # angle about the axle (wheel x), 0 = straight down at qpos0
            radial = (0.0, math.sin(phi), -math.cos(phi))  # from the wheel centre to the roller axis
            pos = (offset, ROLLER_AXIS_RADIUS * radial[1], ROLLER_AXIS_RADIUS * radial[2])
            # roller frame: x radial, y = -axle, z = x × y = (0, cos φ, sin φ), the roller's axis, tangent to the circle
            name = f"wheel{wheel}_roller_{row}{k + 1}"
            lines.append(
                f'          <body name="{name}" pos="{fmt(*pos)}" xyaxes="{fmt(*radial)} -1 0 0">\n'
                f'            <joint name="{name}" class="roller"/>\n'
                f'            <geom name="{name}" class="roller"/>\n'
                f"          </body>"
            )
    return lines


def vehicle_xml(p: Platform) -> str:
    """The vehicle-only MJCF of one platform."""
    n = p.n_wheels
    verts = [(D * math.cos(a), D * math.sin(a)) for a in p.angles]
    ix, iy, iz = chassis_inertia(p)
    wx, wy, wz = wheel_inertia()
    out = [
        f'<mujoco model="{p.name}">',
        "  <!-- Generated by models/build_models.py from its parameters: edit those and rerun, do not edit here.",
        f"       {n}-wheel omniwheel platform, d = {fmt(D)} m, rolling radius {fmt(ROLLING_RADIUS)} m,",
        f"       2 x {ROLLERS_PER_ROW} passive rollers per wheel. Units: m, kg, s, rad. See models/README.md. -->",
        '  <compiler angle="radian" autolimits="true"/>',
        "",
        f'  <option timestep="{fmt(TIMESTEP)}" integrator="implicitfast" cone="pyramidal" solver="Newton"'
        ' iterations="20" ls_iterations="10" ccd_iterations="100" ccd_tolerance="1e-8"/>',
        "",
        "  <default>",
        f'    <default class="{p.name}">',
        '      <default class="visual">',
        '        <geom contype="0" conaffinity="0" group="2" mass="0"/>',
        "      </default>",
        '      <default class="frame">',
        f'        <geom type="box" contype="{BIT_CHASSIS}" conaffinity="{BIT_OBSTACLE}" group="3" mass="0"'
        f' friction="{fmt(OBSTACLE_FRICTION)} 0.005 0.0001" rgba="0.3 0.3 0.35 1"/>',
        "      </default>",
        '      <default class="side">',
        f'        <geom type="capsule" size="{fmt(SIDE_RADIUS)}" contype="0" conaffinity="0" group="4" mass="0"'
        ' rgba="1 0.5 0 0.6"/>',
        "      </default>",
        '      <default class="wheel">',
        f'        <joint type="hinge" axis="-1 0 0" armature="{fmt(WHEEL_ARMATURE)}" damping="{fmt(WHEEL_DAMPING)}"/>',
        "      </default>",
        '      <default class="roller">',
        f'        <joint type="hinge" axis="0 0 1" armature="{ROLLER_ARMATURE:g}" damping="0" frictionloss="0"/>',
        f'        <geom type="ellipsoid" size="{fmt(ROLLER_B, ROLLER_B, ROLLER_A)}" mass="{fmt(ROLLER_MASS)}"'
        f' contype="{BIT_ROLLER}" conaffinity="{BIT_FLOOR | BIT_OBSTACLE}" condim="3"'
        f' friction="{fmt(FRICTION)} 0.005 0.0001" solref="{fmt(*CONTACT_SOLREF)}" solimp="{fmt(*CONTACT_SOLIMP)}"'
        ' group="1" rgba="0.15 0.15 0.15 1"/>',
        "      </default>",
        '      <default class="wheel_motor">',
        f'        <velocity kv="{fmt(KV)}" forcerange="{fmt(-TORQUE_LIMIT, TORQUE_LIMIT)}"'
        f' ctrlrange="{fmt(-CTRL_LIMIT, CTRL_LIMIT)}"/>',
        "      </default>",
        "    </default>",
        "  </default>",
        "",
        "  <asset>",
        f'    <mesh name="{p.name}_deck" vertex="{fmt(*plate_vertices(p))}"/>',
        '    <material name="deck" rgba="0.55 0.6 0.65 1"/>',
        '    <material name="hub" rgba="0.8 0.45 0.1 1"/>',
        "  </asset>",
        "",
        "  <worldbody>",
        f'    <body name="chassis" pos="0 0 {fmt(REST_HEIGHT)}" childclass="{p.name}">',
        '      <freejoint name="root"/>',
        f'      <inertial pos="0 0 {fmt(COM_Z)}" mass="{fmt(p.chassis_mass)}" diaginertia="{fmt(ix, iy, iz)}"/>',
        '      <site name="chassis_center" size="0.02" rgba="1 0 0 1" group="2"/>',
        f'      <geom name="deck" class="visual" type="mesh" mesh="{p.name}_deck" pos="0 0 {fmt(PLATE_Z)}"'
        ' material="deck"/>',
    ]
    for i in range(n):
        (x0, y0), (x1, y1) = verts[i], verts[(i + 1) % n]
        length = math.hypot(x1 - x0, y1 - y0)
        ux, uy = (x1 - x0) / length, (y1 - y0) / length
        cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
        half = 0.5 * length - FRAME_END_GAP
        yaw = math.atan2(uy, ux)
        out.append(
            f'      <geom name="frame{i + 1}" class="frame" pos="{fmt(cx, cy, 0)}" euler="0 0 {fmt(yaw)}"'
            f' size="{fmt(half, FRAME_HALF_WIDTH, FRAME_HALF_WIDTH)}"/>'
        )
    for i in range(n):
        (x0, y0), (x1, y1) = verts[i], verts[(i + 1) % n]
        out.append(f'      <geom name="side{i + 1}" class="side" fromto="{fmt(x0, y0, 0, x1, y1, 0)}"/>')
    for i, a in enumerate(p.angles):
        w = i + 1
        x, y = D * math.cos(a), D * math.sin(a)
        out += [
            f'      <body name="wheel{w}" pos="{fmt(x, y, 0)}" euler="0 0 {fmt(a)}">',
            f'        <joint name="wheel{w}" class="wheel"/>',
            f'        <inertial pos="0 0 0" mass="{fmt(HUB_MASS)}" diaginertia="{fmt(wx, wy, wz)}"/>',
            f'        <site name="wheel{w}_center" size="0.01" group="2"/>',
            f'        <geom name="wheel{w}_hub" class="visual" type="cylinder" size="{fmt(HUB_RADIUS, HUB_HALF_WIDTH)}"'
            ' euler="0 1.570796327 0" material="hub"/>',
            *rollers(w),
            "      </body>",
        ]
    out += ["    </body>", "  </worldbody>", "", "  <actuator>"]
    out += [f'    <velocity name="wheel{i + 1}" joint="wheel{i + 1}" class="wheel_motor"/>' for i in range(n)]
    out += [
        "  </actuator>",
        "",
        "  <sensor>",
        '    <framepos name="chassis_pos" objtype="xbody" objname="chassis"/>',
        '    <framequat name="chassis_quat" objtype="xbody" objname="chassis"/>',
        '    <framelinvel name="chassis_linvel" objtype="xbody" objname="chassis"/>',
        '    <frameangvel name="chassis_angvel" objtype="xbody" objname="chassis"/>',
    ]
    out += [f'    <jointvel name="wheel{i + 1}_vel" joint="wheel{i + 1}"/>' for i in range(n)]
    out += ["  </sensor>", "</mujoco>", ""]
    return "\n".join(out)


def scene_xml(vehicle_file: str, name: str) -> str:
    """A scene: floor, light and sky around the included vehicle (Menagerie's scene.xml)."""
    return "\n".join(
        [
            f'<mujoco model="{name} scene">',
            "  <!-- Generated by models/build_models.py. The floor, light and sky in which a vehicle file runs;",
            "       omnisim's World uses scene.xml as its template, the include pointing at the chosen vehicle. -->",
            f'  <include file="{vehicle_file}"/>',
            "",
            '  <statistic center="0 0 0.2" extent="3"/>',
            "",
            "  <visual>",
            '    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>',
            '    <rgba haze="0.15 0.25 0.35 1"/>',
            '    <global azimuth="120" elevation="-30"/>',
            "  </visual>",
            "",
            "  <asset>",
            '    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>',
            '    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"'
            ' rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>',
            '    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="1 1"'
            ' reflectance="0.2"/>',
            "  </asset>",
            "",
            "  <worldbody>",
            '    <light pos="0 0 8" dir="0 0 -1" directional="true"/>',
            f'    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane" contype="{BIT_FLOOR}"'
            f' conaffinity="0" friction="{fmt(FLOOR_FRICTION)} 0.005 0.0001"/>',
            "  </worldbody>",
            "</mujoco>",
            "",
        ]
    )


def outputs() -> dict[Path, str]:
    """Every generated file and its content."""
    files = {HERE / f"{p.name}.xml": vehicle_xml(p) for p in PLATFORMS}
    files[HERE / "scene.xml"] = scene_xml("omni3.xml", "omni3")
    files[HERE / "scene_omni4.xml"] = scene_xml("omni4.xml", "omni4")
    return files


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if a generated file is out of date")
    args = parser.parse_args(argv)
    stale = []
    for path, text in outputs().items():
        current = path.read_text() if path.exists() else None
        if current != text:
            stale.append(path.name)
            if not args.check:
                path.write_text(text)
    if args.check:
        if stale:
            print(f"out of date: {', '.join(stale)} (run python models/build_models.py)", file=sys.stderr)
            return 1
        return 0
    print(
        f"roller b={ROLLER_B} m, a={ROLLER_A} m, ripple {ROLLER_RIPPLE * 1e3:.4f} mm; "
        f"wrote {', '.join(stale) if stale else 'nothing (up to date)'}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
