"""The web app's JSON API through FastAPI's test client: every endpoint, its answers against the
CLI's for the same request, and its errors (422 naming the field, 409 infeasible, 413 too large)."""

from __future__ import annotations

import hashlib
import io
import json
import tempfile
import time
import zipfile
from collections.abc import Iterator
from importlib import resources
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from ppsa_designer.cli import main
from ppsa_designer.web import lib as web_lib  # the app calls the library through this module
from ppsa_designer.web.app import MAX_BODY_BYTES, MAX_SMALL_UPLOAD_BYTES, create_app

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = resources.files("ppsa_designer.data.examples")


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    with TestClient(create_app(), raise_server_exceptions=False) as c:
        yield c


def cli_json(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    code = main(list(args))
    out, _ = capsys.readouterr()
    return code, out


def wait(client: TestClient, job_id: str, timeout: float = 240.0) -> dict[str, Any]:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        s: dict[str, Any] = client.get(f"/api/jobs/{job_id}").json()
        if s["state"] not in ("queued", "running"):
            return s
        time.sleep(0.1)
    raise AssertionError(f"job {job_id} still running after {timeout} s")


def field_of(resp: Any) -> list[str]:
    return [e["field"] for e in resp.json()["detail"]]


def leftover_folders() -> set[str]:
    return {p.name for p in Path(tempfile.gettempdir()).glob("ppsa-web-*")}


# ---- page, static files, OpenAPI ------------------------------------------------------------


def test_page_and_vendored_three_are_served(client: TestClient) -> None:
    r = client.get("/")
    assert r.status_code == 200 and "importmap" in r.text and "/static/app.js" in r.text
    for path in (
        "/static/app.js",
        "/static/style.css",
        "/static/vendor/three/three.module.js",
        "/static/vendor/three/addons/loaders/GLTFLoader.js",
        "/static/vendor/three/addons/controls/OrbitControls.js",
        "/static/vendor/three/LICENSE",
    ):
        assert client.get(path).status_code == 200, path


def test_openapi_documents_every_endpoint(client: TestClient) -> None:
    spec = client.get("/openapi.json").json()
    for path in (
        "/api/success-radius",
        "/api/curvature",
        "/api/pouch",
        "/api/check",
        "/api/hit-test",
        "/api/simulate",
        "/api/files/design",
        "/api/files/calibration",
        "/api/verify",
        "/api/jobs/design",
        "/api/jobs/robustness",
        "/api/jobs/{job_id}",
        "/api/jobs/{job_id}/result",
        "/api/jobs/{job_id}/files/{name}",
        "/api/fields",
    ):
        assert path in spec["paths"], path
    assert "success_radius_m" in json.dumps(spec["components"])
    docs = client.get("/docs")
    assert docs.status_code == 200 and "/static/vendor/swagger-ui/swagger-ui-bundle.js" in docs.text
    assert "http" not in docs.text.replace("http-equiv", "")  # nothing fetched from elsewhere
    assert client.get("/static/vendor/swagger-ui/swagger-ui-bundle.js").status_code == 200


def test_fields_hold_the_paper_design_and_the_solver_bounds(client: TestClient) -> None:
    f = client.get("/api/fields").json()
    assert f["paper_design"]["schema"] == "ppsa-design/1"
    assert {x["name"] for x in f["fields"]} >= {"pouch_length_m", "backbone_pressure_pa"}
    assert set(f["free"]) <= set(f["bounds"])
    # the solver's knobs: every objective of the design command, its default and the default confidence
    assert set(f["objectives"]) == {"least_change", "least_novec", "least_film", "fastest_response", "most_robust"}
    assert f["objective"] == "least_change" and f["confidence"] == 0.9
    assert {"film_thickness_m", "pouches_per_ppsa", "ppsas_per_side"} <= set(f["free"])
    # the page starts from the command's default target, which the default reach probability can meet
    # (the paper's bracket middle, 0.665 m, is past the P = 0.9 limit)
    assert f["default_success_radius_m"] == 0.59 < f["paper_success_radius_m"]


# ---- forward model: the CLI's JSON text -----------------------------------------------------


def test_success_radius_is_the_cli_json(client: TestClient, capsys: pytest.CaptureFixture[str]) -> None:
    r = client.post("/api/success-radius", json={})
    code, out = cli_json(capsys, "success-radius", "--json")
    assert r.status_code == 200 and code == 0
    assert r.text == out


def test_success_radius_follows_lamp_and_room(client: TestClient, capsys: pytest.CaptureFixture[str]) -> None:
    body = {"lamp_scale": 1.3, "ambient_c": 25.0, "model": "paper"}
    r = client.post("/api/success-radius", json=body)
    _, out = cli_json(
        capsys, "success-radius", "--lamp-scale", "1.3", "--ambient-c", "25", "--model", "paper", "--json"
    )
    assert r.text == out


def test_curvature_is_the_cli_json(client: TestClient, capsys: pytest.CaptureFixture[str]) -> None:
    r = client.post("/api/curvature", json={"distance_m": 0.5, "lamp_scale": 1.2})
    _, out = cli_json(capsys, "curvature", "--distance", "0.5", "--lamp-scale", "1.2", "--json")
    assert r.status_code == 200 and r.text == out
    assert set(r.json()) == {"distance_m", "curvature_per_m", "curvature_paper_circle_per_m"}


def test_pouch_energy_balance_is_the_cli_json(client: TestClient, capsys: pytest.CaptureFixture[str]) -> None:
    r = client.post("/api/pouch", json={"distance_m": 0.3, "ambient_c": 25.0})
    code, out = cli_json(capsys, "pouch", "--distance", "0.3", "--ambient-c", "25", "--json")
    assert r.status_code == 200 and code == 0
    assert r.text == out
    b = r.json()
    # the balance closes: what the pouch absorbs it loses (the library's own residual, reported)
    assert b["absorbed_w"]["total"] == pytest.approx(b["losses_w"]["total"], rel=1e-6)
    r = client.post("/api/pouch", json={"distance_m": 0.3, "backing": "insulated"})
    _, out = cli_json(capsys, "pouch", "--distance", "0.3", "--backing", "insulated", "--json")
    assert r.text == out


@pytest.mark.parametrize(
    "body, field",
    [({}, "distance_m"), ({"distance_m": -1}, "distance_m"), ({"distance_m": 0.3, "backing": "x"}, "backing")],
)
def test_bad_pouch_request_is_422_naming_the_field(client: TestClient, body: dict[str, Any], field: str | None) -> None:
    r = client.post("/api/pouch", json=body)
    assert r.status_code == 422, r.text
    assert field_of(r)[0] == field


def test_check_is_the_cli_json(client: TestClient, capsys: pytest.CaptureFixture[str]) -> None:
    r = client.post("/api/check", json={})
    _, out = cli_json(capsys, "check", "--json")
    assert r.status_code == 200 and r.text == out
    assert all({"name", "value", "limit", "margin", "ok"} <= set(c) for c in r.json()["constraints"])


def test_check_infeasible_is_409_with_the_binding_constraint(
    client: TestClient, capsys: pytest.CaptureFixture[str]
) -> None:
    r = client.post("/api/check", json={"ambient_c": 32.0})
    code = main(["check", "--ambient-c", "32", "--json"])
    out, err = capsys.readouterr()
    assert r.status_code == 409 and code == 3
    d = r.json()["detail"]
    assert d["constraints"] == json.loads(out)["constraints"]
    failed = {c["name"] for c in d["constraints"] if not c["ok"]}
    assert "room_temperature" in failed and d["binding"] in failed
    assert err.strip() == f"error: {d['message']}"  # the CLI's message, word for word


def test_check_with_an_unreachable_target_names_the_largest(
    client: TestClient, capsys: pytest.CaptureFixture[str]
) -> None:
    r = client.post("/api/check", json={"target": {"success_radius_m": 3.0}})
    code = main(["check", "--success-radius", "3"])
    err = capsys.readouterr().err
    assert r.status_code == 409 and code == 3
    d = r.json()["detail"]
    assert d["binding"] == "success_radius_reachable" and "the largest is" in d["message"]
    # the nearest feasible target is a field, the number the message gives
    assert isinstance(d["nearest"], float) and f"the largest is {d['nearest']:.3f} m" in d["message"]
    assert d["message"] in err


def test_hit_test_reaches_at_059_and_misses_at_074(client: TestClient) -> None:
    # the paper's Fig. 7: reached from 0.59 m, missed from 0.74 m
    r = client.post("/api/hit-test", json={"offsets_m": [0.59, 0.74]})
    assert r.status_code == 200
    cases = r.json()["cases"]
    assert [c["reached"] for c in cases] == [True, False]
    assert len(cases[0]["path_m"]) > 10 and cases[0]["path_m"][0] == [-1.0, -0.59]
    assert len(r.json()["target"]["corners_m"]) == 4


@pytest.mark.parametrize(
    "path, body, field",
    [
        ("/api/success-radius", {"lamp_scale": -1}, "lamp_scale"),
        ("/api/success-radius", {"ambient_c": 300}, "ambient_c"),
        ("/api/success-radius", {"model": "magic"}, "model"),
        ("/api/success-radius", {"design": {"schema": "ppsa-design/1"}}, "pouch_length_m"),
        ("/api/success-radius", {"unknown": 1}, "unknown"),
        ("/api/curvature", {}, "distance_m"),
        ("/api/curvature", {"distance_m": -0.2}, "distance_m"),
        (
            "/api/check",
            {"target": {"success_radius_m": 0.6, "curvature_saturation_per_m": 5}},
            "curvature_saturation_per_m",
        ),
        ("/api/check", {"target": {"success_radius_m": 30}}, "success_radius_m"),
        ("/api/check", {"growth_speed": 0}, "growth_speed"),
        ("/api/hit-test", {"offsets_m": []}, "offsets_m"),
        ("/api/hit-test", {"offsets_m": [-0.1]}, "offset_m"),
        ("/api/calibration-not-an-endpoint", {}, None),
    ],
)
def test_bad_forward_input_is_422_naming_the_field(
    client: TestClient, path: str, body: dict[str, Any], field: str | None
) -> None:
    r = client.post(path, json=body)
    if field is None:
        assert r.status_code == 404
        return
    assert r.status_code == 422, r.text
    assert field in field_of(r)[0]
    assert "Traceback" not in r.text


def test_bad_input_carries_the_cli_message(client: TestClient, capsys: pytest.CaptureFixture[str]) -> None:
    r = client.post("/api/success-radius", json={"lamp_scale": -1})
    code = main(["success-radius", "--lamp-scale", "-1"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.strip() == f"error: {r.json()['detail'][0]['msg']}"


def test_a_bad_design_field_names_it(client: TestClient) -> None:
    d = client.get("/api/fields").json()["paper_design"]
    r = client.post("/api/success-radius", json={"design": {**d, "pouch_width_m": 2.0}})
    assert r.status_code == 422
    e = r.json()["detail"][0]
    assert e["loc"] == ["body", "design", "pouch_width_m"] and "between" in e["msg"]


def test_an_internal_error_is_500_without_traceback(client: TestClient, monkeypatch: pytest.MonkeyPatch) -> None:
    def boom(*a: Any, **k: Any) -> None:
        raise RuntimeError("simulated failure")

    monkeypatch.setattr(web_lib, "design_from_dict", boom)
    r = client.post("/api/success-radius", json={"design": {"name": "x"}})
    assert r.status_code == 500
    assert "simulated failure" in r.json()["detail"] and "Traceback" not in r.text


# ---- uploads --------------------------------------------------------------------------------


def test_design_upload_is_read_by_the_cli_loader(client: TestClient) -> None:
    text = resources.files("ppsa_designer.data").joinpath("paper_design.json").read_text()
    before = leftover_folders()
    r = client.post("/api/files/design", files={"file": ("my design.json", text, "application/json")})
    assert r.status_code == 200 and r.json()["name"] == "paper"
    assert leftover_folders() <= before  # the request's folder is gone


def test_bad_design_upload_is_422_without_server_paths(client: TestClient) -> None:
    r = client.post("/api/files/design", files={"file": ("d.json", '{"schema": "ppsa-design/1", "pouch_length_m": 1}')})
    assert r.status_code == 422
    msg = r.json()["detail"][0]["msg"]
    assert msg.startswith("design/d.json: ") and tempfile.gettempdir() not in msg
    r = client.post("/api/files/design", files={"file": ("d.json", "{not json")})
    assert r.status_code == 422 and "not valid JSON" in r.json()["detail"][0]["msg"]
    assert r.json()["detail"][0]["field"] == "design"


def test_uploads_are_bounded(client: TestClient) -> None:
    big = "x" * (MAX_SMALL_UPLOAD_BYTES + 10)
    r = client.post("/api/files/design", files={"file": ("d.json", big)})
    assert r.status_code == 413 and r.json()["detail"][0]["field"] == "design"
    r = client.post(
        "/api/files/calibration",
        content=b"x" * (MAX_BODY_BYTES + 1),
        headers={"content-type": "application/octet-stream"},
    )
    assert r.status_code == 413


def test_calibration_upload(client: TestClient) -> None:
    r = client.post("/api/files/calibration", files={"file": ("c.json", '{"flux_scale": 1.2}')})
    assert r.status_code == 200 and r.json()["flux_scale"] == 1.2
    r = client.post("/api/files/calibration", files={"file": ("c.json", '{"flux_scale": -1}')})
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "flux_scale"


def test_simulate_an_uploaded_scene_is_the_cli_json(client: TestClient, capsys: pytest.CaptureFixture[str]) -> None:
    path = REPO / "examples" / "obstacle.toml"
    r = client.post("/api/simulate", files={"scene": ("obstacle.toml", path.read_bytes())})
    _, out = cli_json(capsys, "simulate", "--scene", str(path), "--json")
    assert r.status_code == 200
    assert r.json()["robots"] == json.loads(out)["robots"]
    assert r.json()["scene"]["lamps"][0]["position_m"] == [0.0, 0.0]
    assert r.json()["scene"]["obstacles"] == [{"center_m": [0.06, -0.6], "radius_m": 0.08}]


def test_simulate_a_bad_scene_names_the_field(client: TestClient) -> None:
    r = client.post("/api/simulate", files={"scene": ("s.toml", "[[lamp]]\nposition_m = [0, 'a']\n")})
    assert r.status_code == 422
    e = r.json()["detail"][0]
    assert "position_m" in e["field"] and tempfile.gettempdir() not in e["msg"]
    r = client.post("/api/simulate", files={"scene": ("s.toml", "not = = toml")})
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "scene"


def test_verify_an_uploaded_csv_shows_the_report(
    client: TestClient, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    csv = EXAMPLES.joinpath("hit_test.csv").read_bytes()
    before = leftover_folders()
    r = client.post("/api/verify", files={"data": ("hit_test.csv", csv, "text/csv")})
    assert r.status_code == 200, r.text
    assert leftover_folders() <= before  # the upload and the report folder are gone
    body = r.json()
    assert "<html" in body["report_html"] and body["summary"]["kind"] == "hit_test"
    (tmp_path / "hit_test.csv").write_bytes(csv)
    _, out = cli_json(capsys, "verify", "paper", str(tmp_path / "hit_test.csv"), "--out", str(tmp_path / "v"), "--json")
    cli = json.loads(out)
    assert body["summary"] == {k: v for k, v in cli.items() if k != "out"}  # the CLI's keys and values
    assert body["report_html"] == (tmp_path / "v" / "report.html").read_text(encoding="utf-8")


def test_verify_bad_csv_is_422_naming_the_field(client: TestClient) -> None:
    r = client.post("/api/verify", files={"data": ("m.csv", "0.4,1\n")})
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "header"
    r = client.post("/api/verify", files={"data": ("m.csv", b"\xff\xfe")})
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "data"
    r = client.post("/api/verify", files={"data": ("m.csv", "offset_m,reached\n0.4,1\n")}, data={"model": "x"})
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "model"


# ---- background jobs ------------------------------------------------------------------------


def test_design_job_zip_is_the_cli_build_folder(
    client: TestClient, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # the default request: a reach probability of 0.9 (the design command's default)
    r = client.post("/api/jobs/design", json={"target": {"success_radius_m": 0.6}})
    assert r.status_code == 202
    job = r.json()["id"]
    s = wait(client, job)
    assert s["state"] == "done" and s["progress"] == 1.0
    res = client.get(f"/api/jobs/{job}/result").json()
    z = client.get(f"/api/jobs/{job}/files/build.zip")
    assert z.headers["content-type"] == "application/zip"
    code, out = cli_json(capsys, "design", "--success-radius", "0.6", "--out", str(tmp_path / "cli"), "--json")
    assert code == 0
    cli = json.loads(out)
    assert {k: v for k, v in res.items() if k != "outputs"} == {k: v for k, v in cli.items() if k != "outputs"}
    assert res["outputs"]["files"] == cli["outputs"]["files"]
    assert res["reach_probability"]["estimate"] >= 0.9 and res["reach_probability"]["samples"] > 0
    with zipfile.ZipFile(io.BytesIO(z.content)) as zf:
        names = sorted(n.split("/", 1)[1] for n in zf.namelist())
        assert names == sorted(p.name for p in (tmp_path / "cli").iterdir())
        for n in names:
            assert zf.read(f"design-r0.600/{n}") == (tmp_path / "cli" / n).read_bytes(), n
        man = json.loads(zf.read("design-r0.600/manifest.json"))
    for f in man["files"]:
        assert hashlib.sha256((tmp_path / "cli" / f["path"]).read_bytes()).hexdigest() == f["sha256"]
    for name, kind in (("pattern.svg", "image/svg+xml"), ("preview.glb", "model/gltf-binary")):
        f = client.get(f"/api/jobs/{job}/files/{name}")
        assert f.status_code == 200 and f.headers["content-type"] == kind
    assert client.get(f"/api/jobs/{job}/files/nothing.txt").status_code == 404
    # the same request again: the same zip, byte for byte
    again = client.post("/api/jobs/design", json={"target": {"success_radius_m": 0.6}}).json()["id"]
    assert wait(client, again)["state"] == "done"
    assert client.get(f"/api/jobs/{again}/files/build.zip").content == z.content
    assert not [n for n in leftover_folders() if n.startswith((f"ppsa-web-job-{job}-", f"ppsa-web-job-{again}-"))]


def watch(client: TestClient, job_id: str, timeout: float = 240.0) -> list[tuple[str, str, float]]:
    """Every (state, stage, progress) the job shows while it runs, polled every 20 ms, and its last."""
    seen: list[tuple[str, str, float]] = []
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        s = client.get(f"/api/jobs/{job_id}").json()
        if not seen or seen[-1] != (s["state"], s["stage"], s["progress"]):
            seen.append((s["state"], s["stage"], s["progress"]))
        if s["state"] not in ("queued", "running"):
            return seen
        time.sleep(0.02)
    raise AssertionError(f"job {job_id} still running after {timeout} s")


def test_design_job_reports_its_stages_with_rising_progress(client: TestClient) -> None:
    # the fastest design job the tests run: a nominal target (no reach-probability rounds)
    job = client.post("/api/jobs/design", json={"target": {"success_radius_m": 0.67}, "nominal": True}).json()["id"]
    seen = watch(client, job)
    assert seen[-1] == ("done", "done", 1.0)
    running = [(stage, p) for state, stage, p in seen if state == "running"]
    stages = [stage for stage, _ in running]
    progress = [p for _, p in running]
    assert progress == sorted(progress) and progress[-1] < 1.0
    # the library's stages as they come: the optimiser's starts, the fresh Monte Carlo, the folder, the zip
    assert len(set(stages)) >= 3, stages
    assert any(s.startswith("optimising: start 1 of 2") for s in stages), stages
    assert any(s.startswith("optimising: start 2 of 2") for s in stages), stages
    assert any(s.startswith("writing the build folder") for s in stages), stages
    assert len({round(p, 3) for p in progress}) >= 3, progress


def test_stage_messages_are_at_most_ten_a_second_and_the_latest_is_sent() -> None:
    from ppsa_designer.web.worker import STAGE_INTERVAL_S, StageSender

    class Pipe:
        def __init__(self) -> None:
            self.got: list[tuple[float, str, float]] = []

        def send(self, msg: tuple[str, str, float]) -> None:
            assert msg[0] == "stage"
            self.got.append((time.monotonic(), msg[1], msg[2]))

    pipe = Pipe()
    send = StageSender(pipe)
    t0 = time.monotonic()
    i = 0
    while time.monotonic() - t0 < 0.5:  # a hook called far more often than ten times a second
        send(f"step {i}", i / 1e6)
        i += 1
    last = f"step {i - 1}"
    time.sleep(5 * STAGE_INTERVAL_S)  # the call held back is sent once the interval is over
    assert i > 1000 and 2 <= len(pipe.got) <= 7, len(pipe.got)
    gaps = [b[0] - a[0] for a, b in zip(pipe.got, pipe.got[1:])]
    assert min(gaps) >= STAGE_INTERVAL_S * 0.95, gaps
    assert pipe.got[0][1] == "step 0" and pipe.got[-1][1] == last
    # after close nothing more is sent (the job's last message is its result)
    send("late", 1.0)
    time.sleep(0.01)
    send("later", 1.0)
    send.close()
    time.sleep(5 * STAGE_INTERVAL_S)
    assert pipe.got[-1][1] == "late"


def test_design_job_with_fixed_variables_and_bounds_uses_the_cli_config(
    client: TestClient, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    free = ["pouch_length_m", "novec_volume_per_pouch_m3"]
    body = {"target": {"success_radius_m": 0.62}, "free": free, "bounds": {"pouch_length_m": [0.03, 0.06]}}
    job = client.post("/api/jobs/design", json={**body, "nominal": True}).json()["id"]
    # the same request as a --config file: every other solver variable fixed at the paper's value
    f = client.get("/api/fields").json()
    fixed = [f"{n} = {f['paper_design'][n]!r}" for n in f["free"] if n not in free]
    (tmp_path / "cfg.toml").write_text("[fixed]\n" + "\n".join(fixed) + "\n[bounds]\npouch_length_m = [0.03, 0.06]\n")
    _, out = cli_json(
        capsys,
        "design",
        "--success-radius",
        "0.62",
        "--nominal",
        "--config",
        str(tmp_path / "cfg.toml"),
        "--out",
        str(tmp_path / "o"),
        "--json",
    )
    assert wait(client, job)["state"] == "done"
    res = client.get(f"/api/jobs/{job}/result").json()
    cli = json.loads(out)
    assert res["design"] == cli["design"] and res["reach_probability"] == cli["reach_probability"]
    assert res["design"]["pouch_width_m"] == f["paper_design"]["pouch_width_m"]
    assert 0.03 <= res["design"]["pouch_length_m"] <= 0.06


def test_design_job_objective_is_the_cli_design(
    client: TestClient, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    body = {"target": {"curvature_saturation_per_m": 5.0}, "objective": "least_novec", "nominal": True}
    job = client.post("/api/jobs/design", json=body).json()["id"]
    _, out = cli_json(
        capsys,
        "design",
        "--curvature",
        "5",
        "--objective",
        "least_novec",
        "--nominal",
        "--out",
        str(tmp_path / "o"),
        "--json",
    )
    assert wait(client, job)["state"] == "done"
    res = client.get(f"/api/jobs/{job}/result").json()
    cli = json.loads(out)
    assert res["solver"]["objective"] == "least_novec"
    assert {k: v for k, v in res.items() if k != "outputs"} == {k: v for k, v in cli.items() if k != "outputs"}
    assert res["outputs"]["folder"] == "design-k5.00"


def test_design_job_for_an_uploaded_scene_is_the_cli_design(
    client: TestClient, capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    text = (REPO / "examples" / "lab_layout.toml").read_text(encoding="utf-8")
    body = {"scene": text, "scene_name": "lab_layout.toml", "nominal": True}
    job = client.post("/api/jobs/design", json=body).json()["id"]
    (tmp_path / "lab_layout.toml").write_text(text, encoding="utf-8")
    monkeypatch.chdir(tmp_path)  # the CLI run beside the scene file, as the web names it
    _, out = cli_json(capsys, "design", "--scene", "lab_layout.toml", "--nominal", "--out", "cli", "--json")
    assert wait(client, job)["state"] == "done"
    res = client.get(f"/api/jobs/{job}/result").json()
    cli = json.loads(out)
    assert {k: v for k, v in res.items() if k != "outputs"} == {k: v for k, v in cli.items() if k != "outputs"}
    assert res["outputs"]["folder"] == "design-scene-lab_layout"
    with zipfile.ZipFile(io.BytesIO(client.get(f"/api/jobs/{job}/files/build.zip").content)) as zf:
        for n in zf.namelist():
            assert zf.read(n) == (tmp_path / "cli" / n.split("/", 1)[1]).read_bytes(), n


def test_infeasible_design_is_409_with_binding_constraint_and_limit(
    client: TestClient, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    job = client.post("/api/jobs/design", json={"target": {"success_radius_m": 5.0}}).json()["id"]
    code = main(["design", "--success-radius", "5", "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert wait(client, job)["state"] == "infeasible"
    r = client.get(f"/api/jobs/{job}/result")
    assert r.status_code == 409 and code == 3
    d = r.json()["detail"]
    # the binding constraints are those at the true limit, as the message names them
    assert "the largest success radius within the buildable bounds is" in d["message"]
    assert f"(binding there: {d['binding']})" in d["message"]
    assert err.strip() == f"error: {d['message']}"  # the CLI's refusal, word for word
    # the hard limit is a field (InfeasibleError.limit): the largest nominal success radius any
    # buildable design reaches, the number the message gives; the nearest feasible target is the one
    # at the requested reach probability (0.9 by default), also as the message gives it, and below the limit
    assert isinstance(d["limit"], float) and f"bounds is {d['limit']:.3f} m" in d["message"]
    assert isinstance(d["nearest"], float) and f"at that probability is about {d['nearest']:.3f} m" in d["message"]
    assert d["nearest"] < d["limit"]
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize(
    "body, field",
    [
        ({"target": {"success_radius_m": -1}}, "success_radius_m"),
        ({"sheet": "axb"}, "sheet"),
        ({"kerf": 5}, "kerf"),
        ({"page": "a3"}, "page"),
        ({"model": "x"}, "model"),
        ({"free": ["colour"]}, "free"),
        ({"objective": "cheapest"}, "objective"),
        ({"confidence": 1.5}, "confidence"),
        ({"confidence": 0.0}, "confidence"),
        ({"robot": 1}, "robot"),
        ({"scene": "x = 1", "target": {"success_radius_m": 0.6}}, "scene"),
        ({"scene": "not = = toml"}, "scene"),
        ({"scene": "[[lamp]]\nposition_m = [0, 0]\n", "scene_name": "../etc/x.txt"}, "scene_name"),
        ({"bed": "axb"}, "bed"),
        ({"bounds": {"pouch_width_m": [0.08, 0.02]}}, "bounds.pouch_width_m"),
        ({"bounds": {"spine_wall_m": [1e-5, 1e-4]}}, "bounds.spine_wall_m"),
        ({"base": {"schema": "ppsa-design/1"}}, "pouch_length_m"),
        ({"growth_speed": -1}, "growth_speed"),
        ({"calibration": {"flux_scale": 0}}, "flux_scale"),
    ],
)
def test_bad_design_request_is_422_before_any_job(client: TestClient, body: dict[str, Any], field: str | None) -> None:
    r = client.post("/api/jobs/design", json=body)
    assert r.status_code == 422, r.text
    assert field_of(r)[0] == field


def test_robustness_job_is_the_cli_json(client: TestClient, capsys: pytest.CaptureFixture[str]) -> None:
    job = client.post("/api/jobs/robustness", json={"samples": 100}).json()["id"]
    _, out = cli_json(capsys, "robustness", "--samples", "100", "--json")
    assert wait(client, job)["state"] == "done"
    assert client.get(f"/api/jobs/{job}/result").text == out


def test_robustness_bad_samples_fails_the_job_with_422(client: TestClient) -> None:
    job = client.post("/api/jobs/robustness", json={"samples": 3}).json()["id"]
    assert wait(client, job)["state"] == "failed"
    r = client.get(f"/api/jobs/{job}/result")
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "samples"


def test_cancel_stops_the_job_and_removes_its_folder(client: TestClient) -> None:
    job = client.post("/api/jobs/robustness", json={"samples": 200_000}).json()["id"]
    # cancelled while it reports its progress through the Monte Carlo's offsets
    for _ in range(400):
        s = client.get(f"/api/jobs/{job}").json()
        if s["stage"].startswith("tolerance Monte Carlo of 200000 robots: offset"):
            break
        time.sleep(0.05)
    assert s["state"] == "running" and s["stage"].startswith("tolerance Monte Carlo of 200000 robots: offset"), s
    r = client.delete(f"/api/jobs/{job}")
    assert r.status_code == 200
    s = wait(client, job, timeout=20)
    assert s["state"] == "cancelled"
    assert client.get(f"/api/jobs/{job}/result").status_code == 410
    assert not [n for n in leftover_folders() if n.startswith(f"ppsa-web-job-{job}-")]
    assert client.get("/api/jobs/no-such-job").status_code == 404
    assert client.delete("/api/jobs/no-such-job").status_code == 404


def test_four_simultaneous_designs_complete_and_the_page_answers(client: TestClient) -> None:
    # nominal targets beyond the paper robot's 0.660 m, so each design moves and lands on its target
    targets = (0.67, 0.68, 0.69, 0.70)
    jobs = [
        client.post("/api/jobs/design", json={"target": {"success_radius_m": r}, "nominal": True}).json()["id"]
        for r in targets
    ]
    # the forward model still answers while the four run (a value not cached yet)
    assert client.post("/api/success-radius", json={"lamp_scale": 1.01}).status_code == 200
    states = [wait(client, j)["state"] for j in jobs]
    assert states == ["done"] * 4
    # all four ran at once: each started before any of them ended
    web: Any = client.app
    runs = [web.state.jobs.get(j) for j in jobs]
    assert max(r.started for r in runs) < min(r.ended for r in runs)
    radii = [client.get(f"/api/jobs/{j}/result").json()["verified"]["success_radius_m"] for j in jobs]
    for want, got in zip(targets, radii):
        assert got == pytest.approx(want, rel=0.02)


def test_serve_binds_to_localhost_unless_told(monkeypatch: pytest.MonkeyPatch) -> None:
    import uvicorn

    seen = {}
    monkeypatch.setattr(uvicorn, "run", lambda app, **kw: seen.update(kw))
    assert main(["serve", "--port", "8123"]) == 0
    assert seen["host"] == "127.0.0.1" and seen["port"] == 8123
    assert main(["serve", "--host", "0.0.0.0"]) == 0 and seen["host"] == "0.0.0.0"
    assert main(["serve", "--port", "70000"]) == 2
