"""Facing the robot or not, from face points: front, turned, profile, back, no body."""

from __future__ import annotations

import numpy as np

from server.vision.child.facing import facing, head_yaw
from server.vision.skeleton import Joint, Skeleton


def person(nose_dx: float = 0.0, *, hide: tuple[Joint, ...] = ()) -> Skeleton:
    """A frontal adult at x=320 (eyes 30 px apart, shoulders 120 px), nose moved by nose_dx."""
    kp = np.zeros((18, 3), np.float32)
    points = {
        Joint.NOSE: (320 + nose_dx, 100),
        Joint.RIGHT_EYE: (305, 90),
        Joint.LEFT_EYE: (335, 90),
        Joint.RIGHT_EAR: (290, 95),
        Joint.LEFT_EAR: (350, 95),
        Joint.NECK: (320, 150),
        Joint.RIGHT_SHOULDER: (260, 150),
        Joint.LEFT_SHOULDER: (380, 150),
    }
    for joint, (x, y) in points.items():
        if joint not in hide:
            kp[joint] = (x, y, 0.9)
    return Skeleton(kp)


def test_a_frontal_face_faces_the_robot() -> None:
    assert facing(person()) == "toward"
    assert head_yaw(person()) == 0.0


def test_a_head_turned_past_an_eye_is_away() -> None:
    assert facing(person(nose_dx=10)) == "toward"  # looking slightly aside still attends
    assert facing(person(nose_dx=40)) == "away"


def test_a_profile_or_the_back_of_the_head_is_away() -> None:
    assert facing(person(hide=(Joint.LEFT_EYE, Joint.LEFT_EAR))) == "away"
    assert facing(person(hide=(Joint.NOSE, Joint.RIGHT_EYE, Joint.LEFT_EYE))) == "away"


def test_no_body_is_unknown_not_inattentive() -> None:
    body = (Joint.NECK, Joint.RIGHT_SHOULDER, Joint.LEFT_SHOULDER)
    assert facing(person(hide=(*body, Joint.NOSE))) == "unknown"
    assert facing(person(hide=body)) == "toward"


def test_missing_face_points_without_a_profile_or_a_back_are_unknown() -> None:
    # A source with no face points at all (a Kinect: the head as a nose, no eyes, no ears).
    assert (
        facing(person(hide=(Joint.RIGHT_EYE, Joint.LEFT_EYE, Joint.RIGHT_EAR, Joint.LEFT_EAR)))
        == "unknown"
    )
    assert (
        facing(
            person(
                hide=(Joint.NOSE, Joint.RIGHT_EYE, Joint.LEFT_EYE, Joint.RIGHT_EAR, Joint.LEFT_EAR)
            )
        )
        == "unknown"
    )
    # One eye missing, but the nose is not past the other one: a detector's miss, not a profile.
    assert facing(person(nose_dx=-25, hide=(Joint.LEFT_EYE, Joint.LEFT_EAR))) == "unknown"


def test_a_hand_hiding_the_eyes_is_unknown() -> None:
    kp = person(hide=(Joint.RIGHT_EYE, Joint.LEFT_EYE)).keypoints.copy()
    kp[Joint.RIGHT_WRIST] = (318.0, 92.0, 0.9)  # over the eyes
    assert facing(Skeleton(kp)) == "unknown"
