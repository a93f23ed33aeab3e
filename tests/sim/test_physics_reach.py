"""The physics model's hit test still falls in the paper's bracket after the energy-conserving heat balance."""

import pytest

from ppsa_designer.constants import PAPER_HIT_OFFSET_MISSED, PAPER_HIT_OFFSET_REACHED
from ppsa_designer.model.design import paper_design
from ppsa_designer.sim import predict


def test_physics_success_radius_in_the_papers_bracket():
    r = predict.success_radius(paper_design())
    assert PAPER_HIT_OFFSET_REACHED < r < PAPER_HIT_OFFSET_MISSED
    assert r == pytest.approx(0.660, abs=0.002)  # the model at the paper's 42 mm chamber (0.6604 m)
