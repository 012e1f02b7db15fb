"""Several vehicles on one floor: the outline distance, the schema, and runs where the geometry gives the answer.

Oracles: the signed outline distance against a dense sampling of both polygons' boundaries (an independent method:
points, no segment algebra); a vehicle held still beside one passing on a straight line has the min vehicle
clearance of the analytic minimum over the line (the twin's poses are exact; sampling in time can miss at most
|v| / rate / 2); a vehicle driven through another collides on the physics and overlaps in the twin; the disc each
controller sees is the other vehicle where it is at that instant, with its velocity; a symmetric crossing of four
vehicles ends in a deadlock of all four in the twin; the same run twice is the same to the last bit.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest

from omnisim.core.fleet import outline_distance, outline_radius
from omnisim.errors import ScenarioError
from omnisim.runs.loading import scenario_from_mapping
from omnisim.runs.runner import run_scenario
from tests.test_moving import HOLD  # the held controller of the moving-obstacle tests

# test_moving's Hold (zero rim speeds), and a watcher of the last circle it is given (the other vehicle's disc)
CONTROLLERS = (
    HOLD
    + '''

class WatchLast(Hold):
    """Zero rim speeds; reports the last circle it was given and how many it was given."""

    diagnostics = None

    def __call__(self, obs):
        c = obs.obstacles[-1]
        self.diagnostics = {"x": c.center[0], "y": c.center[1], "vx": c.velocity[0], "vy": c.velocity[1],
                            "r": c.radius, "n": len(obs.obstacles)}
        return np.zeros(self.n)
'''
)

LAW7 = {"gains": [8.0, 10.0, 10.0]}


@pytest.fixture(scope="module")
def code(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("fleet") / "fleet_controllers.py"
    path.write_text(CONTROLLERS)
    return path


def _fleet(code: Path, vehicles: list[dict], duration: float = 6.0, **top: object):
    doc = {"vehicles": vehicles, "simulation": {"duration": duration}, **top}
    return scenario_from_mapping(copy.deepcopy(doc), code.parent / "fleet.yaml")


def _held(code: Path, law: str = "Hold", **extra: object) -> dict:
    return {
        "name": "held",
        "vehicle": "omni3",
        "start": [0.0, 0.0, 0.0],
        "goal": [0.0, 0.0, 0.0],
        "controller": {"law": f"{code}:{law}", "gains": [1.0, 1.0, 1.0], **extra},
    }


def _passer(y: float, controller: dict | None = None, vehicle: str = "omni3") -> dict:
    return {
        "name": "passer",
        "vehicle": vehicle,
        "start": [-4.5, y, 0.0],
        "goal": [4.5, y, 0.0],
        "controller": controller or LAW7,
    }


# --- the outline distance --------------------------------------------------------------------------------------------
def _boundary(vertices: np.ndarray, per_side: int) -> np.ndarray:
    s = np.linspace(0.0, 1.0, per_side, endpoint=False)[:, None]
    return np.concatenate([a + s * (b - a) for a, b in zip(vertices, np.roll(vertices, -1, axis=0), strict=True)])


def _inside(p: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Points p (P, 2) strictly inside the polygon (winding number, an independent point-in-polygon test)."""
    rel = poly[None, :, :] - p[:, None, :]
    ang = np.arctan2(rel[..., 1], rel[..., 0])
    turn = np.diff(np.concatenate([ang, ang[:, :1]], axis=1), axis=1)
    turn = (turn + np.pi) % (2 * np.pi) - np.pi
    return np.abs(turn.sum(axis=1)) > np.pi


def _world(outline: np.ndarray, q: np.ndarray) -> np.ndarray:
    c, s = math.cos(q[2]), math.sin(q[2])
    return outline @ np.array([[c, s], [-s, c]]) + q[:2]


def test_outline_distance_matches_dense_sampling_of_both_boundaries() -> None:
    from omnisim.physics.platform import load_platform

    rng = np.random.default_rng(7)
    outlines = [np.asarray(load_platform(n).geometry.outline) for n in ("omni3", "omni4", "mecanum4")]
    apart = overlapping = 0
    for _ in range(50):
        a, b = outlines[rng.integers(3)], outlines[rng.integers(3)]
        qa = np.array([0.0, 0.0, rng.uniform(-math.pi, math.pi)])
        qb = np.array([*rng.uniform(-2.2, 2.2, 2), rng.uniform(-math.pi, math.pi)])
        got = float(outline_distance(a, qa[None], b, qb[None])[0])
        pa, pb = _world(a, qa), _world(b, qb)
        sa, sb = _boundary(pa, 200), _boundary(pb, 200)
        step = max(np.max(np.linalg.norm(np.roll(p, -1, 0) - p, axis=1)) for p in (pa, pb)) / 200
        sampled = float(np.min(np.linalg.norm(sa[:, None, :] - sb[None, :, :], axis=-1)))
        overlap = bool(_inside(sa, pb).any() or _inside(sb, pa).any())
        if overlap:
            overlapping += 1
            assert got < 0.0
        else:
            apart += 1
            assert got - 1e-12 <= sampled <= got + step  # samples lie on the boundary: never nearer than the truth
    assert apart >= 10 and overlapping >= 10  # both branches were exercised


def test_a_vertex_inside_gives_minus_its_depth() -> None:
    square = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    # the second square's left vertex (a diamond) 0.3 m inside the first's right side
    got = outline_distance(square, np.zeros((1, 3)), square, np.array([[1.0 + math.sqrt(2) - 0.3, 0.0, math.pi / 4]]))
    assert got[0] == pytest.approx(-0.3, abs=1e-12)
    got = outline_distance(square, np.zeros((1, 3)), square, np.array([[2.5, 0.0, 0.0]]))
    assert got[0] == pytest.approx(0.5, abs=1e-12)


# --- the schema ------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("change", "words"),
    [
        ({"vehicle": "omni3"}, "key 'vehicle': with vehicles"),
        ({"vehicles": "twins"}, "key 'vehicles'"),
        ({"dup": True}, "key 'vehicles[1].name': 'held' is also the name of vehicles[0]"),
        ({"close": True}, "key 'vehicles[1].start': vehicle 'held' at [0.0, 0.0, 0.0] overlaps vehicle 'passer'"),
        ({"gains": True}, "vehicles[1] (passer): key 'controller.gains'"),
        ({"loop": True}, "key 'vehicles[1].controller.loop': 'reference'"),
    ],
)
def test_bad_fleets_are_refused_in_one_line_naming_the_key(code: Path, change: dict, words: str) -> None:
    vehicles = [_held(code), _passer(3.0)]
    top: dict = {}
    if change.get("dup"):
        vehicles[1]["name"] = "held"
    elif change.get("close"):
        vehicles[1]["start"] = [-1.5, 0.0, 0.0]
    elif change.get("gains"):
        vehicles[1]["controller"] = {"penalty": {"c": 1.0, "epsilon": 0.5}}
    elif change.get("loop"):
        vehicles[1]["controller"] = {**LAW7, "loop": "reference"}
    elif "vehicles" in change:
        vehicles = change["vehicles"]  # type: ignore[assignment]
    else:
        top = change
    with pytest.raises(ScenarioError) as info:
        _fleet(code, vehicles, **top)
    text = str(info.value)
    assert words in text and "\n" not in text and "fleet.yaml" in text


def test_vehicles_dot_paths_reach_each_vehicle(code: Path) -> None:
    from omnisim.campaign.dotpath import check_path, set_path
    from omnisim.runs.schema import ScenarioSpec

    doc = {"vehicles": [_held(code), _passer(3.0)], "simulation": {"duration": 1.0}}
    for key, value in (("vehicles.1.start.1", 4.0), ("vehicles.0.controller.rate", 50.0)):
        set_path(doc, check_path(ScenarioSpec, key, key), value, key)
    sc = scenario_from_mapping(doc, code.parent / "fleet.yaml")
    assert sc.members[1].start[1] == 4.0 and sc.members[1].goal[1] == 3.0
    assert sc.members[0].spec.controller.rate == 50.0


# --- runs ------------------------------------------------------------------------------------------------------------
def _straight_line_minimum(a: np.ndarray, b: np.ndarray, y: float) -> float:
    """The least outline distance of b sliding along y = y (θ = 0) past a at the origin, by dense sampling."""
    pa = _boundary(a, 100)
    best = math.inf
    for x in np.linspace(-2.5, 2.5, 251):  # every 2 cm: the distance is 1-Lipschitz in x, so within 1 cm
        pb = _boundary(_world(b, np.array([x, y, 0.0])), 100)
        best = min(best, float(np.min(np.linalg.norm(pa[:, None] - pb[None], axis=-1))))
    return best


def test_a_passing_vehicle_keeps_the_analytic_distance_from_a_held_one(code: Path) -> None:
    sc = _fleet(code, [_held(code), _passer(2.6)], duration=6.0)
    result = run_scenario(sc, "both")
    m = result.metrics
    held, passer = (result.fleet[i] for i in (0, 1))
    assert np.allclose(passer.kinematic.q[:, 1:], [2.6, 0.0], atol=1e-12)  # the twin's straight line
    geometry = sc.members[0].geometry
    outline = np.asarray(geometry.outline)
    exact = _straight_line_minimum(outline, outline, 2.6)
    vmax = float(np.max(np.hypot(passer.kinematic.qdot[:, 0], passer.kinematic.qdot[:, 1])))
    got = m["min_vehicle_clearance"]["kinematic"]
    # the sampled oracle is at most its boundary step h and 1 cm (its 2 cm grid in x) above the true minimum; the
    # run's minimum over its instants at most |v| / rate / 2 above it
    h = float(np.max(np.linalg.norm(np.roll(outline, -1, 0) - outline, axis=1))) / 100
    assert exact - h - 0.01 <= got <= exact + vmax / 100.0 / 2
    assert m["vehicles"]["passer"]["kinematic"]["reached_goal"] and not m["kinematic"]["collided"]
    # the physics: the held vehicle stays put, nobody touches, and the figures are per vehicle and over all
    assert np.max(np.abs(held.physics.q[:, :2])) < 1e-3
    assert set(m["vehicles"]) == {"held", "passer"} and m["physics"]["collided"] is False
    assert 0.0 < m["min_vehicle_clearance"]["physics"] < exact + 0.3
    assert m["provenance"]["mujoco"]


def test_a_vehicle_driven_through_another_collides(code: Path) -> None:
    # law (7) has no penalty: the passer does not see the held vehicle, and drives through it
    sc = _fleet(code, [_held(code), {**_passer(2.3), "start": [-4.5, 0.4, 0.0], "goal": [4.5, 0.4, 0.0]}], 6.0)
    result = run_scenario(sc, "both")
    m = result.metrics
    for mode in ("physics", "kinematic"):
        assert m["vehicles"]["held"][mode]["collided"] and m["vehicles"]["passer"][mode]["collided"]
    assert m["passed"] is False and m["physics"]["collided"] and m["kinematic"]["collided"]
    assert m["min_vehicle_clearance"]["kinematic"] < 0.0
    overlap = result.fleet[1].kinematic.extra["vehicle_clearance"] < 0.0
    assert overlap.sum() > 50  # the twin drives straight through: overlapping for more than 0.5 s
    held = result.fleet[0].physics.q
    assert np.max(np.hypot(held[:, 0], held[:, 1])) > 0.1  # on the physics, the held vehicle is pushed


def test_each_vehicle_sees_the_other_as_its_disc_where_it_is_now(code: Path) -> None:
    watcher = _held(code, "WatchLast", penalty={"c": 1.0, "epsilon": 3.0})
    passer = _passer(3.0, {**LAW7, "rate": 50.0})  # at its own rate: half the watcher's
    sc = _fleet(code, [watcher, passer], duration=4.0)
    result = run_scenario(sc, "both")
    w, p = result.fleet
    radius = outline_radius(sc.members[1].geometry)
    for mode in ("physics", "kinematic"):
        tw, tp = getattr(w, mode), getattr(p, mode)
        assert tp.n_samples == (tw.n_samples + 1) // 2 and np.allclose(np.diff(tp.t), 0.02)
        seen = np.column_stack([tw.extra[f"diag.{k}"] for k in ("x", "y", "vx", "vy")])
        common = slice(None, None, 2)  # the instants both share
        assert np.allclose(seen[common, :2], tp.q[:, :2], atol=1e-12)
        if mode == "physics":
            assert np.allclose(seen[common, 2:], tp.qdot[:, :2], atol=1e-12)
        assert np.all(tw.extra["diag.r"] == radius) and np.all(tw.extra["diag.n"] == 1)
        assert np.ptp(seen[:, 0]) > 1.0  # it moved


def test_four_vehicles_crossing_the_centre_deadlock_in_the_twin(code: Path) -> None:
    pen = {"gains": [8.0, 10.0, 10.0], "penalty": {"c": 500.0, "epsilon": 1.0}}
    starts = {"east": (6.0, 0.0, math.pi), "north": (0.0, 6.0, -math.pi / 2), "west": (-6.0, 0.0, 0.0)}
    starts["south"] = (0.0, -6.0, math.pi / 2)
    vehicles = [
        {"name": n, "vehicle": "omni3", "start": list(q), "goal": [-q[0], -q[1], q[2]], "controller": pen}
        for n, q in starts.items()
    ]
    m = run_scenario(_fleet(code, vehicles, duration=8.0), "kinematic").metrics
    for name in starts:
        stall = m["vehicles"][name]["kinematic"]["stalled"]
        assert stall["cause"] == "deadlock" and "held by vehicle" in stall["detail"], stall
        assert stall["time"] < 6.0
    assert 0.0 < m["min_vehicle_clearance"]["kinematic"] < 1.0 and m["kinematic"]["reached_goal"] is False


def test_a_fleet_run_is_the_same_twice(code: Path) -> None:
    sc = _fleet(code, [_held(code), _passer(2.6, vehicle="omni4")], duration=2.0)
    one, two = run_scenario(sc, "physics"), run_scenario(sc, "physics")
    for a, b in zip(one.fleet, two.fleet, strict=True):
        assert a.physics.equals(b.physics)


def test_the_recording_draws_every_vehicle_and_its_twin(code: Path, tmp_path: Path) -> None:
    rerun_chunk = pytest.importorskip("rerun.chunk")
    from omnisim.recording.writer import write_recording

    sc = _fleet(code, [_held(code), _passer(2.6, vehicle="omni4")], duration=1.0)
    path = tmp_path / "recording.rrd"
    write_recording(run_scenario(sc, "both"), path)
    paths = {chunk.entity_path for chunk in rerun_chunk.RrdReader(path).store().stream()}
    for name in ("held", "passer"):
        for mode in ("physics", "twin"):
            assert f"/world/{name}/{mode}/platform" in paths and f"/world/{name}/{mode}/path" in paths
            assert f"/plots/e/{name}/{mode}" in paths
        assert f"/world/{name}/goal" in paths


def test_an_ensemble_moves_every_vehicles_start_by_its_own_draw(code: Path) -> None:
    from omnisim.runs.ensemble import Perturbation, member_documents

    sc = _fleet(code, [_held(code), _passer(2.6)], duration=1.0)
    where = code.parent / "fleet.yaml"
    docs, redrawn = member_documents(
        sc.mapping(), sc.name, Perturbation(5, (0.01, 0.02, 0.0), 3), lambda d: scenario_from_mapping(d, where)
    )
    assert len(docs) == 5 and redrawn == 0
    nominal = np.array([v["start"] for v in docs[0]["vehicles"]])
    moves = np.array([[v["start"] for v in d["vehicles"]] for d in docs[1:]]) - nominal
    assert np.all(np.abs(moves[..., 0]) <= 0.01) and np.all(np.abs(moves[..., 1]) <= 0.02)
    assert np.all(moves[..., 2] == 0.0) and np.all(moves[..., :2] != 0.0)
    assert not np.allclose(moves[:, 0], moves[:, 1])  # each vehicle its own draw
    member = scenario_from_mapping(docs[1], code.parent / "fleet.yaml")
    assert np.allclose(member.members[1].start, nominal[1] + moves[0, 1])


def test_the_discs_constraints_are_a_circle_fields_of_that_reach(rng: np.random.Generator) -> None:
    from omnisim.core.fleet import fleet_constraints
    from omnisim.core.obstacles import Circle, CircleField
    from omnisim.physics.platform import load_platform

    geometry = load_platform("omni4").geometry
    near = far = 0
    for _ in range(200):
        q = np.array([*rng.uniform(-1, 1, 2), rng.uniform(-3, 3)])
        discs = [Circle(tuple(rng.uniform(-6, 6, 2)), float(rng.uniform(0.3, 1.2))) for _ in range(3)]
        got = fleet_constraints(geometry, q, None, discs, reach=1.0)
        want = CircleField(geometry, discs, reach=1.0).evaluate(q)
        assert np.array_equal(got.distance, want.distance) and np.array_equal(got.gradient, want.gradient)
        assert np.array_equal(np.isnan(got.platform_point), np.isnan(want.platform_point))
        if np.isfinite(want.distance).any():
            near += 1
        else:
            far += 1
    assert near > 20 and far > 20  # both the evaluated and the screened branch


def test_the_command_writes_each_vehicles_files_and_a_report_of_them(code: Path, tmp_path: Path) -> None:
    import yaml

    from omnisim.cli import main
    from omnisim.recording import writer as recording_writer

    pytest.importorskip("matplotlib")
    at_goal = {"name": "held", "vehicle": "omni3", "start": [0.0, 0.0, 0.0], "controller": LAW7}  # stays there
    doc = {"name": "pair", "vehicles": [at_goal, _passer(2.6)], "simulation": {"duration": 1.0}}
    path = tmp_path / "pair.yaml"
    path.write_text(yaml.safe_dump(doc))
    out = tmp_path / "out"
    run = ["run", str(path), "--mode", "kinematic", "--out", str(out), "--report", "-q"]
    try:
        _check_fleet_command(main, run, path, out)
    finally:
        recording_writer.stop()  # the recording writer the commands started in this process (others patch the log)


def _check_fleet_command(main, run: list[str], path: Path, out: Path) -> None:
    """The command run in this process: each vehicle's files, the report, and a rerun as one vehicle."""
    import json

    import yaml

    assert main(run) == 1  # it ran; the passer is not at its goal after 1 s
    for name in ("held", "passer"):
        sub = out / "pair" / "vehicles" / name
        metrics = json.loads((sub / "metrics.json").read_text())
        assert metrics["scenario"] == "pair" and metrics["vehicle_name"] == name and (sub / "trace.npz").is_file()
    page = (out / "report.html").read_text()
    assert "pair / held" in page and "pair / passer" in page and "the vehicles compared" in page
    # a rerun as one vehicle leaves no file of the fleet's vehicles behind
    path.write_text(yaml.safe_dump({"name": "pair", **{k: v for k, v in _passer(2.6).items() if k != "name"}}))
    assert main([*run[:-2], "-q"]) == 0  # the default 30 s: at its goal
    assert not (out / "pair" / "vehicles").exists() and (out / "pair" / "metrics.json").is_file()


def test_a_range_scanner_sees_the_other_vehicle_where_it_is(code: Path) -> None:
    from omnisim.physics.platform import load_platform

    watcher = _held(code, penalty={"c": 1.0, "epsilon": 1.0})
    perception = {"source": "rangefinder", "rays": 180, "fov": 2 * math.pi, "range": 5.0, "rate": 20.0}
    sc = _fleet(code, [watcher, _passer(2.6)], duration=5.0, perception=perception)
    result = run_scenario(sc, "physics")
    log = result.fleet[0].physics.info["scan_log"]
    passer = result.fleet[1].physics
    reach = load_platform("omni3").reach
    seen = 0
    for t, points in zip(log["t"], log["points"], strict=True):
        hits = points[np.isfinite(points).all(axis=1)]
        if not hits.shape[0]:
            continue
        k = int(np.argmin(np.abs(passer.t - t)))
        seen += 1
        # no obstacle and no other platform: every hit is on the passer, within its reach of its chassis
        assert np.all(np.hypot(*(hits - passer.q[k, :2]).T) <= reach + 1e-6), t
    assert seen >= 10  # it was seen for at least half a second
    assert result.metrics["vehicles"]["held"]["physics"]["clipped_commands"] == 0


@pytest.mark.parametrize("mode", ["physics", "kinematic"])
def test_with_the_hull_outline_the_other_vehicles_disc_is_measured_from_the_hull(code: Path, mode: str) -> None:
    from omnisim.core.obstacles import Circle, CircleField

    hull = {**LAW7, "penalty": {"c": 1.0, "epsilon": 1.0}, "outline": "hull"}
    sc = _fleet(code, [{**_passer(2.6), "name": "a", "controller": hull}, _held(code)], duration=4.0)
    result = run_scenario(sc, mode)
    ta, tb = (getattr(r, mode) for r in result.fleet)
    a, b = sc.members
    assert ta.distance.shape[1] == a.hull_geometry.n_sides != a.geometry.n_sides  # no obstacle: the disc's rows
    near = np.flatnonzero(np.isfinite(ta.distance).any(axis=1))
    assert near.shape[0] > 10  # it passed within ε of the disc
    for k in near[:: max(1, near.shape[0] // 5)]:
        disc = Circle((float(tb.q[k, 0]), float(tb.q[k, 1])), outline_radius(b.geometry))
        want = CircleField(a.hull_geometry, [disc], reach=1.0).evaluate(ta.q[k]).distance
        assert np.allclose(ta.distance[k], want, rtol=0, atol=1e-12)
