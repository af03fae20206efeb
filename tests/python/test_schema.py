"""Real outputs of the CLI validate against docs/schema/plan.schema.json and result.schema.json."""
import json

import pytest

from conftest import FIG13, FIG14_MAP, ROOT, run_cli

jsonschema = pytest.importorskip("jsonschema", reason="python3-jsonschema is not installed")


def schema(name):
    s = json.loads((ROOT / "docs/schema" / name).read_text())
    jsonschema.Draft7Validator.check_schema(s)
    return jsonschema.Draft7Validator(s)


@pytest.mark.parametrize("start, goal, status", [
    ("25,20,0", "25,25,180", "ok"),
    ("25,20,0", "25,20,0", "ok"),            # already there: no segments
    ("25,20,0", "0.5,0.5,0", "goal_occupied"),
])
def test_plan_json_validates(cli, tmp_path, start, goal, status):
    out = tmp_path / "plan.json"
    run_cli(cli, "plan", "--map", FIG14_MAP, "--start", start, "--goal", goal, "-o", out)
    doc = json.loads(out.read_text())
    assert doc["status"] == status
    schema("plan.schema.json").validate(doc)


def test_an_off_map_goal_is_bad_input_and_writes_nothing(cli, tmp_path):
    out = tmp_path / "plan.json"
    r = run_cli(cli, "plan", "--map", FIG14_MAP, "--start", "25,20,0", "--goal", "500,20,0", "-o", out)
    assert r.returncode == 2
    assert "--goal: (500, 20) lies outside the map" in r.stderr and "x in [0, 90] m" in r.stderr
    assert not out.exists()


def test_plan_json_of_a_backward_plan_and_of_the_paper_method_validate(cli, tmp_path):
    cfg = tmp_path / "paper.yaml"
    cfg.write_text("trajectory: { curve_shortcut: false }\n")
    out = tmp_path / "plan.json"
    run_cli(cli, "plan", "--map", ROOT / "scenarios/paper/maps/fig13_parallel.grid", "--start", "25,20,0",
            "--goal", "25,25,0", "--config", cfg, "-o", out)
    doc = json.loads(out.read_text())
    assert doc["status"] == "ok" and {s["direction"] for s in doc["segments"]} == {"forward", "backward"}
    schema("plan.schema.json").validate(doc)


@pytest.mark.parametrize("scenario", ["fig13_parallel", "fig15a_parallel_gps1", "fig15a_parallel_gps1_ekf"])
def test_result_json_of_one_run_validates(cli, tmp_path, scenario):
    out = tmp_path / "result.json"
    run_cli(cli, "simulate", ROOT / f"scenarios/paper/{scenario}.yaml", "-o", out)
    doc = json.loads(out.read_text())
    assert doc["trace"]
    schema("result.schema.json").validate(doc)


def test_result_json_of_a_failed_plan_validates(cli, tmp_path):
    scen = tmp_path / "blocked.yaml"
    scen.write_text(f"map: {FIG14_MAP}\nstart: {{ x: 25, y: 20, yaw_deg: 0 }}\ngoal: {{ x: 0.5, y: 0.5, yaw_deg: 0 }}\n")
    out = tmp_path / "result.json"
    run_cli(cli, "simulate", scen, "-o", out)
    doc = json.loads(out.read_text())
    assert doc["status"] == "no_path"
    schema("result.schema.json").validate(doc)


def test_result_json_of_monte_carlo_validates(cli, tmp_path):
    out = tmp_path / "mc.json"
    run_cli(cli, "simulate", ROOT / "scenarios/paper/fig15a_parallel_gps1_ekf.yaml", "--runs", "4", "--threads", "2",
            "-o", out)
    doc = json.loads(out.read_text())
    assert len(doc["runs"]) == 4
    schema("result.schema.json").validate(doc)


def test_the_schemas_refuse_what_is_not_there(cli, tmp_path):
    out = tmp_path / "plan.json"
    run_cli(cli, "plan", "--map", FIG14_MAP, "--start", "25,20,0", "--goal", "25,25,180", "-o", out)
    doc = json.loads(out.read_text())
    doc["stats"]["unheard_of"] = 1
    with pytest.raises(jsonschema.ValidationError):
        schema("plan.schema.json").validate(doc)
    doc = json.loads(out.read_text())
    doc["samples"][0]["direction"] = 0
    with pytest.raises(jsonschema.ValidationError):
        schema("plan.schema.json").validate(doc)
