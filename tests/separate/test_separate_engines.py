"""`separate`'s robot search (the engine's class_key="group"): the compiled kernel and the
Python reference agree exactly, marks, stats and cell counts."""

from topocli.separate.problem import build_problem
from topocli.separate.search import RobotSearch


def stats(st):
    return (st.expanded, st.pushed, st.pruned, st.truncated, st.exhausted, st.max_cost_reached, st.found)


def test_separate_robot_searches_agree_between_engines(small_world):
    problem = build_problem(small_world)
    for robot in (0, 1):
        out = []
        for engine in ("python", "compiled"):
            S = RobotSearch(problem, robot, max_states=20_000, engine=engine, count_cells=True)
            marks = [(round(b.cost, 9), b.side, b.word, b.vertex, tuple(b.vertices), b.down_key) for b in S]
            out.append((marks, stats(S.stats), S.cell_counts))
        assert len(out[0][0]) > 5
        assert out[0] == out[1]
        word = out[0][0][3][2]
        side = out[0][0][3][1]
        one = [next(iter(RobotSearch(problem, robot, target=word, target_side=side, engine=e)))
               for e in ("python", "compiled")]
        assert one[0] == one[1] and one[0].word == word
