"""The energy balance of one lit pouch, term by term (``ppsa-design pouch``).

Light in (optics.py): the irradiance G on the lit face times the face area is the incident power;
the film and the disc absorb parts of it, the rest is reflected or passes through, the four summing
to the incident power. Heat out (heat.py): front-face convection and radiation and conduction
through the spine, at the steady temperature where they equal the absorbed power. Then the state
that temperature sets (vapour.py, pouch.py): Novec's vapour and gauge pressure, the contraction
under the load, the force the pouch holds there, the membrane stress in the film, and the time
from room temperature to 90 % of that contraction (transient.py).

A source other than the paper's lamp enters through its own spectrum: its irradiance is absorbed
with its own film/disc split, and the chain runs at the lamp-equivalent flux (sources.py), the
paper-scale flux at which the lamp would give the same absorbed power.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ppsa_designer.constants import ATMOSPHERIC_PRESSURE, ZERO_CELSIUS
from ppsa_designer.errors import InputError
from ppsa_designer.physics import (
    fluid,
    heat,
    optics,
    pouch,
    sources,
    spectra,
    transient,
    vapour,
)
from ppsa_designer.physics.checks import check_range

#: The balance must close to this fraction of the absorbed power (1 %); the steady
#: solver's 1e-6 K tolerance closes it to ~1e-7.
CLOSURE_TOLERANCE = 0.01


def _lit_face(
    design: Any,
    alpha: float,
    flux: float | None,
    irradiance: float | None,
    source: str,
    source_temperature: float | None,
) -> tuple[float, float, Any]:
    """(paper-scale or lamp-equivalent flux Q [W/m^2], irradiance G [W/m^2], the face's optics) for
    a flux under the paper's lamp or an irradiance of ``source``."""
    if flux is not None:
        Q = float(check_range("flux", flux, 0.0, heat.FLUX_MAX, unit="W/m^2"))
        return Q, float(optics.irradiance_from_flux(Q)), optics.face_optics(design, alpha, "lamp")
    G = float(check_range("irradiance", irradiance, 0.0, 2.0 * heat.FLUX_MAX, unit="W/m^2"))
    face = optics.face_optics(design, alpha, source, source_temperature)
    Q = float(sources.lamp_equivalent_flux(G, design, alpha, source, source_temperature))
    if Q > heat.FLUX_MAX:
        raise InputError(
            "irradiance", irradiance, f"heats the pouch like more than {heat.FLUX_MAX:g} W/m^2 of the paper's lamp"
        )
    return Q, G, face


def _pouch_state(T: float, design: Any, F: float, correction: dict[str, float] | None) -> dict[str, Any]:
    """What the pouch temperature T [K] sets under the tension F [N]: vapour and gauge pressure [Pa],
    contraction [-], the force held and the blocked force [N] (None when unbounded), film stress [Pa]."""
    t_lo, t_hi = float(fluid.SATURATION_FIT["Tmin"]), float(fluid.SATURATION_FIT["Tmax"])
    psat = float(fluid.novec_saturation_pressure(min(max(T, t_lo), t_hi)))
    gamma = float(vapour.contraction_vs_temperature(T, design, load=F, correction=correction))
    theta = float(pouch.angle_of_contraction(gamma))
    m_fill = float(fluid.novec_mass(design.novec_volume_per_pouch_m3))
    volume = float(pouch.pouch_volume(theta, design.pouch_width_m, design.pouch_length_m))
    gauge = (
        float(fluid.pouch_gauge_pressure(T, m_fill, volume)) if volume > 0 else max(psat - ATMOSPHERIC_PRESSURE, 0.0)
    )
    force = float(pouch.predict_force(T, gamma, design, correction))
    blocked = float(pouch.predict_force(T, 0.0, design, correction))
    radius = design.pouch_length_m / (2.0 * theta) if theta > 0 else math.inf
    return {
        "vapour_pressure_pa": psat,
        "gauge_pressure_pa": gauge,
        "contraction": gamma,
        "force_n": force if math.isfinite(force) else None,
        "blocked_force_n": blocked if math.isfinite(blocked) else None,
        "film_stress_pa": gauge * radius / design.film_thickness_m if theta > 0 else 0.0,
    }


def pouch_energy_balance(
    design: Any,
    *,
    flux: float | None = None,
    irradiance: float | None = None,
    source: str = "lamp",
    source_temperature: float | None = None,
    ambient_temperature: float | None = None,
    load: float | None = None,
    correction: dict[str, float] | None = None,
    backing: str = "spine",
) -> dict[str, Any]:
    """The energy balance and state of one lit pouch (module docstring).

    Parameters
    ----------
    design : Design
    flux : float, optional
        Flux on the paper's scale [W/m^2] (the lamp law; ``source="lamp"`` only).
    irradiance : float, optional
        Irradiance on the lit face [W/m^2] of ``source`` (give this or ``flux``).
    source : {"lamp", "sun", "greybody"}
        The source's spectrum (spectra.SOURCE_KINDS).
    source_temperature : float, optional
        Greybody temperature [K].
    ambient_temperature : float, optional
        Room temperature [K]; default the design's.
    load : float, optional
        PPSA tension [N]; default the design's P A / 2.
    correction : dict, optional
        Correction overrides (pouch.CORRECTION_NAMES).
    backing : {"spine", "insulated"}

    Returns
    -------
    dict
        SI values: face_area_m2, flux_w_m2 (paper scale or lamp-equivalent), irradiance_w_m2,
        incident_w, absorbed_w {film, disc, total}, reflected_w, transmitted_w, losses_w
        {convection, radiation, conduction_spine, total}, balance_residual (|absorbed - losses| /
        absorbed), temperature_k / temperature_c, vapour_pressure_pa, gauge_pressure_pa,
        contraction, load_n, force_n (the force the pouch holds at that contraction), blocked_force_n
        (at zero contraction; None when unbounded), film_stress_pa, response_time_s (None when it
        never contracts), absorber_absorptance, ambient_c, source.
    """
    if backing not in heat.BACKINGS:
        raise InputError("backing", backing, "must be one of " + ", ".join(heat.BACKINGS))
    if source not in spectra.SOURCE_KINDS:
        raise InputError("source", source, "must be one of " + ", ".join(spectra.SOURCE_KINDS))
    if (flux is None) == (irradiance is None):
        raise InputError("flux", flux, "give exactly one of flux and irradiance")
    if flux is not None and source != "lamp":
        raise InputError(
            "flux", flux, f"a paper-scale flux belongs to the paper's lamp; give an irradiance for the {source}"
        )
    c = pouch.resolve_correction(correction)
    alpha = c["absorber_absorptance"]
    Ta = float(heat.resolve_ambient(design, ambient_temperature))
    F = float(vapour.design_load(design, load))
    Q, G, face = _lit_face(design, alpha, flux, irradiance, source, source_temperature)
    A = float(heat.face_area(design))
    q_abs = face.absorbed * G
    T = float(heat.steady_temperature(np.array(q_abs), Ta, design, backing))
    terms = heat.loss_terms(np.array(T), Ta, design, backing)
    losses = {k: float(terms[k]) * A for k in ("convection", "radiation", "conduction_spine")}
    losses["total"] = sum(losses.values())
    absorbed = {"film": face.film * G * A, "disc": face.disc * G * A}
    absorbed["total"] = absorbed["film"] + absorbed["disc"]
    residual = abs(absorbed["total"] - losses["total"]) / absorbed["total"] if absorbed["total"] > 0 else 0.0
    if residual > CLOSURE_TOLERANCE:  # pragma: no cover - a solver failure, never expected
        raise RuntimeError(f"pouch energy balance did not close: residual {residual:.3g}")
    state = _pouch_state(T, design, F, correction)
    tau = float(transient.response_time(Q, design, Ta, load=F, correction=correction, backing=backing))
    return {
        "source": f"greybody at {source_temperature:.1f} K" if source == "greybody" and source_temperature else source,
        "face_area_m2": A,
        "flux_w_m2": Q,
        "irradiance_w_m2": G,
        "incident_w": G * A,
        "absorbed_w": absorbed,
        "reflected_w": face.reflected * G * A,
        "transmitted_w": face.transmitted * G * A,
        "losses_w": losses,
        "balance_residual": residual,
        "absorber_absorptance": alpha,
        "ambient_c": Ta - ZERO_CELSIUS,
        "temperature_k": T,
        "temperature_c": T - ZERO_CELSIUS,
        "vapour_pressure_pa": state["vapour_pressure_pa"],
        "gauge_pressure_pa": state["gauge_pressure_pa"],
        "contraction": state["contraction"],
        "load_n": F,
        "force_n": state["force_n"],
        "blocked_force_n": state["blocked_force_n"],
        "film_stress_pa": state["film_stress_pa"],
        "response_time_s": tau if math.isfinite(tau) else None,
        "backing": backing,
    }


__all__ = ["CLOSURE_TOLERANCE", "pouch_energy_balance"]
