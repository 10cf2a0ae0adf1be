"""separate --teams --dynamics as a closed loop: each round plans from where the simulated
transports left the objects, the final positions are the simulated ones, and the verification
replays the recorded positions. The fast tests replace the LCP simulation by a scripted one (the
loop, not the physics, is under test); the slow one runs the real dynamics."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from shapely.geometry import Point, Polygon
from typer.testing import CliRunner

import topocli.teams.dynamics_check as dynamics_check
import topocli.teams.solve as teams_solve
from topocli.cli import app
from topocli.teams.models import TeamsRequest
from topocli.teams.verify import verify_teams
from topocli.world.model import World

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "maps" / "separate" / "teams_small.yaml"


def _world() -> World:
    return World.model_validate(yaml.safe_load(SMALL.read_text()))


def _scripted(nudges: dict[str, tuple[float, float]], into: dict[str, str] | None = None):
    """A stand-in for ``simulate_transport``: the enclosed disks end in a row inside the basket
    (or in ``into``'s basket), and on its first transport each disk named in ``nudges`` is moved
    there (once)."""
    world = _world()
    polys = {b.id: Polygon(b.polygon) for b in world.baskets}
    done: set[str] = set()

    def fake(rec, side, ids, centres, radii, basket, **_):
        final = np.array(centres, dtype=float).reshape(-1, 2).copy()
        for k, oid in enumerate(ids):
            if oid in rec.enclosed:
                target = polys[(into or {}).get(oid, rec.basket)]
                held = sum(1 for j, other in enumerate(ids) if target.contains(Point(final[j])))
                x0, y0, _, _ = target.bounds
                final[k] = (x0 + 0.6 + 0.7 * held, y0 + 0.6)
            elif oid in nudges and oid not in done:
                final[k] = nudges[oid]
                done.add(oid)
        moved = [oid for oid, a, b in zip(ids, centres, final) if oid not in rec.enclosed and np.hypot(*(b - a)) > 0.1]
        return {"simulated": 10.0, "finished": True, "ids": list(ids), "final": final,
                "carried_ids": list(rec.enclosed), "others_moved": moved}

    return fake


def test_the_next_round_plans_from_where_the_transport_left_a_nudged_disk(monkeypatch):
    """Round 1 takes R1 and (scripted) nudges B1 from (4.2, 2.1) to (5.0, 3.4): every later round
    must see B1 there (an open loop would plan from its start position), and the verification
    replays it there."""
    monkeypatch.setattr(dynamics_check, "simulate_transport", _scripted({"B1": (5.0, 3.4)}))
    seen: list[dict[str, tuple[float, float]]] = []
    real = teams_solve.plan_in

    def spy(rect, scene, classes, window=False):
        seen.append({oid: tuple(map(float, c)) for oid, c in zip(scene.ids, scene.centres)})
        return real(rect, scene, classes, window)

    monkeypatch.setattr(teams_solve, "plan_in", spy)
    result = teams_solve.solve(_world(), TeamsRequest(dynamics=True))
    first = result.teams[0].history[0]
    assert first.enclosed == ["R1"] and first.dynamics.others_moved == ["B1"]
    assert first.dynamics.positions["B1"] == (5.0, 3.4)
    later = [s for s in seen if "R1" not in s and "B1" in s]  # the bottom team's frame is the world's
    assert later and all(s["B1"] == (5.0, 3.4) for s in later)
    assert result.status == "complete" and result.verification.passed, result.verification
    # the final positions are the simulated ones, inside the baskets of their colours
    polys = {b.id: Polygon(b.polygon) for b in _world().baskets}
    assert all(polys[o.basket].contains(Point(o.final)) for o in result.objects)
    # a record that does not replay to the final positions fails the verification
    last = next(r for t in result.teams for r in t.history if "B1" in r.dynamics.positions and r.round > 1)
    last.dynamics.positions["B1"] = (0.0, 0.0)
    ver = verify_teams(_world(), result.objects, result.teams, result.left)
    assert not next(c for c in ver.checks if c.name == "final_in_basket_of_colour").passed


def test_a_wrong_colour_delivery_by_the_dynamics_is_never_ok(monkeypatch):
    """The (scripted) dynamics carry R1 into the blue basket: counted as a wrong-colour delivery,
    and the result fails its verification."""
    monkeypatch.setattr(dynamics_check, "simulate_transport", _scripted({}, into={"R1": "blue_bin"}))
    result = teams_solve.solve(_world(), TeamsRequest(dynamics=True))
    assert result.totals.wrong_colour == 1
    failed = {c.name for c in result.verification.checks if not c.passed}
    assert {"wrong_colour_deliveries_zero", "dynamics_transports"} <= failed
    assert result.status == "unverified"


def test_a_disk_pushed_out_of_the_world_is_left_and_fails_the_check(monkeypatch):
    monkeypatch.setattr(dynamics_check, "simulate_transport", _scripted({"B3": (40.0, 40.0)}))
    result = teams_solve.solve(_world(), TeamsRequest(dynamics=True))
    assert result.status == "stalled" and [o.id for o in result.left] == ["B3"]
    assert "out of the world's workspace" in result.left[0].reason
    check = next(c for c in result.verification.checks if c.name == "dynamics_transports")
    assert not check.passed and "B3" in check.detail


def test_sweep_margin_option(tmp_path):
    out = tmp_path / "bad"
    res = CliRunner().invoke(app, ["separate", str(SMALL), "--teams", "--sweep-margin", "-0.5", "--out", str(out)])
    assert res.exit_code == 2 and "--sweep-margin" in res.output and not out.exists()
    import json

    good = tmp_path / "good"
    res = CliRunner().invoke(app, ["separate", str(SMALL), "--teams", "--sweep-margin", "0.7", "--out", str(good)])
    assert res.exit_code == 0, res.output
    assert json.loads((good / "manifest.json").read_text())["options"]["sweep_margin"] == 0.7
    plain = tmp_path / "plain"
    assert CliRunner().invoke(app, ["separate", str(SMALL), "--teams", "--out", str(plain)]).exit_code == 0
    assert json.loads((plain / "manifest.json").read_text())["options"]["sweep_margin"] == 0.0


@pytest.mark.slow
def test_dynamics_36_objects_complete_in_the_closed_loop():
    """36 objects, 4 teams, the real LCP dynamics, no sweep margin (the plain plans): two
    transports nudge a disk in the field (round 1 R35, round 7 B33); each is planned later from
    where it went and every disk ends (simulated) inside the basket of its colour."""
    from topocli.teams.scenes import teams_scene

    world = World.model_validate(teams_scene(36, 4, 1, radius=0.3))
    result = teams_solve.solve(world, TeamsRequest(dynamics=True, sweep_margin=0.0))
    assert result.status == "complete" and result.verification.passed and result.totals.wrong_colour == 0
    recs = [r for t in result.teams for r in t.history]
    nudged = {oid: r.round for r in recs for oid in r.dynamics.others_moved}
    assert nudged, "no transport nudged a disk in the field: the scene no longer tests the closed loop"
    start = {o.id: o.center for o in world.obstacles}
    for oid, rnd in nudged.items():
        taken = next(r for r in recs if oid in r.enclosed)
        assert taken.round > rnd  # planned again after the nudge, from the nudged position:
        at = next(r.dynamics.positions[oid] for r in recs if r.round == rnd and oid in r.dynamics.positions)
        assert np.hypot(at[0] - start[oid][0], at[1] - start[oid][1]) > 0.1
    polys = {b.id: Polygon(b.polygon) for b in world.baskets}
    kinds = {b.id: b.kind for b in world.baskets}
    for o in result.objects:
        assert polys[o.basket].contains(Point(o.final).buffer(0.3)) and kinds[o.basket] == o.kind


def test_a_disk_left_outside_the_field_twice_is_not_planned_again(monkeypatch):
    """The (scripted) dynamics leave B2 beside the field, at (20, 3), every time it is enclosed.
    It is planned once more (a workspace may reach it), but after STRAND_AFTER such transports no
    workspace reaches it (on 196/8 a team whose workspace grew to such a disk beside its basket
    pulled it on, round after round, out of the world): it is left, with why."""
    world = _world()
    polys = {b.id: Polygon(b.polygon) for b in world.baskets}
    fake = _scripted({})

    def strand(rec, side, ids, centres, radii, basket, **kw):
        out = fake(rec, side, ids, centres, radii, basket, **kw)
        if "B2" in rec.enclosed:
            out["final"][ids.index("B2")] = (20.0, 3.0)
        return out

    monkeypatch.setattr(dynamics_check, "simulate_transport", strand)
    result = teams_solve.solve(world, TeamsRequest(dynamics=True))
    rounds = [r.round for t in result.teams for r in t.history if "B2" in r.enclosed]
    assert len(rounds) == teams_solve.STRAND_AFTER == 2
    assert result.status == "stalled" and [o.id for o in result.left] == ["B2"]
    assert "2 simulated transports left it outside the field" in result.left[0].reason
    assert "(20.00, 3.00)" in result.left[0].reason
    others = [o for o in result.objects if o.id != "B2"]
    assert all(polys[o.basket].contains(Point(o.final)) for o in others)


def test_the_deposit_leg_brings_a_bundle_beside_the_mouth_to_the_basket_middle():
    """A team on the right (frame -y is world +x): its bundle came to rest near the mouth's upper
    corner, next to the neighbouring basket (196/8: three reds then lay in the blue one). The
    deposit leg moves the robots sideways too, by the bundle's offset from the basket's middle,
    but no robot beyond the basket's side (the loop would shove its disks out), and only forward
    (never back towards the field)."""
    from topocli.teams.frame import SIDES, Frame

    frame = Frame(SIDES["right"])
    basket = [(66.0, 2.3), (66.0, 13.5), (74.0, 13.5), (74.0, 2.3)]  # middle (70, 7.9)
    robots = np.array([[66.0, 7.4], [66.0, 8.4]])
    bundle = np.array([[67.5, 11.5], [67.9, 12.0], [68.5, 12.2]])
    left, right = dynamics_check.deposit_paths(robots, bundle, basket, frame)
    step = left[1] - left[0]
    assert np.allclose(right[1] - right[0], step)
    assert np.allclose(bundle.mean(axis=0) + step, (70.0, 7.9))
    # further to the side: the robots go sideways only as far as the basket's side
    left, right = dynamics_check.deposit_paths(robots, bundle + (0.0, 2.5), basket, frame)
    assert np.isclose(left[1][1], 2.3) and np.isclose(right[1][1], 3.3)
    # a bundle deeper than the middle but to the side: sideways only
    left, _ = dynamics_check.deposit_paths(robots, bundle + (4.0, 0.0), basket, frame)
    assert np.allclose(left[1] - left[0], (0.0, 7.9 - bundle[:, 1].mean()))
    # at the middle: no leg
    assert dynamics_check.deposit_paths(robots, np.array([[70.2, 7.8]]), basket, frame) is None


def test_the_robots_reach_the_mouth_narrower_than_it_is_wide():
    """The robots end the approach symmetric about the mouth's middle, MOUTH_SHARE of its width
    apart (room for the deposit leg's sideways move), or 0.8 of the cable if that is less."""
    from topocli.teams.models import RoundRecord

    rec = RoundRecord(round=1, workspace=(0.0, 0.0, 10.0, 10.0), window=None, colour="red", basket="red_bin",
                      enclosed=["R1"], cost_left=1.0, cost_right=1.0, delta=1.0, efficiency=1.0,
                      left_path=[(4.0, 0.0)], right_path=[(6.0, 0.0)],
                      cable=[(4.0, 0.0), (-10.0, 8.0), (20.0, 8.0), (6.0, 0.0)],  # 62 m, 0.8 of it > 6 m
                      transit=[[(4.0, -1.0), (4.0, 0.0)], [(6.0, -1.0), (6.0, 0.0)]],
                      transport=[[(4.0, 0.0), (4.0, 0.0), (-4.0, -7.0)], [(6.0, 0.0), (6.0, 0.0), (2.0, -7.0)]],
                      path_length=1.0, time=1.0)
    left, right = dynamics_check.pull_first_paths(rec, "bottom", 0.3)  # mouth (-4, -7) to (2, -7)
    share = dynamics_check.MOUTH_SHARE
    assert share < 1.0
    # the mouth point, then (the pull is 9.3 m, 6 of it before the mouth) straight on
    assert np.allclose(left[-2], (-1.0 - 3.0 * share, -7.0)) and np.allclose(right[-2], (-1.0 + 3.0 * share, -7.0))
    assert np.allclose(left[-1], left[-2] - (0.0, 3.3)) and np.allclose(right[-1], right[-2] - (0.0, 3.3))


def _record(cable, transport, workspace=(0.0, 0.0, 10.0, 10.0)):
    from topocli.teams.models import RoundRecord

    return RoundRecord(round=1, workspace=workspace, window=None, colour="red", basket="red_bin", enclosed=["R1"],
                       cost_left=1.0, cost_right=1.0, delta=1.0, efficiency=1.0, left_path=[cable[0]],
                       right_path=[cable[-1]], cable=cable, transit=[[cable[0]], [cable[-1]]], transport=transport,
                       path_length=1.0, time=1.0)


def test_the_pull_never_takes_the_robots_past_the_mouth_line_and_back():
    """A tall loop (its top 9 m above the base edge, the mouth 5 m below it): the straight pull
    (10.3 m) would take the robots 5.3 m past the mouth's line, beside the basket, and back up to
    the mouth (196/8: the cable then swept the disks already in the baskets out of their mouths).
    The robots stop LANE_CLEAR short of the line, go to the mouth and on straight in: along both
    paths the frame y (here world y) never rises, and nowhere beyond the line but inside the
    mouth's span. A short loop keeps its whole straight pull before the mouth."""
    tall = _record([(0.0, 0.0), (3.0, 9.0), (7.0, 9.0), (10.0, 0.0)],
                   [[(0.0, 0.0), (0.0, 0.0), (3.0, -5.0)], [(10.0, 0.0), (10.0, 0.0), (7.0, -5.0)]])
    for path in dynamics_check.pull_first_paths(tall, "bottom", 0.3):
        assert (np.diff(path[:, 1]) <= 1e-9).all()
        beyond = path[path[:, 1] < -5.0 - 1e-9]
        assert len(beyond) and ((beyond[:, 0] >= 3.0) & (beyond[:, 0] <= 7.0)).all()
        assert np.isclose(path[1, 1], -5.0 + dynamics_check.LANE_CLEAR)
        assert np.isclose(path[-1, 1], -5.0 - (10.3 - 4.0))  # what is left of the pull, from the mouth on
    short = _record([(0.0, 0.0), (5.0, 1.0), (10.0, 0.0)],
                    [[(0.0, 0.0), (0.0, 0.0), (3.0, -5.0)], [(10.0, 0.0), (10.0, 0.0), (7.0, -5.0)]])
    left, _ = dynamics_check.pull_first_paths(short, "bottom", 0.3)
    assert np.isclose(left[1, 1], -2.3) and (left[:, 1] >= -5.0 - 1e-9).all()


def test_a_deposit_does_not_push_the_held_disks_out_of_the_far_side():
    """Bottom team (frame = world), basket x 0..8, y -18..-10 (mouth at y = -10, middle (4, -14)).
    Held disks lying near the far side in the bundle's way: the bundle stops in front of them
    (196/8 seed 2: bundles driven to the middle each time pushed one across the far side). Held
    disks at the middle, with room behind them: the bundle goes to the middle. No robot's sideways
    move runs into held disks between the robots, and a bundle disk still across the mouth's line
    is taken in however short the move."""
    from topocli.teams.frame import SIDES, Frame

    frame = Frame(SIDES["bottom"])
    basket = [(0.0, -18.0), (8.0, -18.0), (8.0, -10.0), (0.0, -10.0)]
    robots = np.array([[2.0, -11.0], [6.0, -11.0]])
    bundle, rb = np.array([[4.0, -9.0], [4.6, -9.0]]), np.array([0.3, 0.3])
    gap = dynamics_check.HELD_GAP
    deep = np.array([[4.0, -17.4 + 0.6 * k] for k in range(7)])  # from 0.3 m off the far side to y = -13.5
    left, right = dynamics_check.deposit_paths(robots, bundle, basket, frame, deep, rb, np.full(7, 0.3))
    step = left[1] - left[0]
    assert np.allclose(step, (-0.3, (-13.8 + 0.3 + gap + 0.3) + 9.0))  # its lowest point gap above the held
    assert np.allclose(right[1] - right[0], step)
    # the same pile but no deeper than the middle: the bundle goes to the middle
    left, _ = dynamics_check.deposit_paths(robots, bundle, basket, frame, deep[:2], rb, rb)
    assert np.allclose(left[1] - left[0], (-0.3, -5.0))
    middle = np.array([[4.0, -14.5]])  # 3.2 m of room behind it: pushed a little, the bundle to the middle
    left, _ = dynamics_check.deposit_paths(robots, bundle, basket, frame, middle, rb, rb[:1])
    assert np.allclose(left[1] - left[0], (-0.3, -5.0))
    # the bundle far to the right: unclipped, the left robot would run into the held disk at x 3
    side = dynamics_check.deposit_paths(robots, bundle + (3.0, -5.0), basket, frame, np.array([[4.5, -16.0]]), rb,
                                        rb[:1])
    assert side is not None and np.isclose(side[1][1][0], 4.5 + 0.3 + gap)
    unclipped = dynamics_check.deposit_paths(robots, bundle + (3.0, -5.0), basket, frame)
    assert unclipped is not None and np.isclose(unclipped[1][1][0], 4.0)  # the basket's side clip alone
    # across the mouth's line, 0.4 m above its target (-10.6): a leg all the same
    across = np.array([[4.0, -10.2]])
    held = np.array([[4.0, -17.0 + 0.4 * k] for k in range(15)])
    leg = dynamics_check.deposit_paths(robots, across, basket, frame, held, rb[:1], np.full(15, 0.3))
    assert leg is not None and leg[0][1][1] < leg[0][0][1]
    inside = across - (0.0, 0.2)
    assert dynamics_check.deposit_paths(robots, inside, basket, frame, held, rb[:1], np.full(15, 0.3)) is None


def test_in_loop():
    joints = np.array([[0.0, 0.0], [0.0, 4.0], [2.0, 6.0], [4.0, 4.0], [4.0, 0.0]])
    assert dynamics_check.in_loop(joints, np.array([2.0, 3.0]))
    assert not dynamics_check.in_loop(joints, np.array([5.0, 3.0]))
    assert not dynamics_check.in_loop(joints, np.array([2.0, -1.0]))


def test_the_simulator_rays_are_turned_only_when_two_disks_share_a_ray_line():
    """196/8 seed 3 starts B171 and R185 at the same x (10.97): rays along +y from both lie on one
    line, which the simulator's word tracking (``RaySet``) refuses. The direction is then turned a
    little, and left exactly as it is otherwise."""
    from topocli.topology.rays import RaySet

    up = np.array([0.0, 1.0])
    assert dynamics_check.ray_direction(up, np.array([[10.97, 3.0], [11.5, 8.0]])) == (0.0, 1.0)
    shared = np.array([[10.97, 3.0], [10.97, 8.0], [12.0, 1.0]])
    d = dynamics_check.ray_direction(up, shared)
    assert d != (0.0, 1.0) and np.isclose(np.hypot(*d), 1.0) and d[1] > 0.999
    RaySet(points=shared, direction=d)  # accepted


def test_a_disk_left_past_a_basket_mouth_line_is_not_planned_again(monkeypatch):
    """The (scripted) dynamics leave B2 beside the red basket, at (-6, -8): past the mouth line
    (y = -7) less a disk and the margin (-5.7). A workspace reaching it would have its base edge
    beside the baskets, below their mouths: B2 is never enclosed again and is left, with why."""
    world = _world()
    fake = _scripted({})

    def strand(rec, side, ids, centres, radii, basket, **kw):
        out = fake(rec, side, ids, centres, radii, basket, **kw)
        if "B2" in rec.enclosed:
            out["final"][ids.index("B2")] = (-6.0, -8.0)
        return out

    monkeypatch.setattr(dynamics_check, "simulate_transport", strand)
    result = teams_solve.solve(world, TeamsRequest(dynamics=True))
    assert len([r for t in result.teams for r in t.history if "B2" in r.enclosed]) == 1
    assert result.status == "stalled" and [o.id for o in result.left] == ["B2"]
    assert "past a basket's mouth line" in result.left[0].reason and "(-6.00, -8.00)" in result.left[0].reason
