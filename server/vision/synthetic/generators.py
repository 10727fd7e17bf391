"""Each static pose's generator: how to draw its arms, and its definition as a test.

A pose entry of ``rhymes/poses.yaml`` names its generator (``generator: hands_up``); the
entry of that name here says how the synthetic people make the pose (:class:`SampleSpec`,
from the arm drawings of :mod:`.poses`) and what counts as it (a predicate of
:mod:`.definitions`, the entry's ``definition`` in code). From the shipped library
(:mod:`server.library.shipped`) this module gives the tables by pose id the generator, the
training and the simulated child use: :data:`POSE_SPECS` and :data:`DEFINITIONS`, in the
library's order; :func:`satisfied` tells which definitions a 3D body satisfies.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from server.library.shipped import static_generators
from server.vision.synthetic import definitions as d
from server.vision.synthetic.body import Body, Vec
from server.vision.synthetic.definitions import HeadPoints, PoseTest
from server.vision.synthetic.poses import (
    ARM_JOINTS,
    WRISTS,
    SampleSpec,
    arm_crossed,
    arm_finger_on_lips,
    arm_forward,
    arm_on_head,
    arm_on_hip,
    arm_on_shoulder,
    arm_relaxed,
    arm_up,
)


@dataclass(frozen=True)
class Generator:
    """How to draw a pose's samples, and the test each sample must pass.

    Attributes:
        draw: the arms (and what hides them); its ``pose_id`` is set per pose.
        definition: the pose's ``definition`` as a test on the 3D body.
    """

    draw: SampleSpec
    definition: PoseTest


# Generator name (a pose entry's `generator`) -> its drawing and its test.
GENERATORS: dict[str, Generator] = {
    "hands_up": Generator(SampleSpec(arm_up, arm_up), d.both(d.arm_up)),
    "hands_on_head": Generator(SampleSpec(arm_on_head, arm_on_head), d.both(d.arm_on_head)),
    "hands_on_shoulders": Generator(
        SampleSpec(arm_on_shoulder, arm_on_shoulder), d.both(d.arm_on_shoulder)
    ),
    "arms_forward": Generator(
        SampleSpec(arm_forward, arm_forward, occlusion=dict.fromkeys(ARM_JOINTS, 0.08)),
        d.both(d.arm_forward),
    ),
    # Crossed arms hide a hand (or both) under the other arm.
    "arms_crossed": Generator(
        SampleSpec(arm_crossed, arm_crossed, occlusion=dict.fromkeys(WRISTS, 0.2)),
        d.both(d.arm_across),
    ),
    "hands_on_hips": Generator(SampleSpec(arm_on_hip, arm_on_hip), d.both(d.arm_on_hip)),
    "finger_on_lips": Generator(
        SampleSpec(arm_finger_on_lips, arm_relaxed, random_side=False), d.finger_on_lips
    ),
}

# Pose id -> how to draw it and its test, for every static pose of the shipped library whose
# generator exists (server/vision/synthetic/check.py names a pose whose generator does not).
POSE_SPECS: dict[str, SampleSpec] = {
    pose_id: replace(GENERATORS[name].draw, pose_id=pose_id)
    for pose_id, name in static_generators().items()
    if name in GENERATORS
}
DEFINITIONS: dict[str, PoseTest] = {
    pose_id: GENERATORS[name].definition
    for pose_id, name in static_generators().items()
    if name in GENERATORS
}


def satisfied(body: Body, hp: HeadPoints, joints: Vec, *, loose: bool = False) -> list[str]:
    """The pose ids whose definition the 3D joints satisfy (``loose``: with wider margins)."""
    return [pose_id for pose_id, test in DEFINITIONS.items() if test(body, hp, joints, loose)]
