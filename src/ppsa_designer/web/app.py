"""The FastAPI app behind ``ppsa-design serve``: a JSON API over the library, and the page that uses it.

Every endpoint parses its request, calls one library function (through :mod:`.lib`) and returns
its result with the CLI's JSON keys, as the CLI's canonical JSON text. Errors are the CLI's: bad
input is HTTP 422 naming the field, with the CLI's message; a valid request that cannot be met is
HTTP 409 with the binding constraint (and the nearest feasible target where the library gives one);
anything else is HTTP 500 with a one-line message, never a traceback.

The forward model (success radius, curvature, constraints, hit-test paths) answers in the request,
computed in a small pool of processes (one per core, so answers use both cores and never wait for
the interpreter lock of the server) and remembered in a bounded cache; a scene and a verification
run on worker threads, off the event loop; the back-solve and the Monte Carlo run as background
jobs in their own processes (:mod:`.jobs`), with progress and cancel. Uploads are bounded in size
(:data:`MAX_BODY_BYTES`, :data:`MAX_UPLOAD_BYTES`), saved in a temporary folder of their own request
and read by the CLI's own loaders, and that folder is removed when the request ends.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import re
import shutil
import tempfile
from collections.abc import Iterator
from importlib import resources
from pathlib import Path
from typing import Annotated, Any

from fastapi import FastAPI, File, Form, Request, UploadFile
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel, ConfigDict, Field

from ppsa_designer.io.lru import LruCache
from ppsa_designer.web import lib as L
from ppsa_designer.web.jobs import DEFAULT_WORKERS, ForwardPool, JobManager
from ppsa_designer.web.worker import refusal_numbers

#: Largest request body [bytes] (CHOICE: a measurement CSV of ~100 000 rows is ~3 MB; 8 MiB leaves room
#: for it and the form fields, and bounds what one request can make the server hold).
MAX_BODY_BYTES = 8 * 1024 * 1024
#: Largest uploaded file [bytes] (CHOICE: as above, for one file).
MAX_UPLOAD_BYTES = 4 * 1024 * 1024
#: Largest design, calibration, config or scene file [bytes] (CHOICE: the paper's design is 0.6 kB; a
#: scene with many obstacles a few kB).
MAX_SMALL_UPLOAD_BYTES = 256 * 1024
#: Most hit-test offsets in one request (CHOICE: the page draws three; bounded time per request).
MAX_OFFSETS = 16
#: Forward-model answers remembered, per endpoint (CHOICE: a page's slider drags revisit values; ~50 kB
#: each at most, so a few tens of MB).
CACHE_ENTRIES = 512
#: Free-variable names the page may choose from (the solver's).
FREE_CHOICES = tuple(L.DEFAULT_FREE)

STATIC = resources.files("ppsa_designer.web").joinpath("static")


# ---------------------------------------------------------------------------------------------
# errors


class WebError(Exception):
    """An error with its HTTP status and JSON body."""

    def __init__(self, status: int, body: dict[str, Any]):
        self.status = status
        self.body = body
        super().__init__(body)


def _key(field: str) -> str:
    return L.OPTION_KEYS.get(field, field)


def input_error(exc: L.InputError, scope: tuple[str, ...] = (), folder: Path | None = None) -> WebError:
    """HTTP 422 naming the field (the API's key for it) with the CLI's message."""
    msg = str(exc)
    if folder is not None:
        msg = msg.replace(str(folder) + "/", "").replace(str(folder), "upload")
    key = _key(exc.field)
    loc = ["body", *scope, *key.split(".")] if key not in scope else ["body", *scope]
    return WebError(422, {"detail": [{"loc": loc, "msg": msg, "type": "value_error", "field": key}]})


def infeasible(message: str, binding: str | None, nearest: Any = None, limit: Any = None, **extra: Any) -> WebError:
    """HTTP 409: the binding constraint, the nearest feasible target (``nearest``, where the library
    gives one: for a design at a reach probability the estimated largest target at that probability,
    else the true limit; the check's limit) and the hard limit behind it (``limit``: the largest
    nominal target any buildable design reaches)."""
    body = {"message": message, "binding": binding, "nearest": nearest, "limit": nearest if limit is None else limit}
    return WebError(409, {"detail": {**body, **extra}})


def infeasible_of(exc: L.InfeasibleError) -> WebError:
    """HTTP 409 for a library refusal (:func:`infeasible`)."""
    n = refusal_numbers(exc)
    return infeasible(str(exc), exc.constraint, n["nearest"], n["limit"])


@contextlib.contextmanager
def fields(*scope: str, folder: Path | None = None) -> Iterator[None]:
    """Turn the library's errors raised inside the block into HTTP errors naming the field."""
    try:
        yield
    except L.InputError as exc:
        raise input_error(exc, scope, folder) from None
    except L.InfeasibleError as exc:
        raise infeasible_of(exc) from None


@contextlib.contextmanager
def request_folder() -> Iterator[Path]:
    """A temporary folder of this request's own, removed when the request ends."""
    folder = Path(tempfile.mkdtemp(prefix="ppsa-web-"))
    try:
        yield folder
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def json_text(obj: Any, status: int = 200) -> Response:
    """The CLI's canonical JSON text (``dumps``) as the response."""
    return Response(L.dumps(obj), status_code=status, media_type="application/json")


class BodyLimit:
    """ASGI middleware: refuse request bodies over ``limit`` bytes with HTTP 413, before they are read
    whole (by Content-Length, and by counting for a streamed body)."""

    def __init__(self, app: Any, limit: int):
        self.app = app
        self.limit = limit

    async def __call__(self, scope: Any, receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = dict(scope.get("headers") or [])
        length = headers.get(b"content-length")
        if length is not None and length.isdigit() and int(length) > self.limit:
            return await _too_large(send, self.limit)
        seen = 0

        async def counted() -> Any:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.limit:
                    raise _TooLarge
            return message

        try:
            await self.app(scope, counted, send)
        except _TooLarge:
            await _too_large(send, self.limit)


class _TooLarge(Exception):
    pass


async def _too_large(send: Any, limit: int) -> None:
    body = json.dumps(
        {
            "detail": [
                {
                    "loc": ["body"],
                    "msg": f"request body is larger than {limit} bytes",
                    "type": "too_large",
                    "field": "body",
                }
            ]
        }
    ).encode()
    await send(
        {
            "type": "http.response.start",
            "status": 413,
            "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())],
        }
    )
    await send({"type": "http.response.body", "body": body})


# ---------------------------------------------------------------------------------------------
# request models (JSON keys as in the CLI's JSON and the design file)


class Common(BaseModel):
    """What every forward-model request carries."""

    model_config = ConfigDict(extra="forbid", protected_namespaces=())
    design: dict[str, Any] | None = Field(
        default=None, description="A design-file object (keys of design.json, SI); null for the paper's robot."
    )
    calibration: dict[str, Any] | None = Field(default=None, description="A calibration-file object; null for none.")
    model: str = Field(default="physics", description="Contraction model: 'physics' or 'paper'.")
    lamp_scale: float = Field(
        default=1.0, description="Flux multiplier for a lamp stronger or weaker than the paper's [-]."
    )
    ambient_c: float | None = Field(default=None, description="Room temperature [C]; null for the design's.")


class TargetIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    success_radius_m: float | None = Field(default=None, description="Target success radius [m].")
    curvature_saturation_per_m: float | None = Field(default=None, description="Target saturation curvature [1/m].")


class CurvatureRequest(Common):
    distance_m: float = Field(..., description="Distance of the section from the lamp [m].")


class CheckRequest(Common):
    target: TargetIn | None = None
    growth_speed: float | None = Field(default=None, description="Tip growth speed [m/s] for the response check.")


class HitTestRequest(Common):
    offsets_m: list[float] = Field(..., description=f"Offsets of the paper's hit test [m], at most {MAX_OFFSETS}.")


class RobustnessRequest(Common):
    offset_m: float | None = Field(default=None, description="Start offset to test [m]; null for the success radius.")
    samples: int = Field(default=L.DEFAULT_SAMPLES, description="Monte Carlo samples (fixed seed).")


class DesignRequest(BaseModel):
    """The ``design`` command's options; ``base``, ``free`` and ``bounds`` are its --config file's."""

    model_config = ConfigDict(extra="forbid", protected_namespaces=())
    target: TargetIn = Field(
        default_factory=lambda: TargetIn(), description="One target; none: the paper's success radius."
    )
    lamp_scale: float = 1.0
    ambient_c: float | None = None
    growth_speed: float | None = None
    model: str = "physics"
    calibration: dict[str, Any] | None = None
    base: dict[str, Any] | None = Field(
        default=None, description="Starting design (design-file object); null: the paper's."
    )
    free: list[str] | None = Field(
        default=None,
        description=f"Variables the solver may move, of {', '.join(FREE_CHOICES)}; "
        "the others stay at the base design's values.",
    )
    bounds: dict[str, list[float]] | None = Field(
        default=None, description="Bounds [low, high] (SI) of free variables."
    )
    objective: str | None = Field(
        default=None, description=f"Objective, one of {', '.join(L.OBJECTIVES)}; null: {L.DEFAULT_OBJECTIVE}."
    )
    confidence: float = Field(
        default=L.DEFAULT_CONFIDENCE,
        description="Reach probability the design must have under the tolerance model, in (0, 1).",
    )
    nominal: bool = Field(
        default=False, description="Design for the nominal target only (the reach probability is still reported)."
    )
    scene: str | None = Field(
        default=None, description="Scene TOML text: design the robot that reaches its target (design --scene)."
    )
    scene_name: str = Field(default="scene.toml", description="The scene's file name (names the build folder).")
    robot: int | None = Field(default=None, description="Which robot of the scene to design; null: the first.")
    tolerance: bool = Field(default=False, description="Also run the Monte Carlo over tolerances.")
    samples: int = L.DEFAULT_SAMPLES
    sheet: str = Field(default="600x400", description="Stock sheet WIDTHxHEIGHT [mm].")
    kerf: float = Field(default=0.0, description="Laser kerf [mm].")
    page: str = Field(default="a4", description="Page of the tiled 1:1 PDF: a4 or letter.")
    bed: str = Field(default="250x220", description="Sealing printer's bed WIDTHxDEPTH [mm] for weld.gcode.")


class PouchRequest(Common):
    """The ``pouch`` command's options for the paper's lamp on its axis."""

    distance_m: float = Field(..., description="Distance from the paper's lamp on its axis [m].")
    load_n: float | None = Field(default=None, description="Tension in the PPSA [N]; null: the design's P A / 2.")
    backing: str = Field(default="spine", description="What is behind the pouch: 'spine' or 'insulated'.")


# ---------------------------------------------------------------------------------------------
# parsing helpers (the CLI's validators)


def parse_design(data: dict[str, Any] | None, scope: str = "design") -> Any:
    if data is None:
        return L.paper_design()
    with fields(scope):
        return L.design_from_dict(data)


def parse_calibration(data: dict[str, Any] | None) -> Any:
    if data is None:
        return L.IDENTITY
    with fields("calibration"):
        return L.calibration_from_dict(data, where="calibration")


def parse_common(req: Common) -> tuple[Any, Any, float | None]:
    """Design, calibration, lamp scale and room temperature [K] of a forward request."""
    d = parse_design(req.design)
    cal = parse_calibration(req.calibration)
    with fields():
        L.check_positive("--lamp-scale", req.lamp_scale)
        amb = L.ambient_kelvin(req.ambient_c)
    return d, cal, amb


def target_of(t: TargetIn | None, lamp_scale: float, ambient_c: float | None, default_paper: bool) -> Any:
    t = t or TargetIn()
    with fields("target"):
        return L.make_target(
            t.success_radius_m, t.curvature_saturation_per_m, lamp_scale, ambient_c, default_paper=default_paper
        )


def _toml_value(v: Any) -> str:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return json.dumps(str(v))
    return repr(float(v)) if isinstance(v, float) else str(v)


def config_of(req: DesignRequest, folder: Path) -> Any:
    """The solver config of a design request, through the CLI's --config reader: the request's base,
    free variables and bounds are written as that TOML file in the request's folder and read back."""
    base = parse_design(req.base, "base")
    lines = []
    if req.base is not None:
        (folder / "base.json").write_text(base.to_json(), encoding="utf-8")
        lines.append('base = "base.json"')
    if req.free is not None:
        bad = [n for n in req.free if n not in FREE_CHOICES]
        if bad:
            raise input_error(L.InputError("free", bad[0], "must be some of " + ", ".join(FREE_CHOICES)))
        fixed = [n for n in FREE_CHOICES if n not in req.free]
        if fixed:
            lines.append("[fixed]")
            lines += [f"{n} = {_toml_value(getattr(base, n))}" for n in fixed]
    if req.bounds:
        lines.append("[bounds]")
        for name, val in req.bounds.items():
            if not re.fullmatch(r"[a-z0-9_]{1,64}", name):
                raise input_error(
                    L.InputError(f"bounds.{name[:64]}", val, "must be one of " + ", ".join(L.DEFAULT_BOUNDS))
                )
            lines.append(f"{name} = [{', '.join(_toml_value(v) for v in val)}]")
    if not lines:
        with fields():
            return L.load_config(None, req.objective)
    path = folder / "config.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with fields(folder=folder):
        return L.load_config(path, req.objective)


def scene_target(req: DesignRequest, folder: Path, base: Any) -> Any:
    """The goal of a scene design request, through the CLI's reader (solver.designer.scene_goal): the
    scene's text is saved under its own file name in the request's folder, and the goal names it by
    that file name, as ``design --scene NAME`` run beside the file does."""
    name = Path(req.scene_name).name
    if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}\.toml", name):
        raise input_error(L.InputError("scene_name", req.scene_name, "must be a file name ending in .toml"))
    if req.scene is None or len(req.scene.encode()) > MAX_SMALL_UPLOAD_BYTES:
        raise input_error(L.InputError("scene", "", f"must be TOML text of at most {MAX_SMALL_UPLOAD_BYTES} bytes"))
    path = folder / name
    path.write_text(req.scene, encoding="utf-8")
    with fields("scene", folder=folder):
        goal = L.scene_goal(path, req.robot, L.ambient_kelvin(req.ambient_c), base)
    return dataclasses.replace(goal, scene_path=name)


async def save_upload(upload: UploadFile, folder: Path, field: str, limit: int) -> Path:
    """Save an upload into the request's folder under a safe name, refusing one over ``limit`` bytes."""
    data = await upload.read(limit + 1)
    if len(data) > limit:
        raise WebError(
            413,
            {
                "detail": [
                    {
                        "loc": ["body", field],
                        "field": field,
                        "type": "too_large",
                        "msg": f"{field}: the file is larger than {limit} bytes",
                    }
                ]
            },
        )
    stem = re.sub(r"[^A-Za-z0-9._-]", "_", Path(upload.filename or field).name)[:80].lstrip(".") or field
    path = folder / field / stem
    path.parent.mkdir()
    path.write_bytes(data)
    return path


class Cache(LruCache[str, str]):
    """A small thread-safe LRU of forward-model answers keyed by the validated request's JSON."""

    def __init__(self, size: int = CACHE_ENTRIES):
        super().__init__(size)
        self.size = size


def _cache_key(name: str, req: BaseModel) -> str:
    return name + json.dumps(req.model_dump(), sort_keys=True)


# ---------------------------------------------------------------------------------------------
# the app


def create_app(workers: int = DEFAULT_WORKERS) -> FastAPI:
    """The web app: JSON API under /api, the page at /, OpenAPI at /docs and /openapi.json.

    Longer than the project's ~80 lines on purpose: it declares every endpoint, each a few lines
    that parse, call one library function and present it, as closures over this app's own job
    manager, forward-model pool and cache (so two apps, e.g. in tests, never share state).
    """
    jobs = JobManager(workers=workers)
    forward = ForwardPool()

    @contextlib.asynccontextmanager
    async def lifespan(app: FastAPI) -> Any:
        forward.warm()
        yield
        jobs.shutdown()
        forward.shutdown()

    app = FastAPI(
        title="ppsa-design",
        description="Design light-seeking vine robots with photothermal PPSA actuators: the forward model, the "
        "back-solve, the Monte Carlo over tolerances, the build folder and verification, with the "
        "command line's JSON keys. Bad input: 422 naming the field; infeasible: 409 with the binding "
        "constraint and the nearest feasible target.",
        version="1",
        lifespan=lifespan,
        docs_url=None,  # served below from the vendored swagger-ui, so the OpenAPI page needs no network
        redoc_url=None,
    )
    app.state.jobs = jobs
    app.state.forward = forward
    cache = Cache()
    app.add_middleware(BodyLimit, limit=MAX_BODY_BYTES)

    @app.exception_handler(WebError)
    async def _web_error(request: Request, exc: WebError) -> JSONResponse:
        return JSONResponse(exc.body, status_code=exc.status)

    @app.exception_handler(L.InputError)
    async def _input_error(request: Request, exc: L.InputError) -> JSONResponse:
        err = input_error(exc)
        return JSONResponse(err.body, status_code=err.status)

    @app.exception_handler(L.InfeasibleError)
    async def _infeasible(request: Request, exc: L.InfeasibleError) -> JSONResponse:
        err = infeasible_of(exc)
        return JSONResponse(err.body, status_code=err.status)

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError) -> JSONResponse:
        detail = []
        for e in exc.errors():
            loc = [str(x) for x in e.get("loc", ())]
            detail.append(
                {
                    "loc": loc,
                    "msg": f"{'.'.join(loc[1:]) or 'body'}: {e.get('msg')}",
                    "type": e.get("type"),
                    "field": ".".join(loc[1:]) or "body",
                }
            )
        return JSONResponse({"detail": detail}, status_code=422)

    @app.exception_handler(Exception)
    async def _internal(request: Request, exc: Exception) -> JSONResponse:
        return JSONResponse(
            {"detail": f"internal error (please report it): {type(exc).__name__}: {exc}"}, status_code=500
        )

    # ---- page ----
    app.mount("/static", StaticFiles(directory=str(STATIC)), name="static")

    @app.get("/docs", include_in_schema=False)
    def docs() -> Response:
        from fastapi.openapi.docs import get_swagger_ui_html

        ui = "/static/vendor/swagger-ui"
        return get_swagger_ui_html(
            openapi_url="/openapi.json",
            title="ppsa-design API",
            swagger_js_url=f"{ui}/swagger-ui-bundle.js",
            swagger_css_url=f"{ui}/swagger-ui.css",
            swagger_favicon_url=f"{ui}/favicon-32x32.png",
        )

    @app.get("/", include_in_schema=False)
    def index() -> FileResponse:
        return FileResponse(str(STATIC.joinpath("index.html")), media_type="text/html")

    # ---- reference data ----
    @app.get("/api/fields", summary="Design fields, the paper's design, the solver's free variables and bounds")
    def design_fields() -> Response:
        return json_text(
            {
                "fields": [
                    {
                        "name": f.name,
                        "unit": f.unit,
                        "low": f.low,
                        "high": f.high,
                        "integer": f.kind is int,
                        "description": f.description,
                        "source": f.source,
                    }
                    for f in L.FIELDS
                ],
                "paper_design": L.paper_design().to_dict(),
                "free": list(FREE_CHOICES),
                "bounds": {k: list(v) for k, v in L.DEFAULT_BOUNDS.items()},
                "paper_success_radius_m": L.PAPER_SUCCESS_RADIUS,
                # what `ppsa-design design` designs for without a target (the page's starting value)
                "default_success_radius_m": L.DEFAULT_DESIGN_RADIUS,
                "objectives": {k: L.OBJECTIVE_HELP.get(k, k) for k in L.OBJECTIVES},
                "objective": L.DEFAULT_OBJECTIVE,
                "confidence": L.DEFAULT_CONFIDENCE,
            }
        )

    # ---- forward model (answers in the request) ----
    async def cached(name: str, req: BaseModel, **kwargs: Any) -> str:
        """The forward model's answer (CLI JSON text) from the cache, or computed in the forward pool."""
        key = _cache_key(name, req)
        hit = cache.get(key)
        if hit is None:
            status, out = await forward.run(name, kwargs)
            if status != "ok":
                raise job_error(out)
            hit = out
            cache.put(key, hit)
        return hit

    @app.post("/api/success-radius", summary="Success radius of a design (the paper's hit test), to 1 mm")
    async def api_success_radius(req: Common) -> Response:
        d, cal, amb = parse_common(req)
        text = await cached(
            "success_radius",
            req,
            design=d,
            calibration=cal,
            lamp_scale=req.lamp_scale,
            model=req.model,
            ambient_temperature=amb,
        )
        return Response(text, media_type="application/json")

    @app.post(
        "/api/curvature",
        summary="Curvature at a distance from the lamp (the paper's test): centreline and the paper's circle",
    )
    async def api_curvature(req: CurvatureRequest) -> Response:
        d, cal, amb = parse_common(req)
        with fields():
            L.check_positive("--distance", req.distance_m)
        text = await cached(
            "curvature",
            req,
            design=d,
            calibration=cal,
            lamp_scale=req.lamp_scale,
            model=req.model,
            ambient_temperature=amb,
            distance_m=req.distance_m,
        )
        return Response(text, media_type="application/json")

    @app.post("/api/pouch", summary="The energy balance of one lit pouch on the paper's lamp axis (pouch --json)")
    async def api_pouch(req: PouchRequest) -> Response:
        d, cal, _ = parse_common(req)
        text = await cached(
            "pouch",
            req,
            design=d,
            calibration=cal,
            distance_m=req.distance_m,
            load_n=req.load_n,
            lamp_scale=req.lamp_scale,
            ambient_c=req.ambient_c,
            backing=req.backing,
        )
        return Response(text, media_type="application/json")

    @app.post("/api/check", summary="Every feasibility constraint with its margin (409 when one fails)")
    async def api_check(req: CheckRequest) -> Response:
        d, cal, amb = parse_common(req)
        tgt = target_of(req.target, req.lamp_scale, req.ambient_c, default_paper=False)
        with fields():
            L.check_positive("--growth-speed", req.growth_speed)
        text = await cached(
            "check",
            req,
            design=d,
            calibration=cal,
            lamp_scale=req.lamp_scale,
            model=req.model,
            ambient_temperature=amb,
            target=tgt,
            growth_speed=req.growth_speed,
        )
        body = json.loads(text)
        if not body["feasible"]:
            raise infeasible(body["message"], body["binding"], body.get("limit"), constraints=body["constraints"])
        return Response(text, media_type="application/json")

    @app.post("/api/hit-test", summary="The paper's hit test at given offsets, with the paths")
    async def api_hit_test(req: HitTestRequest) -> Response:
        d, cal, amb = parse_common(req)
        if not req.offsets_m or len(req.offsets_m) > MAX_OFFSETS:
            raise input_error(L.InputError("offsets_m", len(req.offsets_m), f"must hold 1 to {MAX_OFFSETS} offsets"))
        text = await cached(
            "hit_test",
            req,
            design=d,
            calibration=cal,
            lamp_scale=req.lamp_scale,
            model=req.model,
            ambient_temperature=amb,
            offsets_m=list(req.offsets_m),
        )
        return Response(text, media_type="application/json")

    @app.post("/api/simulate", summary="Grow the robots of an uploaded scene TOML (the simulate command)")
    async def api_simulate(
        scene: Annotated[UploadFile, File(description="Scene TOML file (README: scene file format).")],
        design: Annotated[
            str | None, Form(description="Design-file JSON text for robots that name none; empty for the paper's.")
        ] = None,
        model: Annotated[str, Form()] = "physics",
    ) -> Response:
        d = parse_design(json_object(design, "design"))
        with request_folder() as folder:
            path = await save_upload(scene, folder, "scene", MAX_SMALL_UPLOAD_BYTES)

            def run() -> dict[str, Any]:
                with fields("scene", folder=folder):
                    sc = L.load_scene(path, default_design=d)
                    robots = L.simulate_scene(sc, None, model)
                public = [{k: v for k, v in r.items() if not k.startswith("_")} for r in robots]
                return {
                    "robots": public,
                    "scene": {
                        "lamps": [{"position_m": lp.position_m, "facing": lp.facing} for lp in sc.lamps],
                        "target": None if sc.target is None else {"corners_m": sc.target.corners()},
                        "obstacles": [
                            {"center_m": ob.center_m, "radius_m": ob.radius_m}
                            if isinstance(ob, L.CircleObstacle)
                            else {"vertices_m": ob.vertices_m}
                            for ob in sc.obstacles
                        ],
                    },
                }

            from starlette.concurrency import run_in_threadpool

            return json_text(await run_in_threadpool(run))

    # ---- uploads of input files, read by the CLI's loaders ----
    @app.post("/api/files/design", summary="Read an uploaded design.json with the CLI's loader")
    async def upload_design(file: Annotated[UploadFile, File()]) -> Response:
        with request_folder() as folder:
            path = await save_upload(file, folder, "design", MAX_SMALL_UPLOAD_BYTES)
            with fields("design", folder=folder):
                d = L.load_design(path)
            return json_text(d.to_dict())

    @app.post("/api/files/calibration", summary="Read an uploaded calibration.json with the CLI's loader")
    async def upload_calibration(file: Annotated[UploadFile, File()]) -> Response:
        with request_folder() as folder:
            path = await save_upload(file, folder, "calibration", MAX_SMALL_UPLOAD_BYTES)
            with fields("calibration", folder=folder):
                cal = L.load_calibration(path)
            return Response(cal.to_json(), media_type="application/json")

    # ---- verification ----
    @app.post("/api/verify", summary="Verify a built robot's measurement CSV; the report (the verify command)")
    async def api_verify(
        data: Annotated[UploadFile, File(description="Measurement CSV (README: measurement files).")],
        design: Annotated[str | None, Form(description="Design-file JSON text; empty: the paper's.")] = None,
        calibration: Annotated[str | None, Form(description="Calibration JSON text; empty: none.")] = None,
        model: Annotated[str, Form()] = "physics",
        tolerance: Annotated[float | None, Form(description="Pass/fail threshold of the metric.")] = None,
        min_agreement: Annotated[float, Form(description="Hit test: fraction of cases that must agree.")] = 1.0,
    ) -> Response:
        d = parse_design(json_object(design, "design"))
        cal = parse_calibration(json_object(calibration, "calibration"))
        with request_folder() as folder:
            path = await save_upload(data, folder, "data", MAX_UPLOAD_BYTES)

            def run() -> dict[str, Any]:
                with fields(folder=folder):
                    ds = L.read_csv(path, expect=L.VERIFY_KINDS)
                    check_model(model)
                    result = L.verify(
                        d, ds, calibration=cal, tolerance=tolerance, min_agreement=min_agreement, model=model
                    )
                out = folder / "report"
                out.mkdir()
                files = L.write_report(out, result)
                summary = {
                    **result.summary,
                    "data": ds.source,
                    "design": d.name,
                    "files": files,
                    "notes": list(result.notes),
                }
                return {
                    "summary": summary,
                    "report_html": (out / "report.html").read_text(encoding="utf-8"),
                    "calibration": json.loads((out / "calibration.json").read_text(encoding="utf-8")),
                }

            from starlette.concurrency import run_in_threadpool

            return json_text(await run_in_threadpool(run))

    # ---- background jobs ----
    def submit(kind: str, request: dict[str, Any]) -> Response:
        try:
            job = jobs.submit(kind, request)
        except OverflowError as exc:
            raise WebError(503, {"detail": str(exc)}) from None
        return json_text(job.public(), status=202)

    @app.post(
        "/api/jobs/design",
        status_code=202,
        summary="Start a back-solve: design, verify, (Monte Carlo), build folder; poll /api/jobs/{id}",
    )
    def start_design(req: DesignRequest) -> Response:
        if req.scene is not None and (
            req.target.success_radius_m is not None or req.target.curvature_saturation_per_m is not None
        ):
            raise input_error(L.InputError("scene", req.scene_name, "give a scene or a target, not both"))
        if req.robot is not None and req.scene is None:
            raise input_error(L.InputError("robot", req.robot, "only applies with a scene"))
        with fields():
            conf = None if req.nominal else L.check_confidence(req.confidence)
        with request_folder() as folder:
            cfg = config_of(req, folder)
            if req.scene is not None:
                tgt = scene_target(req, folder, cfg.base)
        if req.scene is None:
            tgt = target_of(req.target, req.lamp_scale, req.ambient_c, default_paper=True)
        cal = parse_calibration(req.calibration)
        with fields():
            L.check_positive("--growth-speed", req.growth_speed)
            sheet = L.parse_sheet(req.sheet)
            L.check_fab_options(sheet, req.kerf, req.page.lower())
            bed = L.parse_bed(req.bed)
            L.check_bed(bed)
            check_model(req.model)
        return submit(
            "design",
            {
                "target": tgt,
                "config": cfg,
                "calibration": cal,
                "model": req.model,
                "growth_speed": req.growth_speed,
                "confidence": conf,
                "tolerance": req.tolerance,
                "samples": req.samples,
                "fab_opts": {"sheet_mm": sheet, "kerf_mm": req.kerf, "page": req.page.lower(), "bed_mm": bed},
                "tag": f"design-{tgt.design_name()}",
            },
        )

    @app.post(
        "/api/jobs/robustness",
        status_code=202,
        summary="Start the Monte Carlo over fabrication and set-up tolerances; poll /api/jobs/{id}",
    )
    def start_robustness(req: RobustnessRequest) -> Response:
        d, cal, _ = parse_common(req)
        with fields():
            L.check_positive("--offset", req.offset_m)
            check_model(req.model)
        return submit(
            "robustness",
            {
                "design": d,
                "offset_m": req.offset_m,
                "samples": req.samples,
                "lamp_scale": req.lamp_scale,
                "calibration": cal,
                "model": req.model,
            },
        )

    def find(job_id: str) -> Any:
        job = jobs.get(job_id)
        if job is None:
            raise WebError(404, {"detail": f"no job {job_id!r} (finished jobs are kept for a while only)"})
        return job

    @app.get("/api/jobs/{job_id}", summary="A job's state, stage, progress and elapsed time")
    def job_status(job_id: str) -> Response:
        return json_text(find(job_id).public())

    @app.get(
        "/api/jobs/{job_id}/result",
        summary="A finished job's result (202 while running, 409 infeasible, 422 bad input)",
    )
    def job_result(job_id: str) -> Response:
        job = find(job_id)
        if job.state in ("queued", "running"):
            return json_text(job.public(), status=202)
        if job.state == "done":
            return json_text(job.result)
        if job.state == "cancelled":
            raise WebError(410, {"detail": "the job was cancelled"})
        raise job_error(job.error or {}, job.result)

    @app.delete("/api/jobs/{job_id}", summary="Cancel a job (its process is stopped, its files removed)")
    def job_cancel(job_id: str) -> Response:
        job = find(job_id)
        jobs.cancel(job_id)
        return json_text(job.public())

    media = {
        ".zip": "application/zip",
        ".svg": "image/svg+xml",
        ".glb": "model/gltf-binary",
        ".png": "image/png",
        ".html": "text/html; charset=utf-8",
    }

    @app.get(
        "/api/jobs/{job_id}/files/{name}",
        summary="A design job's build.zip (the CLI's build folder) or a file shown on the page",
    )
    def job_file(job_id: str, name: str) -> Response:
        job = find(job_id)
        blob = job.blobs.get(name)
        if blob is None:
            raise WebError(
                404, {"detail": f"job {job_id} has no file {name!r}; it has: {', '.join(sorted(job.blobs))}"}
            )
        headers = {}
        if name == "build.zip":
            folder = (job.result or {}).get("outputs", {}).get("folder", "design")
            headers["Content-Disposition"] = f'attachment; filename="{folder}.zip"'
        return Response(blob, media_type=media.get(Path(name).suffix, "application/octet-stream"), headers=headers)

    return app


def job_error(err: dict[str, Any], result: Any = None) -> WebError:
    """The HTTP error for an error a worker process reported (worker._error)."""
    if err.get("kind") == "infeasible":
        return infeasible(
            err.get("message", ""), err.get("binding"), err.get("nearest"), err.get("limit"), result=result
        )
    if err.get("kind") == "input":
        key = _key(err.get("field", ""))
        return WebError(
            422,
            {
                "detail": [
                    {"loc": ["body", *key.split(".")], "field": key, "type": "value_error", "msg": err.get("message")}
                ]
            },
        )
    return WebError(500, {"detail": f"internal error (please report it): {err.get('message')}"})


def check_model(model: str) -> None:
    """The contraction model's name, checked against the library's list (its own message)."""
    if model not in L.MODELS:
        raise L.InputError("--model", model, "must be one of " + ", ".join(L.MODELS))


def json_object(text: str | None, field: str) -> dict[str, Any] | None:
    """A form field holding JSON text, or None when empty; 422 naming the field otherwise."""
    if text is None or not text.strip():
        return None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise input_error(
            L.InputError(field, text[:40], f"is not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})")
        ) from None
    if not isinstance(data, dict):
        raise input_error(L.InputError(field, type(data).__name__, "must be a JSON object"))
    return data


__all__ = [
    "BodyLimit",
    "CACHE_ENTRIES",
    "Cache",
    "CheckRequest",
    "Common",
    "CurvatureRequest",
    "DesignRequest",
    "FREE_CHOICES",
    "HitTestRequest",
    "PouchRequest",
    "MAX_BODY_BYTES",
    "MAX_OFFSETS",
    "MAX_SMALL_UPLOAD_BYTES",
    "MAX_UPLOAD_BYTES",
    "RobustnessRequest",
    "STATIC",
    "TargetIn",
    "WebError",
    "check_model",
    "config_of",
    "create_app",
    "fields",
    "infeasible",
    "input_error",
    "job_error",
    "json_object",
    "json_text",
    "parse_calibration",
    "parse_common",
    "parse_design",
    "request_folder",
    "save_upload",
    "scene_target",
    "target_of",
]
