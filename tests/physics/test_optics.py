"""PET film optics, the pouch face's energy split and the paper's plate balance (physics/optics.py)."""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ppsa_designer.errors import InputError
from ppsa_designer.model.design import paper_design
from ppsa_designer.physics import optics, spectra

PAPER = paper_design()


def test_film_slab_conserves_energy_and_is_clear_in_the_near_ir():
    T, R, A = optics.film_spectral(PAPER.film_thickness_m)
    assert_allclose(T + R + A, 1.0, atol=1e-12)
    assert np.all((A >= -1e-15) & (T >= 0) & (R >= 0))
    wl = spectra.wavelength_grid()
    near = (wl > 0.5e-6) & (wl < 3e-6)
    # clear: only the two Fresnel reflections at n = 1.636 (about 11.5 % with multiple reflections)
    assert_allclose(T[near], (1 - 0.0580) / (1 + 0.0580), rtol=2e-3)
    assert np.all(np.abs(A[near]) < 1e-12)
    # opaque in the C=O band (5.8 um): nothing transmitted
    co = (wl > 5.65e-6) & (wl < 5.95e-6)
    assert np.all(T[co] < 1e-3)


def test_face_fractions_sum_to_one_and_never_exceed_the_light():
    for source, temp in (("lamp", None), ("sun", None), ("greybody", 573.15)):
        for alpha in (0.5, 0.95, 1.0):
            f = optics.face_optics(PAPER, alpha, source, temp)
            parts = [f.film, f.disc, f.reflected, f.transmitted]
            assert all(p >= 0 for p in parts)
            assert_allclose(sum(parts), 1.0, atol=1e-12)
            assert f.absorbed <= 1.0


def test_lamp_heats_the_film_over_the_whole_face_the_sun_does_not():
    lamp = optics.face_optics(PAPER, 1.0, "lamp")
    sun = optics.face_optics(PAPER, 1.0, "sun")
    hot = optics.face_optics(PAPER, 1.0, "greybody", 573.15)
    # pinned from the band table (PET_BANDS): the lamp's film share ~0.22 of the face's light, the
    # sun's under 0.01, a 300 C surface's ~0.6; a black disc over 60 % of the face (the 38 mm disc
    # on the paper's 42 x 45 mm pouch) takes the rest
    assert_allclose(lamp.film, 0.217, atol=0.005)
    assert sun.film < 0.01
    assert hot.film > 0.5
    assert_allclose(lamp.disc_fraction, np.pi * 0.038**2 / 4 / (0.042 * 0.045))
    # a perfectly black disc and this film absorb at most ~64 % of the lamp's light on the face
    assert_allclose(lamp.absorbed, 0.642, atol=0.01)


def test_band_strength_uncertainty_moves_absorption_by_a_few_per_cent(monkeypatch):
    # each band's kappa is uncertain by about x2 (optics docstring): halve and double them all
    base = optics.face_optics(PAPER, 1.0, "lamp").absorbed
    out = []
    original = optics.PET_BANDS
    for factor in (0.5, 2.0):
        bands = tuple((lo, hi, k * factor) for lo, hi, k in original)
        monkeypatch.setattr(optics, "PET_BANDS", bands)
        optics._face.cache_clear()
        out.append(optics.face_optics(PAPER, 1.0, "lamp").absorbed)
    optics._face.cache_clear()
    monkeypatch.undo()
    assert base * 0.9 < out[0] < base < out[1] < base * 1.1


def test_face_emissivity_is_kirchhoffs():
    e = optics.face_emissivity(PAPER, 0.95, 316.0)
    assert 0.85 < e < 0.95
    # the heat balance's constant emissivity (constants.POUCH_EMISSIVITY, 0.9) is within 2.5 % of the
    # spectral model's Kirchhoff value from 22 C to 100 C at the fitted absorptance
    from ppsa_designer.constants import POUCH_EMISSIVITY

    for T in (295.15, 316.0, 373.15):
        assert abs(optics.face_emissivity(PAPER, 1.0, T) / POUCH_EMISSIVITY - 1) < 0.025
    # equal to the stack's absorptance for a room-temperature black surrounding
    assert e == optics.face_optics(PAPER, 0.95, "greybody", 316.0).absorbed


def test_disc_absorptance_is_bounded():
    for bad in (0.0, -0.1, 1.01, float("nan")):
        with pytest.raises(InputError, match="absorber_absorptance"):
            optics.face_optics(PAPER, bad)


def test_disc_fraction_caps_at_one():
    wide = dataclasses.replace(PAPER, absorber_diameter_m=0.2)
    assert optics.disc_area_fraction(wide) == 1.0


def test_plate_balance_two_faces():
    # paper's law at 0.76 m: Q = 81.922 / 0.76^1.883 = 137.3 W/m^2; the plate sits at 31.9 C and
    # the irradiance on it is 2.06 Q (two faces, paint absorptance 0.95)
    q = 81.922 / 0.76**1.883
    T = optics.plate_temperature(q)
    assert_allclose(T - 273.15, 31.885, atol=0.005)
    g = optics.plate_irradiance(q)
    assert_allclose(g / q, 2.0588, atol=0.0005)
    # the one-face black estimate at that temperature gives back Q
    from ppsa_designer.physics import heat

    assert_allclose(heat.plate_flux(T, optics.PLATE_AMBIENT, form="balance", faces=1), q, rtol=1e-9)
    # two black faces would absorb exactly 2 Q; paint at 0.95 adds 1/0.95 on the radiative part only
    g_black = optics.plate_irradiance(q, absorptance=1.0, emissivity=1.0)
    assert_allclose(g_black, 2 * q, rtol=1e-9)


def test_irradiance_table_matches_direct_and_inverts():
    q = np.array([0.0, 10.0, 50.0, 161.737, 400.0, 591.0, 2000.0])
    assert_allclose(optics.irradiance_from_flux(q), optics.plate_irradiance(q), rtol=1e-5, atol=1e-9)
    assert_allclose(optics.flux_from_irradiance(optics.irradiance_from_flux(q)), q, rtol=1e-9, atol=1e-9)


def test_plate_irradiance_is_about_twice_the_papers_flux():
    # the paper's one-face estimate counts half of what a two-faced plate loses (optics docstring)
    q = np.array([50.0, 161.737, 400.0, 2000.0])
    ratio = optics.plate_irradiance(q) / q
    assert np.all((ratio > 2.05) & (ratio < 2.065))
