"""Free convection, the paper's flux plate, the pouch heat balance and its response time (heat.py)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppsa_designer.constants import (
    PAPER_FLUX_FIT,
    PAPER_FULL_TURN_TIME,
    PAPER_SINGLE_POUCH_RESPONSE,
    STEFAN_BOLTZMANN,
    ZERO_CELSIUS,
)
from ppsa_designer.errors import InputError
from ppsa_designer.model.design import paper_design
from ppsa_designer.physics import heat, pouch, transient

PAPER = paper_design()
TA = PAPER.ambient_temperature_k  # 22 C


def paper_flux(x):
    """The paper's lamp law Q = 81.922 / x^1.883 [W/m^2] at distance x [m]."""
    return PAPER_FLUX_FIT["c1"] / x ** PAPER_FLUX_FIT["c2"]


# ---- air and correlations ---------------------------------------------------------------------
def test_air_properties_match_lemmon_jacobsen():
    import chemicals.thermal_conductivity as chem_k
    import chemicals.viscosity as chem_mu

    T = np.linspace(270.0, 400.0, 27)
    rho_molar = 101325.0 / (8.314462618 * T)
    mu = np.array([chem_mu.mu_air_lemmon(t, r) for t, r in zip(T, rho_molar)])
    k = np.array([chem_k.k_air_lemmon(t, r) for t, r in zip(T, rho_molar)])
    _, mu_ours, k_ours, pr = heat.air_properties(T)
    assert_allclose(mu_ours, mu, rtol=5e-3)  # constants.AIR_SUTHERLAND_VISCOSITY: within 0.5 %
    assert_allclose(k_ours, k, rtol=5e-3)  # constants.AIR_CONDUCTIVITY_EXPONENT: within 0.5 %
    # Lemmon-Jacobsen: air at 300 K, mu 1.854e-5 Pa s, k 0.02639 W/m/K, Pr 0.707
    rho, mu300, k300, pr300 = heat.air_properties(300.0)
    assert_allclose([mu300, k300, pr300], [1.854e-5, 0.02639, 0.707], rtol=1e-9)
    assert_allclose(rho, 1.1763, rtol=1e-3)  # ideal gas at 1 atm


def test_churchill_chu_equals_ht():
    import ht.conv_free_immersed as conv

    Pr = np.array([0.69, 0.7, 0.707, 0.72])
    Gr = np.array([1e2, 3.05e6, 2.63e9, 1e12])
    for p in Pr:
        for g in Gr:
            assert_allclose(heat.nu_vertical_plate_churchill(p, g), conv.Nu_vertical_plate_Churchill(p, g), rtol=1e-12)
    assert_allclose(heat.nu_vertical_plate_churchill(0.707, 3.05e6), 20.35, atol=0.005)  # ht's value
    # Bergman Ex. 9.2 via ht
    assert_allclose(heat.nu_vertical_plate_churchill(0.69, 2.63e9), 147.16185223770603, rtol=1e-12)


def test_churchill_chu_laminar_is_bergman_9_27_the_papers_citation():
    # Bergman Eq. 9.27: Nu = 0.68 + 0.670 Ra^(1/4) / (1 + (0.492/Pr)^(9/16))^(4/9), Ra <= 1e9
    Pr, Ra = 0.707, 1e5
    expected = 0.68 + 0.670 * Ra**0.25 / (1 + (0.492 / Pr) ** (9 / 16)) ** (4 / 9)
    assert_allclose(heat.nu_vertical_plate_laminar(Pr, Ra / Pr), expected, rtol=1e-12)
    assert_allclose(expected, 9.8204, atol=1e-4)
    # the plate and pouch use it in the laminar range, Eq. 9.26 beyond
    assert heat.nu_vertical_plate(Pr, Ra / Pr) == heat.nu_vertical_plate_laminar(Pr, Ra / Pr)
    assert heat.nu_vertical_plate(Pr, 1e10 / Pr) == heat.nu_vertical_plate_churchill(Pr, 1e10 / Pr)
    # the two forms differ by 6-7 % at a pouch's Ra (1e4-1e5)
    assert 1.05 < heat.nu_vertical_plate_laminar(Pr, 1e4 / Pr) / heat.nu_vertical_plate_churchill(Pr, 1e4 / Pr) < 1.08


def test_thess_enclosure_equals_ht():
    import ht.conv_free_enclosed as enc

    for Gr in (2e4, 1e5, 1e6, 1e7, 1e8):
        assert_allclose(
            heat.nu_enclosure_thess(0.707, Gr), enc.Nu_Nusselt_vertical_Thess(0.707, Gr, H=1.0, L=1.0), rtol=1e-12
        )
    assert heat.nu_enclosure_thess(0.707, 1.0) == 1.0  # conduction floor below the correlation's range


def test_h_vertical_plate_scalar_array_and_value():
    h = heat.h_vertical_plate(316.55, TA, 0.045)
    assert isinstance(h, float)
    assert_allclose(h, 6.5873, atol=1e-3)  # a 4.5 cm face at 43.4 C in a 22 C room (Eq. 9.27)
    arr = heat.h_vertical_plate(np.array([300.0, 320.0, 340.0]), TA, 0.045)
    assert arr.shape == (3,) and np.all(np.diff(arr) > 0)
    # a cooled plate gets the same correlation
    assert heat.h_vertical_plate(TA - 10, TA, 0.045) > 0
    # taller plates have a lower mean coefficient in laminar flow
    assert heat.h_vertical_plate(320.0, TA, 0.1) < heat.h_vertical_plate(320.0, TA, 0.016)


# ---- the paper's flux plate ------------------------------------------------------------------------
def test_plate_flux_balance_vs_printed_form():
    # plate temperatures that the balance (black, one face, Churchill-Chu for the 1.6 cm plate)
    # maps onto the paper's flux range 50-400 W/m^2 and its sigmoid midpoint
    T = np.array([26.035286, 33.405846, 46.910026]) + ZERO_CELSIUS
    balance = heat.plate_flux(T, TA)
    assert_allclose(balance, [50.0, 161.737, 400.0], atol=0.01)
    printed = heat.plate_flux(T, TA, form="paper")
    # the printed form Q = sigma T^4 - h (T - T_amb) counts the plate's whole emission (~430 W/m^2
    # at room temperature) and subtracts convection, so it falls as the plate warms: 380 W/m^2 above
    # the balance at 50 W/m^2, 27 W/m^2 below it at 400 W/m^2
    printed_now = heat.plate_flux(T, TA, form="paper")
    assert_allclose(printed, printed_now)
    assert np.all(printed[:2] - balance[:2] > 200) and printed[2] < balance[2] + 10
    assert np.all(np.diff(printed) < 0)
    # at ambient the balance is zero, the printed form sigma T^4
    assert_allclose(heat.plate_flux(TA, TA), 0.0, atol=1e-12)
    assert_allclose(heat.plate_flux(TA, TA, form="paper"), STEFAN_BOLTZMANN * TA**4)


def test_plate_flux_options():
    T = 310.0
    one = heat.plate_flux(T, TA)
    assert_allclose(heat.plate_flux(T, TA, faces=2), 2 * one)
    h = heat.h_vertical_plate(T, TA, 0.016)
    assert_allclose(heat.plate_flux(T, TA, h=h), one)
    # the paper's h range 2-25 W/m^2/K brackets the estimate (its error bars)
    lo, hi = heat.plate_flux(T, TA, h=2.0), heat.plate_flux(T, TA, h=25.0)
    assert lo < one < hi
    # a grey plate emits less, so the same temperature means less absorbed flux
    assert heat.plate_flux(T, TA, emissivity=0.9) < one


@pytest.mark.parametrize(
    "kwargs",
    [{"form": "printed"}, {"faces": 3}, {"emissivity": 0.0}, {"emissivity": 1.2}, {"plate_length": 0.0}, {"h": -1.0}],
)
def test_plate_flux_errors(kwargs):
    with pytest.raises(InputError):
        heat.plate_flux(310.0, TA, **kwargs)


# ---- pouch heat balance ----------------------------------------------------------------------------
def test_back_conductance_paper_design():
    U = heat.back_conductance(np.array([305.0, 316.55, 330.0]), PAPER)
    # derived series path (module docstring): ~3 W/m^2/K, a quarter of the front face's losses
    assert_allclose(U, [2.8762, 3.3455, 3.6738], atol=1e-3)  # the paper's 42 mm chamber
    front = heat.h_vertical_plate(316.55, TA, PAPER.pouch_width_m) + 4 * 0.9 * STEFAN_BOLTZMANN * 316.55**3
    assert U[1] < 0.35 * front
    # a thicker LDPE wall can only insulate more
    assert heat.back_conductance(316.55, PAPER.with_changes(spine_wall_m=5e-4)) < U[1]


def test_steady_temperature_pinned_and_monotone():
    Q = np.array([0.0, 50.0, 161.737, 250.0, 400.0])
    T = heat.pouch_steady_temperature(Q, PAPER) - ZERO_CELSIUS
    # The energy-conserving optics (a black disc, absorber_absorptance at its bound 1) leave the
    # pouch at 36.4 C at the sigmoid midpoint, 7.0 K below the centre of the paper's 40.3-46.5 C
    # box-test window (data/pouch_correction.json: the missing heat, not tuned in); 42.9 C at the
    # paper's 250 W/m^2 plateau, where the box test says the pouch is saturated (>= 46.5-50 C).
    # Pinned at the paper's 42 mm chamber (the disc covers 60 % of its face).
    assert_allclose(T, [22.0, 27.159, 36.373, 42.882, 53.088], atol=2e-3)
    assert isinstance(heat.pouch_steady_temperature(100.0, PAPER), float)
    # the balance holds
    Tk = T + ZERO_CELSIUS
    assert_allclose(heat.pouch_heat_loss(Tk, PAPER), heat.absorbed_flux(Q, PAPER), rtol=1e-6, atol=1e-6)
    # insulating the back makes the pouch hotter
    assert heat.pouch_steady_temperature(161.737, PAPER, backing="insulated") > Tk[2] + 3
    # ambient broadcasts against flux
    T2 = heat.pouch_steady_temperature(np.array([100.0, 100.0]), PAPER, ambient_temperature=np.array([290.0, 300.0]))
    assert T2[1] > T2[0]


def test_absorptance_override_and_energy_bound():
    half = heat.pouch_steady_temperature(161.737, PAPER, correction={"absorber_absorptance": 0.5})
    assert half < heat.pouch_steady_temperature(161.737, PAPER)
    # never more than falls on the face: the plate's irradiance (2.06 Q) times at most 1; the disc
    # covers 60 % of the paper's 42 x 45 mm face (tests/physics/test_optics.py)
    from ppsa_designer.physics import optics

    Q = np.array([50.0, 161.737, 591.0])
    assert np.all(heat.absorbed_flux(Q, PAPER) <= optics.irradiance_from_flux(Q))
    assert_allclose(heat.absorbed_flux(161.737, PAPER) / optics.irradiance_from_flux(161.737), 0.642, atol=0.01)


def test_heat_capacity_paper_pouch():
    C = transient.pouch_heat_capacity(PAPER)
    assert_allclose(C, 3.2689, atol=1e-3)  # two 42 x 45 mm Mylar layers 0.31, absorber disc 0.23, 1.5 mL Novec 2.73 J/K
    liquid = 1.5e-6 * 1400.0 * 1300.0
    assert 0.8 < liquid / C < 0.85


def test_temperature_rate_signs():
    Q = paper_flux(0.35)
    Tss = heat.pouch_steady_temperature(Q, PAPER)
    rate = transient.pouch_temperature_rate(np.array([TA, Tss - 5, Tss, Tss + 5]), Q, PAPER, None)
    assert rate[0] > 0 and rate[1] > 0 and rate[3] < 0
    assert abs(rate[2]) < 1e-6
    assert isinstance(transient.pouch_temperature_rate(300.0, Q, PAPER, TA), float)
    # at ambient the whole absorbed power heats the sensible capacity
    face = PAPER.pouch_width_m * PAPER.pouch_length_m
    assert_allclose(rate[0], heat.absorbed_flux(Q, PAPER) * face / transient.pouch_heat_capacity(PAPER), rtol=1e-9)
    # while the pouch inflates, the latent heat of its vapour slows the rise
    T_inflating = 320.0
    assert transient.pouch_temperature_rate(T_inflating, Q, PAPER, None) < transient.pouch_temperature_rate(
        T_inflating, Q, PAPER, None, latent=False
    )


def test_response_time_full_turn_within_35_percent_of_the_paper():
    # Full turn of the robot at ~0.35 m (591 W/m^2): the paper says ~90 s; the model's pouches on
    # the spine under 5 N reach 90 % of their steady contraction in 70.7 s (0.79 x the paper; the
    # issue asks for within 35 %). Pinned at the paper's 42 mm chamber.
    t_turn = transient.response_time(paper_flux(0.35), PAPER)
    assert_allclose(t_turn, 70.75, atol=0.1)
    assert abs(t_turn / PAPER_FULL_TURN_TIME - 1.0) < 0.35


def test_response_time_single_pouch_misses_the_paper_by_the_missing_heat():
    # Absorber test (config. A): a single unloaded 7.0 x 3.7 cm pouch on a polystyrene block at
    # 0.76 m (137 W/m^2) fully inflated in 95 s. With the energy-conserving optics the pouch sits
    # at Novec's boiling point there (34.1-34.2 C), so it barely inflates: thousands of seconds.
    # This is the same missing heat as at the sigmoid's midpoint (1.6 x the absorbed power,
    # data/pouch_correction.json), not a fitted number: the test pins the miss, not a match.
    single = PAPER.with_changes(pouch_length_m=0.070, pouch_width_m=0.037, absorber_diameter_m=0.037)
    t_single = transient.response_time(paper_flux(0.76), single, load=0.0, backing="insulated")
    assert t_single / PAPER_SINGLE_POUCH_RESPONSE > 10
    assert_allclose(t_single, 4800.0, rtol=0.01)
    # even with the absorbed power the box-test window needs (x 1.59 at the paper's 42 mm chamber) the
    # same pouch, filled like the paper's PPSA (1.5 mL; the test's "equal volumes" are not given),
    # takes 337 s, 3.5 x the paper's
    need = pouch.fitted_correction_file()["fit"]["absorbed_power_needed_ratio"]
    assert_allclose(need, 1.59, atol=0.005)
    t_more = transient.response_time(need * paper_flux(0.76), single, load=0.0, backing="insulated")
    assert_allclose(t_more, 336.7, atol=0.5)
    # on the spine under 5 N at 0.76 m the paper's pouch sits at 34.5 C, just above the 34.2 C at which
    # Novec lifts the load, and takes 1919 s, 20 x the paper's single pouch
    assert_allclose(transient.response_time(paper_flux(0.76), PAPER), 1919.2, rtol=0.01)


def test_response_time_properties():
    Q = np.array([0.0, 100.0, 300.0, 600.0])
    t = transient.response_time(Q, PAPER)
    assert t.shape == (4,)
    assert np.isinf(t[0]) and np.isinf(t[1])  # never contracts at 100 W/m^2 under 5 N
    assert t[2] > t[3] > 0  # more light, faster
    # latent heat counts: without it the response is faster
    assert transient.response_time(600.0, PAPER, latent=False) < t[3]
    # half way is reached sooner than 90 %
    assert transient.response_time(600.0, PAPER, fraction=0.5) < t[3]
    # the quadrature has converged
    assert_allclose(transient.response_time(600.0, PAPER, steps=1024), t[3], rtol=5e-3)


@pytest.mark.parametrize(
    "call",
    [
        lambda: heat.pouch_steady_temperature(-1.0, PAPER),
        lambda: heat.pouch_steady_temperature(np.nan, PAPER),
        lambda: heat.pouch_steady_temperature(1e6, PAPER),
        lambda: heat.pouch_steady_temperature(100.0, PAPER, ambient_temperature=400.0),
        lambda: heat.pouch_steady_temperature(100.0, PAPER, backing="foam"),
        lambda: heat.pouch_steady_temperature(100.0, PAPER, correction={"absorber_absorptance": -1.0}),
        lambda: heat.pouch_steady_temperature(100.0, PAPER, correction={"absorber_absorptance": 1.2}),
        lambda: heat.pouch_steady_temperature(100.0, PAPER, correction={"albedo": 0.5}),
        lambda: heat.h_vertical_plate(300.0, TA, 0.0),
        lambda: heat.h_vertical_plate(-5.0, TA, 0.1),
        lambda: transient.response_time(300.0, PAPER, fraction=1.0),
        lambda: transient.response_time(300.0, PAPER, fraction=0.0),
        lambda: transient.response_time(300.0, PAPER, load=-1.0),
        lambda: transient.pouch_temperature_rate(2000.0, 300.0, PAPER, None),
    ],
)
def test_errors_outside_range(call):
    with pytest.raises(InputError):
        call()


def test_response_times_of_many_designs_in_one_call_are_each_designs_own():
    # transient.response_time with DesignColumns (one flux per design) gives each design's own
    # time bit for bit: what explore's shared call and the cached predictions rely on
    from ppsa_designer.model.design import DesignColumns
    from ppsa_designer.physics.transient import response_time

    base = paper_design()
    designs = [
        base,
        base.with_changes(film_thickness_m=98.6e-6, pouch_width_m=0.0359, absorber_diameter_m=0.0208),
        base.with_changes(novec_volume_per_pouch_m3=0.3e-6),
        base.with_changes(spine_diameter_m=0.05, pouch_length_m=0.058, ambient_temperature_k=299.0),
    ]
    q = np.array([591.0, 300.0, 1200.0, 150.0])
    together = response_time(q, DesignColumns(designs, column=False))
    alone = [float(response_time(qi, d)) for qi, d in zip(q, designs)]
    assert together.tolist() == alone
    assert len(set(alone)) == 4
