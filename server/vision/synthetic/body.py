"""A parametric human body (adult or child), its joints in 3D, and a pinhole camera.

Body frame, in metres: origin at the neck (the shoulders' midpoint), x toward the
person's left, y up, z forward out of the chest. A person facing the camera therefore has
their left shoulder on the image right, as in OpenPose. Proportions blend a small child
(about 4 years: big head, short arms) and an adult, with per-person variation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from server.vision.skeleton import NUM_JOINTS, Joint, Skeleton

Vec = NDArray[np.float64]
RIGHT, LEFT = -1, 1
SIDES: tuple[int, int] = (RIGHT, LEFT)

# Segment lengths as fractions of standing height, child (age 0) then adult (age 1); from
# anthropometric tables and OpenPose keypoints measured on real skeletons (the keypoints
# sit inside the bony landmarks, so e.g. shoulder width is under biacromial breadth).
_PROPORTIONS: dict[str, tuple[float, float]] = {
    "shoulder_width": (0.205, 0.200),
    "upper_arm": (0.160, 0.168),
    "forearm": (0.132, 0.150),
    "neck_to_nose": (0.135, 0.118),
    "head_width": (0.140, 0.090),
    "head_height": (0.190, 0.130),
    "torso": (0.300, 0.310),
    "hip_width": (0.140, 0.140),
    "thigh": (0.215, 0.245),
    "shin": (0.200, 0.240),
}


@dataclass(frozen=True)
class Body:
    """One person's proportions, in metres (see ``_PROPORTIONS`` for what each length is).

    Attributes:
        height: standing height.
        age: 0 for a small child's proportions, 1 for an adult's (blended in between).
        twist: the shoulders turned over the pelvis (radians, about the vertical axis):
            the body frame follows the shoulders, so the hips and whatever rests on them
            (hands on the hips, on the lap) turn the other way (see :meth:`pelvis`).
    """

    height: float
    age: float
    shoulder_width: float
    upper_arm: float
    forearm: float
    neck_to_nose: float
    head_width: float
    head_height: float
    torso: float
    hip_width: float
    thigh: float
    shin: float
    twist: float = 0.0

    def pelvis(self, point: Vec) -> Vec:
        """A point given in the pelvis's frame, in the body (shoulders') frame."""
        return np.asarray(rot_y(-self.twist) @ point, dtype=np.float64)

    def to_pelvis(self, point: Vec) -> Vec:
        """A body-frame point in the pelvis's frame (the inverse of :meth:`pelvis`)."""
        return np.asarray(rot_y(self.twist) @ point, dtype=np.float64)

    def shoulder(self, side: int) -> Vec:
        """The shoulder joint of a side (RIGHT=-1, LEFT=+1)."""
        return np.array([side * self.shoulder_width / 2.0, 0.0, 0.0])

    def hip(self, side: int) -> Vec:
        """The hip joint of a side (in the body frame: turned by the twist)."""
        return self.pelvis(np.array([side * self.hip_width / 2.0, -self.torso, 0.0]))


def sample_body(rng: np.random.Generator, child_fraction: float = 0.5) -> Body:
    """A random person: a child (3-10 years) or an adult, with varied proportions.

    Args:
        rng: the random source (seeded by the caller for reproducibility).
        child_fraction: probability of a child.
    """
    if rng.random() < child_fraction:
        age = float(rng.uniform(0.0, 0.6))
        height = float(rng.uniform(0.95, 1.40))
    else:
        age = float(rng.uniform(0.85, 1.0))
        height = float(rng.uniform(1.50, 1.95))
    lengths = {}
    for name, (child, adult) in _PROPORTIONS.items():
        frac = child + age * (adult - child)
        lengths[name] = height * frac * float(rng.lognormal(0.0, 0.06))
    return Body(height=height, age=age, **lengths)


@dataclass(frozen=True)
class Head:
    """Head orientation about the neck, radians: yaw (turn), pitch (nod, + up), roll."""

    yaw: float = 0.0
    pitch: float = 0.0
    roll: float = 0.0


def sample_head(rng: np.random.Generator) -> Head:
    """A natural head orientation: mostly facing the camera."""
    return Head(
        yaw=math.radians(float(rng.normal(0.0, 12.0))),
        pitch=math.radians(float(rng.normal(0.0, 8.0))),
        roll=math.radians(float(rng.normal(0.0, 5.0))),
    )


def rot_x(a: float) -> Vec:
    """Rotation about x (pitch; positive tips +y toward +z)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> Vec:
    """Rotation about the vertical axis (yaw)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> Vec:
    """Rotation about the viewing axis (roll)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def head_points(body: Body, head: Head) -> dict[str, Vec]:
    """Nose, eyes, ears, mouth, head top and forehead in the body frame."""
    nn, hw, hh = body.neck_to_nose, body.head_width, body.head_height
    local = {
        "nose": np.array([0.0, nn, 0.48 * hw]),
        "mouth": np.array([0.0, nn - 0.20 * hh, 0.44 * hw]),
        "right_eye": np.array([-0.24 * hw, nn + 0.14 * hh, 0.38 * hw]),
        "left_eye": np.array([0.24 * hw, nn + 0.14 * hh, 0.38 * hw]),
        "right_ear": np.array([-0.50 * hw, nn + 0.05 * hh, 0.0]),
        "left_ear": np.array([0.50 * hw, nn + 0.05 * hh, 0.0]),
        "top": np.array([0.0, nn + 0.62 * hh, 0.0]),
        "forehead": np.array([0.0, nn + 0.35 * hh, 0.42 * hw]),
    }
    rot = rot_y(head.yaw) @ rot_x(-head.pitch) @ rot_z(head.roll)
    return {k: rot @ v for k, v in local.items()}


@dataclass(frozen=True)
class Camera:
    """Where the body stands relative to a pinhole camera.

    Attributes:
        body_yaw: the body turned away from facing the camera (radians).
        lean: the body leaning sideways (radians).
        cam_pitch: the camera looking up or down at the person (radians).
        cam_roll: the camera tilted about its axis (radians): tilts the whole image.
        distance: camera to neck, metres.
        focal: focal length in pixels.
        neck_px: where the neck lands in the image (pixels).
        image_size: width, height in pixels.
    """

    body_yaw: float
    lean: float
    cam_pitch: float
    cam_roll: float
    distance: float
    focal: float
    neck_px: tuple[float, float]
    image_size: tuple[int, int] = (640, 480)


@dataclass(frozen=True)
class ViewRange:
    """The spread of viewpoints to draw from.

    Attributes:
        image_size: width, height in pixels.
        yaw_sd_deg: standard deviation of the body's turn away from the camera (or the
            upper body's twist: the features use no hip, so the two look alike).
        max_yaw_deg: the turn is clipped to this.
        roll_sd_deg: standard deviation of the camera's tilt.
        pitch_deg: the camera looking up (negative) or down at the person: a robot's head
            camera at about 1.1 m looks down at a small child and up at an adult.
        lean_share: share of people leaning sideways (up to ``max_lean_deg``) or bent
            forward (up to ``max_bend_deg``, as in a squat); the others stand upright
            (a few degrees).
        distance_m: range of the camera-to-person distance (drawn log-uniform); at 1 m
            arms held toward the camera are already strongly foreshortened.
        min_shoulder_px: a person farther than this shoulder width in pixels is brought
            closer (an estimator loses smaller people anyway).
    """

    image_size: tuple[int, int] = (640, 480)
    yaw_sd_deg: float = 20.0
    max_yaw_deg: float = 55.0
    roll_sd_deg: float = 4.0
    lean_share: float = 0.35
    max_lean_deg: float = 25.0
    max_bend_deg: float = 25.0
    pitch_deg: tuple[float, float] = (-12.0, 18.0)
    distance_m: tuple[float, float] = (1.2, 3.5)
    min_shoulder_px: float = 32.0


def sample_camera(
    rng: np.random.Generator,
    body: Body,
    view: ViewRange | None = None,
    *,
    yaw_deg: tuple[float, float] | None = None,
) -> Camera:
    """A random viewpoint: body turn, lean, camera tilt and height, distance, image position.

    From a small child far away (about 35 px between the shoulders) to an adult close to
    the robot (about 200 px).

    Args:
        rng: the random source.
        body: the person (their size limits the distance).
        view: the spread of viewpoints.
        yaw_deg: when given, the body's turn is drawn from this range of degrees, to
            either side, instead of from ``view`` (e.g. walking past, side on).
    """
    view = view or ViewRange()
    focal = float(rng.uniform(480.0, 720.0))
    lo, hi = view.distance_m
    distance = math.exp(rng.uniform(math.log(lo), math.log(hi)))
    distance = min(distance, focal * body.shoulder_width / view.min_shoulder_px)
    if yaw_deg is not None:
        yaw = float(rng.uniform(*yaw_deg)) * (1.0 if rng.random() < 0.5 else -1.0)
    else:
        yaw = float(np.clip(rng.normal(0.0, view.yaw_sd_deg), -view.max_yaw_deg, view.max_yaw_deg))
    roll = float(np.clip(rng.normal(0.0, view.roll_sd_deg), -12.0, 12.0))
    lean, bend = float(rng.normal(0.0, 3.0)), 0.0
    # No draw at all without leaning, so an upright view keeps its random stream.
    if view.lean_share > 0 and rng.random() < view.lean_share:
        if rng.random() < 0.6:
            lean = float(rng.uniform(-view.max_lean_deg, view.max_lean_deg))
        else:
            bend = float(rng.uniform(0.0, view.max_bend_deg))
    w, h = view.image_size
    return Camera(
        body_yaw=math.radians(yaw),
        lean=math.radians(lean),
        # Bending forward tips the head toward the camera, as a camera looking down does.
        cam_pitch=math.radians(float(rng.uniform(*view.pitch_deg)) + bend),
        cam_roll=math.radians(roll),
        distance=distance,
        focal=focal,
        neck_px=(float(rng.uniform(0.25, 0.75) * w), float(rng.uniform(0.35, 0.6) * h)),
        image_size=view.image_size,
    )


def sample_person(
    rng: np.random.Generator, view: ViewRange | None = None, child_fraction: float = 0.5
) -> tuple[Body, Head, Camera]:
    """A random person and a random viewpoint on them, drawn in that order (the body, the
    head, then the camera, as :func:`sample_body`, :func:`sample_head` and
    :func:`sample_camera` draw them)."""
    body, head = sample_body(rng, child_fraction), sample_head(rng)
    return body, head, sample_camera(rng, body, view)


def project(
    points: NDArray[np.float64], cam: Camera
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Project body-frame points (N, 3) to pixels (N, 2); also which land in the image.

    Returns:
        pixel coordinates and a mask of the points in front of the camera and in frame.
    """
    rot = rot_z(cam.cam_roll) @ rot_x(cam.cam_pitch) @ rot_z(cam.lean) @ rot_y(cam.body_yaw)
    p = points @ rot.T
    depth = cam.distance - p[:, 2]
    ok = depth > 0.1
    depth = np.where(ok, depth, 0.1)
    u = cam.neck_px[0] + cam.focal * p[:, 0] / depth
    v = cam.neck_px[1] - cam.focal * p[:, 1] / depth
    w, h = cam.image_size
    inside = ok & (u >= 0) & (u < w) & (v >= 0) & (v < h)
    return np.stack([u, v], axis=1), inside


@dataclass(frozen=True)
class Noise:
    """Estimator imperfections.

    Attributes:
        jitter: per-joint Gaussian noise, as a fraction of the shoulder width in pixels.
        p_missing: probability that a joint is dropped, per joint index (18 values).
    """

    jitter: float
    p_missing: NDArray[np.float64]


def sample_noise(rng: np.random.Generator) -> Noise:
    """Typical noise: a few percent of the shoulder width; rare drops, hips often cut."""
    p = np.full(NUM_JOINTS, 0.01)
    p[[Joint.RIGHT_WRIST, Joint.LEFT_WRIST]] = 0.04
    p[[Joint.RIGHT_ELBOW, Joint.LEFT_ELBOW]] = 0.02
    p[[Joint.RIGHT_EAR, Joint.LEFT_EAR]] = 0.2
    p[[Joint.NOSE, Joint.NECK]] = 0.005
    if rng.random() < 0.15:  # hips hidden behind a table or cut by the frame
        p[[Joint.RIGHT_HIP, Joint.LEFT_HIP, Joint.RIGHT_KNEE, Joint.LEFT_KNEE]] = 1.0
        p[[Joint.RIGHT_ANKLE, Joint.LEFT_ANKLE]] = 1.0
    return Noise(jitter=float(rng.uniform(0.01, 0.05)), p_missing=p)


def render(
    joints: NDArray[np.float64],
    cam: Camera,
    noise: Noise,
    rng: np.random.Generator,
    extra_missing: NDArray[np.float64] | None = None,
) -> Skeleton:
    """Turn 3D joints (18, 3) into a COCO-18 Skeleton as an estimator would report it.

    Points outside the image or dropped at random are missing (written as 0, 0, 0 as
    OpenPose does); the rest get pixel noise and a confidence between 0.55 and 1.

    Args:
        joints: COCO-18 joints in the body frame.
        cam: the viewpoint.
        noise: jitter and drop probabilities.
        rng: the random source.
        extra_missing: per-joint extra drop probabilities for this pose (e.g. occlusion).
    """
    px, in_front = project(joints, cam)
    rs, ls = px[Joint.RIGHT_SHOULDER], px[Joint.LEFT_SHOULDER]
    scale = max(float(np.hypot(*(ls - rs))), 8.0)
    sigma = noise.jitter * scale + 0.5
    kp = np.zeros((NUM_JOINTS, 3), dtype=np.float64)
    kp[:, :2] = px + rng.normal(0.0, sigma, size=(NUM_JOINTS, 2))
    kp[:, 2] = rng.uniform(0.55, 1.0, size=NUM_JOINTS)
    w, h = cam.image_size
    inside = in_front & (kp[:, 0] >= 0) & (kp[:, 0] < w) & (kp[:, 1] >= 0) & (kp[:, 1] < h)
    p_drop = (
        noise.p_missing
        if extra_missing is None
        else 1 - (1 - noise.p_missing) * (1 - extra_missing)
    )
    dropped = rng.random(NUM_JOINTS) < p_drop
    missing = dropped | ~inside
    kp[missing] = 0.0
    return Skeleton.from_array(kp.astype(np.float32))
