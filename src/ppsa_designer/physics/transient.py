"""Transient heat: a pouch's heat capacity, temperature rate and response time.

C_eff(T) dT/dt = A (q_abs - losses), C_eff = C + L(T) dm_v/dT: the lumped heat capacity of the
two Mylar layers, the absorber disc and the Novec liquid, plus the latent heat of the vapour
that fills the pouch as it inflates (m_v(T) = vapour mass at the quasi-static contraction under
the load), L(T) Novec's latent heat at temperature (fluid.novec_latent_heat, thermo's HEOS_FIT).
:func:`response_time` integrates it from ambient.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ppsa_designer.constants import (
    ABSORBER_SPECIFIC_HEAT,
    MYLAR_DENSITY,
    MYLAR_SPECIFIC_HEAT,
    NOVEC7000_LIQUID_DENSITY,
    NOVEC7000_SPECIFIC_HEAT,
)
from ppsa_designer.errors import InputError
from ppsa_designer.physics.checks import as_output, check_range
from ppsa_designer.physics.fluid import latent_heat_unchecked
from ppsa_designer.physics.heat import (
    BACKINGS,
    FLUX_MAX,
    absorbed_per_area,
    absorber_area,
    disc_absorptance,
    face_area,
    heat_losses,
    resolve_ambient,
    steady_temperature,
)
from ppsa_designer.physics.vapour import contraction_at_temperature, vapour_mass

__all__ = ["pouch_heat_capacity", "pouch_temperature_rate", "response_time"]

#: The end temperature's search (response_time): SEARCH_ROUNDS rounds of SEARCH_WAYS cells narrow the
#: bracket [room, steady] to 64^-8 = 2^-48 of its width, the resolution of the 48 bisections it replaces.
SEARCH_WAYS = 64
SEARCH_ROUNDS = 8


def pouch_heat_capacity(design: Any) -> Any:
    """Lumped sensible heat capacity of one pouch [J/K].

    Two Mylar layers over the pitch (2 w l t rho c), the absorber disc (areal density x area x c)
    and the Novec liquid (volume x 1400 kg/m^3 x 1300 J/kg/K). The paper's pouch: about 3.3 J/K,
    84 % of it the liquid.
    """
    film = 2.0 * face_area(design) * design.film_thickness_m * MYLAR_DENSITY * MYLAR_SPECIFIC_HEAT
    absorber = design.absorber_areal_density_kg_m2 * absorber_area(design) * ABSORBER_SPECIFIC_HEAT
    liquid = design.novec_volume_per_pouch_m3 * NOVEC7000_LIQUID_DENSITY * NOVEC7000_SPECIFIC_HEAT
    return film + absorber + liquid


def _effective_capacity(T: Any, design: Any, load: Any, correction: Any, latent: Any) -> Any:
    C = pouch_heat_capacity(design)
    if not latent:
        return np.full(np.shape(T), C)
    dT = 0.05  # [K] central difference of the vapour mass, far below the ~10 K inflation range
    m_hi = vapour_mass(T + dT, design, load, correction)
    m_lo = vapour_mass(np.maximum(T - dT, 151.0), design, load, correction)
    return C + latent_heat_unchecked(T) * np.maximum(m_hi - m_lo, 0.0) / (2.0 * dT)


def pouch_temperature_rate(
    T: Any,
    flux: Any,
    design: Any,
    ambient: Any,
    *,
    load: Any = None,
    correction: Any = None,
    latent: Any = True,
    backing: Any = "spine",
) -> Any:
    """Rate of change of a pouch's temperature [K/s] (lumped capacitance, quasi-static inflation).

    Parameters
    ----------
    T : float or array
        Pouch temperature [K], 151-1000 K.
    flux : float or array
        Flux on the pouch, paper scale [W/m^2].
    design : Design
    ambient : float or array or None
        Room temperature [K]; None for the design's.
    load : float, optional
        Tension in the PPSA [N] (sets how far the pouch inflates, hence the latent heat);
        default ``design.ppsa_load_n``.
    correction : dict, optional
        Correction overrides (pouch.CORRECTION_NAMES).
    latent : bool
        Count the latent heat of the vapour that fills the pouch as it inflates (C_eff =
        C + L dm_v/dT); False for the sensible heat capacity alone.
    backing : {"spine", "insulated"}

    Returns
    -------
    float or array
        dT/dt [K/s] = A (q_abs - losses(T)) / C_eff(T), A = w l.
    """
    if backing not in BACKINGS:
        raise InputError("backing", backing, "must be one of " + ", ".join(BACKINGS))
    T = check_range("temperature", T, 151.0, 1000.0, unit="K")
    Q = check_range("flux", flux, 0.0, FLUX_MAX, unit="W/m^2")
    Ta = resolve_ambient(design, ambient)
    F = design.ppsa_load_n if load is None else float(check_range("load", load, 0.0, unit="N"))
    q_abs = absorbed_per_area(Q, design, disc_absorptance(correction))
    net = face_area(design) * (q_abs - heat_losses(T, Ta, design, backing)[0])
    return as_output(net / _effective_capacity(T, design, F, correction, latent))


def response_time(
    flux: Any,
    design: Any,
    ambient: Any = None,
    fraction: Any = 0.9,
    *,
    load: Any = None,
    correction: Any = None,
    latent: Any = True,
    backing: Any = "spine",
    steps: Any = 256,
) -> Any:
    """Time for a pouch starting at room temperature to reach ``fraction`` of its steady contraction.

    Parameters
    ----------
    flux : float or array
        Flux switched on at t = 0, paper scale [W/m^2].
    design : Design
    ambient : float, optional
        Room temperature [K]; default the design's (the pouch starts at it).
    fraction : float
        Fraction of the steady contraction [-], in (0, 1); 0.9 by default.
    load : float, optional
        PPSA tension [N]; default ``design.ppsa_load_n``. 0 for an unloaded pouch.
    correction : dict, optional
        Correction overrides (pouch.CORRECTION_NAMES).
    latent : bool
        Include the latent heat of the vapour that fills the pouch (default True).
    backing : {"spine", "insulated"}
    steps : int
        Quadrature intervals in temperature (256: converged to < 0.5 %).

    Returns
    -------
    float or array
        Response time [s]: the integral of C_eff(T) / (A (q_abs - losses(T))) dT from ambient to
        the temperature at which the contraction reaches ``fraction`` of its steady value.
        ``inf`` where the steady contraction is zero (the pouch never contracts). At the paper's
        design (tests/physics/test_heat.py): 70.7 s at 0.35 m (591 W/m^2) under 5 N on the spine,
        against the paper's ~90 s full turn; an unloaded 7.0 x 3.7 cm pouch on an insulating block
        at 0.76 m (137 W/m^2) sits at Novec's boiling point and takes ~4800 s, against the paper's
        95 s absorber test (the missing heat, docs/model.md). Under 5 N at 0.76 m it barely passes
        the boiling point and takes ~1900 s.
    """
    if backing not in BACKINGS:
        raise InputError("backing", backing, "must be one of " + ", ".join(BACKINGS))
    frac = float(check_range("fraction", fraction, 0.0, 1.0, strict_low=True))
    if frac >= 1.0:
        raise InputError("fraction", fraction, "must be below 1 (the steady state is reached only asymptotically)")
    Q = check_range("flux", flux, 0.0, FLUX_MAX, unit="W/m^2")
    Ta_in = resolve_ambient(design, ambient)
    F = design.ppsa_load_n if load is None else float(check_range("load", load, 0.0, unit="N"))
    shape = np.broadcast(Q, Ta_in).shape
    Q = np.broadcast_to(Q, shape).ravel()
    Ta = np.broadcast_to(Ta_in, shape).ravel()
    q_abs = absorbed_per_area(Q, design, disc_absorptance(correction))
    T_ss = steady_temperature(q_abs, Ta, design, backing)
    g_ss = contraction_at_temperature(T_ss, design, F, correction)
    g_target = frac * g_ss
    # temperature at which the contraction first reaches the target (contraction rises with T):
    # each round tries SEARCH_WAYS - 1 temperatures across the bracket at once and keeps the cell
    # where the target is crossed, so 8 rounds of 64 narrow it to 2^-48 of the range (as 48
    # bisections would, in a sixth of the calls)
    lo, hi = Ta.copy(), T_ss.copy()
    frac_j = np.arange(1, SEARCH_WAYS)[:, None] / SEARCH_WAYS
    for _ in range(SEARCH_ROUNDS):
        t = lo[None, :] + (hi - lo)[None, :] * frac_j
        below = contraction_at_temperature(t, design, F, correction) < g_target[None, :]
        j = np.sum(below, axis=0)  # tries below the target (they come first: contraction rises with T)
        new_lo = np.where(j > 0, t[np.maximum(j - 1, 0), np.arange(t.shape[1])], lo)
        hi = np.where(j < SEARCH_WAYS - 1, t[np.minimum(j, SEARCH_WAYS - 2), np.arange(t.shape[1])], hi)
        lo = new_lo
    T_end = hi
    # midpoint quadrature on [Ta, T_end]
    s = (np.arange(steps) + 0.5) / steps
    edges = np.arange(steps + 1) / steps
    Tm = Ta[None, :] + (T_end - Ta)[None, :] * s[:, None]
    Te = Ta[None, :] + (T_end - Ta)[None, :] * edges[:, None]
    net = face_area(design) * (q_abs[None, :] - heat_losses(Tm, Ta[None, :], design, backing)[0])
    dT = (T_end - Ta) / steps
    with np.errstate(divide="ignore", invalid="ignore"):  # net = 0 only where nothing contracts
        sensible = _sum_steps(pouch_heat_capacity(design) / net) * dT
        if latent:
            m = vapour_mass(Te, design, F, correction)
            lat = _sum_steps(latent_heat_unchecked(Tm) * np.diff(m, axis=0) / net)
        else:
            lat = 0.0
        t = np.where(g_ss > 1e-9, sensible + lat, np.inf)
    return as_output(t.reshape(shape))


def _sum_steps(x: Any) -> Any:
    """Sum over the quadrature's steps (axis 0) of each point, each point's steps summed as one
    contiguous row (numpy's pairwise sum), so a point's time does not depend on how many points
    share the call (numpy sums a column of a wide array in another order)."""
    x = np.broadcast_to(x, np.broadcast(x, np.empty((1, 1))).shape)
    return np.ascontiguousarray(np.moveaxis(x, 0, -1)).sum(axis=-1)
