"""What a background job runs, in its own process (started by jobs.py through a fork server).

Each function gets a pipe end to report on, a temporary folder that the parent owns (and removes
when the process ends, cancelled or not) and the validated request. It sends ``("stage", name,
fraction)`` messages as it goes and ends with one ``("done", payload)``, ``("infeasible", info)`` or
``("error", info)``. The library does the work; this module only sequences the calls the
``design`` and ``robustness`` commands make, in the same order, so the build folder is the CLI's.

The stages come from the library's progress hook (``progress=``, io/progress.py): each call becomes
a ``("stage", name, fraction)`` message, at most one per :data:`STAGE_INTERVAL_S`.
"""

from __future__ import annotations

import io
import json
import threading
import time
import zipfile
from pathlib import Path
from typing import Any

from ppsa_designer.web import lib as L

#: Files of the build folder the page shows beside the zip.
SHOWN_FILES = ("pattern.svg", "weld.svg", "preview.glb", "trajectory.png", "checklist.html")
#: Fixed timestamp of every zip entry (the zip format's earliest), so the same request gives the same zip bytes.
ZIP_DATE = (1980, 1, 1, 0, 0, 0)
#: Least time between two stage messages [s] (CHOICE: ten a second; the page polls every 0.3 s).
STAGE_INTERVAL_S = 0.1
#: Share of a design job's progress the library's work takes; zipping the build folder the rest
#: (CHOICE: the zip took 0.06 s of a 21 s design job with its tolerance Monte Carlo).
DESIGN_SHARE = 0.99


class StageSender:
    """A progress hook (io/progress.py) that sends ``("stage", name, fraction)`` on ``conn``, at most
    one message per ``interval`` seconds.

    A call that comes sooner is held and sent when the interval is over (by a timer thread), unless
    a newer call replaces it first; so the page sees the stage the job is in, not one it has left.
    :meth:`close` drops what is held and stops the timer, before the job's last message."""

    def __init__(self, conn: Any, interval: float = STAGE_INTERVAL_S):
        self.conn = conn
        self.interval = interval
        self.last: float | None = None
        self.held: tuple[str, float] | None = None
        self.timer: threading.Timer | None = None
        self.closed = False
        self.sent = 0
        self.lock = threading.Lock()

    def __call__(self, stage: str, fraction: float) -> None:
        with self.lock:
            if self.closed:
                return
            now = time.monotonic()
            wait = 0.0 if self.last is None else self.last + self.interval - now
            if wait <= 0:
                self._send(stage, fraction, now)
                return
            self.held = (stage, float(fraction))
            if self.timer is None:
                self._start_timer(wait)

    def _start_timer(self, wait: float) -> None:
        self.timer = threading.Timer(wait, self._release)
        self.timer.daemon = True
        self.timer.start()

    def _release(self) -> None:
        with self.lock:
            self.timer = None
            if self.held is None or self.closed:
                return
            # a call may have sent meanwhile (and held a newer one): wait out its interval too
            now = time.monotonic()
            wait = 0.0 if self.last is None else self.last + self.interval - now
            if wait > 0:
                self._start_timer(wait)
            else:
                self._send(*self.held, now)

    def _send(self, stage: str, fraction: float, now: float) -> None:
        self.conn.send(("stage", stage, float(fraction)))
        self.last, self.held = now, None
        self.sent += 1

    def close(self) -> None:
        with self.lock:
            self.closed = True
            self.held = None
            if self.timer is not None:
                self.timer.cancel()
                self.timer = None


def zip_folder(folder: Path, prefix: str) -> bytes:
    """The files below ``folder`` as a zip, entries sorted under ``prefix/``, no timestamps or owners."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=9) as zf:
        for p in sorted(folder.rglob("*")):
            if p.is_file():
                info = zipfile.ZipInfo(f"{prefix}/{p.relative_to(folder).as_posix()}", date_time=ZIP_DATE)
                info.compress_type = zipfile.ZIP_DEFLATED
                info.external_attr = 0o644 << 16
                info.create_system = 3  # unix, whatever machine writes it
                zf.writestr(info, p.read_bytes())
    return buf.getvalue()


def refusal_numbers(exc: L.InfeasibleError) -> dict[str, float | None]:
    """A refusal's ``nearest`` and ``limit`` as numbers for JSON (None where the library gives
    none or a value that is not one number, such as a sheet size)."""

    def number(v: object) -> float | None:
        return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None

    return {"nearest": number(exc.nearest), "limit": number(exc.limit)}


def _error(exc: BaseException) -> dict[str, Any]:
    if isinstance(exc, L.InputError):
        return {
            "kind": "input",
            "field": exc.field,
            "value": repr(exc.value),
            "allowed": exc.allowed,
            "message": str(exc),
        }
    if isinstance(exc, L.InfeasibleError):
        return {
            "kind": "infeasible",
            "binding": exc.constraint,
            **refusal_numbers(exc),
            "message": str(exc),
        }
    return {"kind": "internal", "message": f"{type(exc).__name__}: {exc}"}


def run(kind: str, conn: Any, folder: str, request: dict[str, Any]) -> None:
    """Entry point of a job process: run ``kind`` and report on ``conn``; never raises."""
    send = StageSender(conn)
    try:
        if kind == "design":
            final: tuple[str, Any] = ("done", _design(send, Path(folder), **request))
        elif kind == "robustness":
            final = ("done", _robustness(send, **request))
        else:  # pragma: no cover - the manager only starts known kinds
            raise ValueError(f"unknown job kind {kind!r}")
    except BaseException as exc:  # noqa: BLE001 - reported to the parent, never a traceback on the page
        final = ("error", _error(exc))
    try:
        send.close()  # no stage after the last message
        conn.send(final)
    finally:
        conn.close()


def _design(
    send: StageSender,
    folder: Path,
    *,
    target: Any,
    config: Any,
    calibration: Any,
    model: str,
    growth_speed: float | None,
    confidence: float | None,
    tolerance: bool,
    samples: int,
    fab_opts: dict[str, Any],
    tag: str,
) -> dict[str, Any]:
    """The ``design`` command's one call (pipeline.run_design: design for the reach probability,
    verify, refuse with the true limit, optional Monte Carlo, build folder), then the zip."""
    send("starting the design", 0.0)
    out = folder / tag
    result = L.run_design(
        target,
        config,
        calibration,
        model,
        growth_speed=growth_speed,
        confidence=confidence,
        out=out,
        force=False,
        fab_opts=fab_opts,
        tolerance_samples=samples if tolerance else None,
        progress=lambda stage, f: send(stage, DESIGN_SHARE * f),
    )
    send("packing the build folder as a zip", DESIGN_SHARE)
    result["outputs"]["folder"] = tag
    public = {k: v for k, v in result.items() if not k.startswith("_")}
    shown = {name: (out / name).read_bytes() for name in SHOWN_FILES if (out / name).is_file()}
    return {"result": json.loads(L.dumps(public)), "zip": zip_folder(out, tag), "files": shown}


def _robustness(
    send: StageSender,
    *,
    design: Any,
    offset_m: float | None,
    samples: int,
    lamp_scale: float,
    calibration: Any,
    model: str,
) -> dict[str, Any]:
    """The ``robustness`` command's call: the Monte Carlo over fabrication and set-up tolerances."""
    send("starting the Monte Carlo over tolerances", 0.0)
    target = None
    if offset_m is not None or lamp_scale != 1.0:
        off = offset_m if offset_m is not None else L.success_radius(design, calibration, lamp_scale, model)
        target = L.Target("success_radius", off, lamp_scale)
    result = L.robustness(design, target, calibration, model, samples=samples, progress=send)
    return {"result": json.loads(L.dumps(result))}


# ---- the forward model, in the app's pool of forward-model processes ----------------------------


def _success_radius(design: Any, calibration: Any, lamp_scale: float, model: str, ambient_temperature: Any) -> Any:
    return {"success_radius_m": L.success_radius(design, calibration, lamp_scale, model, ambient_temperature)}


def _curvature(
    design: Any, calibration: Any, lamp_scale: float, model: str, ambient_temperature: Any, distance_m: float
) -> Any:
    return L.curvature_report(design, distance_m, calibration, model, lamp_scale, ambient_temperature)


def _pouch(design: Any, calibration: Any, **kwargs: Any) -> Any:
    return L.pouch_report(design, calibration, **kwargs)


def _check(
    design: Any,
    calibration: Any,
    lamp_scale: float,
    model: str,
    ambient_temperature: Any,
    target: Any,
    growth_speed: Any,
) -> Any:
    rep = L.check_design(
        design,
        target,
        calibration,
        model,
        lamp_scale=lamp_scale,
        ambient_temperature=ambient_temperature,
        growth_speed=growth_speed,
    )
    out = {"feasible": rep["feasible"], "constraints": rep["constraints"]}
    if not rep["feasible"]:
        out.update(binding=rep.get("binding"), message=rep.get("message"), limit=rep.get("limit"))
    return out


def _hit_test(
    design: Any, calibration: Any, lamp_scale: float, model: str, ambient_temperature: Any, offsets_m: list[float]
) -> Any:
    hits = L.hit_test(design, offsets_m, calibration, lamp_scale, model, ambient_temperature, record=True)
    res = hits["result"]
    assert res.n_points is not None and res.path is not None  # recorded (record=True)
    cases = []
    for i, off in enumerate(offsets_m):
        n = int(res.n_points[i])
        cases.append(
            {
                "offset_m": off,
                "reached": bool(hits["reached"][i]),
                "tip_m": hits["tip_m"][i],
                "end_m": hits["end_m"][i],
                "path_m": res.path[i, :n],
            }
        )
    tgt = L.paper_target()
    lamp = L.paper_lamp(lamp_scale)
    return {
        "cases": cases,
        "lamp": {"position_m": lamp.position_m, "facing": lamp.facing},
        "target": {"corners_m": tgt.corners()},
    }


FORWARD: dict[str, Any] = {
    "success_radius": _success_radius,
    "curvature": _curvature,
    "pouch": _pouch,
    "check": _check,
    "hit_test": _hit_test,
}


def forward(name: str, kwargs: dict[str, Any]) -> tuple[str, Any]:
    """One forward-model answer as the CLI's JSON text: ("ok", text) or ("error", info); never raises."""
    try:
        return "ok", L.dumps(FORWARD[name](**kwargs))
    except BaseException as exc:  # noqa: BLE001 - reported to the app, never a traceback on the page
        return "error", _error(exc)


def warm() -> int:
    """Tabulate the paper design's section model in this process (the page's first request)."""
    L.success_radius(L.paper_design())
    return 0


__all__ = [
    "DESIGN_SHARE",
    "FORWARD",
    "SHOWN_FILES",
    "STAGE_INTERVAL_S",
    "ZIP_DATE",
    "StageSender",
    "forward",
    "refusal_numbers",
    "run",
    "warm",
    "zip_folder",
]
