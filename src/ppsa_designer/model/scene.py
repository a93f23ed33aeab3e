"""A 2-D scene: lamps, robots, an optional target region, optional obstacles.

Scenes are frozen dataclasses; :func:`load_scene` reads the TOML format documented in the README
(``[[lamp]]``, ``[[robot]]``, ``[target]``, ``[[obstacle]]``, and an optional top-level
``shading = "paper" | "bearing"``), validating every field.

The target default (CHOICE: the paper's "area directly in front of the IR light" has no stated
size) is a rectangle in front of the first lamp: 0.6 m across its axis and 0.3 m deep, starting
at the lamp. For the paper's lamp at the origin facing -y that is center (0, -0.15), size (0.6, 0.3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ppsa_designer.errors import InputError
from ppsa_designer.io import limits
from ppsa_designer.io.files import referenced, resolve_reference
from ppsa_designer.model.design import Design, load_design
from ppsa_designer.physics.light import PAPER_IR, LampProfile, load_lamp_profile
from ppsa_designer.types import ArrayLike, BoolArray, FloatArray

SHADING_RULES = ("paper", "bearing")
DEFAULT_TARGET_WIDTH = 0.6  # [m] across the lamp's axis (CHOICE, module docstring)
DEFAULT_TARGET_DEPTH = 0.3  # [m] along the lamp's axis (CHOICE, module docstring)


#: Source models with their own spectrum (physics/sources.py), beside the lamp profiles.
SOURCE_MODELS = ("greybody", "sun")


@dataclass(frozen=True)
class HeatSource:
    """A source with its own spectrum: a hot greybody disc (``kind="greybody"``: temperature_k [K],
    emissivity [-], diameter_m [m]) or the sun (``kind="sun"``: irradiance_w_m2 [W/m^2] on a lit
    face). The simulator turns it into a lamp-equivalent flux law per design (physics/sources.py)."""

    kind: str
    temperature_k: float = 0.0
    emissivity: float = 1.0
    diameter_m: float = 0.0
    irradiance_w_m2: float = 0.0

    def profile_for(self, design: Design, absorber_absorptance: float) -> LampProfile:
        """The lamp-equivalent flux law of this source for ``design`` (physics.sources)."""
        from ppsa_designer.physics import sources

        if self.kind == "greybody":
            p = sources.greybody_profile(
                self.temperature_k,
                self.emissivity,
                self.diameter_m,
                design,
                absorber_absorptance,
                ambient_temperature=design.ambient_temperature_k,
            )
        else:
            p = sources.sun_profile(self.irradiance_w_m2, design, absorber_absorptance)
        return LampProfile(c1=p["c1"], c2=p["c2"], angular_exponent=p["angular_exponent"], name=self.kind)


@dataclass(frozen=True)
class Lamp:
    """A lamp at ``position_m`` facing ``facing`` (unit vector), flux law ``profile`` times ``scale``.

    With ``source`` (a greybody disc or the sun) the profile is that source's lamp-equivalent law
    for the paper's design; the simulator recomputes it for each robot's design."""

    position_m: tuple[float, float] = (0.0, 0.0)
    facing: tuple[float, float] = (0.0, -1.0)
    profile: LampProfile = PAPER_IR
    scale: float = 1.0
    source: HeatSource | None = None


@dataclass(frozen=True)
class Robot:
    """A robot growing from ``base_m`` along ``heading`` (unit vector) to ``length_m`` of grown body."""

    base_m: tuple[float, float]
    heading: tuple[float, float]
    length_m: float
    design: Design


@dataclass(frozen=True)
class Target:
    """An oriented rectangle: centre [m], unit axis (its depth direction), depth and width [m]."""

    center_m: tuple[float, float]
    size_m: tuple[float, float]  # (extent along x-axis of the rectangle's frame, along y)
    axis: tuple[float, float] = (1.0, 0.0)  # direction of the first size component

    def contains(self, x: ArrayLike, y: ArrayLike) -> BoolArray:
        """Whether points (x, y) [m] are inside (vectorised)."""
        ux, uy = self.axis
        dx: FloatArray = np.asarray(x, dtype=float) - self.center_m[0]
        dy: FloatArray = np.asarray(y, dtype=float) - self.center_m[1]
        a = dx * ux + dy * uy
        b = -dx * uy + dy * ux
        return (np.abs(a) <= 0.5 * self.size_m[0]) & (np.abs(b) <= 0.5 * self.size_m[1])

    def axis_aligned_bounds(self) -> tuple[float, float, float, float] | None:
        """(xmin, xmax, ymin, ymax) [m] if the rectangle is axis aligned, else None."""
        ux, uy = self.axis
        if ux == 0 or uy == 0:
            hx, hy = (
                (0.5 * self.size_m[0], 0.5 * self.size_m[1])
                if uy == 0
                else (0.5 * self.size_m[1], 0.5 * self.size_m[0])
            )
            cx, cy = self.center_m
            return (cx - hx, cx + hx, cy - hy, cy + hy)
        return None

    def corners(self) -> FloatArray:
        """The four corners [m], counter-clockwise."""
        ux, uy = self.axis
        hx, hy = 0.5 * self.size_m[0], 0.5 * self.size_m[1]
        c = np.array(self.center_m)
        u = np.array([ux, uy])
        v = np.array([-uy, ux])
        return np.array([c - hx * u - hy * v, c + hx * u - hy * v, c + hx * u + hy * v, c - hx * u + hy * v])


@dataclass(frozen=True)
class CircleObstacle:
    center_m: tuple[float, float]
    radius_m: float


@dataclass(frozen=True)
class PolygonObstacle:
    vertices_m: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class Scene:
    lamps: tuple[Lamp, ...]
    robots: tuple[Robot, ...]
    target: Target | None = None
    obstacles: tuple[CircleObstacle | PolygonObstacle, ...] = ()
    shading: str = "paper"


def default_target(lamp: Lamp) -> Target:
    """The area in front of a lamp (module docstring)."""
    fx, fy = lamp.facing
    c = (lamp.position_m[0] + fx * DEFAULT_TARGET_DEPTH / 2, lamp.position_m[1] + fy * DEFAULT_TARGET_DEPTH / 2)
    # frame: first size component across the axis, second along it
    return Target(center_m=c, size_m=(DEFAULT_TARGET_WIDTH, DEFAULT_TARGET_DEPTH), axis=(-fy, fx))


# ---------------------------------------------------------------- validation helpers
def _num(
    where: str, name: str, value: Any, *, positive: bool = False, nonneg: bool = False, extent: bool = False
) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(name, value, "must be a number", where=where)
    if isinstance(value, int) and abs(value) > 2**63:
        raise InputError(name, value, "must be finite", where=where)
    v = float(value)
    if not math.isfinite(v):
        raise InputError(name, value, "must be finite", where=where)
    if extent:
        limits.check_extent(name, v, where=where)
    if positive and v <= 0:
        raise InputError(name, value, "must be positive", where=where)
    if nonneg and v < 0:
        raise InputError(name, value, "must be zero or positive", where=where)
    return v


def _lamp_scale(where: str, value: Any) -> float:
    v = _num(where, "scale", value, positive=True)
    if v > limits.MAX_LAMP_SCALE:
        raise InputError(
            "scale", v, f"must be at most {limits.MAX_LAMP_SCALE:g} ({limits.cite('MAX_LAMP_SCALE')})", where=where
        )
    return v


def _vec(where: str, name: str, value: Any, *, unit: bool = False) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise InputError(name, value, "must be a list of two numbers [x, y]", where=where)
    x, y = (_num(where, name, v, extent=True) for v in value)
    if unit:
        n = math.hypot(x, y)
        if n == 0:
            raise InputError(name, list(value), "must be a non-zero direction", where=where)
        return (x / n, y / n)
    return (x, y)


def _keys(
    where: str, table: Any, allowed: set[str], required: frozenset[str] | set[str] = frozenset()
) -> dict[str, Any]:
    if not isinstance(table, dict):
        raise InputError(where, table, "must be a table", where=None)
    for k in table:
        if k not in allowed:
            raise InputError(k, table[k], "unknown key; allowed: " + ", ".join(sorted(allowed)), where=where)
    for k in required:
        if k not in table:
            raise InputError(k, None, "is required", where=where)
    return table


def _source(where: str, model: str, t: dict[str, Any]) -> HeatSource | None:
    """A greybody or sun source from a [[lamp]] table, validated; None for a lamp profile."""
    if model not in SOURCE_MODELS:
        return None
    if model == "greybody":
        for k in ("temperature_k", "emissivity", "diameter_m"):
            if k not in t:
                raise InputError(k, None, "is required for model = 'greybody'", where=where)
        if "irradiance_w_m2" in t:
            raise InputError("irradiance_w_m2", t["irradiance_w_m2"], "belongs to model = 'sun'", where=where)
        T = _num(where, "temperature_k", t["temperature_k"], positive=True)
        eps = _num(where, "emissivity", t["emissivity"], positive=True)
        if eps > 1:
            raise InputError("emissivity", eps, "must be in (0, 1]", where=where)
        return HeatSource(
            "greybody",
            temperature_k=T,
            emissivity=eps,
            diameter_m=_num(where, "diameter_m", t["diameter_m"], positive=True, extent=True),
        )
    for k in ("temperature_k", "emissivity", "diameter_m"):
        if k in t:
            raise InputError(k, t[k], "belongs to model = 'greybody'", where=where)
    if "irradiance_w_m2" not in t:
        raise InputError("irradiance_w_m2", None, "is required for model = 'sun'", where=where)
    return HeatSource("sun", irradiance_w_m2=_num(where, "irradiance_w_m2", t["irradiance_w_m2"], nonneg=True))


def _source_profile(where: str, source: HeatSource) -> LampProfile:
    from ppsa_designer.model.design import paper_design
    from ppsa_designer.physics.pouch import fitted_correction

    try:
        return source.profile_for(paper_design(), fitted_correction()["absorber_absorptance"])
    except InputError as exc:
        raise InputError(exc.field, exc.value, exc.allowed, where=where) from None


def _resolve(spec: str, field: str, where: str, base_dir: Path) -> str:
    """A built-in name as it is, or a referenced file resolved inside ``base_dir``."""
    if spec in ("paper", "paper-ir", "isotropic"):
        return spec
    return str(resolve_reference(spec, base_dir, field, where=where))


def _lamp_from_dict(w: str, t: Any, base_dir: Path) -> Lamp:
    """One [[lamp]] table (``w`` names it in messages)."""
    t = _keys(
        w,
        t,
        {"position_m", "facing", "model", "scale", "temperature_k", "emissivity", "diameter_m", "irradiance_w_m2"},
        {"position_m"},
    )
    model = t.get("model", "paper-ir")
    if not isinstance(model, str):
        raise InputError(
            "model",
            model,
            "must be 'paper-ir', 'isotropic', 'greybody', 'sun' or a lamp-profile JSON path",
            where=w,
        )
    source = _source(w, model, t)
    if source is not None:
        profile = _source_profile(w, source)
    else:
        for k in ("temperature_k", "emissivity", "diameter_m", "irradiance_w_m2"):
            if k in t:
                raise InputError(k, t[k], "belongs to model = 'greybody' or 'sun'", where=w)
        ref = _resolve(model, "model", w, base_dir)
        with referenced("model", model, where=w):
            profile = load_lamp_profile(ref)
    return Lamp(
        position_m=_vec(w, "position_m", t["position_m"]),
        facing=_vec(w, "facing", t.get("facing", [0.0, -1.0]), unit=True),
        profile=profile,
        scale=_lamp_scale(w, t.get("scale", 1.0)),
        source=source,
    )


def _robot_from_dict(w: str, t: Any, base_dir: Path, default_design: Design | None) -> Robot:
    """One [[robot]] table; its design is ``default_design`` (else the paper's) unless it names one."""
    t = _keys(w, t, {"base_m", "heading", "length_m", "design"}, {"base_m", "heading", "length_m"})
    spec = t.get("design")
    if spec is None:
        design = default_design if default_design is not None else load_design("paper")
    elif isinstance(spec, str):
        ref = _resolve(spec, "design", w, base_dir)
        with referenced("design", spec, where=w):
            design = load_design(ref)
    else:
        raise InputError("design", spec, "must be 'paper' or a path to a design JSON file", where=w)
    length = _num(w, "length_m", t["length_m"], positive=True)
    if length > 50:
        raise InputError("length_m", length, "must be at most 50 m", where=w)
    return Robot(
        base_m=_vec(w, "base_m", t["base_m"]),
        heading=_vec(w, "heading", t["heading"], unit=True),
        length_m=length,
        design=design,
    )


def _target_from_dict(w: str, t: Any) -> Target:
    """The [target] table."""
    t = _keys(w, t, {"center_m", "size_m"}, {"center_m", "size_m"})
    size = _vec(w, "size_m", t["size_m"])
    if size[0] <= 0 or size[1] <= 0:
        raise InputError("size_m", list(t["size_m"]), "must be two positive lengths", where=w)
    return Target(center_m=_vec(w, "center_m", t["center_m"]), size_m=size)


def _obstacle_from_dict(w: str, t: Any) -> CircleObstacle | PolygonObstacle:
    """One [[obstacle]] table: a polygon, or a circle (center and radius)."""
    t = _keys(w, t, {"center_m", "radius_m", "polygon_m"})
    if "polygon_m" in t:
        if "center_m" in t or "radius_m" in t:
            raise InputError("polygon_m", t["polygon_m"], "give either polygon_m or center_m and radius_m", where=w)
        pts = t["polygon_m"]
        if not isinstance(pts, list) or len(pts) < 3:
            raise InputError("polygon_m", pts, "must be a list of at least three [x, y] points", where=w)
        verts = tuple(_vec(w, "polygon_m", p) for p in pts)
        from shapely.geometry import Polygon

        poly = Polygon(verts)
        if not poly.is_valid or poly.area <= 0:
            raise InputError("polygon_m", pts, "must be a simple polygon with a positive area", where=w)
        return PolygonObstacle(vertices_m=verts)
    if "center_m" not in t or "radius_m" not in t:
        raise InputError("obstacle", t, "needs center_m and radius_m, or polygon_m", where=w)
    return CircleObstacle(
        center_m=_vec(w, "center_m", t["center_m"]),
        radius_m=_num(w, "radius_m", t["radius_m"], positive=True, extent=True),
    )


def scene_from_dict(
    data: Any, *, base_dir: Path | None = None, where: str = "scene", default_design: Design | None = None
) -> Scene:
    """Validate a scene dictionary (the TOML format) and build a :class:`Scene`."""
    data = _keys(where, data, {"lamp", "robot", "target", "obstacle", "shading"})
    base_dir = base_dir or Path.cwd()

    def count(key: str, raw: Any, limit: str) -> None:
        if isinstance(raw, list):
            limits.check_count(key, len(raw), limit, where=where)

    lamps_raw = data.get("lamp", [])
    count("lamp", lamps_raw, "MAX_LAMPS")
    count("robot", data.get("robot", []), "MAX_ROBOTS")
    count("obstacle", data.get("obstacle", []), "MAX_OBSTACLES")
    if not isinstance(lamps_raw, list) or not lamps_raw:
        raise InputError("lamp", lamps_raw, "the scene needs at least one [[lamp]]", where=where)
    lamps = [_lamp_from_dict(f"{where}: lamp[{i}]", t, base_dir) for i, t in enumerate(lamps_raw)]
    robots_raw = data.get("robot", [])
    if not isinstance(robots_raw, list) or not robots_raw:
        raise InputError("robot", robots_raw, "the scene needs at least one [[robot]]", where=where)
    robots = [_robot_from_dict(f"{where}: robot[{i}]", t, base_dir, default_design) for i, t in enumerate(robots_raw)]
    target = _target_from_dict(f"{where}: target", data["target"]) if "target" in data else default_target(lamps[0])
    raw_obstacles = data.get("obstacle", []) or []
    if not isinstance(raw_obstacles, list):
        raise InputError("obstacle", raw_obstacles, "must be a list of [[obstacle]] tables", where=where)
    n_vertices = sum(
        len(t["polygon_m"]) for t in raw_obstacles if isinstance(t, dict) and isinstance(t.get("polygon_m"), list)
    )
    limits.check_count("obstacle polygon_m vertices", n_vertices, "MAX_POLYGON_VERTICES", where=where)
    obstacles = [_obstacle_from_dict(f"{where}: obstacle[{i}]", t) for i, t in enumerate(raw_obstacles)]
    shading = data.get("shading", "paper")
    if not isinstance(shading, str) or shading not in SHADING_RULES:
        raise InputError("shading", shading, "must be one of " + ", ".join(SHADING_RULES), where=where)
    return Scene(lamps=tuple(lamps), robots=tuple(robots), target=target, obstacles=tuple(obstacles), shading=shading)


def load_scene(path: str | Path, *, default_design: Design | None = None) -> Scene:
    """Read and validate a scene TOML file (format: README, "Scene file").

    Parameters
    ----------
    path : str or Path
        The TOML file; design paths in it are relative to it.
    default_design : Design, optional
        The design of robots that name none (default: the paper's).

    Returns
    -------
    Scene

    Raises
    ------
    InputError
        Naming the field, for unknown keys, wrong types, NaN, zero headings, non-positive lengths
        and unreadable files.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> lines = ["[[lamp]]", "position_m = [0.0, 0.0]", "[[robot]]", "base_m = [-1.0, -0.5]", "heading = [1.0, 0.0]",
    ...          "length_m = 1.8"]
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     p = pathlib.Path(tmp) / "scene.toml"
    ...     _ = p.write_text("\\n".join(lines))
    ...     scene = load_scene(p)
    >>> len(scene.lamps), scene.robots[0].length_m, scene.target.size_m   # the default target
    (1, 1.8, (0.6, 0.3))
    """
    from ppsa_designer.io.files import read_structured

    p = Path(path)
    data = read_structured(p, "scene", "scene TOML file")
    return scene_from_dict(data, base_dir=p.parent, where=str(p), default_design=default_design)


__all__ = [
    "CircleObstacle",
    "DEFAULT_TARGET_DEPTH",
    "DEFAULT_TARGET_WIDTH",
    "HeatSource",
    "Lamp",
    "PolygonObstacle",
    "Robot",
    "SHADING_RULES",
    "Scene",
    "Target",
    "default_target",
    "load_scene",
    "scene_from_dict",
]
