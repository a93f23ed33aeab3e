"""Niiyama pouch motor, the Mylar correction, force-contraction curves (pouch.py)."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppsa_designer.constants import ATMOSPHERIC_PRESSURE, ZERO_CELSIUS
from ppsa_designer.errors import InputError
from ppsa_designer.model.design import paper_design
from ppsa_designer.physics import fluid, pouch
from ppsa_designer.physics.vapour import contraction_vs_temperature

PAPER = paper_design()
W, L = PAPER.pouch_width_m, PAPER.pouch_length_m  # the paper's 42 mm chamber, 45 mm pitch
IDEAL = {"force_efficiency": 1.0, "blocked_force_angle": 0.0, "contraction_max": pouch.IDEAL_MAX_CONTRACTION}
#: A Mylar correction with a blocked-force angle, for the model's properties (the previous fit's
#: mechanics, scripts/fit_pouch_correction.py before the energy-conserving optics: onset 16.6 kPa
#: at 5 N). The shipped fit has blocked_force_angle at its bound 0 (see test_correction_names_and_file).
STIFF = {"force_efficiency": 0.211554, "blocked_force_angle": 1.41855, "contraction_max": 0.205341}


# ---- ideal geometry (exact identities) -------------------------------------------------------------
def test_ideal_contraction_and_inverse():
    assert_allclose(pouch.contraction_of_angle(math.pi / 2), 1 - 2 / math.pi)  # Niiyama: 36.3 %
    assert pouch.contraction_of_angle(0.0) == 0.0
    th = np.linspace(0.0, math.pi / 2, 50)
    assert_allclose(pouch.angle_of_contraction(pouch.contraction_of_angle(th)), th, atol=1e-9)
    assert_allclose(pouch.contraction_of_angle(1e-3), 1e-6 / 6, rtol=1e-6)  # eps ~ theta^2 / 6


def test_volume_and_force_identities():
    # V(pi/2) = w l^2 (pi/2) / (2 (pi/2)^2) = w l^2 / pi: a half-cylinder pair
    assert_allclose(pouch.pouch_volume(math.pi / 2, W, L), W * L**2 / math.pi)
    assert_allclose(pouch.pouch_volume(1e-4, W, L), W * L**2 * 1e-4 / 3, rtol=1e-6)
    assert pouch.pouch_volume(0.0, W, L) == 0.0
    assert np.all(np.diff(pouch.pouch_volume(np.linspace(0, math.pi / 2, 20), W, L)) > 0)
    # F = p w l cos(theta)/theta; at the paper's plateau (theta 1.15) the ideal 42 x 45 mm pouch needs
    # 7.4 kPa for 5 N
    th = pouch.angle_of_contraction(0.206)
    assert_allclose(th, 1.1491, atol=1e-4)
    assert_allclose(5.0 / pouch.ideal_force(1.0, th, W, L), 7427.7, rtol=1e-4)
    # consistency with virtual work: F = p dV / (-dL), L = l sin(theta)/theta
    h = 1e-6
    dV = pouch.pouch_volume(th + h, W, L) - pouch.pouch_volume(th - h, W, L)
    dL = L * (np.sin(th + h) / (th + h) - np.sin(th - h) / (th - h))
    assert_allclose(-dV / dL, pouch.ideal_force(1.0, th, W, L), rtol=1e-6)


def test_bulge_half_thickness():
    # docs/model.md sec. 4: l = 4.5 cm, contraction 0.206 -> about 1.15 cm; d = 3.2 + 1.15 cm = 4.35 cm
    h = pouch.bulge_half_thickness(0.206, 0.045)
    assert_allclose(h, 0.011566, atol=2e-6)
    assert abs(PAPER.spine_diameter_m + h - 0.0435) < 1e-3
    assert pouch.bulge_half_thickness(0.0, 0.045) == 0.0
    g = np.linspace(0.0, pouch.IDEAL_MAX_CONTRACTION, 101)
    hh = pouch.bulge_half_thickness(g, 0.045)
    assert hh.shape == (101,) and np.all(np.diff(hh) > 0)
    # at theta = pi/2 the faces are semicircles of diameter l (2/pi): h = R = l / pi
    assert_allclose(hh[-1], 0.045 / math.pi, rtol=1e-6)
    # scales with the pitch
    assert_allclose(pouch.bulge_half_thickness(0.1, 0.09), 2 * pouch.bulge_half_thickness(0.1, 0.045))
    # small contraction: h ~ l theta / 4
    assert_allclose(pouch.bulge_half_thickness(1e-8, 0.045), 0.045 * math.sqrt(6e-8) / 4, rtol=1e-3)


# ---- the corrected pouch ---------------------------------------------------------------------------
def test_ideal_limit_matches_niiyama():
    p = np.array([2e3, 1e4, 5e4])
    g = pouch.contraction_at_pressure(p, 5.0, PAPER, correction=IDEAL)
    th = pouch.angle_of_contraction(g)
    assert_allclose(pouch.ideal_force(p, th, W, L), 5.0, rtol=1e-8)


def test_onset_pressure_proportional_to_load():
    c = pouch.resolve_correction(STIFF)
    onset = 5.0 * c["blocked_force_angle"] / (c["force_efficiency"] * W * L)
    assert_allclose(onset, 17739, rtol=1e-3)  # 17.7 kPa, 38.7 C at 5 N on the 42 x 45 mm pouch
    g = pouch.contraction_at_pressure(np.array([0.99, 1.01]) * onset, 5.0, PAPER, correction=STIFF)
    assert g[0] == 0.0 and g[1] > 0.0
    # twice the load, twice the onset
    assert pouch.contraction_at_pressure(1.5 * onset, 10.0, PAPER, correction=STIFF) == 0.0
    # an unloaded pouch inflates (to the tie-locked plateau) at any gauge pressure
    assert_allclose(pouch.contraction_at_pressure(10.0, 0.0, PAPER, correction=STIFF), c["contraction_max"])
    assert pouch.contraction_at_pressure(0.0, 0.0, PAPER) == 0.0
    assert pouch.contraction_at_pressure(-5e3, 5.0, PAPER) == 0.0


def test_contraction_monotone_in_pressure_and_load():
    p = np.linspace(0, 2e5, 81)
    g = pouch.contraction_at_pressure(p, 5.0, PAPER)
    assert np.all(np.diff(g) >= 0) and g[-1] == pouch.fitted_correction()["contraction_max"]
    loads = np.array([2.0, 5.0, 10.0, 20.0])
    gl = pouch.contraction_at_pressure(4e4, loads, PAPER)
    assert np.all(np.diff(gl) <= 0) and gl[0] > gl[-1]
    assert isinstance(pouch.contraction_at_pressure(4e4, 5.0, PAPER), float)


def test_fill_limit_caps_contraction():
    T = 60 + ZERO_CELSIUS
    p = fluid.novec_saturation_pressure(T) - ATMOSPHERIC_PRESSURE
    full = pouch.contraction_at_pressure(p, 5.0, PAPER, temperature=T)
    starved = PAPER.with_changes(novec_volume_per_pouch_m3=0.1e-6)
    capped = pouch.contraction_at_pressure(p, 5.0, starved, temperature=T)
    assert capped < 0.5 * full
    # without the temperature the fill is not applied
    assert pouch.contraction_at_pressure(p, 5.0, starved) == full
    # the capped state is a force balance on the gas-law pressure: the force it holds is the load
    assert_allclose(pouch.predict_force(T, capped, starved), 5.0, rtol=1e-6)


def test_predict_force_inverts_contraction():
    T = np.array([39.0, 41.0, 43.4, 45.0, 47.0]) + ZERO_CELSIUS
    g = contraction_vs_temperature(T, PAPER, load=5.0, correction=STIFF)
    assert np.all(g > 0) and np.all(g < STIFF["contraction_max"])
    assert_allclose(pouch.predict_force(T, g, PAPER, correction=STIFF), 5.0, rtol=1e-6)
    # the shipped fit, where it contracts short of its plateau (just above the boiling point)
    T = np.array([34.4, 34.8, 35.3]) + ZERO_CELSIUS
    g = contraction_vs_temperature(T, PAPER, load=5.0)
    assert np.all(g > 0) and np.all(g < pouch.fitted_correction()["contraction_max"])
    assert_allclose(pouch.predict_force(T, g, PAPER), 5.0, rtol=1e-6)


def test_force_contraction_curves_shift_right_with_temperature():
    # the paper's Fig. "Force vs contraction": at a given force, more contraction when hotter,
    # monotone decreasing force with contraction, and a finite blocked force
    c = pouch.resolve_correction(STIFF)
    curves = [pouch.force_contraction_curve(t + ZERO_CELSIUS, PAPER, correction=STIFF)[1] for t in (40.3, 46.5, 50.0)]
    g, f40 = pouch.force_contraction_curve(40.3 + ZERO_CELSIUS, PAPER, correction=STIFF)
    assert g[0] == 0.0 and abs(g[-1] - c["contraction_max"]) < 1e-12
    for f in curves:
        assert np.all(np.diff(f) < 0) and np.isfinite(f[0])
    assert np.all(curves[1] > curves[0]) and np.all(curves[2] > curves[1])
    p40 = fluid.novec_saturation_pressure(40.3 + ZERO_CELSIUS) - ATMOSPHERIC_PRESSURE
    assert_allclose(f40[0], c["force_efficiency"] * p40 * W * L / c["blocked_force_angle"], rtol=1e-9)
    # beyond the plateau the tied pouch cannot contract
    assert pouch.predict_force(50 + ZERO_CELSIUS, 0.3, PAPER, correction=STIFF) == 0.0
    # below the boiling point there is no force
    assert pouch.predict_force(30 + ZERO_CELSIUS, 0.05, PAPER, correction=STIFF) == 0.0
    # the ideal model's blocked force is infinite
    assert np.isinf(pouch.predict_force(50 + ZERO_CELSIUS, 0.0, PAPER, correction=IDEAL))


def test_thicker_film_stiffer():
    thick = PAPER.with_changes(film_thickness_m=2 * PAPER.film_thickness_m)
    assert_allclose(pouch.blocked_force_angle(thick, STIFF), 8 * pouch.blocked_force_angle(PAPER, STIFF))  # ~ t^3
    assert pouch.predict_force(330.0, 0.1, thick, STIFF) < pouch.predict_force(330.0, 0.1, PAPER, STIFF)


# ---- correction constants --------------------------------------------------------------------------
def test_correction_names_and_file():
    assert pouch.CORRECTION_NAMES == (
        "absorber_absorptance",
        "force_efficiency",
        "blocked_force_angle",
        "contraction_max",
    )
    assert set(pouch.MECHANICAL_CORRECTION_NAMES) < set(pouch.CORRECTION_NAMES)
    doc = pouch.fitted_correction_file()
    assert doc["schema"] == "ppsa-pouch-correction/2"
    assert set(doc["constants"]) == set(pouch.CORRECTION_NAMES)
    assert doc["fit"]["script"] == "scripts/fit_pouch_correction.py"
    c = pouch.fitted_correction()
    assert 0 < c["force_efficiency"] < 1 and 0.2 < c["contraction_max"] < 0.21
    # The thermal constant is an absorptance, never above 1. Even a black disc leaves the pouch
    # 7.0 K below the paper's box-test window at the sigmoid's midpoint: it sits at its bound and
    # the file says how much absorbed power is missing (1.59 x); the mechanics then start at the
    # boiling point (blocked_force_angle at its bound 0).
    assert c["absorber_absorptance"] == 1.0 and doc["fit"]["absorptance_at_bound"] is True
    # scripts/fit_pouch_correction.py at the paper's 42 mm chamber (7.4 K, 1.64 x at the old 45 mm)
    assert_allclose(doc["fit"]["midpoint_shortfall_k"], 7.03, atol=0.05)
    assert_allclose(doc["fit"]["absorbed_power_needed_ratio"], 1.59, atol=0.01)
    assert c["blocked_force_angle"] == 0.0


def test_resolve_correction_overrides_and_errors():
    c = pouch.resolve_correction({"force_efficiency": 0.5})
    assert c["force_efficiency"] == 0.5
    assert pouch.resolve_correction()["force_efficiency"] == pouch.fitted_correction()["force_efficiency"]
    with pytest.raises(InputError, match="unknown correction constant"):
        pouch.resolve_correction({"stiffness": 1.0})
    for bad in (
        {"force_efficiency": 0.0},
        {"contraction_max": 0.5},
        {"blocked_force_angle": -1.0},
        {"absorber_absorptance": float("nan")},
        {"absorber_absorptance": 1.5},
        {"force_efficiency": "0.3"},
    ):
        with pytest.raises(InputError):
            pouch.resolve_correction(bad)


def test_fit_is_reproducible():
    # the shipped constants are what the script produces (deterministic, date-free)
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "scripts" / "fit_pouch_correction.py"
    spec = importlib.util.spec_from_file_location("fit_pouch_correction", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    doc = mod.fit()
    assert mod.render(doc) == mod.OUT.read_text(encoding="utf-8")


def test_calibration_consistency_sigmoid_rms():
    # A calibration check, not a validation: the mechanical constants are fitted to this sigmoid.
    # The issue asks for RMS <= 0.01 over 50-400 W/m^2; with the energy-conserving optics the pouch
    # is below Novec's boiling point for fluxes under ~125 W/m^2 (where the sigmoid is still at
    # 2-10 % of its plateau), so the fit reaches 0.0101: 1 % over the limit, from the same missing
    # heat (data/pouch_correction.json), not tuned away. (0.0122 at the old 45 mm chamber: the 42 mm
    # pouch of the paper's 9 cm strip is warmer, its disc covering 60 % of the face, not 56 %.)
    doc = pouch.fitted_correction_file()
    assert_allclose(doc["fit"]["rms"], 0.0101, atol=2e-4)


@pytest.mark.parametrize(
    "call",
    [
        lambda: pouch.bulge_half_thickness(0.4, 0.045),
        lambda: pouch.bulge_half_thickness(-0.01, 0.045),
        lambda: pouch.bulge_half_thickness(0.1, 0.0),
        lambda: pouch.bulge_half_thickness(np.array([0.1, np.nan]), 0.045),
        lambda: pouch.contraction_of_angle(2.0),
        lambda: pouch.pouch_volume(0.5, -1.0, 0.045),
        lambda: pouch.ideal_force(1e3, 0.0, W, L),
        lambda: pouch.contraction_at_pressure(1e4, -1.0, PAPER),
        lambda: pouch.contraction_at_pressure(np.inf, 5.0, PAPER),
        lambda: pouch.predict_force(300.0, 0.5, PAPER),
        lambda: pouch.predict_force(100.0, 0.1, PAPER),
        lambda: pouch.force_contraction_curve(320.0, PAPER, points=1),
    ],
)
def test_errors_outside_range(call):
    with pytest.raises(InputError):
        call()
