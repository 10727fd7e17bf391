"""A pose is its definition: the library's words, the generator's test and what is recognised.

Every pose of rhymes/poses.yaml has a definition; every static one the generator it names
(server/vision/synthetic/generators.py: its drawing and its definition as a test); the test
draws the boundary a therapist would (a Y is hands up, a T is not); and the shipped
classifier recognises the variants the definition allows (leaning, twisting, arms end-on to
the camera).
"""

from __future__ import annotations

import numpy as np
import pytest

from server.library.loading import load_library
from server.library.poses import POSES_FILE
from server.paths import RHYMES_DIR
from server.vision.recognition.classifier import PoseClassifier, load_classifier
from server.vision.recognition.moves import all_movements
from server.vision.synthetic import SyntheticConfig, generate_pose
from server.vision.synthetic.body import LEFT, RIGHT, Body, Head, ViewRange, head_points
from server.vision.synthetic.check import generator_errors
from server.vision.synthetic.generators import DEFINITIONS, POSE_SPECS, satisfied
from server.vision.synthetic.kinematics import assemble, direction, free_arm, frontal_up
from server.vision.synthetic.sequences import generate_sequences

LIBRARY = load_library(RHYMES_DIR)
STATIC = sorted(p.id for p in LIBRARY.poses.values() if p.kind == "static")
MOVEMENT = sorted(p.id for p in LIBRARY.poses.values() if p.kind == "movement")
ADULT = Body(
    height=1.70,
    age=1.0,
    shoulder_width=0.34,
    upper_arm=0.286,
    forearm=0.255,
    neck_to_nose=0.20,
    head_width=0.153,
    head_height=0.221,
    torso=0.527,
    hip_width=0.238,
    thigh=0.416,
    shin=0.408,
)


@pytest.fixture(scope="module")
def shipped() -> PoseClassifier:
    return load_classifier("mains-en-lair")


def test_every_library_pose_has_a_definition_a_generator_and_a_recogniser(
    shipped: PoseClassifier,
) -> None:
    assert LIBRARY.errors == []
    assert generator_errors(RHYMES_DIR / POSES_FILE, LIBRARY.poses) == []
    assert all(len(pose.definition) >= 10 for pose in LIBRARY.poses.values())
    assert sorted(POSE_SPECS) == STATIC
    assert sorted(DEFINITIONS) == STATIC
    assert all(POSE_SPECS[p].pose_id == p for p in STATIC)
    assert sorted(shipped.pose_ids) == STATIC
    assert sorted(m.pose_id for m in all_movements()) == MOVEMENT
    kinds = {seq.label for seq in generate_sequences(0, 1, 0)}
    assert kinds == set(MOVEMENT)


def _joints(arms: dict[int, tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    shoulders = {side: ADULT.shoulder(side) for side in (RIGHT, LEFT)}
    return assemble(ADULT, Head(), arms, shoulders)


def _both(upper: tuple[float, float], fore: tuple[float, float]) -> np.ndarray:
    """Both arms by (elevation, azimuth) of the upper arm and the forearm (degrees)."""
    lengths = (ADULT.upper_arm, ADULT.forearm)
    return _joints(
        {
            side: free_arm(
                ADULT.shoulder(side), direction(side, *upper), direction(side, *fore), lengths
            )
            for side in (RIGHT, LEFT)
        }
    )


def _up(out_deg: float) -> np.ndarray:
    lengths = (ADULT.upper_arm, ADULT.forearm)
    return _joints(
        {
            side: free_arm(
                ADULT.shoulder(side),
                frontal_up(side, out_deg, 5),
                frontal_up(side, out_deg, 5),
                lengths,
            )
            for side in (RIGHT, LEFT)
        }
    )


@pytest.mark.parametrize(
    ("name", "joints", "expected"),
    [
        ("straight up", _up(3), ["hands_up"]),
        ("a Y, 45 degrees out", _up(45), ["hands_up"]),
        ("a T", _both((90, 0), (90, 0)), []),
        ("arms forward, level", _both((90, 90), (90, 90)), ["arms_forward"]),
        ("arms forward, hands together", _both((95, 75), (95, 110)), ["arms_forward"]),
        ("arms forward, 25 degrees up", _both((115, 90), (115, 90)), ["arms_forward"]),
        ("arms hanging", _both((5, 0), (5, 0)), []),
        ("arms down and out (an A)", _both((40, 0), (45, 10)), []),
    ],
)
def test_definitions_draw_the_boundary_a_therapist_would(
    name: str, joints: np.ndarray, expected: list[str]
) -> None:
    assert satisfied(ADULT, head_points(ADULT, Head()), joints) == expected, name


VARIANTS = {
    "leaning": ViewRange(lean_share=1.0, max_lean_deg=25.0, max_bend_deg=0.0),
    "bent forward": ViewRange(lean_share=1.0, max_lean_deg=0.0, max_bend_deg=25.0),
    "turned or twisted": ViewRange(yaw_sd_deg=35.0, max_yaw_deg=50.0),
    "facing the camera": ViewRange(yaw_sd_deg=2.0, max_yaw_deg=4.0, pitch_deg=(-3.0, 3.0)),
}


@pytest.mark.parametrize("variant", sorted(VARIANTS))
@pytest.mark.parametrize("pose_id", STATIC)
def test_samples_satisfying_the_definition_are_recognised(
    shipped: PoseClassifier, pose_id: str, variant: str
) -> None:
    """Fresh synthetic people (a seed never trained on) in each variant of the pose."""
    config = SyntheticConfig(seed=777, view=VARIANTS[variant])
    results = shipped.classify_many(generate_pose(pose_id, 40, config))
    recall = float(np.mean([r.label == pose_id for r in results]))
    assert recall >= 0.75, f"{pose_id} {variant}: {recall:.2f}"
