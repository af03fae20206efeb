"""The Python module sitenav: maps, planner, results, simulation, errors, the GIL."""
import json
import math
import pathlib
import resource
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
    with pytest.raises(ValueError, match=r"start: \(500, 20\) lies outside the map \(x in \[0, 60\] m"):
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


def ticks_while(work):
    """Runs work() in a thread; returns (its result, the main thread's 1 ms ticks meanwhile, s)."""
    done = threading.Event()
    result = {}

    def run():
        result["r"] = work()
        done.set()

    t = threading.Thread(target=run)
    ticks = 0
    t0 = time.monotonic()
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    return result["r"], ticks, time.monotonic() - t0


def test_the_gil_is_released_while_simulating():
    result, ticks, elapsed = ticks_while(
        lambda: sitenav.simulate(str(ROOT / "scenarios/paper/fig12b_passages.yaml"), runs=30, threads=1))
    assert result["summary"]["success_rate"] == 1.0
    # Held GIL: the loop would not run at all until the drive ends.
    assert elapsed > 0.1 and ticks >= 0.3 * elapsed / 0.0015, (ticks, elapsed)


def test_the_gil_is_released_while_preparing_and_planning():
    # A 3000 x 3000 cell map of 0.1 m: preparing the site takes a few tenths of a second.
    occ = yard(3000, 3000)
    occ[1200:1300, 400:2600] = True
    m = sitenav.GridMap.from_array(occ, resolution=0.1)
    queries = [((20, 20, 0), (280, 280, math.pi / 2)), ((40, 200, 0), (240, 60, math.pi))] * 3

    def prepare_and_plan():
        p = sitenav.Planner(m, config={"time_budget_s": 30})
        return [p.plan(start=a, goal=b).status for a, b in queries]

    statuses, ticks, elapsed = ticks_while(prepare_and_plan)
    assert statuses == ["ok"] * len(queries)
    # Held GIL: the loop would not run while the site is prepared and the queries planned.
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


# --- issue 27: a complete module ---------------------------------------------------------------

def test_simulate_from_objects_is_the_scenario_file(cli, tmp_path):
    # fig13_parallel.yaml given as objects: the same run, row for row.
    m = sitenav.load_map(str(ROOT / "scenarios/paper/maps/fig13_parallel.grid"))
    res = sitenav.simulate(m, (25.0, 20.0, 0.0), (25.0, 25.0, 0.0),
                           planner={"trajectory": {"curve_shortcut": False}},
                           localization={"mode": "exact"},
                           simulation={"dt_s": 0.01, "max_time_s": 300, "seed": 1})
    out = tmp_path / "result.json"
    run_cli(cli, "simulate", FIG13, "-o", out)
    want = json.loads(out.read_text())
    assert isinstance(res, dict) and isinstance(res, sitenav.SimulationResult)
    assert set(want) == set(res)  # the same fields as result.json
    for key in want:
        if key not in ("trace", "estimates", "planning_time_ms"):
            assert res[key] == want[key], key
    assert np.array_equal(res["trace"], np.array(want["trace"], dtype=float))


def test_simulate_from_objects_with_a_vehicle_events_and_movers():
    m = sitenav.load_map(str(ROOT / "scenarios/paper/maps/fig12b_passages.grid"))
    res = sitenav.simulate(
        m, (15.0, 40.0, 0.0), (125.0, 40.0, 0.0), vehicle=str(ROOT / "vehicles/thor.yaml"),
        localization={"mode": "ekf", "gps_sigma_m": 0.5}, seed=2,
        events=[{"t": 5.0, "add_box": {"x": 60.0, "y": 40.0, "yaw_deg": 0, "length": 6.0, "width": 10.0}},
                {"t": 200.0, "remove_box": 0}],
        movers=[{"length": 8.0, "width": 3.0, "speed": 2.0, "start_t": 5.0, "loop": True,
                 "plan_known": True, "path": [[100.0, 5.0], [100.0, 75.0]]}])
    assert res["status"] == "reached" and res["replans"] >= 1 and res["events_seen"] >= 1
    assert res["collision"] is None and res["mover_contacts"] == 0
    assert "blocked" in [r["reason"] for r in res["replan_records"]]  # the box on the route
    assert res["trace"].shape[1] == 6 and res["trace"].shape[0] > 100


@pytest.mark.parametrize("kwargs, error, words", [
    ({"localization": {"mode": "ekf", "gps_sigma_m": "1.0"}}, ValueError, ["localization.gps_sigma_m", "string"]),
    ({"localization": {"mode": "ekf", "gps_sigma_m": math.nan}}, ValueError, ["localization", "NaN"]),
    ({"localization": "ekf"}, TypeError, ["localization must be a dict"]),
    ({"events": {"t": 1}}, TypeError, ["events must be a list"]),
    ({"simulation": {"dt_s": 0.01, "max_time": 5}}, ValueError, ["simulation.max_time", "unknown key"]),
    ({"seed": True}, TypeError, ["seed must be an integer"]),
    ({"seed": 1.5}, TypeError, ["seed must be an integer"]),
    ({"seed": -1}, ValueError, ["seed"]),
    ({"runs": "3"}, TypeError, ["runs must be an integer"]),
    ({"vehicle": {"defaults": "thor", "wheelbase": 1e-300}}, ValueError, ["vehicle", "wheelbase", "[0.05, 20]"]),
])
def test_simulate_from_objects_refuses_bad_settings_naming_them(kwargs, error, words):
    m = sitenav.GridMap.from_array(yard())
    with pytest.raises(error) as e:
        sitenav.simulate(m, (15, 20, 0), (40, 20, 0), **kwargs)
    for w in words:
        assert w in str(e.value)


def test_simulate_poses_are_checked():
    m = sitenav.GridMap.from_array(yard())
    with pytest.raises(ValueError, match=r"goal: \(500, 20\) lies outside the map"):
        sitenav.simulate(m, (15, 20, 0), (500, 20, 0))
    with pytest.raises(TypeError, match=r"start\[0\] must be a number"):
        sitenav.simulate(m, ("15", 20, 0), (40, 20, 0))
    with pytest.raises(TypeError, match="start and goal are required"):
        sitenav.simulate(m)
    with pytest.raises(TypeError, match="the settings are the file's"):
        sitenav.simulate(str(FIG13), localization={"mode": "ekf"})


def test_grid_map_save_and_load_round_trip(tmp_path):
    occ = yard()
    occ[10:14, 20:25] = True
    m = sitenav.GridMap.from_array(occ, resolution=0.25, origin=(-3.5, 12.0))
    for name in ("site.yaml", "site.grid"):
        m.save(tmp_path / name)
        back = sitenav.GridMap.load(str(tmp_path / name))
        assert np.array_equal(back.to_array(), occ), name
        assert (back.resolution, back.origin) == (0.25, (-3.5, 12.0)), name
    assert (tmp_path / "site.pgm").exists()  # the ROS map's image beside its YAML
    # The CLI reads what save wrote.
    p = sitenav.Planner(sitenav.load_map(tmp_path / "site.yaml"))
    assert p.map.width == 60
    with pytest.raises(ValueError, match="writes a .yaml"):
        m.save(tmp_path / "site.png")


def test_from_array_takes_bool_or_uint8_zero_one_only():
    ok = sitenav.GridMap.from_array(np.array([[0, 1], [1, 0]], dtype=np.uint8)).to_array()
    assert ok.tolist() == [[False, True], [True, False]]
    assert sitenav.GridMap.from_array([[True, False]]).to_array().tolist() == [[True, False]]
    with pytest.raises(TypeError, match="occupied must be a bool array, or uint8 of 0 and 1.*threshold="):
        sitenav.GridMap.from_array(np.array([[0.3, 0.0]]))
    with pytest.raises(TypeError, match="got dtype int64"):
        sitenav.GridMap.from_array(np.array([[0, 1]], dtype=np.int64))
    with pytest.raises(ValueError, match=r"occupied: uint8 values must be 0 or 1, got 2 at \[0, 1\]"):
        sitenav.GridMap.from_array(np.array([[0, 2]], dtype=np.uint8))
    # A float image with the documented threshold= (occupied where value >= threshold).
    img = np.array([[0.2, 0.7], [0.5, 0.49]])
    assert sitenav.GridMap.from_array(img, threshold=0.5).to_array().tolist() == [[False, True], [True, False]]
    with pytest.raises(ValueError, match=r"occupied: NaN or infinite value at \[0, 1\]"):
        sitenav.GridMap.from_array(np.array([[0.3, math.nan]]), threshold=0.5)
    with pytest.raises(TypeError, match="threshold must be a number"):
        sitenav.GridMap.from_array(img, threshold="0.5")
    # A view with strides (every other column, flipped rows) is read as it is, not as its buffer.
    base = np.zeros((4, 6), dtype=bool)
    base[0, 0] = True
    assert sitenav.GridMap.from_array(base[::-1, ::2]).to_array()[3, 0]


def test_from_array_refuses_a_huge_array_before_copying_it():
    huge = np.broadcast_to(np.bool_(False), (100_000, 100_000))  # 10^10 cells, no memory
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # [KiB]
    with pytest.raises(ValueError, match="occupied: of 100000 x 100000 cells is too large"):
        sitenav.GridMap.from_array(huge)
    grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before
    assert grown < 100_000, f"{grown} KiB more: the array was copied"


@pytest.mark.parametrize("call, error, words", [
    (lambda m: sitenav.GridMap.from_array(yard(), resolution="2.0"), TypeError, ["resolution must be a number", "str"]),
    (lambda m: sitenav.GridMap.from_array(yard(), resolution=True), TypeError, ["resolution must be a number", "bool"]),
    (lambda m: sitenav.GridMap.from_array(yard(), origin=(0, "1")), TypeError, ["origin[1] must be a number"]),
    (lambda m: sitenav.Planner(m, config={"gear_change_cost": "2.0"}), ValueError,
     ["config: gear_change_cost: expected a number, got the string '2.0'"]),
    (lambda m: sitenav.Planner(m, vehicle={"defaults": "thor", "width": "2.5"}), ValueError, ["vehicle: width"]),
    (lambda m: sitenav.Planner(m).plan(("25", 20, 0), (30, 20, 0)), TypeError, ["start[0] must be a number"]),
    (lambda m: sitenav.Planner(m).plan((25, 20, 0), (30, 20, 0), time_budget_s="1"), TypeError,
     ["time_budget_s must be a number"]),
    (lambda m: sitenav.Planner(m).plan((25, 20, 0), (30, 20, 0), time_budget_s=True), TypeError,
     ["time_budget_s must be a number"]),
    (lambda m: sitenav.Planner(m).plan("25,20,0", (30, 20, 0)), TypeError, ["start must be (x [m], y [m], yaw [rad])"]),
])
def test_numbers_must_be_numbers(call, error, words):
    with pytest.raises(error) as e:
        call(sitenav.GridMap.from_array(yard()))
    for w in words:
        assert w in str(e.value), str(e.value)


def test_type_stubs_are_installed_beside_the_module_and_complete():
    import ast
    stub = pathlib.Path(sitenav.__file__).with_name("sitenav.pyi")
    assert stub.exists(), stub
    tree = ast.parse(stub.read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    declared |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    public = {n for n in dir(sitenav) if not n.startswith("_")}
    assert public <= declared | {"annotations"}, public - declared
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    for cls in ("GridMap", "PlanResult", "Planner", "SimulationResult"):
        members = {f.name for f in classes[cls].body if isinstance(f, ast.FunctionDef)}
        real = {n for n in dir(getattr(sitenav, cls)) if not n.startswith("_")}
        assert real - {"clear", "copy", "fromkeys", "get", "items", "keys", "pop", "popitem",
                       "setdefault", "update", "values"} <= members, (cls, real - members)


def test_to_mcap_writes_logs(tmp_path):
    m = sitenav.load_map(str(FIG14_MAP))
    r = sitenav.Planner(m).plan((25, 20, 0), (25, 25, math.pi))
    r.to_mcap(tmp_path / "plan.mcap")
    data = (tmp_path / "plan.mcap").read_bytes()
    assert data[:8] == b"\x89MCAP0\r\n" and data[-8:] == b"\x89MCAP0\r\n"
    run = sitenav.simulate(str(FIG13))
    run.to_mcap(str(tmp_path / "run.mcap"))
    assert (tmp_path / "run.mcap").stat().st_size > 100_000
    with pytest.raises(ValueError, match="only a single run"):
        sitenav.simulate(str(FIG13), runs=2).to_mcap(tmp_path / "mc.mcap")


def test_the_readme_python_example_runs(tmp_path):
    # The README's Python block, as written, in a folder with the repository's scenarios.
    text = (ROOT / "README.md").read_text()
    start = text.index("```python\nimport math, numpy")
    block = text[start + len("```python\n"):text.index("```", start + 10)]
    (tmp_path / "scenarios").symlink_to(ROOT / "scenarios")
    import os
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        exec(compile(block, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    assert (tmp_path / "site.yaml").exists() and (tmp_path / "site.pgm").exists()
    assert (tmp_path / "plan.mcap").stat().st_size > 1000 and (tmp_path / "run.mcap").stat().st_size > 1000
