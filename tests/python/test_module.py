"""The Python module sitenav: maps, planner, results, simulation, errors, the GIL."""
import json
import math
import re
import threading
import time

import numpy as np
import pytest

import sitenav
from conftest import FIG13, FIG14_MAP, ROOT, run_cli


def yard(rows=40, cols=60):
    """A fenced yard, row 0 = the bottom row."""
    occ = np.zeros((rows, cols), dtype=bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    return occ


def without_time(text):
    return re.sub(r'"planning_time_ms": [^,\n]+', '"planning_time_ms": 0', text)


def test_load_map_reads_every_format_the_cli_reads(tmp_path):
    m = sitenav.load_map(str(FIG14_MAP))
    assert (m.width, m.height, m.resolution, m.origin) == (90, 50, 1.0, (0.0, 0.0))
    assert m.to_array().shape == (50, 90) and m.to_array().dtype == bool
    # MovingAI: the file's first row is the top, i.e. the array's last row.
    movingai = tmp_path / "tiny.map"
    movingai.write_text("type octile\nheight 3\nwidth 4\nmap\n@...\n....\n....\n")
    a = sitenav.load_map(str(movingai)).to_array()
    assert a.shape == (3, 4) and a[2, 0] and a.sum() == 1


def test_from_array_row_zero_is_the_bottom():
    occ = np.zeros((10, 20), dtype=bool)
    occ[0, 3] = True  # bottom row, column 3
    m = sitenav.GridMap.from_array(occ, resolution=0.5, origin=(10.0, -2.0))
    assert (m.width, m.height, m.resolution, m.origin) == (20, 10, 0.5, (10.0, -2.0))
    assert np.array_equal(m.to_array(), occ)
    # The cell (3, 0) covers x 11.5..12, y -2..-1.5: a start there is in an obstacle.
    r = sitenav.Planner(m, vehicle={"defaults": "thor", "width": 0.4, "length_front": 0.4,
                                    "length_rear": 0.1, "wheelbase": 0.3}).plan(
        start=(11.75, -1.75, 0.0), goal=(15.0, 1.0, 0.0))
    assert r.status == "start_occupied"


def test_plan_matches_the_cli_byte_for_byte(cli, tmp_path):
    planner = sitenav.Planner(sitenav.load_map(str(FIG14_MAP)))
    for sx, sy, syaw, gx, gy, gyaw in [(25, 20, 0, 25, 25, 180), (25, 20, 0, 40, 30, 90), (25, 20, 0, 0.5, 0.5, 0)]:
        r = planner.plan(start=(sx, sy, math.radians(syaw)), goal=(gx, gy, math.radians(gyaw)))
        out = tmp_path / "plan.json"
        run_cli(cli, "plan", "--map", FIG14_MAP, "--start", f"{sx},{sy},{syaw}", "--goal", f"{gx},{gy},{gyaw}",
                "-o", out)
        assert without_time(r.to_json()) == without_time(out.read_text()), (sx, sy, gx, gy)


def test_plan_result_fields():
    r = sitenav.Planner(sitenav.load_map(str(FIG14_MAP))).plan(start=(25, 20, 0), goal=(25, 25, math.pi))
    assert r.status == "ok" and r.reason == "none" and r.ok and bool(r)
    assert r.stats["length_m"] > 5 and "strategy" in r.stats and "planning_time_ms" in r.stats
    s = r.samples
    assert s.ndim == 2 and s.shape[1] == 7 and s.shape[0] > 10
    assert set(np.unique(s[:, 5])) <= {1.0, -1.0}
    assert np.all(np.diff(s[:, 0]) <= 0.25 + 1e-9) and s[-1, 0] == pytest.approx(r.stats["length_m"], abs=1e-6)
    assert s[0, 1:3] == pytest.approx([25, 20]) and s[-1, 1:3] == pytest.approx([25, 25])
    assert len(r.segments) == r.stats["direction_changes"] + 1
    assert r.segments[0]["direction"] in ("forward", "backward")
    assert r.segments[0]["waypoints"].shape[1] == 3
    doc = json.loads(r.to_json())
    assert len(doc["samples"]) == s.shape[0] and doc["samples"][-1]["s"] == pytest.approx(s[-1, 0])


def test_failed_plan_is_a_status_not_an_exception():
    r = sitenav.Planner(sitenav.GridMap.from_array(yard())).plan(start=(20, 20, 0), goal=(0.5, 0.5, 0))
    assert r.status == "goal_occupied" and not r.ok and r.samples.shape == (0, 7) and r.segments == []


def test_vehicle_and_config_from_dicts_and_files():
    m = sitenav.load_map(str(FIG14_MAP))
    by_file = sitenav.Planner(m, vehicle=str(ROOT / "vehicles/thor.yaml"), config={"gear_change_cost": 20})
    by_default = sitenav.Planner(m, vehicle=None, config=None)
    a = by_file.plan(start=(25, 20, 0), goal=(40, 30, math.pi / 2))
    b = by_default.plan(start=(25, 20, 0), goal=(40, 30, math.pi / 2))
    assert a.status == b.status == "ok"
    c = sitenav.Planner(m, config={"trajectory": {"curve_shortcut": False}}).plan(
        start=(25, 20, 0), goal=(25, 25, math.pi))
    assert c.ok and c.stats["curves"] == 0


@pytest.mark.parametrize("kwargs, words", [
    ({"vehicle": {"wheelbase": -1}}, ["vehicle", "wheelbase"]),
    ({"vehicle": {"wheel_base": 2.8}}, ["vehicle", "wheel_base"]),
    ({"config": {"gear_change_cost": "a lot"}}, ["config", "gear_change_cost"]),
    ({"config": "/nonexistent/planner.yaml"}, ["/nonexistent/planner.yaml"]),
    ({"vehicle": 3}, ["vehicle"]),
])
def test_bad_settings_raise_value_error_naming_the_key(kwargs, words):
    with pytest.raises(ValueError) as e:
        sitenav.Planner(sitenav.load_map(str(FIG14_MAP)), **kwargs)
    for w in words:
        assert w in str(e.value)


def test_bad_inputs_raise_value_error():
    with pytest.raises(ValueError, match="nonexistent.grid"):
        sitenav.load_map("/nonexistent.grid")
    with pytest.raises(ValueError, match="2-D"):
        sitenav.GridMap.from_array(np.zeros(5, dtype=bool))
    with pytest.raises(ValueError, match="resolution"):
        sitenav.GridMap.from_array(yard(), resolution=0.0)
    p = sitenav.Planner(sitenav.GridMap.from_array(yard()))
    with pytest.raises(ValueError, match="time_budget_s"):
        p.plan(start=(20, 20, 0), goal=(30, 20, 0), time_budget_s=-1)
    with pytest.raises(ValueError, match="start"):
        p.plan(start=(math.nan, 20, 0), goal=(30, 20, 0))
    with pytest.raises(ValueError, match="invalid_input"):
        p.plan(start=(500, 20, 0), goal=(30, 20, 0))
    with pytest.raises(ValueError, match="runs"):
        sitenav.simulate(str(FIG13), runs=0)
    with pytest.raises(ValueError, match="nonexistent.yaml"):
        sitenav.simulate("/nonexistent.yaml")


def test_time_budget_is_per_query():
    p = sitenav.Planner(sitenav.load_map(str(FIG14_MAP)))
    r = p.plan(start=(25, 20, 0), goal=(25, 25, math.pi), time_budget_s=5.0)
    assert r.ok


def test_simulate_one_run_matches_the_cli(cli, tmp_path):
    res = sitenav.simulate(str(FIG13))
    out = tmp_path / "result.json"
    run_cli(cli, "simulate", FIG13, "-o", out)
    want = json.loads(out.read_text())
    assert res["status"] == want["status"] == "reached"
    for key in ("final_position_error_m", "final_heading_error_deg", "rms_lateral_error_m", "distance_m"):
        assert res[key] == want[key], key
    trace = res["trace"]
    assert isinstance(trace, np.ndarray) and trace.shape == (len(want["trace"]), 6)
    assert np.allclose(trace, np.array(want["trace"], dtype=float))
    assert res["estimates"].shape == (trace.shape[0], 3)


def test_simulate_runs_gives_runs_and_summary():
    res = sitenav.simulate(str(ROOT / "scenarios/paper/fig15a_parallel_gps1.yaml"), runs=3, seed=7, threads=2)
    assert len(res["runs"]) == 3 and "summary" in res and "trace" not in res
    again = sitenav.simulate(str(ROOT / "scenarios/paper/fig15a_parallel_gps1.yaml"), runs=3, seed=7, threads=1)
    assert [r["final_position_error_m"] for r in res["runs"]] == [r["final_position_error_m"] for r in again["runs"]]


def test_the_gil_is_released_while_simulating():
    done = threading.Event()
    result = {}

    def drive():
        result["r"] = sitenav.simulate(str(ROOT / "scenarios/paper/fig12b_passages.yaml"), runs=30, threads=1)
        done.set()

    t = threading.Thread(target=drive)
    ticks = 0
    t0 = time.monotonic()
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    elapsed = time.monotonic() - t0
    assert result["r"]["summary"]["success_rate"] == 1.0
    # Held GIL: the loop would not run at all until the drive ends.
    assert elapsed > 0.1 and ticks >= 0.3 * elapsed / 0.0015, (ticks, elapsed)


def test_the_example_script_runs(tmp_path):
    import os
    import subprocess
    import sys
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.abspath(sitenav.__file__)))
    r = subprocess.run([sys.executable, str(ROOT / "examples/python/plan_and_plot.py"), str(FIG14_MAP),
                        str(tmp_path / "plot.png")], capture_output=True, text=True, timeout=300, cwd=tmp_path,
                       env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.startswith("ok (none):")


def test_planning_from_threads_gives_the_sequential_plans():
    # One planner shared by several threads (the GIL is released): the same plans as one by one.
    p = sitenav.Planner(sitenav.load_map(str(FIG14_MAP)), config={"time_budget_s": 10})
    queries = [((25, 20, 0), (25, 25, math.pi)), ((25, 20, 0), (40, 30, math.pi / 2)),
               ((10, 10, 0), (60, 40, 0)), ((25, 20, 0), (70, 10, -math.pi / 2))] * 2
    one_by_one = [without_time(p.plan(start=a, goal=b).to_json()) for a, b in queries]
    parallel = [None] * len(queries)

    def work(i):
        parallel[i] = without_time(p.plan(start=queries[i][0], goal=queries[i][1]).to_json())

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(queries))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert parallel == one_by_one


def test_paths_may_be_pathlib_paths():
    import pathlib
    m = sitenav.load_map(pathlib.Path(FIG14_MAP))
    p = sitenav.Planner(m, vehicle=pathlib.Path(ROOT / "vehicles/thor.yaml"))
    assert p.plan(start=(25, 20, 0), goal=(25, 25, math.pi)).ok
    assert sitenav.simulate(pathlib.Path(FIG13))["status"] == "reached"
    with pytest.raises(ValueError, match="path"):
        sitenav.load_map(3)
