"""Feasibility: the constraints a design must meet before anyone cuts Mylar.

Each constraint has a value, a limit, a relative margin (positive when met: (limit - value)/|limit|
for an upper limit, (value - limit)/|limit| for a lower one), and the source of its limit. The
design back-solve maximises nothing here; it uses them to refuse (solve.py) and to report.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

from ppsa_designer.constants import EVERSION_PRESSURE_RANGE, LDPE_YIELD_STRESS, NOVEC7000_BOILING_POINT, ZERO_CELSIUS
from ppsa_designer.errors import InputError
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.model.design import Design
from ppsa_designer.physics.spine import hoop_stress

if TYPE_CHECKING:
    from ppsa_designer.model.scene import Scene
    from ppsa_designer.physics.light import LampProfile

#: Room temperature must stay this far below Novec 7000's boiling point [K] (CHOICE: the pouch
#: sits above room temperature from room light and a warm floor; the paper's PPSAs start contracting
#: near 40 C; 5 K keeps an unlit pouch flat with margin).
AMBIENT_MARGIN = 5.0
#: Safety factor on the spine's yield stress [-] (CHOICE: thin films creep and seals concentrate
#: stress; 2 is a common factor for films loaded for minutes at room temperature).
STRESS_SAFETY_FACTOR = 2.0
#: PET (Mylar) film ultimate tensile strength at 25 C [Pa]: 20 kg/mm^2 machine direction (24 TD)
#: (DuPont Teijin Films, Mylar Physical-Thermal Properties H-37232-3, Table 1; ASTM D882).
PET_TENSILE_STRENGTH = 20.0 * 9.80665e6
#: PET film's crystalline melting point [K]: 254 C (the same datasheet, Table 1, DSC).
PET_MELTING_POINT = 254.0 + ZERO_CELSIUS
#: Temperature at which PET_TENSILE_STRENGTH is given [K] (the datasheet's room temperature).
PET_STRENGTH_TEMPERATURE = 25.0 + ZERO_CELSIUS
#: Safety factor on the film's tensile strength [-]: ASME Boiler and Pressure Vessel Code, Section
#: VIII Division 2 with Section II Part D (Table 5A basis): the allowable membrane stress is the
#: smaller of S_u / 2.4 and S_y / 1.5. Oriented PET film has no distinct yield point; its stress at
#: 5 % strain (F-5, 10 kg/mm^2 at 25 C) is a deformation, not a failure, limit, so the tensile
#: branch is used (on F-5 / 1.5 the paper's robot would fail at its own 0.35 m speed test; on the
#: tensile branch it sits at the limit there, 67.6 MPa against 67.4 MPa, margin -0.2 %, after the
#: 42 mm chamber's refit: the check is as strict as the hottest point the paper's robot survived).
FILM_SAFETY_FACTOR = 2.4
#: Fraction of the success radius at which the hit test's path is taken for the film checks (the
#: reaching case the response check also uses).
FILM_CHECK_OFFSET_FRACTION = 0.9
#: Novec fill safety factor on the vapour mass that fills a pouch at the hottest temperature [-]
#: (CHOICE: Novec 7000 permeates and evaporates while the pouch is sealed; 2 x leaves half spare).
FILL_SAFETY_FACTOR = 2.0
#: Fraction of the spine circumference the two folded PPSA strips may cover [-] (they must not
#: overlap when the tube is inverted with the strips inside). 1.0: the paper's strips (4.5 cm folded,
#: two on a 3.2 cm tube) already cover 90 % of it and were built.
PACKING_FILL = 1.0
#: Default tip growth speed for the response-time check [m/s] (CHOICE: the paper does not give it;
#: its hit tests let the robot "move until it reaches the target or stops moving", i.e. slow,
#: quasi-static growth; 1 mm/s grows 1.8 m in 30 min).
DEFAULT_GROWTH_SPEED = 0.001
#: Offset, as a fraction of the success radius, at which the response check looks at the lit stretch
#: (the preview's reaching case, predict.preview_pose).
RESPONSE_OFFSET_FRACTION = 0.9


@dataclass(frozen=True)
class Constraint:
    name: str
    value: float
    limit: float
    margin: float
    ok: bool
    unit: str
    bound: str  # "upper" or "lower"
    source: str

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def pet_strength(temperature: float) -> float:
    """Tensile strength of PET film at ``temperature`` [K] [Pa].

    CHOICE: the datasheet's 25 C value falling linearly to zero at the melting point (254 C). The
    datasheet shows strength falling with temperature (its Fig. 2) but tabulates only 25 C;
    polymers lose strength roughly linearly with temperature at a fixed strain rate (Ward and
    Sweeney, Mechanical Properties of Solid Polymers, ch. 11). At 60 C: 166 MPa.
    """
    frac = (PET_MELTING_POINT - float(temperature)) / (PET_MELTING_POINT - PET_STRENGTH_TEMPERATURE)
    return PET_TENSILE_STRENGTH * min(max(frac, 0.0), 1.0)


def film_constraints(
    design: Design,
    flux: float,
    ambient_temperature: float,
    *,
    correction: dict[str, float] | None = None,
    contraction: float,
    where: str,
    temperature: float | None = None,
) -> list[Constraint]:
    """Film stress, pouch pressure and seal load of a lit pouch at ``flux`` [W/m^2] (paper scale).

    The pouch at its steady temperature there (heat.pouch_steady_temperature), its gauge pressure
    from Novec's saturation curve with the fill limit (fluid.pouch_gauge_pressure over the largest
    pouch volume), its faces arcs of radius R = l / (2 theta) at ``contraction`` (the state it
    settles in there). Membrane stress p R / t against PET's tensile strength at that temperature
    / FILM_SAFETY_FACTOR; the same allowable as a pressure (sigma t / R) and, seals taken as strong
    as the film (no seal-strength data for impulse-sealed Mylar), as a seal line load p R [N/m]
    against sigma t. ``where`` says where on the path the flux is met; ``temperature`` [K] is that
    steady temperature if the caller has it.
    """
    from ppsa_designer.physics import fluid, heat
    from ppsa_designer.physics.pouch import angle_of_contraction

    t_hot = (
        float(heat.pouch_steady_temperature(flux, design, ambient_temperature, correction=correction))
        if temperature is None
        else float(temperature)
    )
    m_fill = float(fluid.novec_mass(design.novec_volume_per_pouch_m3))
    p_hot = float(fluid.pouch_gauge_pressure(t_hot, m_fill, pouch_max_volume(design)))
    theta = float(angle_of_contraction(min(max(contraction, 1e-6), 0.36)))
    radius = design.pouch_length_m / (2 * theta)
    t = design.film_thickness_m
    allow = pet_strength(t_hot) / FILM_SAFETY_FACTOR
    at = (
        f"at {flux:.0f} W/m^2, the highest flux on {where}; film at {t_hot - ZERO_CELSIUS:.1f} C, "
        f"gauge {p_hot / 1e3:.0f} kPa"
    )
    strength = (
        f"PET tensile strength at {t_hot - ZERO_CELSIUS:.0f} C, {pet_strength(t_hot) / 1e6:.0f} MPa (Mylar "
        f"datasheet 196 MPa at 25 C, falling linearly to 0 at the 254 C melt) / {FILM_SAFETY_FACTOR:g} "
        "(ASME BPVC VIII-2 tensile basis)"
    )
    return [
        make_constraint(
            "pouch_film_stress",
            p_hot * radius / t / 1e6,
            allow / 1e6,
            "MPa",
            "upper",
            f"membrane stress p R / t {at}, against {strength}",
        ),
        make_constraint(
            "pouch_pressure",
            p_hot / 1e3,
            allow * t / radius / 1e3,
            "kPa",
            "upper",
            f"gauge pressure {at}, against the pressure the film holds at that stress limit, sigma t / R",
        ),
        make_constraint(
            "seal_load",
            p_hot * radius,
            allow * t,
            "N/m",
            "upper",
            f"seal line load p R {at}, against sigma t (seals taken as strong as the film: no "
            "seal-strength data for impulse-sealed Mylar)",
        ),
    ]


def make_constraint(name: str, value: float, limit: float, unit: str, bound: str, source: str) -> Constraint:
    """A :class:`Constraint` with its margin: (limit - value) / |limit| for an upper bound, the reverse for a lower."""
    if bound == "upper":
        margin = (limit - value) / abs(limit) if limit != 0 else -value
    else:
        margin = (value - limit) / abs(limit) if limit != 0 else value
    return Constraint(name, float(value), float(limit), float(margin), bool(margin >= 0), unit, bound, source)


def design_constraints(
    design: Design,
    *,
    ambient_temperature: float | None = None,
    lamp_scale: float = 1.0,
    growth_speed: float = DEFAULT_GROWTH_SPEED,
    calibration: Calibration = IDENTITY,
    model: str = "physics",
    scene: Scene | None = None,
) -> list[Constraint]:
    """The constraints that depend on the design alone (no target).

    The film checks look at the highest flux on the robot's predicted path: the paper's hit test at
    0.9 x the success radius, or every robot of ``scene``.
    """
    from ppsa_designer.sim import predict

    Ta = design.ambient_temperature_k if ambient_temperature is None else ambient_temperature
    out = [
        make_constraint(
            "room_temperature",
            Ta - ZERO_CELSIUS,
            NOVEC7000_BOILING_POINT - AMBIENT_MARGIN - ZERO_CELSIUS,
            "C",
            "upper",
            f"Novec 7000 boils at 34 C (3M datasheet); {AMBIENT_MARGIN:g} K margin so unlit pouches stay flat",
        ),
    ]
    hoop = hoop_stress(design.backbone_pressure_pa, design.spine_diameter_m, design.spine_wall_m)
    out.append(
        make_constraint(
            "spine_hoop_stress",
            hoop / 1e6,
            LDPE_YIELD_STRESS / STRESS_SAFETY_FACTOR / 1e6,
            "MPa",
            "upper",
            f"thin wall P r / t against LDPE yield ~10 MPa / safety factor {STRESS_SAFETY_FACTOR:g}",
        )
    )
    out.append(
        make_constraint(
            "growth_pressure",
            design.backbone_pressure_pa / 1e3,
            EVERSION_PRESSURE_RANGE[0] / 1e3,
            "kPa",
            "lower",
            "lowest growth pressure reported for LDPE vine robots, 11.5 kPa (Agharese and Okamura, arXiv 2306.01166)",
        )
    )
    radius_hit = predict.success_radius(design, calibration, lamp_scale, model, Ta)
    out.extend(_hot_spot_constraints(design, Ta, lamp_scale, calibration, model, scene, radius_hit))
    strips = 2 * (design.pouch_width_m + design.seal_width_m)  # two folded strips, each W + seal wide
    out.append(
        make_constraint(
            "packing",
            strips * 1e3,
            PACKING_FILL * math.pi * design.spine_diameter_m * 1e3,
            "mm",
            "upper",
            "two folded strips on opposite sides must not overlap around the spine's circumference "
            "(the paper's cover 90 %)",
        )
    )
    out.append(_response_constraint(design, Ta, growth_speed, calibration, model, radius_hit))
    return out


#: What the model raises for a design it cannot evaluate (explore's row says "model: ...").
MODEL_ERRORS = (InputError, ValueError, ZeroDivisionError, FloatingPointError)


def warm_design_constraints(
    designs: Sequence[Design],
    *,
    lamp_scale: float = 1.0,
    calibration: Calibration = IDENTITY,
    model: str = "physics",
) -> None:
    """Fill the prediction caches with what :func:`design_constraints` (no scene, each design's own
    room) and a design's quality-check response time ask of each design, found for all of them
    together: the success radii (their sweeps in shared engine runs), the film checks' paths at
    FILM_CHECK_OFFSET_FRACTION of each radius (one recorded run) and the response times (one physics
    call). The same numbers as one design at a time (sim.predict.success_radii, path_peak_flux_many,
    response_times_at_flux), so what follows is the one-design code's result; a design the model
    rejects is left to that code, which raises for it as before. Used by explore's chunks and the
    optimiser's finite differences."""
    from ppsa_designer.model.design import design_from_dict
    from ppsa_designer.sim import predict

    ok = []
    for d in designs:
        try:
            design_from_dict(d.to_dict())
            predict.section_model(d, calibration, model)
        except MODEL_ERRORS:
            continue
        ok.append(d)
    if not ok:
        return
    radii = predict.success_radii(ok, calibration, lamp_scale, model, errors="nan")
    reached = [(d, r) for d, r in zip(ok, radii) if math.isfinite(r)]
    predict.path_peak_flux_many(
        [d for d, _ in reached],
        calibration,
        lamp_scale,
        model,
        offsets=[FILM_CHECK_OFFSET_FRACTION * r for _, r in reached],
    )
    # the response times: at the quality-check distance (explore's row, the fastest_response
    # objective) and at the plateau flux (the response constraint)
    checks: list[tuple[Design, float]] = []
    works: list[tuple[Design, float]] = []
    for d in ok:
        try:
            works.append((d, predict.plateau_flux(d, calibration, model)))
            dq = predict.quality_check_distance(d, calibration, model)
            checks.append((d, float(predict.flux_at_distance(dq, calibration, lamp_scale))))
        except MODEL_ERRORS:
            continue
    corr = dict(calibration.pouch_correction) or None
    for pairs, cc in ((checks, None), (works, corr)):
        try:
            predict.response_times_at_flux([d for d, _ in pairs], [q for _, q in pairs], None, cc)
        except MODEL_ERRORS:
            pass  # one of them is outside the model: each design asks again alone


def _hot_spot_constraints(
    design: Design,
    Ta: float,
    lamp_scale: float,
    calibration: Calibration,
    model: str,
    scene: Scene | None,
    radius_hit: float,
) -> list[Constraint]:
    """Film stress, pressure, seals and the Novec fill where the robot meets the most light on its
    predicted path (the hit test at FILM_CHECK_OFFSET_FRACTION x the success radius, or the scene)."""
    from ppsa_designer.physics import fluid, heat
    from ppsa_designer.sim import predict

    corr = dict(calibration.pouch_correction) or None
    peak = predict.path_peak_flux(
        design, calibration, lamp_scale, model, Ta, scene=scene, offset_m=FILM_CHECK_OFFSET_FRACTION * radius_hit
    )
    q_hot = peak["flux_w_m2"]
    gamma_hot = float(predict.contraction_at_flux(design, q_hot, calibration, model, Ta))
    t_hot = float(heat.pouch_steady_temperature(q_hot, design, Ta, correction=corr))
    out = film_constraints(
        design, q_hot, Ta, correction=corr, contraction=gamma_hot, where=peak["where"], temperature=t_hot
    )
    m_fill = float(fluid.novec_mass(design.novec_volume_per_pouch_m3))
    v_max = pouch_max_volume(design)
    need = float(fluid.vapour_mass_needed(v_max, t_hot))
    out.append(
        make_constraint(
            "novec_fill",
            m_fill * 1e3,
            FILL_SAFETY_FACTOR * need * 1e3,
            "g",
            "lower",
            f"vapour that fills the pouch ({v_max * 1e6:.1f} mL) at {t_hot - ZERO_CELSIUS:.1f} C, x "
            f"{FILL_SAFETY_FACTOR:g} (gas law; docs/model.md)",
        )
    )
    return out


def _response_constraint(
    design: Design, Ta: float, growth_speed: float, calibration: Calibration, model: str, radius_hit: float
) -> Constraint:
    """The length grown during one pouch response against the lit stretch of the hit-test path."""
    from ppsa_designer.sim import predict

    corr = dict(calibration.pouch_correction) or None
    q_work = predict.plateau_flux(design, calibration, model, Ta)
    tau = predict.response_time_at_flux(design, q_work, Ta, corr) * calibration.response_time_scale
    lit = lit_length(RESPONSE_OFFSET_FRACTION * radius_hit, predict.lamp_profile(calibration))
    return make_constraint(
        "response_vs_growth",
        growth_speed * tau * 1e3,
        lit * 1e3,
        "mm",
        "upper",
        f"length grown during one pouch response ({tau:.0f} s at the design's plateau flux "
        f"{q_work:.0f} W/m^2, growth {growth_speed * 1e3:g} mm/s) against the stretch of the hit-test "
        f"path lit at half power or more, at {RESPONSE_OFFSET_FRACTION:g} x the success radius "
        "(the time-stepped simulator's limits fall at 0.9-1.0 of it: scripts/check_growth_limit.py)",
    )


def lit_length(offset: float, profile: LampProfile) -> float:
    """Length [m] of a straight path at ``offset`` [m] from a lamp, facing it, over which the flux is
    at least half its peak: the flux falls as cos(alpha)^(c2 + n) along the path (distance law
    and angular law together), so the half-power half-angle is acos(2^(-1 / (c2 + n)))."""
    k = profile.c2 + profile.angular_exponent
    if k <= 0:
        return math.inf
    return 2.0 * offset * math.tan(math.acos(2.0 ** (-1.0 / k)))


def pouch_max_volume(design: Design) -> float:
    """Largest vapour volume of one pouch [m^3]: the ideal pouch at theta = pi/2 (pouch.py)."""
    from ppsa_designer.physics.pouch import pouch_volume

    return float(pouch_volume(math.pi / 2, design.pouch_width_m, design.pouch_length_m))


def target_constraint(kind: str, target: float, limit: float, source: str) -> Constraint:
    if kind == "success_radius":
        return make_constraint("success_radius_reachable", target, limit, "m", "upper", source)
    return make_constraint("curvature_reachable", target, limit, "1/m", "upper", source)


def binding(constraints: list[Constraint]) -> Constraint | None:
    """The violated constraint with the most negative margin, or None when all are met."""
    bad = [c for c in constraints if not c.ok]
    return min(bad, key=lambda c: c.margin) if bad else None


__all__ = [
    "AMBIENT_MARGIN",
    "MODEL_ERRORS",
    "Constraint",
    "DEFAULT_GROWTH_SPEED",
    "FILL_SAFETY_FACTOR",
    "FILM_SAFETY_FACTOR",
    "PACKING_FILL",
    "RESPONSE_OFFSET_FRACTION",
    "STRESS_SAFETY_FACTOR",
    "binding",
    "design_constraints",
    "film_constraints",
    "lit_length",
    "make_constraint",
    "pet_strength",
    "pouch_max_volume",
    "target_constraint",
    "warm_design_constraints",
]
