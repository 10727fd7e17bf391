"""Which way the child's head points, from the face points of a COCO-18 skeleton.

A face seen from the front shows the nose between both eyes. Turning the head moves the
nose toward one eye and then past it, and hides the far eye and ear; from behind, the nose
and both eyes are gone while the ears and shoulders are still there. These are the only cues
a 2D skeleton gives (no gaze): enough for "facing the robot or not", which is what attention
needs, and deliberately no finer.

``away`` needs that evidence: a face point that is merely missing says nothing. A source
without face points (a Kinect, OpenPose without the face) and a hand in front of the face
(a finger on the lips, hands on the head: perhaps the very pose asked for) are ``unknown``,
never inattention. The game's attention watch and its analysis of a failed window both ask
:func:`facing`.
"""

from __future__ import annotations

import logging
from typing import Literal

import numpy as np

from server.vision.recognition.features import to_body_frame
from server.vision.skeleton import Joint, Skeleton

logger = logging.getLogger(__name__)

Facing = Literal["toward", "away", "unknown"]

# The nose may sit this far outside the eyes' span (in spans) and still count as frontal:
# detectors place eyes loosely, and a child looking slightly aside still attends.
NOSE_MARGIN = 0.35
# Eyes closer together than this fraction of the shoulders' width: the head is turned far.
MIN_EYE_TO_SHOULDER = 0.1
# A wrist this close to what is seen of the face (shoulder widths) may hide its points.
HAND_AT_FACE_SW = 0.6

_FACE = (Joint.NOSE, Joint.RIGHT_EYE, Joint.LEFT_EYE, Joint.RIGHT_EAR, Joint.LEFT_EAR)
_EYE_EAR = ((Joint.RIGHT_EYE, Joint.RIGHT_EAR), (Joint.LEFT_EYE, Joint.LEFT_EAR))


def head_yaw(sk: Skeleton) -> float | None:
    """The nose's offset from the eyes' midpoint, in half eye-spans (0 frontal, about ±1 when
    the nose reaches an eye, beyond in profile); None when the nose or an eye is missing.

    Sign: positive when the nose is to the image's right of the eyes' midpoint.
    """
    nose, right, left = (sk.point(j) for j in (Joint.NOSE, Joint.RIGHT_EYE, Joint.LEFT_EYE))
    if nose is None or right is None or left is None:
        return None
    half_span = abs(left[0] - right[0]) / 2.0
    if half_span <= 0.0:
        return None
    return (nose[0] - (left[0] + right[0]) / 2.0) / half_span


def facing(sk: Skeleton) -> Facing:
    """``toward`` the camera, ``away`` (profile or back, seen as such), or ``unknown``.

    The body must be there (neck or a shoulder present) for ``away`` to mean anything: a
    skeleton with neither is ``unknown``, never "inattentive"; so is one whose face points
    are missing without a profile or a back of the head to show for it, or hidden by a hand.
    """
    body = any(
        sk.point(j) is not None for j in (Joint.NECK, Joint.RIGHT_SHOULDER, Joint.LEFT_SHOULDER)
    )
    face = [sk.point(j) for j in (Joint.NOSE, Joint.RIGHT_EYE, Joint.LEFT_EYE)]
    if not body:
        return "toward" if all(p is not None for p in face) else "unknown"
    if any(p is None for p in face):
        if hand_at_face(sk):
            return "unknown"  # the hand may be what hides them
        return "away" if _back_or_profile(sk) else "unknown"
    yaw = head_yaw(sk)
    if yaw is None or abs(yaw) > 1.0 + 2.0 * NOSE_MARGIN:
        return "away"
    right_sh, left_sh = sk.points(Joint.RIGHT_SHOULDER, Joint.LEFT_SHOULDER)
    right_eye, left_eye = face[1], face[2]
    if right_sh is not None and left_sh is not None and right_eye and left_eye:
        shoulders = abs(left_sh[0] - right_sh[0])
        if shoulders > 0 and abs(left_eye[0] - right_eye[0]) < MIN_EYE_TO_SHOULDER * shoulders:
            return "away"
    return "toward"


def _back_or_profile(sk: Skeleton) -> bool:
    """Face points are missing: do the ones left show the back of the head or a profile?

    The back shows an ear and no face point at all. A profile shows the nose and one eye,
    with that side's ear behind the eye and the nose past it (ear, eye, nose in a row).
    """
    nose = sk.point(Joint.NOSE)
    eyes = [(sk.point(eye), sk.point(ear)) for eye, ear in _EYE_EAR]
    seen_eyes = [(eye, ear) for eye, ear in eyes if eye is not None]
    if nose is None and not seen_eyes:
        return any(ear is not None for _, ear in eyes)
    if nose is None or len(seen_eyes) != 1:
        return False
    eye, ear = seen_eyes[0]
    assert eye is not None
    return ear is not None and (nose[0] - eye[0]) * (eye[0] - ear[0]) > 0


def hand_at_face(sk: Skeleton) -> bool:
    """A wrist within :data:`HAND_AT_FACE_SW` shoulder widths of what is seen of the face."""
    pts = to_body_frame(sk, (*_FACE, Joint.RIGHT_WRIST, Joint.LEFT_WRIST))
    if pts is None:
        return False
    face, wrists = pts[: len(_FACE)], pts[len(_FACE) :]
    face = face[~np.isnan(face).any(axis=1)]
    wrists = wrists[~np.isnan(wrists).any(axis=1)]
    if len(face) == 0 or len(wrists) == 0:
        return False
    centre = face.mean(axis=0)
    return float(np.min(np.hypot(*(wrists - centre).T))) < HAND_AT_FACE_SW
