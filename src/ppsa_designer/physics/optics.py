"""Optics of a pouch and of the paper's flux plate: what is absorbed, never more than falls on it.

PET (Mylar) film, spectral
    A film of thickness t and refractive index n is a slab with incoherent multiple reflections
    (Siegel and Howell, Thermal Radiation Heat Transfer, "partially transmitting slab"):
        R1 = ((n - 1)/(n + 1))^2,  tau_i = exp(-kappa t)
        T = (1 - R1)^2 tau_i / (1 - R1^2 tau_i^2),  R = R1 + R1 (1 - R1)^2 tau_i^2 / (1 - R1^2 tau_i^2)
        A = 1 - T - R
    n = 1.636 (Filmetrics' PET index at 633 nm; constants.MYLAR_REFRACTIVE_INDEX). The absorption
    coefficient kappa(lambda) is a band table (:data:`PET_BANDS`): PET is clear in the visible and
    near IR (Zhang et al., Appl. Opt. 59 (2020) 2337: k < 1e-5 from 0.4 to 2 um) and absorbs in
    the mid IR at the bands assigned by Chen, Hay and Jenkins (Eur. Polym. J. 48 (2012) 1586):
    C-H stretches near 3.4 um (2900-3000 cm^-1), the ester C=O stretch at 5.8 um (1715 cm^-1),
    ring and CH2 modes at 6.2-7.5 um (1340-1610 cm^-1), the ester C-O stretches at 7.9, 8.9-9.1
    and 9.8 um (1240, 1100-1120, 1018 cm^-1), and the ring out-of-plane band at 13.8 um
    (725 cm^-1). CHOICE: the band-averaged kappa of each band is read so that a 50 um film's
    internal transmittance matches the typical transmission spectra of such films (saturated at
    the C=O, C-O and 725 cm^-1 bands, partly transparent between them; Rubin, Solar Energy
    Materials 6 (1982) 375, computes PET's thermal emittance from its optical constants and finds
    50-100 um films strongly but not fully absorbing). Each kappa is uncertain by about a factor
    of 2; tests/test_optics.py shows how far that moves the absorbed power (a few per cent of it).

Pouch face, lit side (per unit of face area, normal incidence, for one source spectrum)
    Over the absorber disc (area fraction f_d = (pi d^2 / 4) / (w l)): film 1 in front of the
    disc, a grey absorber of absorptance alpha_d (reflectance 1 - alpha_d), multiple reflections
    between them summed:
        X = T1 / (1 - R1 (1 - alpha_d)),   disc absorbs alpha_d X,   film absorbs A1 (1 + (1 - alpha_d) X)
    Outside the disc: film 1 in front of film 2 (the back layer), and what film 2 transmits leaves
    the pouch (into the spine):  X = T1 / (1 - R1 R2),  film 1 absorbs A1 (1 + R2 X), film 2 A2 X.
    Every fraction is spectral, then averaged over the source's spectrum (spectra.py); reflected
    and transmitted parts are reported too, and the four sum to 1 (tests/test_optics.py).
    alpha_d is the *effective absorptance* of the disc: the calibrated, bounded parameter of the
    model (``absorber_absorptance``, in (0, 1]; scripts/fit_pouch_correction.py).
    Not modelled: the Novec liquid (1.5 mL, a film up to 0.7 mm thick where it pools, absorbing in
    its own C-F bands near 7.5-10 um, largely under PET's), the LDPE spine behind film 2, oblique
    incidence (the lamp is near normal to the lit pouches on the paper's path).

Pouch face, long-wave emissivity (Kirchhoff)
    The pouch is isothermal (a heat pipe: Novec boils and condenses inside). Its front face emits
    what it would absorb from a black surrounding at its own temperature: the same stack's
    absorbed fraction averaged over the Planck spectrum at the pouch temperature, disc and film
    parts together (:func:`face_emissivity`). At the paper's design and 43 C: 0.90.

The paper's flux plate (paper, "Flux versus Distance from Light")
    A black-painted aluminium plate about 1.6 x 1.6 cm, 2 cm above the foam floor, thermocouple on
    its back. The paper's law Q = c1 / x^c2 is its *flux estimate*: the one-face balance
    Q = sigma (T^4 - T_a^4) + h (T - T_a) with the plate taken as a black body (heat.plate_flux,
    form "balance", faces=1: the scale of the paper's numbers; its printed formula
    sigma T^4 - h (T - T_a) falls as the plate warms and cannot be what it evaluated). A thin
    aluminium plate is isothermal through its thickness and loses heat from both faces, so the
    irradiance G on its lit face satisfies the two-face balance
        alpha_p G = 2 [eps_p sigma (T^4 - T_a^4) + h (T - T_a)]
    with the paint's absorptance alpha_p for the lamp's spectrum and emissivity eps_p
    (:func:`plate_irradiance`). The plate's T is recovered from Q by inverting the paper's
    one-face estimate, at the paper's room temperature (22 C, 295.15 K: the paper design's).
    CHOICE: alpha_p = eps_p = 0.95 (black paints absorb and emit 0.90-0.97, Bergman Table A.12);
    then G = 2.055 Q to 2.062 Q from 50 to 2000 W/m^2 (tests/physics/test_optics.py). Edges (4 x
    1.6 cm x the plate's thickness) and the foam's
    re-radiation onto the back face are not counted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from ppsa_designer.constants import PLATE_LENGTH, STEFAN_BOLTZMANN
from ppsa_designer.errors import InputError
from ppsa_designer.physics import spectra

#: Refractive index of PET at 633 nm (Filmetrics PET/Mylar composite; used from the visible to
#: the mid IR, where PET's index stays within 1.5-1.7 outside its absorption bands).
PET_REFRACTIVE_INDEX = 1.636

#: PET absorption bands: (lower wavelength [m], upper wavelength [m], band-averaged absorption
#: coefficient kappa [1/m]); kappa = 0 outside them below 15 um (module docstring). The comment
#: gives the 50.8 um film's internal transmittance exp(-kappa t) the value stands for.
PET_BANDS = (
    (3.2e-6, 3.6e-6, 7.0e3),  # C-H stretches, 2800-3100 cm^-1: tau_i 0.70
    (3.6e-6, 5.6e-6, 2.0e3),  # overtones and combinations: tau_i 0.90
    (5.6e-6, 6.0e-6, 1.5e5),  # ester C=O stretch, 1715 cm^-1: saturated
    (6.0e-6, 7.6e-6, 2.4e4),  # ring and CH2 modes 1340-1610 cm^-1: tau_i 0.30
    (7.6e-6, 10.2e-6, 7.7e4),  # ester C-O stretches 1240, 1100-1120, 1018 cm^-1: tau_i 0.02
    (10.2e-6, 13.4e-6, 1.8e4),  # between the ester and 725 cm^-1 bands: tau_i 0.40
    (13.4e-6, 14.2e-6, 1.5e5),  # ring out-of-plane, 725 cm^-1: saturated
    (14.2e-6, 1.0e-3, 2.4e4),  # far IR: tau_i 0.30
)

#: CHOICE: absorptance and emissivity of the paper's black-painted plate [-] (module docstring).
PLATE_ABSORPTANCE = 0.95
PLATE_EMISSIVITY = 0.95
#: The paper's room temperature during the plate measurement [K]: the paper design's 22 C.
PLATE_AMBIENT = 295.15

#: Allowed range of the effective disc absorptance (the calibrated parameter).
ABSORPTANCE_RANGE = (0.0, 1.0)


def _absorption_coefficient(wl: np.ndarray) -> np.ndarray:
    k = np.zeros_like(wl)
    for lo, hi, kappa in PET_BANDS:
        k = np.where((wl >= lo) & (wl < hi), kappa, k)
    return k


def pet_absorption_coefficient(wavelength: Any) -> Any:
    """Band-averaged absorption coefficient of PET [1/m] at ``wavelength`` [m] (:data:`PET_BANDS`)."""
    wl = np.asarray(wavelength, dtype=float)
    if np.any(~np.isfinite(wl) | (wl <= 0)):
        raise InputError("wavelength", wl.flat[0].item(), "must be a finite wavelength > 0 m")
    out = _absorption_coefficient(wl)
    return float(out) if out.ndim == 0 else out


def _slab(kappa: np.ndarray, t: float, n: float = PET_REFRACTIVE_INDEX) -> tuple[Any, Any, Any]:
    r1 = ((n - 1.0) / (n + 1.0)) ** 2
    ti = np.exp(-kappa * t)
    den = 1.0 - r1**2 * ti**2
    T = (1.0 - r1) ** 2 * ti / den
    R = r1 + r1 * (1.0 - r1) ** 2 * ti**2 / den
    return T, R, 1.0 - T - R


def film_spectral(thickness: float, wavelength: Any = None) -> tuple[Any, Any, Any]:
    """Spectral transmittance, reflectance and absorptance of one PET film at normal incidence.

    ``thickness`` [m] > 0; ``wavelength`` [m], default the spectra grid. Returns (T, R, A) [-].
    """
    t = float(thickness)
    if not (math.isfinite(t) and t > 0):
        raise InputError("film_thickness_m", thickness, "must be a finite thickness > 0 m")
    wl = spectra.wavelength_grid() if wavelength is None else np.asarray(wavelength, dtype=float)
    return _slab(_absorption_coefficient(wl), t)


@dataclass(frozen=True)
class FaceOptics:
    """Fractions of the irradiance on a pouch's lit face, per unit of face area [-] (sum to 1)."""

    film: float  # absorbed by the two Mylar layers (front over the whole face, back outside the disc)
    disc: float  # absorbed by the black absorber disc
    reflected: float  # leaves the face back toward the source
    transmitted: float  # passes both layers outside the disc (into the spine)
    disc_fraction: float  # disc area / face area

    @property
    def absorbed(self) -> float:
        return self.film + self.disc

    def to_dict(self) -> dict[str, float]:
        return {
            "film": self.film,
            "disc": self.disc,
            "absorbed": self.absorbed,
            "reflected": self.reflected,
            "transmitted": self.transmitted,
            "disc_area_fraction": self.disc_fraction,
        }


def _check_absorptance(alpha: float) -> float:
    a = float(alpha)
    if not (math.isfinite(a) and 0.0 < a <= 1.0):
        raise InputError("absorber_absorptance", alpha, "must be an absorptance in (0, 1]")
    return a


def disc_area_fraction(design: Any) -> float:
    """Absorber disc area over the pouch face area, (pi d^2 / 4) / (w l), capped at 1 [-]."""
    share = math.pi * float(design.absorber_diameter_m) ** 2 / 4.0 / (design.pouch_width_m * design.pouch_length_m)
    return min(1.0, float(share))


def absorbed_fraction(design: Any, absorber_absorptance: float, source: str = "lamp") -> Any:
    """:func:`face_optics`'s absorbed fraction [-]: a float for a Design, and for designs given as
    columns (model.design.DesignColumns) an array of their shape, each row its design's value."""
    designs = getattr(design, "designs", None)
    if designs is None:
        return face_optics(design, absorber_absorptance, source).absorbed
    out = np.array([face_optics(d, absorber_absorptance, source).absorbed for d in designs], dtype=float)
    return out.reshape(np.shape(design.pouch_width_m))


def _stack_spectral(thickness: float, alpha_d: float, f_d: float) -> tuple[Any, Any, Any, Any]:
    T1, R1, A1 = film_spectral(thickness)
    rho = 1.0 - alpha_d
    X = T1 / (1.0 - R1 * rho)
    disc = alpha_d * X
    film_d = A1 * (1.0 + rho * X)
    refl_d = R1 + T1 * rho * X
    Xo = T1 / (1.0 - R1 * R1)
    film_o = A1 * (1.0 + R1 * Xo) + A1 * Xo
    refl_o = R1 + T1 * R1 * Xo
    trans_o = T1 * Xo
    return (f_d * disc, f_d * film_d + (1.0 - f_d) * film_o, f_d * refl_d + (1.0 - f_d) * refl_o, (1.0 - f_d) * trans_o)


@lru_cache(maxsize=256)
def _face(thickness: float, alpha_d: float, f_d: float, kind: str, temperature: float | None) -> FaceOptics:
    shape = spectra.source_shape(kind, temperature)
    disc, film, refl, trans = _stack_spectral(thickness, alpha_d, f_d)
    avg = [spectra.spectral_average(v, shape) for v in (disc, film, refl, trans)]
    total = sum(avg)  # 1 up to the trapezoid rule; renormalise so the parts close exactly
    d, fi, r, tr = (v / total for v in avg)
    return FaceOptics(film=fi, disc=d, reflected=r, transmitted=tr, disc_fraction=f_d)


def face_optics(
    design: Any, absorber_absorptance: float, source: str = "lamp", temperature: float | None = None
) -> FaceOptics:
    """Where the light on a pouch's lit face goes, for a source spectrum (module docstring).

    Parameters
    ----------
    design : Design
        film_thickness_m, absorber_diameter_m, pouch_width_m, pouch_length_m.
    absorber_absorptance : float
        Effective absorptance of the disc [-], in (0, 1] (the calibrated parameter).
    source : {"lamp", "sun", "greybody"}
        The source's spectrum (spectra.source_shape).
    temperature : float, optional
        Source temperature [K] (greybody; the lamp's defaults to 1260 K).
    """
    a = _check_absorptance(absorber_absorptance)
    T = None if temperature is None else round(float(temperature), 6)
    return _face(float(design.film_thickness_m), a, disc_area_fraction(design), source, T)


def face_emissivity(design: Any, absorber_absorptance: float, pouch_temperature: float) -> float:
    """Long-wave emissivity of a pouch's front face at ``pouch_temperature`` [K] (Kirchhoff; docstring)."""
    T = float(np.clip(float(pouch_temperature), spectra.TEMPERATURE_RANGE[0], spectra.TEMPERATURE_RANGE[1]))
    return face_optics(design, absorber_absorptance, "greybody", round(T, 1)).absorbed


# ---- the paper's flux plate --------------------------------------------------------------------
def _h_plate(T: Any, Ta: float, L: float) -> np.ndarray:
    from ppsa_designer.physics import heat

    return np.asarray(heat.h_vertical_plate(T, Ta, L), dtype=float)


def _paper_estimate(T: Any, Ta: float, L: float) -> Any:
    return STEFAN_BOLTZMANN * (T**4 - Ta**4) + _h_plate(T, Ta, L) * (T - Ta)


def plate_temperature(flux: Any, ambient_temperature: float = PLATE_AMBIENT, plate_length: float = PLATE_LENGTH) -> Any:
    """Plate temperature [K] at which the paper's one-face estimate gives ``flux`` [W/m^2] (its inverse).

    Bisection (the estimate rises monotonically with T) to 1e-9 K.
    """
    Q = np.asarray(flux, dtype=float)
    if np.any(~np.isfinite(Q) | (Q < 0)):
        raise InputError("flux", Q.flat[0].item(), "must be a finite flux >= 0 W/m^2")
    Ta = float(ambient_temperature)
    lo = np.full(Q.shape, Ta)
    hi = np.full(Q.shape, Ta + 1.0)
    while np.any(_paper_estimate(hi, Ta, plate_length) < Q):
        hi = np.where(_paper_estimate(hi, Ta, plate_length) < Q, Ta + 2.0 * (hi - Ta), hi)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        below = _paper_estimate(mid, Ta, plate_length) < Q
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    out = 0.5 * (lo + hi)
    return float(out) if out.ndim == 0 else out


def plate_irradiance(
    flux: Any,
    *,
    absorptance: float = PLATE_ABSORPTANCE,
    emissivity: float = PLATE_EMISSIVITY,
    ambient_temperature: float = PLATE_AMBIENT,
    plate_length: float = PLATE_LENGTH,
) -> Any:
    """Irradiance on the paper's plate [W/m^2] that gave its flux estimate ``flux`` [W/m^2] (docstring).

    G = 2 [eps_p sigma (T^4 - T_a^4) + h (T - T_a)] / alpha_p at the plate temperature T that the
    paper's one-face estimate turns into ``flux``. ``absorptance``, ``emissivity`` [-] in (0, 1].
    """
    for name, v in (("plate_absorptance", absorptance), ("plate_emissivity", emissivity)):
        if not (math.isfinite(v) and 0 < v <= 1):
            raise InputError(name, v, "must be in (0, 1]")
    Ta = float(ambient_temperature)
    T = np.asarray(plate_temperature(flux, Ta, plate_length), dtype=float)
    loss = emissivity * STEFAN_BOLTZMANN * (T**4 - Ta**4) + _h_plate(T, Ta, plate_length) * (T - Ta)
    out = 2.0 * loss / absorptance
    return float(out) if out.ndim == 0 else out


@lru_cache(maxsize=1)
def _irradiance_table() -> tuple[np.ndarray, np.ndarray]:
    # G(Q) on a log grid of Q, for fast interpolation in the simulator's inner loops
    q = np.concatenate(([0.0], np.geomspace(0.01, 50_000.0, 1201)))
    g = np.asarray(plate_irradiance(q), dtype=float)
    q.setflags(write=False)
    g.setflags(write=False)
    return q, g


def irradiance_from_flux(flux: Any) -> Any:
    """The paper-scale flux [W/m^2] as irradiance on a lit face [W/m^2] (:func:`plate_irradiance`, tabulated).

    Interpolated (linear in Q, on 1200 log-spaced points, within 1e-5 of the direct inverse) for
    fluxes 0 to 50,000 W/m^2; no input checks (callers check the flux).
    """
    q, g = _irradiance_table()
    return np.interp(np.asarray(flux, dtype=float), q, g)


def flux_from_irradiance(irradiance: Any) -> Any:
    """Inverse of :func:`irradiance_from_flux` [W/m^2] (the same table)."""
    q, g = _irradiance_table()
    return np.interp(np.asarray(irradiance, dtype=float), g, q)


__all__ = [
    "ABSORPTANCE_RANGE",
    "PET_BANDS",
    "PET_REFRACTIVE_INDEX",
    "PLATE_ABSORPTANCE",
    "PLATE_AMBIENT",
    "PLATE_EMISSIVITY",
    "FaceOptics",
    "absorbed_fraction",
    "disc_area_fraction",
    "face_emissivity",
    "face_optics",
    "film_spectral",
    "flux_from_irradiance",
    "irradiance_from_flux",
    "pet_absorption_coefficient",
    "plate_irradiance",
    "plate_temperature",
]
