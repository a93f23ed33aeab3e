"""The progress hook's plumbing (io/progress.py): a part's fractions land on its share of the job."""

from __future__ import annotations

import pytest

from ppsa_designer.io.progress import Stages


def test_parts_map_onto_their_share_and_prefix_their_stage() -> None:
    seen: list[tuple[str, float]] = []
    job = Stages(lambda s, f: seen.append((s, f)))
    search = job.part(0.2, 0.6, "optimising: ")
    start = search.part(0.5, 1.0, "start 2 of 2, ")
    job("drawing", 0.0)
    search("start 1 of 2", 0.0)
    start("step 1", 0.5)
    job("done", 1.0)
    assert [s for s, _ in seen] == ["drawing", "optimising: start 1 of 2", "optimising: start 2 of 2, step 1", "done"]
    assert [f for _, f in seen] == pytest.approx([0.0, 0.2, 0.2 + 0.4 * 0.75, 1.0])


def test_fractions_are_clipped_to_the_share() -> None:
    seen: list[float] = []
    part = Stages(lambda s, f: seen.append(f)).part(0.5, 0.75)
    part("before", -1.0)
    part("after", 2.0)
    assert seen == [0.5, 0.75]


def test_no_hook_does_nothing_and_is_false() -> None:
    none = Stages.of(None)
    assert not none and not none.part(0.0, 0.5)
    none("anything", 0.5)  # no hook, no call, no error
    hooked = Stages.of(lambda s, f: None)
    assert hooked and Stages.of(hooked) is hooked


def test_a_raising_hook_propagates() -> None:
    def stop(stage: str, fraction: float) -> None:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        Stages(stop).part(0.1, 0.2)("x", 0.5)
