"""Regenerate the paper's model results (``ppsa-design reproduce``): figures and a summary.

Uses the paper's own model (model="paper": its sigmoid and a constant PPSA spacing) on the paper's
robot, plus the physics chain's contraction curve for comparison where it is shown.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ppsa_designer import constants as C
from ppsa_designer.model.design import Design, paper_design

#: Offsets of the hit-test figure [m]: the paper's reached (0.59) and missed (0.74) cases and
#: others around them.
HIT_OFFSETS = (0.30, 0.45, 0.59, 0.66, 0.74, 0.90)
#: Distances of the curvature-vs-distance table [m]: the paper's Fig. 6 spans about 0.2-1.2 m.
CURVATURE_DISTANCES = tuple(np.round(np.arange(0.20, 1.2001, 0.05), 2))


def _write_figures(folder: Path, design: Design, model: str, hits: Any, radius: float) -> None:
    """The paper's figures as this tool computes them: flux, contraction and curvature against distance
    or flux, the hit test's paths and the success circle (PNG files in ``folder``)."""
    from ppsa_designer import plots
    from ppsa_designer.model.section import paper_contraction_vs_flux
    from ppsa_designer.sim import predict
    from ppsa_designer.sim.hittest import paper_lamp, paper_target

    xs = np.linspace(0.15, 1.5, 300)
    q = predict.flux_at_distance(xs)
    plots.save(
        plots.xy_figure(
            [(xs, q, "Q = 81.922 / x^1.883 (paper Fig. 3A)")],
            xlabel="distance from lamp [m]",
            ylabel="flux [W/m^2]",
            title="Flux vs distance",
            logx=False,
        ),
        folder / "flux_vs_distance.png",
    )
    qs = np.linspace(0, 500, 501)
    series: list[plots.Series] = [(qs, paper_contraction_vs_flux(qs), "paper fit (Fig. 3D)")]
    try:
        series.append((qs, predict.contraction_at_flux(design, qs, model="physics"), "physics chain (this tool)"))
    except ImportError:  # pragma: no cover - physics chain always installed
        pass
    plots.save(
        plots.xy_figure(series, xlabel="flux [W/m^2]", ylabel="contraction [-]", title="Contraction vs flux at 5 N"),
        folder / "contraction_vs_flux.png",
    )
    dd = np.linspace(0.15, 1.3, 300)
    kk = np.asarray(predict.curvature(design, dd, model=model))
    plots.save(
        plots.xy_figure(
            [
                (dd, kk, "model (paper's fits, trapezoid pose)"),
                (
                    dd,
                    kk * C.PAPER_MEASURED_SATURATION_CURVATURE / C.PAPER_SATURATION_CURVATURE,
                    "x 1.32: the paper's measured maximum ~7 1/m",
                ),
            ],
            xlabel="distance from lamp [m]",
            ylabel="curvature [1/m]",
            title="Curvature vs distance (paper Fig. 6)",
        ),
        folder / "curvature_vs_distance.png",
    )
    res = hits["result"]
    assert res.path is not None and res.n_points is not None  # record=True keeps the paths
    paths = [res.path[i, : int(res.n_points[i])] for i in range(len(HIT_OFFSETS))]
    labels = [f"offset {o:.2f} m: {'reached' if r else 'missed'}" for o, r in zip(HIT_OFFSETS, hits["reached"])]
    plots.save(
        plots.scene_figure(
            lamps=[paper_lamp()],
            target=paper_target(),
            paths=paths,
            labels=labels,
            stars=res.actuated_end,
            title="Hit test (paper Fig. 7): the paper's robot",
        ),
        folder / "hit_test.png",
    )
    plots.save(
        plots.success_circle_figure(radius, [], [], C.PAPER_HIT_OFFSET_REACHED, C.PAPER_HIT_OFFSET_MISSED),
        folder / "success_circle.png",
    )


def reproduce(folder: Path | None) -> dict[str, Any]:
    """Compute the paper's model results; with a folder, also write the figures and summary.json."""
    from ppsa_designer.sim import predict

    design = paper_design()
    model = "paper"
    dist = np.array(CURVATURE_DISTANCES)
    curv = np.asarray(predict.curvature(design, dist, model=model))
    hits = predict.hit_test(design, np.array(HIT_OFFSETS), model=model, record=True)
    radius = predict.success_radius(design, model=model)
    summary = {
        "curvature_saturation_per_m": predict.saturation_curvature(design, model=model),
        "curvature_saturation_paper_circle_per_m": predict.saturation_curvature_paper_circle(design, model=model),
        "success_radius_m": radius,
        "hit_test": [{"offset_m": float(o), "reached": bool(r)} for o, r in zip(HIT_OFFSETS, hits["reached"])],
        "curvature_vs_distance": [{"distance_m": float(x), "curvature_per_m": float(k)} for x, k in zip(dist, curv)],
        "paper": {
            "curvature_saturation_per_m": C.PAPER_SATURATION_CURVATURE,
            "reached_offset_m": C.PAPER_HIT_OFFSET_REACHED,
            "missed_offset_m": C.PAPER_HIT_OFFSET_MISSED,
        },
    }
    if folder is None:
        return summary
    from ppsa_designer.io.jsonfmt import dumps

    _write_figures(folder, design, model, hits, radius)
    (folder / "summary.json").write_text(dumps(summary), encoding="utf-8")
    return summary


__all__ = ["CURVATURE_DISTANCES", "HIT_OFFSETS", "reproduce"]
