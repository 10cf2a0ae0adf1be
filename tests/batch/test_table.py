"""The results table's cost and state columns read from each command's plan.json."""

from __future__ import annotations

from topocli.batch.table import cheapest_cost, from_csv, states, to_csv


def test_cheapest_cost_per_command() -> None:
    assert cheapest_cost({"classes": [{"cost": 5.5}, {"cost": 4.25}, {"cost": None}]}) == 4.25
    assert cheapest_cost({"trajectories": [{"cost": 2.316789}, {"cost": 2.239303}], "failed": []}) == 2.239303
    assert cheapest_cost({"cost": 64}) == 64.0 and isinstance(cheapest_cost({"cost": 64}), float)
    assert cheapest_cost({"cost": True}) is None  # a flag is not a cost
    assert cheapest_cost({"plan": {"steps": 3}, "mode": "ground"}) is None  # tow: no single cost


def test_states_per_command() -> None:
    assert states({"stats": {"expanded": 120}}) == 120
    assert states({"stats": {"states_expanded": 30658, "searches": [{"expanded": 15502}]}}) == 30658
    assert states({"stats": {"expanded": [3, 4]}}) == 7
    assert states({"stats": {"cycles": 4}}) is None and states({"stats": None}) is None


def test_csv_reads_back_typed() -> None:
    row = {"job_id": "ab", "command": "classes", "world": "w.yaml", "options": "{}", "seed": 3, "scen_file": None,
           "scen_row": None, "bucket": None, "status": "ok", "exit_code": -9, "cost": 0.1 + 0.2,
           "optimal_length": None, "optimal_match": False, "states": 7, "seconds": 1.5, "peak_mib": 80.25,
           "attempts": 2, "message": "killed, by signal 9", "path": None}
    assert from_csv(to_csv([row])) == [row]
