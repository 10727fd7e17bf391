"""Rolling hands over time: fires on the moulinet, not on still poses, waving or walking."""

from __future__ import annotations

import numpy as np
import pytest

from server.vision.classifier import load_classifier
from server.vision.movement import RollingHandsRecogniser
from server.vision.recogniser import Recogniser
from server.vision.synthetic.sequences import (
    Sequence,
    generate_sequences,
    rolling_hands,
    still,
    walk,
    wave,
)


def _fired(seq: Sequence) -> bool:
    rec = RollingHandsRecogniser()
    scores = [(t, rec.update(t, sk)) for t, sk in seq.frames]
    end = seq.frames[-1][0]
    return any(s >= 0.5 for t, s in scores if t >= end - 1.0)


def test_fires_on_rolling_hands() -> None:
    rng = np.random.default_rng(11)
    seqs = [rolling_hands(rng, 3.0) for _ in range(12)]
    assert sum(_fired(s) for s in seqs) >= 9


@pytest.mark.parametrize("maker", [still, wave, lambda r, d: walk(r, d, past=True)])
def test_does_not_fire_on_still_poses_waving_or_walking_past(maker: object) -> None:
    rng = np.random.default_rng(12)
    seqs = [maker(rng, 3.0) for _ in range(10)]  # type: ignore[operator]
    assert not any(_fired(s) for s in seqs)


def test_a_short_burst_and_nobody_in_view_score_zero() -> None:
    rec = RollingHandsRecogniser()
    seq = generate_sequences(13, 1, 0)[0]
    assert rec.update(seq.frames[0][0], seq.frames[0][1]) == 0.0
    rec.reset()
    assert all(rec.update(i / 10, None) == 0.0 for i in range(30))


def test_recogniser_labels_the_moulinet_and_still_poses() -> None:
    rec = Recogniser(load_classifier("mains-en-lair"))
    assert "rolling_hands" in rec.pose_ids
    rng = np.random.default_rng(14)
    labels = []
    for _ in range(4):
        rec.reset()
        out = [rec.update(t, sk) for t, sk in rolling_hands(rng, 3.0).frames]
        labels.append(out[-1].label)
        assert "rolling_hands" in out[-1].scores
    assert labels.count("rolling_hands") >= 3
    rec.reset()
    assert rec.update(0.0, None).label == "none"
