"""separate --teams (thesis 6.6): workspace rule, coarse grid classes, eq. 6.6.2, bad input, end to end."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from shapely.geometry import LineString, Point
from typer.testing import CliRunner

from topocli.cli import app
from topocli.teams.choice import choose_pair
from topocli.teams.coarse_grid import PathClass, build_coarse_grid, class_search
from topocli.teams.frame import SIDES, Frame
from topocli.teams.solve import solve
from topocli.teams.workspace import TeamSpec, overlap_area, side_length, team_workspaces
from topocli.topology.homology import h_signature_rays
from topocli.topology.rays import RaySet
from topocli.world.model import World

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "maps" / "separate" / "teams_small.yaml"


def _lattice(n=6, pitch=4.0):
    rng = np.random.default_rng(0)
    c = np.array([[(i + 0.5) * pitch, (j + 0.5) * pitch] for j in range(n) for i in range(n)])
    return c + rng.uniform(-1, 1, c.shape), np.full(n * n, 0.3)


def test_workspace_side_bounded_by_cable_and_workspaces_disjoint():
    centres, radii = _lattice()
    teams = [TeamSpec(id=s, frame=Frame(SIDES[s]), cable_length=20.0, basket_x=0.0)
             for s in ("bottom", "right", "top", "left")]
    boxes = team_workspaces(centres, radii, teams, margin=1.0)
    assert all(b is not None for b in boxes)
    for b in boxes:
        assert max(b[2] - b[0], b[3] - b[1]) <= side_length(20.0) + 1e-9  # sqrt(2) l <= L
    for i in range(4):
        for j in range(i + 1, 4):
            assert overlap_area(boxes[i], boxes[j]) == 0.0
    # each team keeps its base side on the objects' box (the bottom team's bottom edge, etc.)
    lo = (centres - 0.3).min(axis=0) - 1.0
    hi = (centres + 0.3).max(axis=0) + 1.0
    assert math.isclose(boxes[0][1], lo[1]) and math.isclose(boxes[1][2], hi[0])
    assert math.isclose(boxes[2][3], hi[1]) and math.isclose(boxes[3][0], lo[0])


def test_workspace_left_edge_from_band_objects():
    centres = np.array([[5.0, 1.0], [2.0, 30.0], [9.0, 2.0]])  # (2, 30) is above the band
    boxes = team_workspaces(centres, np.full(3, 0.5), [TeamSpec("t", Frame(0), 10.0, 0.0)], margin=1.0)
    x0, y0, x1, y1 = boxes[0]
    assert math.isclose(x0, 5.0 - 0.5 - 1.0) and math.isclose(y0, 1.0 - 0.5 - 1.0)
    assert math.isclose(x1, 9.0 + 0.5 + 1.0)  # l = 7.07 would pass the box's right side: clipped to it
    assert math.isclose(y1, 2.0 + 0.5 + 1.0)  # l_y reduced to the objects inside plus the margin
    wide = team_workspaces(np.array([[0.0, 0.0], [1.0, 5.0], [2.0, 9.0]]), np.full(3, 0.5), [TeamSpec("t", Frame(0), 10.0, 0.0)],
                           margin=1.0)[0]
    assert math.isclose(wide[3] - wide[1], 10.0 / math.sqrt(2))  # sqrt(2) l = L bounds the side


def test_two_teams_on_one_side_sit_side_by_side():
    centres = np.array([[1.0, 1.0], [6.0, 1.5], [11.0, 1.2], [16.0, 1.1]])
    teams = [TeamSpec("a", Frame(0), 8.0, 0.0), TeamSpec("b", Frame(0), 8.0, 10.0)]
    a, b = team_workspaces(centres, np.full(4, 0.3), teams, margin=0.5)
    assert a[2] <= b[0] + 1e-12


def test_coarse_grid_class_equals_fine_class():
    refs = np.array([[2.0, 3.0], [5.0, 2.0], [7.5, 5.0], [3.5, 6.5]])
    grid = build_coarse_grid((0.0, 0.0, 10.0, 9.0), refs, refs, np.full(4, 0.3), 0.05)
    assert (grid.nc, grid.nr) == (5, 5)  # four x lines and four y lines cut the box
    found, _ = class_search(grid, grid.start, grid.goals[0], 12)
    assert len(found) >= 5 and len({c.h for c in found}) == len(found)
    assert [c.cost for c in found] == sorted(c.cost for c in found)
    for c in found:
        pts = grid.centres(c.cells)
        fine = tuple(h_signature_rays(pts, RaySet(points=r.reshape(1, 2), direction=(0.0, 1.0)))[0] for r in refs)
        assert fine == c.h


def _path(h, cost, cells, crossings=None):
    return PathClass(cost=cost, h=tuple(h), cells=cells, crossings=tuple(crossings or [abs(v) for v in h]))


def test_eq_6_6_2_choice_on_a_hand_case():
    kinds = ["red", "red", "blue"]
    left = [_path([0, 0, 0], 5.0, [0, 1]), _path([-1, 0, 0], 9.0, [0, 2, 3])]
    right = [_path([0, 0, 0], 5.0, [0, 4]), _path([0, 1, 0], 8.0, [0, 5]), _path([0, 1, 1], 12.0, [0, 6, 7])]
    delta = {"red": 3.0, "blue": 1.0}
    ranked, evaluated = choose_pair(left, right, kinds, delta, {"red": 10, "blue": 10}, cable_length=100.0)
    assert evaluated == 6
    # (left 1, right 1) encloses both reds: 2 / (max(9, 8) + 6) = 0.1333 beats 1 / (8 + 6) = 0.0714;
    # (left *, right 2) mixes red and blue and is not admissible.
    best = ranked[0]
    assert (best.a, best.b, best.colour, best.enclosed) == (1, 1, "red", (0, 1))
    assert math.isclose(best.efficiency, 2 / 15)
    assert all(len({kinds[i] for i in c.enclosed}) == 1 for c in ranked)
    # a short cable rules the pair out; a full basket too
    ranked, _ = choose_pair(left, right, kinds, delta, {"red": 10, "blue": 10}, cable_length=16.0)
    assert (ranked[0].a, ranked[0].b) == (0, 1)
    ranked, _ = choose_pair(left, right, kinds, delta, {"red": 1, "blue": 10}, cable_length=100.0)
    assert all(len(c.enclosed) == 1 for c in ranked)


def test_non_embedded_pair_is_refused():
    left = [_path([-1, 0], 9.0, [0, 2, 3])]
    right = [_path([0, 1], 8.0, [0, 3, 5])]  # shares cell 3 with the left path
    ranked, _ = choose_pair(left, right, ["red", "red"], {"red": 1.0}, {"red": 5}, 100.0)
    assert ranked == []


def test_frames_rotate_each_side_to_the_bottom():
    out = {"bottom": (0, -10), "right": (10, 0), "top": (0, 10), "left": (-10, 0)}
    for side, p in out.items():
        q = Frame(SIDES[side]).to_frame(np.array(p, dtype=float))
        assert np.allclose(q, [0, -10])
        assert np.allclose(Frame(SIDES[side]).to_world(q), p)


def test_small_scene_delivers_every_object_to_its_colour():
    world = World.model_validate(yaml.safe_load(SMALL.read_text()))
    result = solve(world)
    assert result.status == "complete" and result.verification.passed
    kinds = {b.id: b.kind for b in world.baskets}
    assert all(o.basket is not None and kinds[o.basket] == o.kind for o in result.objects)
    assert result.totals.wrong_colour == 0 and result.totals.delivered == 6
    names = {c.name for c in result.verification.checks}
    assert {"no_cable_cable_contact", "teams_in_workspaces", "final_in_basket_of_colour"} <= names


def test_verification_catches_a_wrong_colour_delivery():
    world = World.model_validate(yaml.safe_load(SMALL.read_text()))
    result = solve(world)
    from topocli.teams.verify import verify_teams

    red = next(o for o in result.objects if o.kind == "red")
    blue = next(o for o in result.objects if o.kind == "blue")
    red.final, blue.final = blue.final, red.final
    ver = verify_teams(world, result.objects, result.teams, result.left)
    assert not ver.passed
    failed = {c.name for c in ver.checks if not c.passed}
    assert "wrong_colour_deliveries_zero" in failed and "final_in_basket_of_colour" in failed


def _bad(tmp_path, change):
    data = yaml.safe_load(SMALL.read_text())
    change(data)
    path = tmp_path / "w.yaml"
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "run"
    res = CliRunner().invoke(app, ["separate", str(path), "--teams", "--out", str(out)])
    return res, out


@pytest.mark.parametrize("change, words", [
    (lambda d: d["baskets"][0].update(polygon=[[0, 0], [3, 0], [3, 3], [0, 3]]), "overlaps object"),
    (lambda d: d["baskets"][1].update(polygon=[[0, -12], [6, -12], [6, -7], [0, -7]]), "overlap"),
    (lambda d: d["teams"].append({"id": "north", "robots": [[0, 12], [4, 12]], "cable_length": 30,
                                  "baskets": ["red_bin", "blue_bin"]}), "basket pair"),
    (lambda d: d["teams"][0].update(cable_length=2.0), "too short"),
    (lambda d: d["teams"][0].update(baskets=["red_bin", "nowhere"]), "does not exist"),
    (lambda d: d["teams"][0].update(baskets=["blue_bin", "red_bin"]), "red basket, blue basket"),
])
def test_bad_input_exits_2_and_writes_nothing(tmp_path, change, words):
    res, out = _bad(tmp_path, change)
    assert res.exit_code == 2, res.output
    assert words in res.output
    assert not out.exists()


def test_geojson_world_with_baskets_and_teams(tmp_path):
    data = yaml.safe_load(SMALL.read_text())
    feats = [{"type": "Feature", "properties": {"role": "workspace"}, "geometry": {"type": "Polygon", "coordinates": [
        [[-12, -16], [24, -16], [24, 14], [-12, 14], [-12, -16]]]}}]
    for ob in data["obstacles"]:
        feats.append({"type": "Feature", "properties": {"role": "obstacle", "id": ob["id"], "kind": ob["kind"],
                                                        "radius": ob["radius"]},
                      "geometry": {"type": "Point", "coordinates": ob["center"]}})
    for b in data["baskets"]:
        feats.append({"type": "Feature", "properties": {"role": "basket", "id": b["id"], "kind": b["kind"]},
                      "geometry": {"type": "Polygon", "coordinates": [b["polygon"] + [b["polygon"][0]]]}})
    path = tmp_path / "w.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "properties": {"teams": data["teams"]},
                                "features": feats}))
    out = tmp_path / "run"
    res = CliRunner().invoke(app, ["separate", str(path), "--teams", "--out", str(out)])
    assert res.exit_code == 0, res.output
    plan = json.loads((out / "plan.json").read_text())
    assert plan["schema"] == "topocli.separate-teams/1" and plan["totals"]["delivered"] == 6
    assert set(plan["objects"][0]) == {"id", "kind", "final", "basket"}


@pytest.mark.slow
def test_dynamics_carry_a_sample_transport():
    """The LCP cable dynamics carry the enclosed disks of a planned round out of the workspace and
    leave the others in place (compiles the kernels on first use: slow)."""
    from topocli.teams.dynamics_check import simulate_round

    world = World.model_validate(yaml.safe_load(SMALL.read_text()))
    result = solve(world)
    out = simulate_round(world, result.teams, "south", 1)
    assert out["finished"] and out["carried_out"] == out["enclosed"] >= 1
    assert out["others_moved"] == []


def test_compiled_class_search_equals_the_python_reference():
    from topocli.teams.fast_search import class_search_compiled

    rng = np.random.default_rng(5)
    for m in (3, 25, 70):
        side = 4.0 * math.ceil(math.sqrt(m))
        refs = rng.uniform(1.0, side - 1.0, (m, 2))
        grid = build_coarse_grid((0.0, 0.0, side, side), refs, refs, np.full(m, 0.3), 0.1)
        for goal in grid.goals:
            py, e_py = class_search(grid, grid.start, goal, 30)
            nb, e_nb = class_search_compiled(grid, grid.start, goal, 30)
            assert e_py == e_nb and len(py) == len(nb) >= 3
            assert [(c.cost, c.h, c.cells, c.crossings) for c in py] == [(c.cost, c.h, c.cells, c.crossings) for c in nb]


def test_rotating_priority_drops_slivers_and_changes_who_yields():
    from topocli.teams.workspace import separate_boxes

    a, b = (0.0, 0.0, 10.0, 10.0), (8.0, 0.0, 18.0, 10.0)  # both bottom teams (base side 1)
    first = separate_boxes([a, b], [1, 1], order=[0, 1])
    second = separate_boxes([a, b], [1, 1], order=[1, 0])
    assert first == [a, (10.0, 0.0, 18.0, 10.0)] and second == [(0.0, 0.0, 8.0, 10.0), b]
    # a cut that leaves a side under min_side: the box sits the round out
    c = (9.0, 0.0, 11.0, 10.0)
    assert separate_boxes([a, c], [1, 1], order=[0, 1], min_side=2.8) == [a, None]


def test_edge_window_reaches_an_object_behind_the_other_colour():
    """A red disk deep in a column, with blue ones on both sides of the lane to it: the whole
    workspace's corners are too far apart for the cable, the edge window (6.6.1 reduced to the
    objects nearest the robots) takes it."""
    from topocli.teams.windows import edge_targets, window_around

    c = np.array([[10.0, 1.5], [6.0, 1.5], [14.0, 1.5], [10.0, 6.0]])
    r = np.full(4, 0.3)
    ws = (0.0, 0.0, 20.0, 14.0)
    assert edge_targets(np.arange(4), c, r)[0] == 1  # lowest disk first, ties by x
    w = window_around(3, ws, c, r, 0.1, 1.0, 1.0, 1.0)
    assert w is not None and w[0] < 10.0 < w[2] and w[3] > 6.0
    # the window's bottom lies below the lowest disk meeting its strip (R at y 1.5 is in it)
    assert math.isclose(w[1], 1.5 - 0.4 - 0.5)


def test_eight_teams_deliver_every_object():
    """100 objects, 8 teams (two per side): the old rule (symmetric cuts into slivers, no edge
    windows) stalled with 72 of 100 delivered."""
    from topocli.teams.scenes import teams_scene

    from topocli.teams.solve import team_specs
    from topocli.teams.workspace import owners

    world = World.model_validate(teams_scene(100, 8, 1, radius=0.3))
    c = np.array([o.center for o in world.obstacles])
    r = np.array([o.radius for o in world.obstacles])
    specs = team_specs(world, c, r, 1.0)
    first = owners(c, team_workspaces(c, r, specs, 1.0, list(range(8)), 2 * (0.3 + 0.1 + 1.0)))
    outside = [o.id for o, k in zip(world.obstacles, first) if k < 0]
    assert outside == ["B71"]  # in no workspace at round 1: the recomputed workspaces take it later
    result = solve(world)
    assert result.status == "complete" and result.verification.passed
    assert result.totals.delivered == 100 and result.totals.wrong_colour == 0
    assert next(o for o in result.objects if o.id == "B71").basket is not None
    assert any(r.window is not None for t in result.teams for r in t.history)


def test_a_full_basket_is_the_reason_an_object_is_left():
    data = yaml.safe_load(SMALL.read_text())
    data["baskets"][0]["polygon"] = [[-1.0, -9.0], [0.0, -9.0], [0.0, -8.0], [-1.0, -8.0]]  # room for one disk
    result = solve(World.model_validate(data))
    assert result.status == "stalled" and result.verification.passed
    left = {o.id: o.reason for o in result.left}
    # two reds find their basket full; B3 sits behind R2, which a pull to the blue basket would drag
    assert set(left) == {"R2", "R3", "B3"}, left
    assert "red basket is full" in left["R2"] and "red basket is full" in left["R3"]
    assert "would drag R2 with it" in left["B3"] and "full" not in left["B3"]
    assert sum(o.basket == "red_bin" for o in result.objects) == 1
    assert sum(o.basket == "blue_bin" for o in result.objects) == 2


def test_dynamics_without_teams_is_bad_input(tmp_path):
    out = tmp_path / "run"
    res = CliRunner().invoke(app, ["separate", str(ROOT / "maps" / "separate" / "fig6_17.yaml"), "--dynamics",
                                   "--out", str(out)])
    assert res.exit_code == 2 and "--dynamics" in res.output
    assert not out.exists()


@pytest.mark.slow
def test_dynamics_option_simulates_every_transport_and_verifies_it():
    """--dynamics: every round's transport in the LCP dynamics, recorded and checked (a record
    that says the dynamics carried a disk into the other colour's basket fails the check)."""
    from topocli.teams.models import TeamsRequest
    from topocli.teams.verify import verify_teams

    world = World.model_validate(yaml.safe_load(SMALL.read_text()))
    result = solve(world, TeamsRequest(dynamics=True))
    records = [r for t in result.teams for r in t.history]
    assert records and all(r.dynamics is not None for r in records)
    assert result.status == "complete" and result.verification.passed
    assert all(set(r.dynamics.delivered) == set(r.enclosed) for r in records)
    first = records[0]
    oid = first.enclosed[0]
    first.dynamics.delivered[oid] = next(b.id for b in world.baskets if b.id != first.basket)
    ver = verify_teams(world, result.objects, result.teams, result.left)
    assert not next(c for c in ver.checks if c.name == "dynamics_transports").passed


def test_dynamics_pull_the_whole_loop_below_the_base_edge_first():
    """g_l, g_r lie on the base edge: the paths the dynamics follow first pull both ends straight
    down until the loop's top (the cable's highest point in the team's frame) is below that edge by
    more than the disks' radius, as the kinematic model and verify's pull sweep assume, then go to
    the planned mouth corners; a pull that would take them past the mouth's line stops
    LANE_CLEAR short of it and the rest of it runs straight on from the mouth. The robots never
    head back towards the field."""
    from topocli.teams.dynamics_check import LANE_CLEAR, pull_first_paths
    from topocli.teams.scenes import teams_scene

    world = World.model_validate(teams_scene(36, 4, 1, radius=0.3))
    result = solve(world)
    for team in result.teams:
        frame = Frame(SIDES[team.side])
        for rec in team.history:
            base = frame.rect_to_frame(rec.workspace)[1]
            top = frame.to_frame(np.asarray(rec.cable))[:, 1].max()
            corners = LineString([rec.transport[0][-1], rec.transport[1][-1]])
            length = LineString(rec.cable).length
            paths = pull_first_paths(rec, team.side, 0.3)
            m_top = frame.to_frame(np.asarray([rec.transport[0][-1]]))[0, 1]
            at_mouth = []
            for path, planned in zip(paths, rec.transport):
                p = frame.to_frame(path)
                assert abs(p[1, 0] - p[0, 0]) < 1e-6  # straight down (frame -y)
                assert (np.diff(p[:, 1]) <= 1e-9).all()  # never back towards the field
                assert p[1, 1] >= min(m_top + LANE_CLEAR, p[0, 1]) - 1e-6  # not past the mouth line first
                assert top - (p[0, 1] - p[-1, 1]) <= base - 0.3 - 0.5  # the loop translated by the pull
                mouth = next(k for k in range(len(p)) if corners.distance(Point(path[k])) < 1e-6)
                assert mouth >= len(p) - 2 and abs(p[-1, 0] - p[mouth, 0]) < 1e-6  # then straight on
                assert np.allclose(path[0], planned[0])
                at_mouth.append(path[mouth])
            # the taut cable can span the robots' points on the basket's mouth
            assert np.hypot(*(at_mouth[0] - at_mouth[1])) <= 0.8 * length + 1e-6


def test_sweep_margin_catches_a_disk_beside_the_cable():
    """A disk 0.8 m beside a vertical cable segment is not under the pull, but the dynamics sweep
    it: with the measured margin (the default under --dynamics) the planner counts it as caught."""
    from topocli.teams.models import TeamsRequest
    from topocli.teams.transport import SWEEP_MARGIN, pull_catches

    cable = np.array([[0.0, 0.0], [0.0, 5.0], [3.0, 5.0], [3.0, 0.0]])
    centres, radii = np.array([[1.5, 3.0], [-1.1, 3.0]]), np.array([0.3, 0.3])
    assert pull_catches(cable, centres, radii, {0}) == []
    assert pull_catches(cable, centres, radii, {0}, margin=SWEEP_MARGIN) == [1]
    assert TeamsRequest(dynamics=True).effective_sweep_margin() == SWEEP_MARGIN
    assert TeamsRequest().effective_sweep_margin() == 0.0


@pytest.mark.slow
def test_dynamics_carry_out_a_transport_the_old_pull_left_in_the_workspace():
    """100/4 scene, team bottom, round 4: with the robots stopping on the base edge the dynamics
    carried none of its 4 enclosed disks out; pulling the loop out first carries all 4 and moves
    no other disk."""
    from topocli.teams.dynamics_check import simulate_round
    from topocli.teams.scenes import teams_scene

    world = World.model_validate(teams_scene(100, 4, 1, radius=0.3))
    result = solve(world)
    out = simulate_round(world, result.teams, "bottom", 4)
    assert out["enclosed"] == 4 and out["carried_out"] == 4 and out["others_moved"] == []
