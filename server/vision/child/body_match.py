"""Whether a skeleton may be the child who just left: their size there.

Someone who comes back where the child left stands at about the child's distance from the
camera, so the same person has about the same torso on the picture (neck to hips, in
pixels: it barely changes with the arms' pose), and an adult there has one half as long
again or more. The child's size is the median of their recent frames. A candidate whose
torso cannot be measured is not a match: the lock then asks the therapist rather than guess.

The build (head or thigh against torso) was measured and left out: on the real adults of
kinect-poses-dev it changes with the pose held about as much as it differs between people
(one person's head-to-torso ratio is 0.77 with the arms down and 0.51 with them up, the
neck rising with the shoulders), so it would refuse the child as often as the stranger.
"""

from __future__ import annotations

import math
import statistics
from collections import deque

import numpy as np

from server.vision.skeleton import Joint, Skeleton

# How far a candidate's torso may differ from the child's and still be theirs (a ratio
# either way): the same person varies by about a tenth from pose to pose (arms raised lift
# the neck); an adult where a young child stood is 1.5 to 2 times as long.
SIZE_TOLERANCE = 1.25
# How many of the child's frames the size is the median of.
PRINT_FRAMES = 30
# How many of the child's latest frames an id's next frame is compared with: no child grows
# or shrinks by a quarter on the picture within a tenth of a second, but an adult stepping
# into the child's place in the frame the child leaves does, keeping the child's track id.
# Both the torso and the shoulders must jump, the same way: a bow shortens the torso on the
# picture in a moment (the shoulders stay), a turn narrows the shoulders (the torso stays).
JUMP_FRAMES = 3
# A bend is not another body. Bending to bow or touch the toes shrinks the torso on the
# picture (and estimators lose the shoulders of a body bent toward the camera), and
# standing up again grows it back within a few frames. So a body is bigger only when it is
# bigger than the child standing (the upper envelope of their torso over the last
# :data:`STANDING_FRAMES` frames, five seconds at 30 a second: a bend lasts less); and
# smaller only when the hips moved too: another, smaller body in the child's place stands
# on the same floor with its hips lower by a share of its legs, while a bending child keeps
# their hips about where they were. Half the child's standing torso is over what a bend
# moves the hips and under what another body does.
STANDING_FRAMES = 150
STANDING_PERCENTILE = 90
HIPS_MOVED = 0.5


def torso_px(sk: Skeleton) -> float | None:
    """The torso's length on the picture (neck to the hips' middle), None when unseen."""
    neck = sk.point(Joint.NECK)
    hips = [p for p in sk.points(Joint.RIGHT_HIP, Joint.LEFT_HIP) if p is not None]
    if neck is None or not hips:
        return None
    hip = (sum(p[0] for p in hips) / len(hips), sum(p[1] for p in hips) / len(hips))
    length = math.dist(neck, hip)
    return length if length > 0.0 else None


def hips_px(sk: Skeleton) -> tuple[float, float] | None:
    """The hips' middle on the picture (one hip when the other is unseen), None if neither."""
    hips = [p for p in sk.points(Joint.RIGHT_HIP, Joint.LEFT_HIP) if p is not None]
    if not hips:
        return None
    return (sum(p[0] for p in hips) / len(hips), sum(p[1] for p in hips) / len(hips))


def shoulders_px(sk: Skeleton) -> float | None:
    """The shoulders' width on the picture, None when either is unseen."""
    right, left = sk.points(Joint.RIGHT_SHOULDER, Joint.LEFT_SHOULDER)
    if right is None or left is None:
        return None
    width = math.dist(right, left)
    return width if width > 0.0 else None


class BodyMemory:
    """The child's size over their recent frames, and whether another skeleton fits it."""

    def __init__(self) -> None:
        self._sizes: deque[float] = deque(maxlen=PRINT_FRAMES)
        self._standing: deque[float] = deque(maxlen=STANDING_FRAMES)
        self._latest: deque[tuple[float, float, tuple[float, float]]] = deque(maxlen=JUMP_FRAMES)

    def clear(self) -> None:
        """Forget (another person is the child now)."""
        self._sizes.clear()
        self._standing.clear()
        self._latest.clear()

    def remember(self, sk: Skeleton) -> None:
        """One of the child's frames."""
        size, shoulders, hips = torso_px(sk), shoulders_px(sk), hips_px(sk)
        if size is not None:
            self._sizes.append(size)
            self._standing.append(size)
            if shoulders is not None and hips is not None:
                self._latest.append((size, shoulders, hips))

    def jumped(self, sk: Skeleton) -> bool:
        """Whether ``sk``, the child's id on the next frame, is of another size than the child
        on their latest frames, torso and shoulders alike: another body took the id (False
        when anything is unmeasured). Not a bend, nor standing up from one (see
        :data:`STANDING_FRAMES`)."""
        size, shoulders, hips = torso_px(sk), shoulders_px(sk), hips_px(sk)
        if size is None or shoulders is None or hips is None or not self._latest:
            return False
        torso_ratio = size / statistics.median(t for t, _, _ in self._latest)
        shoulder_ratio = shoulders / statistics.median(s for _, s, _ in self._latest)
        standing = float(np.percentile(list(self._standing), STANDING_PERCENTILE))
        if torso_ratio > SIZE_TOLERANCE and shoulder_ratio > SIZE_TOLERANCE:
            return size > SIZE_TOLERANCE * standing
        if torso_ratio < 1 / SIZE_TOLERANCE and shoulder_ratio < 1 / SIZE_TOLERANCE:
            were = (
                statistics.median(h[0] for _, _, h in self._latest),
                statistics.median(h[1] for _, _, h in self._latest),
            )
            return math.dist(hips, were) > HIPS_MOVED * standing
        return False

    def matches(self, sk: Skeleton) -> bool:
        """Whether ``sk`` may be the child: about the child's size there, both measured."""
        size = torso_px(sk)
        if size is None or not self._sizes:
            return False
        reference = statistics.median(self._sizes)
        return reference / SIZE_TOLERANCE <= size <= reference * SIZE_TOLERANCE
