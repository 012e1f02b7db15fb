"""The scenario loader: schema 1 accepted as written, every class of bad input refused with file, key, value."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from omnisim.core.obstacles import CircleField
from omnisim.errors import OmnisimError, ScenarioError
from omnisim.runs.loading import load_scenario

ROOT = Path(__file__).resolve().parents[1]

DESIGN_EXAMPLE = """
name: paper-4-cluttered          # optional, defaults to the file's stem
vehicle: omni3                   # omni3 | omni4 | path to an MJCF file
start: [15.0, 10.0, 3.0]         # q0: x [m], y [m], heading [rad]
goal: [0.0, 0.0, 0.0]            # q_f
controller:
  u_max: 1.5                     # bound on each wheel's rim speed [m/s]: the paper's u
  gains: [8, 10, 10]             # λ = diag(λ1, λ2, λ3)
  penalty: {c: 10, epsilon: 1.0} # c: a number or "auto" (the bound (14)); no penalty block: law (7)/(8)
  soft_start: {c1: 2.0, alpha: [1, 3]}   # optional: law (10), alpha = n'/n'' with odd n' < n''
  rate: 100                      # control rate in the physics loop [Hz]
  loop: direct
  headroom: 0.1
obstacles:                       # vertical cylinders
  - {center: [12.0, 6.0], radius: 1.0}
simulation:
  mode: both                     # physics | kinematic | both
  duration: 30.0                 # [s]
  timestep: 0.002                # physics step [s]
tolerance: {position: 0.02, heading: 0.02}   # [m], [rad]: what "at the goal" means
expect: {reach_goal: true, collision_free: true}
"""


def write(tmp_path: Path, text: str, name: str = "s.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def with_change(key: str, value) -> str:
    """The design's example with one key (dotted path) replaced or, for value None, removed."""
    doc = yaml.safe_load(DESIGN_EXAMPLE)
    *parents, last = key.split(".")
    node = doc
    for part in parents:
        node = node[part]
    if value is None:
        del node[last]
    else:
        node[last] = value
    return yaml.safe_dump(doc)


def test_the_design_example_loads_as_written(tmp_path):
    sc = load_scenario(write(tmp_path, DESIGN_EXAMPLE))
    assert sc.name == "paper-4-cluttered" and sc.geometry.n_wheels == 3
    assert sc.spec.controller.soft_start.alpha == (1, 3) and sc.penalty_c == 10.0
    assert sc.obstacles[0].center == (12.0, 6.0)


def test_defaults_fill_optional_blocks_and_the_name_comes_from_the_file(tmp_path):
    text = "vehicle: omni4\nstart: [1, 2, 0.5]\ncontroller: {gains: [1, 2, 3]}\n"
    sc = load_scenario(write(tmp_path, text, "my-run.yaml"))
    assert sc.name == "my-run"
    assert sc.spec.simulation.mode == "both" and sc.spec.controller.u_max == 1.5 and sc.spec.controller.rate == 100
    assert sc.spec.expect.reach_goal and sc.spec.tolerance.position == 0.02
    assert tuple(sc.goal) == (0.0, 0.0, 0.0) and sc.obstacles == ()


WHEELS = {
    "omni3": 3,
    "omni4": 4,
    "robot_soccer_kit": 3,
    "mecanum4": 4,
    "summit_xls": 4,
}
SHIPPED = sorted(p for p in (ROOT / "scenarios").rglob("*.yaml") if p.parent.name != "campaigns")  # not campaigns


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_scenario_loads_as_its_file_says(path):
    """Each shipped file, read back: the values written in it (or the documented defaults), and what the theory
    needs of them: a control period of whole physics steps, start and goal outside every safety zone, and for
    ``c: auto`` the bound (14) at a start outside the zones, c = ⌊½⟨λe0, e0⟩ / (0.81 ε²)⌋ + 1."""
    doc = yaml.safe_load(path.read_text())
    sc = load_scenario(path)
    assert sc.name == doc.get("name", path.stem)
    if "vehicles" in doc:  # several vehicles: each one's scenario, as its entry and the shared keys say
        shared = {k: v for k, v in doc.items() if k not in ("vehicles", "name")}
        assert [m.name for m in sc.members] == [v["name"] for v in doc["vehicles"]]
        for entry, member in zip(doc["vehicles"], sc.members, strict=True):
            _check_loaded({**shared, **entry}, member)
        return
    _check_loaded(doc, sc)


def _check_loaded(doc: dict, sc) -> None:
    ctl, sim = doc["controller"], doc.get("simulation", {})
    assert sc.geometry.n_wheels == WHEELS[doc["vehicle"]]
    assert sc.start.tolist() == [float(v) for v in doc["start"]]
    assert sc.goal.tolist() == [float(v) for v in doc.get("goal", [0, 0, 0])]
    assert [(c.center, c.radius) for c in sc.obstacles] == [
        (tuple(float(v) for v in o["center"]), float(o["radius"])) for o in doc.get("obstacles", [])
    ]
    spec = sc.spec
    assert spec.controller.gains == tuple(float(v) for v in ctl["gains"])
    assert spec.controller.u_max == ctl.get("u_max", 1.5) and spec.controller.loop == ctl.get("loop", "direct")
    assert spec.simulation.mode == sim.get("mode", "both") and spec.simulation.duration == sim.get("duration", 30.0)
    assert spec.expect.reach_goal == doc.get("expect", {}).get("reach_goal", True)
    assert spec.expect.collision_free == doc.get("expect", {}).get("collision_free", True)
    steps = 1.0 / (spec.controller.rate * spec.simulation.timestep)
    assert steps >= 1 and abs(steps - round(steps)) < 1e-9
    if "penalty" not in ctl:
        assert sc.penalty_c is None and sc.epsilon is None
        return
    eps = float(ctl["penalty"]["epsilon"])
    assert sc.epsilon == eps
    field = CircleField(sc.geometry, sc.obstacles)
    for q in (sc.start, sc.goal):
        assert field.evaluate(q).min_distance() >= eps
    if ctl["penalty"]["c"] == "auto":
        lam, e0 = np.asarray(spec.controller.gains), sc.start - sc.goal
        assert sc.penalty_c == math.floor(0.5 * float(lam @ (e0 * e0)) / (0.81 * eps * eps)) + 1
    else:
        assert sc.penalty_c == float(ctl["penalty"]["c"])


BAD = [
    # (key, value, words expected in the message)
    ("controller.gainz", [1, 2, 3], ["controller.gainz", "unknown key"]),
    ("colour", "red", ["colour", "unknown key"]),
    ("controller.gains", [8, -10, 10], ["controller.gains[1]", "greater than 0", "-10"]),
    ("controller.gains", [8, 0, 10], ["controller.gains[1]", "0"]),
    ("controller.gains", [8, 10], ["controller.gains", "[8, 10]"]),
    ("controller.gains", ["8", 10, 10], ["controller.gains[0]", "'8'"]),
    ("controller.gains", [8, 10, float("nan")], ["controller.gains[2]", "finite", "nan"]),
    ("controller.u_max", 0, ["controller.u_max", "0"]),
    ("controller.u_max", -1.5, ["controller.u_max", "-1.5"]),
    ("controller.u_max", float("inf"), ["controller.u_max", "finite", "inf"]),
    ("controller.u_max", True, ["controller.u_max", "True"]),
    ("controller.rate", 0.0, ["controller.rate", "0.0"]),
    ("controller.rate", 300, ["controller.rate", "300"]),
    ("controller.loop", "closed", ["controller.loop", "closed"]),
    ("controller.penalty", {"c": "big", "epsilon": 1.0}, ["controller.penalty.c", "big"]),
    ("controller.penalty", {"c": 10}, ["controller.penalty.epsilon", "missing"]),
    ("controller.soft_start", {"c1": 2.0, "alpha": [2, 3]}, ["controller.soft_start.alpha", "odd"]),
    ("start", [15.0, 10.0], ["start", "[15.0, 10.0]"]),
    ("start", "far away", ["start", "far away"]),
    ("start", [12.0, 6.0, 0.0], ["start", "overlaps", "obstacles[0]"]),
    ("start", [12.0, 8.5, 0.0], ["start", "safety zone", "obstacles[0]"]),
    ("goal", [12.5, 6.0, 0.0], ["goal", "overlaps", "obstacles[0]"]),
    ("obstacles", [{"center": [1.0, 2.0], "radius": -1.0}], ["obstacles[0].radius", "-1.0"]),
    ("obstacles", [{"centre": [1.0, 2.0], "radius": 1.0}], ["obstacles[0].centre", "unknown key"]),
    ("simulation.mode", "dream", ["simulation.mode", "dream"]),
    ("simulation.duration", -3.0, ["simulation.duration", "-3.0"]),
    ("simulation.timestep", 0.0, ["simulation.timestep", "0.0"]),
    ("tolerance.position", 0, ["tolerance.position", "0"]),
    ("expect.reach_goal", "yes please", ["expect.reach_goal", "yes please"]),
    ("vehicle", "omni7", ["vehicle", "omni7", "omni3"]),
    ("vehicle", None, ["vehicle", "missing"]),
    ("controller", None, ["controller", "missing"]),
]


@pytest.mark.parametrize(("key", "value", "words"), BAD, ids=[f"{k}={v!r}" for k, v, _ in BAD])
def test_bad_input_is_refused_naming_file_key_and_value(tmp_path, key, value, words):
    path = write(tmp_path, with_change(key, value))
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    msg = str(info.value)
    assert isinstance(info.value, OmnisimError) and isinstance(info.value, ValueError)
    assert "\n" not in msg and msg.startswith(str(path))
    for word in words:
        assert word in msg, f"{word!r} not in {msg!r}"


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("vehicle: omni3\nvehicle: omni4\n", ["duplicate key 'vehicle'", "line 2"]),
        ("vehicle: [omni3\n", ["not valid YAML", "line"]),
        ("!!python/object/apply:os.system ['echo pwned']\n", ["not valid YAML", "python/object"]),
        ("- just\n- a list\n", ["must be a mapping"]),
        ("", ["must be a mapping", "None"]),
        ("schema: 2\nvehicle: omni3\n", ["schema", "2"]),
    ],
)
def test_bad_documents_are_refused(tmp_path, text, words):
    path = write(tmp_path, text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    for word in words:
        assert word in str(info.value)


def test_missing_file_and_missing_model_are_named(tmp_path):
    with pytest.raises(ScenarioError, match="no such scenario file"):
        load_scenario(tmp_path / "nope.yaml")
    path = write(tmp_path, with_change("vehicle", "models/missing.xml"))
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert "vehicle" in str(info.value) and "missing.xml" in str(info.value)


def test_a_relative_model_path_is_relative_to_the_scenario(tmp_path):
    (tmp_path / "sub").mkdir()
    model = (ROOT / "models" / "omni4.xml").read_text()
    # a copy of a built-in model next to the scenario, named by a relative path
    (tmp_path / "sub" / "mine.xml").write_text(model.replace('file="', f'file="{ROOT / "models"}/'))
    path = write(tmp_path / "sub", with_change("vehicle", "mine.xml").replace("12.0, 6.0", "30.0, 30.0"))
    sc = load_scenario(path)
    assert sc.geometry.n_wheels == 4 and sc.vehicle.endswith("mine.xml")


def test_penalty_auto_is_the_bound_14():
    sc = load_scenario(ROOT / "scenarios" / "paper" / "5-one-obstacle.yaml")
    assert sc.penalty_c == 312.0


def test_an_override_is_checked_like_a_file():
    """The whole-step rate and the poses are checked again: an override cannot make what a file could not."""
    sc = load_scenario(ROOT / "scenarios" / "paper" / "4-cluttered.yaml")
    assert sc.override(controller={"rate": 50.0}).steps_per_control == 2 * sc.steps_per_control
    with pytest.raises(ScenarioError, match=r"key 'controller\.rate': 33 Hz must divide"):
        sc.override(controller={"rate": 33.0})
    wide = {"c": 10.0, "epsilon": 5.0}  # a safety zone 5 m wide reaches the start
    with pytest.raises(ScenarioError, match=r"key 'start'.*inside the safety zone"):
        sc.override(controller={"penalty": wide})
    assert sc.override(simulation={"duration": 1.0}).platform is sc.platform
