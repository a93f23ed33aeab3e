"""Heat: flux to steady pouch temperature, free convection, the paper's flux plate.

The transient (heat capacity, temperature rate, response time) is in :mod:`.transient`.

Stage 1 of the physics chain (**flux -> temperature** -> pressure -> contraction).

Free convection
    Vertical plates: Churchill and Chu's correlations as Bergman (7th ed.) gives them. For laminar
    flow, Ra <= 1e9 (every pouch and plate here), Eq. 9.27, the one the paper cites for its flux
    plate: Nu = 0.68 + 0.670 Ra^(1/4) / (1 + (0.492/Pr)^(9/16))^(4/9). Above, the all-range Eq.
    9.26, Nu = (0.825 + 0.387 Ra^(1/6) / (1 + (0.492/Pr)^(9/16))^(8/27))^2
    (``ht.conv_free_immersed.Nu_vertical_plate_Churchill``, tested equal to ht's). At a pouch's or
    the flux plate's Ra of 1e4-1e5, Eq. 9.27 gives 6-7 % more than Eq. 9.26 (2 % at 1e6). Air
    properties at the film temperature (T_s + T_amb) / 2: viscosity by
    Sutherland's law and conductivity by a power law, both anchored at docs/model.md's 300 K values
    (constants.AIR_*), within 0.5 % of the Lemmon-Jacobsen formulations in ``chemicals``;
    Pr = mu c_p / k with c_p fixed by the 300 K values; beta = 1 / T_film (ideal gas).
    Enclosed spine air: the Thess correlation for a vertical enclosure (VDI Heat Atlas;
    ``ht.conv_free_enclosed.Nu_Nusselt_vertical_Thess``), never below pure conduction (Nu = 1).

Pouch heat balance (per unit of the pouch's face area A = w l, the pitch times the width)
    absorbed   q_abs = a(design, alpha_d) G(Q)
    losses     h_front(T) (T - T_a) + eps sigma (T^4 - T_a^4) + U_back(T) (T - T_a)
    - Q is the flux on the paper's scale (its lamp law, its plate estimate); G(Q) the irradiance
      on the lit face, from the paper's plate by its own two-face energy balance (about 2.06 Q;
      :mod:`.optics`, ``irradiance_from_flux``).
    - a: the fraction of G the pouch absorbs, film and disc together, for the lamp's 1260 K
      spectrum (optics.face_optics): never above 1. alpha_d, the disc's effective absorptance, is
      the only thermal calibration constant (``absorber_absorptance``, pouch.CORRECTION_NAMES,
      bounded to (0, 1]). At the paper's design a = 0.64 with alpha_d = 1.
    - h_front: Churchill-Chu with the pouch width as the height (a robot lies on the floor, the
      strips on its sides, the faces vertical, the width across them).
    - eps: the face's long-wave emissivity, exchanging with surroundings at T_a (constants.
      POUCH_EMISSIVITY, 0.9; the spectral model's Kirchhoff value is 0.88-0.90 from 22 to 100 C,
      tests/physics/test_optics.py).
    - U_back: conduction to the spine, derived below (:func:`back_conductance`).
    The pouch is taken as isothermal (the Novec boils and condenses inside it, a heat pipe), its
    geometry as the flat pouch's (inflation changes area by a few per cent).

Back-face conductance (derivation of :func:`back_conductance`)
    Heat leaving the lit pouch's back face crosses its back Mylar layer (t_f / k_PET) and the LDPE
    spine wall (t_w / k_LDPE) into the spine's enclosed air, crosses that air to the opposite wall
    by enclosed free convection (Thess, gap and height = spine diameter), then the opposite wall
    and the shaded pouch (t_w / k_LDPE + 2 t_f / k_PET; its liquid layer neglected) and leaves the
    shaded pouch's face to the room by free convection (Churchill-Chu, height w) and radiation
    (linearised, 4 eps sigma T^3). Per unit area of the lit face, in series:
        1 / U_back = t_f/k_PET + t_w/k_LDPE + 1/h_enc + t_w/k_LDPE + 2 t_f/k_PET + 1/(h_sh + h_rad).
    The temperature differences that set h_enc and h_sh are split in proportion to the
    resistances (two fixed-point passes). At the paper's design U_back is about 3.3 W/m^2/K beside
    about 13 W/m^2/K from the front face (6.6 convection, 6.4 radiation) at 43 C: the spine
    insulates, as the paper says.

"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ppsa_designer.constants import (
    AIR_CONDUCTIVITY_300K,
    AIR_CONDUCTIVITY_EXPONENT,
    AIR_MOLAR_MASS,
    AIR_PRANDTL_300K,
    AIR_SUTHERLAND_VISCOSITY,
    AIR_VISCOSITY_300K,
    ATMOSPHERIC_PRESSURE,
    GAS_CONSTANT,
    LDPE_CONDUCTIVITY,
    MYLAR_CONDUCTIVITY,
    PLATE_LENGTH,
    POUCH_EMISSIVITY,
    STANDARD_GRAVITY,
    STEFAN_BOLTZMANN,
)
from ppsa_designer.errors import InputError
from ppsa_designer.physics.checks import as_output, check_range
from ppsa_designer.physics.pouch import resolve_correction

#: Specific heat of air [J/kg/K] implied by docs/model.md's 300 K values, c_p = Pr k / mu (1006 J/kg/K,
#: Bergman Table A.4 gives 1007).
AIR_SPECIFIC_HEAT = AIR_PRANDTL_300K * AIR_CONDUCTIVITY_300K / AIR_VISCOSITY_300K

#: Valid ambient (room) temperatures [K]: the design file's range (design.FIELDS).
AMBIENT_RANGE = (233.15, 373.15)
#: Valid fluxes [W/m^2]: up to 20 x full sun (1000 W/m^2); the paper's strongest is under 400.
FLUX_MAX = 20_000.0
#: Backing of a pouch's back face: "spine" (taped to the robot, :func:`back_conductance`) or
#: "insulated" (e.g. the paper's absorber test on a polystyrene block).
BACKINGS = ("spine", "insulated")

PLATE_FORMS = ("balance", "paper")


# ---- air and free convection ------------------------------------------------------------------
def air_properties(T: Any) -> Any:
    """Air at 1 atm and temperature ``T`` [K].

    Returns
    -------
    tuple of float or array
        density [kg/m^3], viscosity [Pa s], conductivity [W/m/K], Prandtl number [-]
        (module docstring: Sutherland and power laws anchored at docs/model.md's 300 K values).
    """
    T = check_range("temperature", T, 0.0, strict_low=True, unit="K")
    S = AIR_SUTHERLAND_VISCOSITY
    mu = AIR_VISCOSITY_300K * (T / 300.0) ** 1.5 * (300.0 + S) / (T + S)
    k = AIR_CONDUCTIVITY_300K * (T / 300.0) ** AIR_CONDUCTIVITY_EXPONENT
    rho = ATMOSPHERIC_PRESSURE * AIR_MOLAR_MASS / (GAS_CONSTANT * T)
    return as_output(rho), as_output(mu), as_output(k), as_output(mu * AIR_SPECIFIC_HEAT / k)


def nu_vertical_plate_churchill(Pr: Any, Gr: Any) -> Any:
    """Churchill-Chu all-range Nusselt number of an isothermal vertical plate [-] (Bergman Eq. 9.26; ht's).

    Nu = (0.825 + 0.387 Ra^(1/6) / (1 + (0.492/Pr)^(9/16))^(8/27))^2, Ra = Gr Pr.
    ``Pr`` [-] and ``Gr`` [-] >= 0.
    """
    Pr = np.asarray(Pr, dtype=float)
    Ra = np.asarray(Gr, dtype=float) * Pr
    return (0.825 + 0.387 * Ra ** (1.0 / 6.0) / (1.0 + (0.492 / Pr) ** (9.0 / 16.0)) ** (8.0 / 27.0)) ** 2


#: Upper end of the laminar range of Bergman Eq. 9.27 (Rayleigh number) [-].
LAMINAR_RAYLEIGH = 1e9


def nu_vertical_plate_laminar(Pr: Any, Gr: Any) -> Any:
    """Churchill-Chu laminar Nusselt number of an isothermal vertical plate [-] (Bergman Eq. 9.27).

    Nu = 0.68 + 0.670 Ra^(1/4) / (1 + (0.492/Pr)^(9/16))^(4/9), Ra = Gr Pr <= 1e9.
    """
    Pr = np.asarray(Pr, dtype=float)
    Ra = np.asarray(Gr, dtype=float) * Pr
    return 0.68 + 0.670 * Ra**0.25 / (1.0 + (0.492 / Pr) ** (9.0 / 16.0)) ** (4.0 / 9.0)


def nu_vertical_plate(Pr: Any, Gr: Any) -> Any:
    """Nusselt number of an isothermal vertical plate [-]: Eq. 9.27 for Ra <= 1e9, Eq. 9.26 above."""
    Ra = np.asarray(Gr, dtype=float) * np.asarray(Pr, dtype=float)
    lam = nu_vertical_plate_laminar(Pr, Gr)
    above = Ra > LAMINAR_RAYLEIGH
    if not above.any():  # a pouch's or a plate's Ra is 1e3-1e6: Eq. 9.26 only where it applies
        return lam
    return np.where(above, nu_vertical_plate_churchill(Pr, Gr), lam)


def nu_enclosure_thess(Pr: Any, Gr: Any) -> Any:
    """Nusselt number across a vertical air enclosure as tall as it is wide [-] (Thess, VDI; ht).

    Nu = 0.42 Pr^0.012 Ra^0.25 for Ra < 1e7, 0.049 Ra^0.33 above, and never below 1 (pure
    conduction across the gap; the correlation's stated range starts at Ra = 1e4).
    ``Pr`` [-], ``Gr`` [-] (based on the gap).
    """
    Pr = np.asarray(Pr, dtype=float)
    Ra = np.asarray(Gr, dtype=float) * Pr
    nu = 0.42 * Pr**0.012 * Ra**0.25
    high = Ra >= 1e7
    if high.any():  # the spine's gap has Ra ~1e5: the upper branch only where it applies
        nu = np.where(high, 0.049 * Ra**0.33, nu)
    return np.maximum(nu, 1.0)


def _grashof(Ts: Any, Ta: Any, L: Any) -> Any:
    Tf = 0.5 * (Ts + Ta)
    S = AIR_SUTHERLAND_VISCOSITY
    mu = AIR_VISCOSITY_300K * (Tf / 300.0) ** 1.5 * (300.0 + S) / (Tf + S)
    k = AIR_CONDUCTIVITY_300K * (Tf / 300.0) ** AIR_CONDUCTIVITY_EXPONENT
    rho = ATMOSPHERIC_PRESSURE * AIR_MOLAR_MASS / (GAS_CONSTANT * Tf)
    nu = mu / rho
    # L * L * L, not L**3: a float's and an array's power differ in the last bit in ~5 % of cases, so a
    # design's sizes are only multiplied (a design alone and among DesignColumns then agree bit for bit)
    Gr = STANDARD_GRAVITY * np.abs(Ts - Ta) / Tf * (L * L * L) / nu**2
    return Gr, mu * AIR_SPECIFIC_HEAT / k, k


def _h_plate(Ts: Any, Ta: Any, L: Any) -> Any:
    Gr, Pr, k = _grashof(Ts, Ta, L)
    return nu_vertical_plate(Pr, Gr) * k / L


def _h_enclosure(Th: Any, Tc: Any, gap: Any) -> Any:
    Gr, Pr, k = _grashof(Th, Tc, gap)
    return nu_enclosure_thess(Pr, Gr) * k / gap


def h_vertical_plate(surface_temperature: Any, ambient_temperature: Any, length: Any) -> Any:
    """Free-convection coefficient of an isothermal vertical plate in air (Churchill-Chu, :func:`nu_vertical_plate`).

    Parameters
    ----------
    surface_temperature : float or array
        Plate temperature [K] (hotter or colder than the air).
    ambient_temperature : float or array
        Far-field air temperature [K].
    length : float or array
        Plate height (the characteristic length) [m], > 0.

    Returns
    -------
    float or array
        Mean heat-transfer coefficient [W/m^2/K], with air properties at the film temperature.
        (Eq. 9.27 in the laminar range: Nu = 20.38 at Pr 0.707, Gr 3.05e6, where Eq. 9.26 gives 20.35.)
    """
    Ts = check_range("surface_temperature", surface_temperature, 0.0, strict_low=True, unit="K")
    Ta = check_range("ambient_temperature", ambient_temperature, 0.0, strict_low=True, unit="K")
    L = check_range("length", length, 0.0, strict_low=True, unit="m")
    return as_output(_h_plate(Ts, Ta, L))


# ---- the paper's flux plate ----------------------------------------------------------------------
def plate_flux(
    plate_temperature: Any,
    ambient_temperature: Any,
    *,
    emissivity: Any = 1.0,
    h: Any = None,
    plate_length: Any = PLATE_LENGTH,
    form: Any = "balance",
    faces: Any = 1,
) -> Any:
    """Flux estimated from a black plate's equilibrium temperature (the paper's flux measurement).

    Parameters
    ----------
    plate_temperature : float or array
        Plate temperature [K] (the paper: thermocouple on the plate's back).
    ambient_temperature : float or array
        Room temperature [K].
    emissivity : float
        Plate emissivity [-]; the paper assumes a black body, 1.
    h : float or array, optional
        Convection coefficient [W/m^2/K]; default Churchill-Chu for a vertical plate of height
        ``plate_length`` at the plate's temperature (:func:`h_vertical_plate`).
    plate_length : float
        Plate height [m]; the paper's plate is about 1.6 cm.
    form : {"balance", "paper"}
        ``"balance"``: the energy balance of an absorbing plate, absorbed = emitted + convected,
        Q = faces [eps sigma (T^4 - T_a^4) + h (T - T_a)] (the absorbed flux; for the paper's black
        plate also the incident one, divide by the absorptance otherwise). ``"paper"``: the paper's printed
        form Q = sigma T^4 - h (T - T_a), which subtracts convection and counts the plate's whole
        emission, not its net exchange with the room (docs/model.md).
    faces : {1, 2}
        Faces losing heat (balance form only). CHOICE: 1, as the printed formula has one loss
        term per kind; this is the scale of the paper's flux law, which the pouch model is
        calibrated on (a real free plate loses from both faces, so it absorbs ~2x this).

    Returns
    -------
    float or array
        Estimated flux [W/m^2]. At 22 C ambient the balance gives 50, 161.7 and 400 W/m^2 for
        plates at 26.1, 33.8 and 47.8 C; the printed form gives 429, 414 and 373 W/m^2 there,
        falling as the plate warms (h exceeds 4 sigma T^3), so it cannot be what the paper
        evaluated (tests/physics/test_heat.py).
    """
    if form not in PLATE_FORMS:
        raise InputError("form", form, "must be one of " + ", ".join(PLATE_FORMS))
    if faces not in (1, 2):
        raise InputError("faces", faces, "must be 1 or 2")
    T = check_range("plate_temperature", plate_temperature, 0.0, strict_low=True, unit="K")
    Ta = check_range("ambient_temperature", ambient_temperature, 0.0, strict_low=True, unit="K")
    eps = float(check_range("emissivity", emissivity, 0.0, 1.0, strict_low=True))
    L = float(check_range("plate_length", plate_length, 0.0, strict_low=True, unit="m"))
    hh = _h_plate(T, Ta, L) if h is None else check_range("h", h, 0.0, unit="W/m^2/K")
    if form == "paper":
        return as_output(STEFAN_BOLTZMANN * T**4 - hh * (T - Ta))
    return as_output(faces * (eps * STEFAN_BOLTZMANN * (T**4 - Ta**4) + hh * (T - Ta)))


# ---- pouch heat balance ------------------------------------------------------------------------
def face_area(design: Any) -> Any:
    """Face area of one pouch [m^2]: width times pitch, w l."""
    return design.pouch_width_m * design.pouch_length_m


def absorber_area(design: Any) -> Any:
    """Area of the absorber disc [m^2]: pi d^2 / 4."""
    d = design.absorber_diameter_m
    return math.pi * (d * d) / 4.0  # (d * d: see _grashof)


def resolve_ambient(design: Any, ambient_temperature: Any) -> Any:
    """The room temperature [K]: ``ambient_temperature`` if given, else the design's; checked."""
    Ta = design.ambient_temperature_k if ambient_temperature is None else ambient_temperature
    return check_range("ambient_temperature", Ta, *AMBIENT_RANGE, unit="K")


def disc_absorptance(correction: Any) -> Any:
    """The correction's ``absorber_absorptance`` alpha_d [-] (fitted value unless overridden)."""
    return resolve_correction(correction)["absorber_absorptance"]


def absorbed_flux(flux: Any, design: Any, *, correction: Any = None) -> Any:
    """Heat absorbed per unit of the pouch's face area w l [W/m^2] from ``flux`` [W/m^2] (paper scale).

    a(design, alpha_d) G(Q) (module docstring); alpha_d = the correction's ``absorber_absorptance``.
    """
    Q = check_range("flux", flux, 0.0, FLUX_MAX, unit="W/m^2")
    return as_output(absorbed_per_area(Q, design, disc_absorptance(correction)))


def absorbed_per_area(Q: Any, design: Any, alpha: Any) -> Any:
    """Absorbed heat per face area [W/m^2] for flux Q [W/m^2] and disc absorptance alpha [-]; no checks."""
    from ppsa_designer.physics import optics

    return optics.absorbed_fraction(design, alpha) * optics.irradiance_from_flux(Q)


def back_conductance(pouch_temperature: Any, design: Any, ambient_temperature: Any = None) -> Any:
    """Conductance from a lit pouch's back face through the spine to the room [W/m^2/K].

    Parameters
    ----------
    pouch_temperature : float or array
        Lit pouch temperature [K].
    design : Design
        Uses film_thickness_m, spine_wall_m, spine_diameter_m, pouch_width_m.
    ambient_temperature : float or array, optional
        Room temperature [K]; default the design's.

    Returns
    -------
    float or array
        U_back per unit of the lit face's area [W/m^2/K] (derivation in the module docstring).
    """
    T = check_range("pouch_temperature", pouch_temperature, 0.0, strict_low=True, unit="K")
    Ta = resolve_ambient(design, ambient_temperature)
    return as_output(_back_conductance(T, Ta, design))


def _back_conductance(T: Any, Ta: Any, design: Any) -> Any:
    r_cond = 3.0 * design.film_thickness_m / MYLAR_CONDUCTIVITY + 2.0 * design.spine_wall_m / LDPE_CONDUCTIVITY
    dT = np.abs(T - Ta)
    Tm = 0.5 * (T + Ta)
    h_rad = 4.0 * POUCH_EMISSIVITY * STEFAN_BOLTZMANN * Ta**3
    # first pass: the two air-side resistances taken as ~3 and ~9 W/m^2/K (their typical sizes)
    r_enc, r_out = 1.0 / 3.0, 1.0 / 9.0
    for _ in range(2):
        total = r_cond + r_enc + r_out
        dT_enc = dT * r_enc / total
        dT_out = dT * r_out / total
        h_enc = _h_enclosure(Tm + 0.5 * dT_enc, Tm - 0.5 * dT_enc, design.spine_diameter_m)
        h_sh = _h_plate(Ta + dT_out, Ta, design.pouch_width_m)
        r_enc, r_out = 1.0 / h_enc, 1.0 / (h_sh + h_rad)
    return 1.0 / (r_cond + r_enc + r_out)


def loss_terms(T: Any, Ta: Any, design: Any, backing: Any) -> Any:
    """The pouch's heat losses per unit face area [W/m^2] by path, no input checks.

    {"convection": h_front (T - T_a), "radiation": eps sigma (T^4 - T_a^4), "conduction_spine":
    U_back (T - T_a) (0 with ``backing="insulated"``)}, and the approximate derivative of their sum
    d/dT [W/m^2/K] under "derivative" (d(h dT)/dT ~ 1.25 h, laminar Churchill-Chu).
    """
    dT = T - Ta
    h = _h_plate(T, Ta, design.pouch_width_m)
    conv = h * dT
    rad = POUCH_EMISSIVITY * STEFAN_BOLTZMANN * (T**4 - Ta**4)
    dq = 1.25 * h + 4.0 * POUCH_EMISSIVITY * STEFAN_BOLTZMANN * T**3
    if backing == "spine":
        U = _back_conductance(T, Ta, design)
        spine = U * dT
        dq = dq + 1.25 * U
    else:
        spine = np.zeros_like(np.asarray(conv, dtype=float))
    return {"convection": conv, "radiation": rad, "conduction_spine": spine, "derivative": dq}


def heat_losses(T: Any, Ta: Any, design: Any, backing: Any) -> Any:
    """Heat lost per unit face area [W/m^2] and its derivative d/dT [W/m^2/K] (approximate)."""
    t = loss_terms(T, Ta, design, backing)
    return t["convection"] + t["radiation"] + t["conduction_spine"], t["derivative"]


def pouch_heat_loss(
    pouch_temperature: Any, design: Any, ambient_temperature: Any = None, *, backing: Any = "spine"
) -> Any:
    """Heat a pouch loses per unit of its face area w l [W/m^2] at ``pouch_temperature`` [K].

    Front-face convection and radiation plus the back-face conduction (``backing="spine"``) or
    none (``"insulated"``); ``ambient_temperature`` [K] defaults to the design's.
    """
    if backing not in BACKINGS:
        raise InputError("backing", backing, "must be one of " + ", ".join(BACKINGS))
    T = check_range("pouch_temperature", pouch_temperature, 0.0, strict_low=True, unit="K")
    Ta = resolve_ambient(design, ambient_temperature)
    return as_output(heat_losses(T, Ta, design, backing)[0])


def steady_temperature(q_abs: Any, Ta: Any, design: Any, backing: Any) -> Any:
    """Steady pouch temperature [K] where losses balance the absorbed q_abs [W/m^2] (Newton); no checks."""
    q_abs = np.asarray(q_abs, dtype=float)
    Ta = np.broadcast_to(np.asarray(Ta, dtype=float), np.broadcast(q_abs, Ta).shape)
    # starting guess: radiation plus a constant 12 W/m^2/K for convection and conduction (the
    # paper pouch's combined coefficient near 40 C), a few Newton steps on that quartic; then
    # Newton on the full balance (its derivative approximates d(h dT)/dT by 1.25 h, laminar
    # Churchill-Chu), to 1e-6 K.
    e_sigma = POUCH_EMISSIVITY * STEFAN_BOLTZMANN
    T = Ta + q_abs / 12.0
    for _ in range(4):
        T = T - (12.0 * (T - Ta) + e_sigma * (T**4 - Ta**4) - q_abs) / (12.0 + 4.0 * e_sigma * T**3)
    T = np.maximum(T, Ta)
    # each point stops at its own first step under 1e-6 K, so its result does not depend on the
    # other points of the array (a batch of designs gives each design what it gets alone). After
    # the first step the slope is the secant through the last two iterates (superlinear: the
    # approximate derivative alone converges linearly, ~30 x per step, from starts up to 20 K off),
    # the approximate derivative where the last step did not move the point.
    active = np.ones(T.shape, dtype=bool)
    T_last = q_last = None
    for _ in range(40):
        q, dq = heat_losses(T, Ta, design, backing)
        slope = dq
        if T_last is not None and q_last is not None:
            moved = T != T_last
            with np.errstate(divide="ignore", invalid="ignore"):
                secant = (q - q_last) / np.where(moved, T - T_last, 1.0)
            slope = np.where(moved & (secant > 0), secant, dq)
        step = (q - q_abs) / slope
        T_last, q_last = T, q
        T = np.where(active, np.maximum(T - step, Ta), T)
        active &= ~(np.abs(step) < 1e-6)
        if not active.any():
            break
    return T


def pouch_steady_temperature(
    flux: Any, design: Any, ambient_temperature: Any = None, *, correction: Any = None, backing: Any = "spine"
) -> Any:
    """Steady temperature of a lit pouch: absorbed flux = front convection + radiation + back conduction.

    Parameters
    ----------
    flux : float or array
        Flux on the pouch's face, on the paper's scale [W/m^2], 0 to 20,000.
    design : Design
        Pouch width and length, absorber diameter, film and spine (module docstring).
    ambient_temperature : float or array, optional
        Room temperature [K], 233.15-373.15; default ``design.ambient_temperature_k``.
    correction : dict, optional
        Overrides of the fitted correction constants by name (pouch.CORRECTION_NAMES); only
        ``absorber_absorptance`` [-] matters here.
    backing : {"spine", "insulated"}
        What is behind the pouch (:data:`BACKINGS`).

    Returns
    -------
    float or array
        Pouch temperature [K]; at the paper's design and 22 C, 43.4 C at 161.7 W/m^2, the paper
        sigmoid's midpoint (where scripts/fit_pouch_correction.py puts it; tests/physics/test_heat.py).
    """
    if backing not in BACKINGS:
        raise InputError("backing", backing, "must be one of " + ", ".join(BACKINGS))
    Q = check_range("flux", flux, 0.0, FLUX_MAX, unit="W/m^2")
    Ta = resolve_ambient(design, ambient_temperature)
    return as_output(
        steady_temperature(absorbed_per_area(Q, design, disc_absorptance(correction)), Ta, design, backing)
    )


__all__ = [
    "AIR_SPECIFIC_HEAT",
    "AMBIENT_RANGE",
    "BACKINGS",
    "FLUX_MAX",
    "LAMINAR_RAYLEIGH",
    "absorbed_flux",
    "absorbed_per_area",
    "absorber_area",
    "air_properties",
    "back_conductance",
    "disc_absorptance",
    "face_area",
    "h_vertical_plate",
    "heat_losses",
    "loss_terms",
    "nu_enclosure_thess",
    "nu_vertical_plate",
    "nu_vertical_plate_churchill",
    "nu_vertical_plate_laminar",
    "plate_flux",
    "pouch_heat_loss",
    "pouch_steady_temperature",
    "resolve_ambient",
    "steady_temperature",
]
