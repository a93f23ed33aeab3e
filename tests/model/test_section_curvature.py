"""Centreline curvature and the paper's circle through the lit-side PPSA centres (model/section.py)."""

import numpy as np
import pytest

from ppsa_designer.constants import PAPER_SATURATION_CURVATURE
from ppsa_designer.model.design import paper_design
from ppsa_designer.sim import predict


def test_saturation_curvature_within_3_percent_of_the_paper():
    # the paper's predicted saturation curvature, ~5.3 1/m; the issue allows 3 %
    k = predict.saturation_curvature(paper_design())
    assert k == pytest.approx(PAPER_SATURATION_CURVATURE, rel=0.03)
    assert k == pytest.approx(5.21, abs=0.01)  # the model at the paper's 42 mm chamber (contraction_max 0.2044)


def test_paper_circle_is_the_circle_through_the_lit_chord_midpoints():
    sm = predict.section_model(paper_design())
    g1 = sm.saturation_contraction
    d = float(sm.spacing(g1, 0.0))
    l0 = sm.pouch_length
    # build five equal symmetric trapezoids and fit the circle through their lit-side midpoints
    phi = np.arctan(l0 * g1 / (2 * d))
    chord = l0 * (1 - g1)
    pts, heading, p = [], 0.0, np.zeros(2)
    for _ in range(5):
        heading += phi
        step = chord * np.array([np.cos(heading), np.sin(heading)])
        pts.append(p + 0.5 * step)
        p = p + step
        heading += phi
    pts = np.array(pts)
    A = np.column_stack([2 * pts, np.ones(len(pts))])
    b = (pts**2).sum(axis=1)
    cx, cy, c = np.linalg.lstsq(A, b, rcond=None)[0]
    radius = np.sqrt(c + cx**2 + cy**2)
    assert sm.curvature_paper_circle(g1, 0.0) == pytest.approx(1 / radius, rel=1e-9)
    # larger than the centreline's: the lit line is on the inside of the bend
    assert predict.saturation_curvature_paper_circle(paper_design()) == pytest.approx(5.90, abs=0.01)
    assert sm.curvature_paper_circle(g1, 0.0) > sm.curvature(g1, 0.0)


def test_curvature_cli_reports_both(capsys):
    import json

    from ppsa_designer.cli import main

    assert main(["curvature", "--distance", "0.3", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["curvature_paper_circle_per_m"] > r["curvature_per_m"] > 5.0


def _sampled_designs(n, seed):
    from ppsa_designer.model.design import design_from_dict
    from ppsa_designer.solver.explore import sample_designs
    from ppsa_designer.solver.optimise import load_problem

    out = [paper_design()]
    for d in sample_designs(load_problem(None), n, seed):
        try:
            design_from_dict(d.to_dict())
        except Exception:
            continue
        out.append(d)
    return out


def test_curve_summaries_equal_the_full_tables():
    # the Monte Carlo's shortcut (95 physics points per design) gives the table's numbers exactly
    from ppsa_designer.model.section import build_section_model, curve_summaries

    designs = _sampled_designs(40, 11)
    assert len(designs) > 20
    for s, d in zip(curve_summaries(designs), designs):
        sm = build_section_model(d)
        assert s.plateau_contraction == sm.saturation_contraction
        assert s.half_max_flux == sm.half_max_flux
        assert s.saturation_curvature == sm.saturation_curvature


def test_curve_summaries_of_the_paper_model_and_a_fitted_curve():
    from ppsa_designer.model.calibration import IDENTITY
    from ppsa_designer.model.section import build_section_model, curve_summaries

    d = paper_design()
    (s,) = curve_summaries([d], IDENTITY, "paper")
    sm = build_section_model(d, IDENTITY, "paper")
    assert (s.plateau_contraction, s.half_max_flux) == (sm.saturation_contraction, sm.half_max_flux)
    # the paper's sigmoid: half its plateau at its midpoint 161.737 W/m^2, to the grid's linear interpolation
    assert s.half_max_flux == pytest.approx(161.737, abs=0.05)
