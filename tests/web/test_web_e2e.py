"""End to end: the page in Debian's headless chromium (driven by Playwright, no browser download)
designs a robot, draws the hit-test plot and the 3-D preview, and hands over the build zip."""

from __future__ import annotations

import hashlib
import io
import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
import zipfile
from collections.abc import Iterator
from importlib import resources
from pathlib import Path
from typing import Any

import pytest

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
#: Chromium's flags on this machine (closed network, root, no GPU): no background networking, no
#: component updates or sync, software rendering.
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
]
REPO = Path(__file__).resolve().parents[2]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


@pytest.fixture(scope="module")
def server() -> Iterator[str]:
    port = _free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "ppsa_designer.cli", "serve", "--port", str(port)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
    )
    url = f"http://127.0.0.1:{port}"
    try:
        for _ in range(200):
            try:
                urllib.request.urlopen(url + "/api/fields", timeout=1).read()
                break
            except OSError:
                if proc.poll() is not None:
                    raise RuntimeError(proc.stdout.read().decode() if proc.stdout else "") from None
                time.sleep(0.1)
        yield url
    finally:
        proc.terminate()
        proc.wait(10)


def _non_blank(png: bytes) -> tuple[int, float]:
    """Distinct colours and the fraction of pixels that differ from the most common (background) one."""
    from PIL import Image

    img = Image.open(io.BytesIO(png)).convert("RGB")
    colours: list[Any] = img.getcolors(maxcolors=1 << 20) or []
    colours.sort(reverse=True)
    total = img.width * img.height
    return len(colours), 1.0 - colours[0][0] / total


def _pixels_near(png: bytes, rgb: tuple[int, int, int], tol: int = 40) -> int:
    """Pixels within ``tol`` of a colour in every channel."""
    from PIL import Image

    img = Image.open(io.BytesIO(png)).convert("RGB")
    colours: list[Any] = img.getcolors(maxcolors=1 << 20) or []
    return sum(n for n, c in colours if all(abs(a - b) <= tol for a, b in zip(c, rgb)))


#: The page's colours of the three hit-test paths (app.js COLORS).
PATH_COLOURS = ((31, 119, 180), (44, 160, 44), (214, 39, 40))


def test_page_designs_a_robot_and_hands_over_the_zip(server: str, tmp_path: Path) -> None:
    from playwright.sync_api import sync_playwright

    # screenshots in the test's own folder, or where PPSA_WEB_SHOTS says (to look at them)
    shots = Path(os.environ["PPSA_WEB_SHOTS"]) if os.environ.get("PPSA_WEB_SHOTS") else tmp_path
    shots.mkdir(parents=True, exist_ok=True)
    with sync_playwright() as pw:
        # a fresh, empty profile folder of this test's own (Playwright passes it as --user-data-dir)
        browser = pw.chromium.launch_persistent_context(
            str(tmp_path / "profile"),
            executable_path=CHROMIUM,
            headless=True,
            args=CHROMIUM_ARGS,
            viewport={"width": 1400, "height": 1000},
            accept_downloads=True,
        )
        try:
            page = browser.new_page()
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(server + "/")
            page.wait_for_function("window.__ppsa && window.__ppsa.forward > 0 && window.__ppsa.plot", timeout=30_000)
            assert "m" in page.inner_text("#out-sr")
            assert page.locator("#bars .bar-row").count() >= 6
            # the pouch energy balance: the CLI's `pouch --distance 0.5 --json`, drawn as a table
            cli = json.loads(
                subprocess.run(
                    [sys.executable, "-m", "ppsa_designer.cli", "pouch", "--distance", "0.5", "--json"],
                    capture_output=True,
                    text=True,
                    check=True,
                ).stdout
            )
            pouch = page.inner_text("#pouch")
            for label in ("incident light", "absorbed", "losses", "temperature", "pressure", "contraction"):
                assert label in pouch, label
            assert f"{cli['temperature_c']:.1f} C" in pouch and f"{cli['response_time_s']:.0f} s" in pouch
            assert [o.get_attribute("value") for o in page.locator("#objective option").all()] == [
                "least_change",
                "least_novec",
                "least_film",
                "fastest_response",
                "most_robust",
            ]
            # the answer follows the typing: a stronger lamp reaches further
            before = float(page.inner_text("#out-sr").split()[0])
            n = page.evaluate("window.__ppsa.forward")
            page.fill("#lamp_scale", "1.5")
            page.wait_for_function(f"window.__ppsa.forward > {n}", timeout=30_000)
            assert float(page.inner_text("#out-sr").split()[0]) > before
            page.fill("#lamp_scale", "1")
            page.fill("#target_value", "0.6")  # at the default reach probability of 0.9
            page.click("#design-btn")
            # while it runs: the optimiser's stage and a bar that has moved
            page.wait_for_function(
                "document.querySelector('#job-progress').value > 0 && "
                "document.querySelector('#job-stage').textContent.includes('optimising: start')",
                timeout=60_000,
            )
            page.locator("#job").screenshot(path=str(shots / "job-running.png"))
            assert page.inner_text("#job-percent").endswith("%")
            page.wait_for_function("window.__ppsa.view3d", timeout=180_000)
            # the stages the page showed: several, in order, their progress rising to 100 % when done
            seen = page.evaluate("window.__ppsa.stages")
            running = [s for s in seen if s["state"] == "running"]
            assert len({s["stage"] for s in running}) >= 3, seen
            fractions = [s["progress"] for s in seen]
            assert fractions == sorted(fractions) and seen[-1]["state"] == "done", seen
            assert (
                page.inner_text("#job-percent") == "100 %"
                and page.evaluate("document.querySelector('#job-progress').value") == 1
            )
            page.wait_for_timeout(300)
            plot = page.locator("#plot").screenshot(path=str(shots / "plot.png"))
            view = page.locator("#view3d").screenshot(path=str(shots / "view3d.png"))
            page.screenshot(path=str(shots / "page.png"), full_page=True)
            for png in (plot, view):
                colours, covered = _non_blank(png)
                assert colours > 20 and covered > 0.01, (colours, covered)
            for rgb in PATH_COLOURS:  # each of the three paths is drawn
                assert _pixels_near(plot, rgb) > 100, rgb
            summary = page.inner_text("#design-summary")
            assert "constraints met" in summary and "Reach probability" in summary and "least_change" in summary
            with page.expect_download() as dl:
                page.click("#zip-link")
            zpath = tmp_path / "build.zip"
            dl.value.save_as(zpath)
            # bad input: the CLI's message on the page, the field marked
            page.fill("#lamp_scale", "-1")
            page.wait_for_selector("#error:not([hidden])", timeout=30_000)
            assert "--lamp-scale = -1.0: must be a positive finite number" in page.inner_text("#error")
            page.fill("#lamp_scale", "1")
            page.wait_for_selector("#error[hidden]", state="attached", timeout=30_000)
            # an uploaded scene grows and is drawn; an uploaded measurement CSV gives its report
            page.set_input_files("#scene-file", str(REPO / "examples" / "obstacle.toml"))
            page.wait_for_selector("#scene-plot polyline", timeout=60_000)
            assert "reached the target" in page.inner_text("#scene-result")
            csv = resources.files("ppsa_designer.data.examples").joinpath("hit_test.csv")
            page.set_input_files("#verify-file", str(csv))
            page.wait_for_selector("#report:not([hidden])", timeout=120_000)
            assert "hit_test test, 4 rows: PASS" in page.inner_text("#verify-summary")
            assert "<html" in page.eval_on_selector("#report", "el => el.srcdoc")
            page.screenshot(path=str(shots / "page-after.png"), full_page=True)
            # the OpenAPI page renders from the package's own swagger-ui, listing the endpoints
            page.goto(server + "/docs")
            page.get_by_text("/api/success-radius", exact=True).first.wait_for(timeout=30_000)
            page.screenshot(path=str(shots / "docs.png"))
            assert not errors, errors
        finally:
            browser.close()
    with zipfile.ZipFile(zpath) as zf:
        names = zf.namelist()
        prefix = names[0].split("/")[0]
        assert prefix == "design-r0.600"
        man = json.loads(zf.read(f"{prefix}/manifest.json"))
        listed = {f["path"] for f in man["files"]}
        assert listed == {n.split("/", 1)[1] for n in names} - {"manifest.json"}
        for f in man["files"]:
            data = zf.read(f"{prefix}/{f['path']}")
            assert len(data) == f["size_bytes"] and hashlib.sha256(data).hexdigest() == f["sha256"]
        assert {"pattern.svg", "preview.glb", "design.json", "verification.json"} <= listed
