"""Following every person in view with a stable id: the frame loop of the top-down estimators.

A person detector is slow and a landmark model on one person's crop is fast, so each person
is followed from their own last landmarks (the region for the next frame) and the detector
runs only when needed:

- on every frame while nobody is followed (then on the same frame as the loss, so a lost
  person costs one frame's extra latency, not a missed frame);
- every ``LOST_REDETECT_EVERY`` frames while someone was lost in the last
  ``keep_lost_frames`` frames and others are still followed;
- every ``redetect_every`` frames otherwise, to find newcomers (skipped when ``max_people``
  are already followed).

A detector may look at a frame in several ways (BlazePose: the whole frame, its left and its
right half); with somebody followed each detection is one look, in turn, run on a thread
of its own beside the next frames and its answer taken a fixed two frames later
(:mod:`server.vision.estimation.detect_ahead`), so no frame waits for a whole detector run. With the
default 25 frames a full sweep takes 75 frames, 2.5 s at 30 fps: a person walking in beside
someone already followed is found within that. With nobody followed every look runs on every
frame, in line (a still photo, an empty room).

Every followed person's crop goes to the landmark model in one batch (:meth:`_follow_all`).
Detections are matched to the followed people by the IoU of their regions (an optimal
assignment, :func:`scipy.optimize.linear_sum_assignment`); a matched detection changes
nothing (the landmark crop is more precise). An unmatched one is a candidate: while somebody
is followed it joins the next frame's batch (so a detection frame costs the detector and no
extra landmark inference, and a newcomer is confirmed one frame later); with nobody followed
it is cropped at once. A confirmed candidate first resumes a person lost in the last
``keep_lost_frames`` frames at the same place, the most recently lost first (same id: a
one-frame dropout is not a new person, and in a hug the body found where the followed one
slipped out of their crop is theirs), else it becomes a new person with a new id, unless
its skeleton is one already followed. Ids are never reused, so a lost person's id is never
handed to someone else. Two followed people that converge on the same body: the one whose
skeleton jumped there (or the one held at a searched region) is lost, and searched for.

Two people who touch (a hug, a hand on the child's arm) defeat both halves: the detector,
made for one prominent person, sees one body (on the real two-person clip not even at a
score of 0.05), and the crop of the one whose body the other's enters drifts onto both and
loses them. So a person just lost is also *searched for*: for up to ``keep_lost_frames``
frames, the landmark model looks again where they were a few frames before the drift began
(:data:`ANCHOR_FRAMES`), as it was and shifted away from the nearest person followed
(:meth:`_shift`), one of the two in turn on each frame, in the batch with everyone followed;
a body found there that is nobody else's is them again, with their id, followed from that
region (not from their landmarks) while they touch someone. Two skeletons are the same
body only when their heads coincide too: in a hug the torsos overlap, the heads never do. On
the real two-person clip (at the robot camera's 640 wide, its 16:9 shape kept) both men are
followed on 291 of 300 frames of a loop of it, with their two ids; squeezed to 4:3, as the
benchmark used to, they were a quarter thinner and merged in the hug (212 of 300, four ids).
Only someone lost close to another body is searched for (:func:`_touch`): the extra crop
costs a frame as much as one more person, and someone who walked away in the open is the
detector's to find.

Each person's landmarks are smoothed by a One Euro filter (:mod:`server.vision.estimation.one_euro`),
reset when they are lost.
"""

from __future__ import annotations

import math
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Generic, TypeGuard, TypeVar

import numpy as np
from numpy.typing import NDArray

from server.vision.estimation.detect_ahead import DetectAhead
from server.vision.estimation.one_euro import OneEuroFilter, OneEuroParams
from server.vision.observation import (
    Box,
    Person,
    box_centre,
    box_iou,
    box_size,
    iou_matrix,
    skeleton_box,
)
from server.vision.skeleton import Joint, Skeleton

Region = TypeVar("Region")

MAX_PEOPLE = 4
REDETECT_EVERY = 25
KEEP_LOST_FRAMES = 15
# While others are followed, someone lost is looked for every this many frames (not every
# frame: two people hugging would otherwise run the detector on every frame).
LOST_REDETECT_EVERY = 4
MATCH_MIN_IOU = 0.2
RESUME_MIN_IOU = 0.3
# A candidate region this close to a followed person's is taken for them without a landmark
# crop: its centre within this fraction of the region's size while people are followed (a
# newcomer right in front of someone is found once they part); on a first look (a photo, two
# people one behind the other) only when the regions overlap with this IoU.
SAME_CENTRE_FOLLOWING = 0.1
SAME_REGION_FIRST_LOOK = 0.9
# A newly found person needs this many confident COCO-18 joints (a third of a body): the
# landmark model also "finds" a person in a bench or a tree, with a few joints.
MIN_NEW_JOINTS = 6
MAX_EXTRA_TRIES = 2
# Two skeletons whose torso and head joints lie within this fraction of the person's size
# (median), and their heads too, are the same body.
SAME_BODY = 0.08
# A lost person is searched for where they were this many frames before: the crop that lost
# them had drifted onto the other body for a frame or two already.
ANCHOR_FRAMES = 4
# ... shifted these fractions of its size away from the nearest person (the crop that found
# the other body there sat too close to it).
SEARCH_SHIFTS = (0.0, 0.1)
# Lost people searched for on one frame (the most recently lost first): each costs two
# landmark crops in the batch.
SEARCHED_AT_ONCE = 1
_HEAD_JOINTS = np.array([Joint.NOSE, Joint.NECK])
TOUCH_MARGIN = 0.25
_BODY_JOINTS = np.array(
    [
        Joint.NOSE,
        Joint.RIGHT_SHOULDER,
        Joint.LEFT_SHOULDER,
        Joint.RIGHT_HIP,
        Joint.LEFT_HIP,
        Joint.RIGHT_ELBOW,
        Joint.LEFT_ELBOW,
    ]
)


def usable_frame(frame_bgr: NDArray[np.uint8]) -> bool:
    """Whether a frame can hold a person: False for an empty image.

    Raises:
        ValueError: the frame is not H x W x 3.
    """
    if frame_bgr.ndim != 3 or frame_bgr.shape[2] != 3:
        raise ValueError(f"expected an H x W x 3 BGR image, got shape {frame_bgr.shape}")
    return bool(frame_bgr.shape[0] > 0 and frame_bgr.shape[1] > 0)


def stage_timings() -> dict[str, float]:
    """Zeroed per-stage times of one frame (ms): detector, landmarks, postprocess."""
    return {"detector": 0.0, "landmarks": 0.0, "postprocess": 0.0}


def body_distance(a: Skeleton, b: Skeleton) -> float:
    """Median pixel distance between the head and torso joints both skeletons have (inf when
    fewer than two are shared)."""
    both = a.present[_BODY_JOINTS] & b.present[_BODY_JOINTS]
    if int(both.sum()) < 2:
        return math.inf
    idx = _BODY_JOINTS[both]
    return float(np.median(np.linalg.norm(a.keypoints[idx, :2] - b.keypoints[idx, :2], axis=1)))


def head_distance(a: Skeleton, b: Skeleton) -> float:
    """Pixel distance between the two heads (the nose, else the neck); inf when unknown."""
    for joint in _HEAD_JOINTS:
        if a.present[joint] and b.present[joint]:
            return float(np.linalg.norm(a.keypoints[joint, :2] - b.keypoints[joint, :2]))
    return math.inf


def same_body(a: Skeleton, b: Skeleton) -> bool:
    """Whether two skeletons are the same person: their head and torso joints coincide,
    and so do their heads when both are seen (two people hugging share a torso's place,
    never a head's)."""
    size = max(box_size(skeleton_box(a)), box_size(skeleton_box(b)), 1.0)
    if body_distance(a, b) >= SAME_BODY * size:
        return False
    heads = head_distance(a, b)
    return heads == math.inf or heads < SAME_BODY * size


def _another_body(
    got: tuple[Skeleton, Region] | None, live: list[_Track[Region]]
) -> TypeGuard[tuple[Skeleton, Region]]:
    """Whether a crop found a body to follow: enough of one (not a bench or a tree), and
    nobody's followed already."""
    if got is None or int(got[0].present.sum()) < MIN_NEW_JOINTS:
        return False
    return not any(same_body(got[0], tr.skeleton) for tr in live)


def _touch(a: Skeleton, b: Skeleton) -> bool:
    """Whether two people are close enough to touch: their skeleton boxes, each grown by
    :data:`TOUCH_MARGIN` of its size on every side, overlap (the boxes of two men side by
    side, arms around each other, do not overlap themselves)."""
    return box_iou(_grown(skeleton_box(a)), _grown(skeleton_box(b))) > 0.0


def _grown(box: Box) -> Box:
    margin = TOUCH_MARGIN * box_size(box)
    return (box[0] - margin, box[1] - margin, box[2] + margin, box[3] + margin)


def _same_place(a: Box, b: Box, first_look: bool) -> bool:
    """Whether two regions are surely the same person's (see ``SAME_CENTRE_FOLLOWING``)."""
    if first_look:
        return box_iou(a, b) > SAME_REGION_FIRST_LOOK
    (ax, ay), (bx, by) = box_centre(a), box_centre(b)
    return math.hypot(ax - bx, ay - by) < SAME_CENTRE_FOLLOWING * max(box_size(a), box_size(b))


def match(a: list[Box], b: list[Box], min_iou: float) -> list[tuple[int, int]]:
    """The assignment of boxes ``a`` to boxes ``b`` maximising total IoU, pairs >= ``min_iou``."""
    if not a or not b:
        return []
    from scipy.optimize import linear_sum_assignment  # loaded by the tracker's __init__

    iou = iou_matrix(a, b)
    rows, cols = linear_sum_assignment(-iou)
    return [(int(i), int(j)) for i, j in zip(rows, cols, strict=True) if iou[i, j] >= min_iou]


def smooth(flt: OneEuroFilter, t: float, sk: Skeleton) -> Skeleton:
    """The skeleton with its joints and extra points filtered together (confidences kept)."""
    extras = sk.extras or {}
    names = sorted(extras)
    xy = np.concatenate([sk.keypoints[:, :2], *(extras[n][:, :2] for n in names)], axis=0)
    box = skeleton_box(sk)
    scale = ((box[2] - box[0]) + (box[3] - box[1])) / 2.0
    out = flt(t, xy, scale)
    kp = sk.keypoints.copy()
    kp[:, :2] = out[: len(kp)]
    new_extras: dict[str, NDArray[np.float32]] = {}
    start = len(kp)
    for n in names:
        arr = extras[n].copy()
        arr[:, :2] = out[start : start + len(arr)]
        start += len(arr)
        new_extras[n] = arr
    return Skeleton(kp, sk.threshold, new_extras or None)


@dataclass
class _Track(Generic[Region]):
    id: int
    region: Region
    skeleton: Skeleton
    filter: OneEuroFilter
    lost_frames: int = 0
    jump: float = 0.0  # how far the skeleton moved on the last frame (body joints, median px)
    # The regions that gave the last frames' skeletons, oldest first: where to search.
    anchors: deque[Region] = field(default_factory=lambda: deque(maxlen=ANCHOR_FRAMES))
    # Found again by a search: followed from that region, not from their landmarks, while
    # they touch someone (the landmarks' next region is what drifted onto the other body).
    held: bool = False


class MultiPersonTracker(Generic[Region]):
    """The frame loop of a top-down estimator that follows everyone in view (module doc).

    Subclasses give the person detector (:meth:`_detect`) and the landmark model on a region
    (:meth:`_follow`, and :meth:`_follow_all` for several at once), and the box of a region
    (:meth:`_region_box`).

    Attributes:
        last_timings: ms of the last frame per stage (``detector``, ``landmarks``,
            ``postprocess``).
        max_people: most people followed at once.
        redetect_every: frames between detector runs while people are followed.
        keep_lost_frames: frames a lost person can still be found again with their id.
        smoothing: One Euro parameters, or None for raw landmarks.
        search_lost: look for a person just lost where they were (module doc).
    """

    def __init__(
        self,
        *,
        max_people: int = MAX_PEOPLE,
        redetect_every: int = REDETECT_EVERY,
        keep_lost_frames: int = KEEP_LOST_FRAMES,
        smoothing: OneEuroParams | None = None,
    ) -> None:
        # scipy takes ~0.4 s to import: at load, not on the first frame two people meet.
        import scipy.optimize  # noqa: F401

        self.max_people = max_people
        self.redetect_every = redetect_every
        self.keep_lost_frames = keep_lost_frames
        self.smoothing = smoothing
        self.search_lost = True
        self.last_timings: dict[str, float] = stage_timings()
        self._tracks: list[_Track[Region]] = []
        self._pending: list[Region] = []  # candidates, cropped with everyone on the next frame
        self._next_id = 1
        self._since_detect = 0
        self._looks = 0
        self._ahead: DetectAhead[Region] = DetectAhead(self._detect_ahead)

    def reset(self) -> None:
        """Forget everyone followed: the next frame runs the detector (ids still not reused)."""
        self._tracks = []
        self._pending = []
        self._ahead.drop()

    def estimate(self, frame_bgr: NDArray[np.uint8]) -> list[Skeleton]:
        """The skeletons of everyone in view, by id (see :meth:`track`)."""
        return [p.skeleton for p in self.track(frame_bgr)]

    def track(self, frame_bgr: NDArray[np.uint8], t: float | None = None) -> list[Person]:
        """Everyone in view on this frame, with their ids, lowest id first.

        Args:
            frame_bgr: H x W x 3 uint8 BGR image.
            t: the frame's time in seconds (for the smoothing); now by default.

        Raises:
            ValueError: the frame is not H x W x 3.
        """
        timings = stage_timings()
        self.last_timings = timings
        pending, self._pending = self._pending, []
        if not usable_frame(frame_bgr):
            self._lose(self._tracks)
            return []
        t = time.monotonic() if t is None else t
        live: list[_Track[Region]] = []
        lost_now = False
        followed = [tr for tr in self._tracks if not tr.lost_frames]
        searches = self._searches(followed)
        # Everyone followed, the last detection's candidates and the search for someone
        # just lost: one batch of crops.
        regions = [tr.region for tr in followed] + pending + [r for _, r in searches]
        results = self._follow_all(frame_bgr, regions, timings)
        for tr, got in zip(followed, results, strict=False):  # then the others
            if got is None:
                self._lose([tr])
                lost_now = True
            else:
                tr.jump = body_distance(tr.skeleton, got[0])
                tr.anchors.append(tr.region)
                tr.skeleton = got[0]
                if not tr.held:
                    tr.region = got[1]
                live.append(tr)
        self._dedupe(live)
        self._release(live)
        found = results[len(followed) + len(pending) :]
        self._take_back(searches, found, live)
        self._confirm(pending, results[len(followed) : len(followed) + len(pending)], live)
        self._since_detect += 1
        # Someone lost is looked for by the detector more often, unless the search looks
        # for them already (a frame with both would cost over 33 ms).
        lost = not searches and (lost_now or any(tr.lost_frames for tr in self._tracks))
        due = self._since_detect >= (LOST_REDETECT_EVERY if lost else self.redetect_every)
        if not live:
            # Nobody to follow: the detector's answer is wanted now, on this frame.
            self._ahead.drop()
            t0 = time.perf_counter()
            # With nobody at all to follow, every look of the detector at once (a still
            # image, an empty room); else one look per detection, in turn (cheaper).
            thorough = not self._tracks
            regions = self._detect(frame_bgr, None if thorough else self._looks)
            self._looks += 1
            timings["detector"] += (time.perf_counter() - t0) * 1000.0
            self._since_detect = 0
            self._add_detections(frame_bgr, regions, live, timings, first_look=thorough)
        else:
            # People followed: the detector looks for newcomers beside the next frames
            # (server/vision/estimation/detect_ahead.py).
            t0 = time.perf_counter()
            ahead = self._ahead.due()
            if ahead is not None:  # the wait for it, if it was not ready
                timings["detector"] += (time.perf_counter() - t0) * 1000.0
                self._add_detections(frame_bgr, ahead, live, timings, first_look=False)
            elif due and len(live) < self.max_people and not self._ahead.busy:
                self._ahead.start(frame_bgr, self._looks)
                self._looks += 1
                self._since_detect = 0
        for tr in self._tracks:
            if tr.lost_frames:
                tr.lost_frames += 1
        self._tracks = [tr for tr in self._tracks if tr.lost_frames <= self.keep_lost_frames + 1]
        people = []
        t1 = time.perf_counter()
        for tr in sorted(live, key=lambda tr: tr.id):
            sk = tr.skeleton if self.smoothing is None else smooth(tr.filter, t, tr.skeleton)
            people.append(Person.of(tr.id, sk))
        timings["postprocess"] += (time.perf_counter() - t1) * 1000.0
        return people

    def _searches(self, followed: list[_Track[Region]]) -> list[tuple[_Track[Region], Region]]:
        """Where to look for the people lost most recently (module doc): their anchor, as
        it was and shifted away from the nearest person followed. Only while someone is
        followed: with nobody, the detector runs on every frame anyway."""
        if not followed or not self.search_lost:
            return []
        # Only someone lost against another body (a hug, a hand on an arm): one lost in the
        # open walked away, and the detector finds them again if they come back.
        lost = [
            tr
            for tr in self._tracks
            if tr.lost_frames
            and tr.anchors
            and any(_touch(tr.skeleton, other.skeleton) for other in followed)
        ]
        searches: list[tuple[_Track[Region], Region]] = []
        for tr in sorted(lost, key=lambda tr: tr.lost_frames)[:SEARCHED_AT_ONCE]:
            anchor = tr.anchors[0]
            ax, ay = box_centre(self._region_box(anchor))
            nearest = min(
                followed,
                key=lambda o: math.dist((ax, ay), box_centre(self._region_box(o.region))),
            )
            ox, _ = box_centre(self._region_box(nearest.region))
            away = 1.0 if ax >= ox else -1.0
            # One crop a frame, the shifts in turn: a search frame then costs what a frame
            # with one more person does, not two more.
            step = SEARCH_SHIFTS[tr.lost_frames % len(SEARCH_SHIFTS)]
            shifted = self._shift(anchor, away * step, 0.0) if step else anchor
            if shifted is not None:
                searches.append((tr, shifted))
        return searches

    def _take_back(
        self,
        searches: list[tuple[_Track[Region], Region]],
        results: list[tuple[Skeleton, Region] | None],
        live: list[_Track[Region]],
    ) -> None:
        """A searched-for person found again (a body nobody followed has, with enough of
        it seen): theirs again, with their id."""
        for (tr, region), got in zip(searches, results, strict=True):
            if tr in live or len(live) >= self.max_people or not _another_body(got, live):
                continue
            tr.skeleton, tr.region, tr.lost_frames, tr.jump = got[0], region, 0, 0.0
            tr.held = True
            live.append(tr)

    def _release(self, live: list[_Track[Region]]) -> None:
        """A person held at a searched region who touches nobody any more is followed from
        their landmarks again."""
        for tr in live:
            if tr.held and not any(_touch(tr.skeleton, o.skeleton) for o in live if o is not tr):
                tr.held = False

    def _lose(self, tracks: list[_Track[Region]]) -> None:
        for tr in tracks:
            tr.lost_frames = max(tr.lost_frames, 1)
            tr.held = False
            tr.filter.reset()

    def _dedupe(self, live: list[_Track[Region]]) -> None:
        """Two followed people on the same body (one hid the other, whose crop slid onto
        them): the one whose skeleton jumped there is lost (searched for where they were,
        with their id); the body stays with the one already on it (on a tie, the older
        id)."""
        for a in sorted(live, key=lambda tr: tr.id):
            for b in [tr for tr in live if tr.id > a.id]:
                if a in live and same_body(a.skeleton, b.skeleton):
                    # One held at a searched region is the less sure of the two.
                    gone = b if (b.held, b.jump) >= (a.held, a.jump) else a
                    live.remove(gone)
                    self._lose([gone])

    def _add_detections(
        self,
        frame_bgr: NDArray[np.uint8],
        regions: list[Region],
        live: list[_Track[Region]],
        timings: dict[str, float],
        *,
        first_look: bool,
    ) -> None:
        """Take the detections nobody followed accounts for as candidates.

        While somebody is followed they are cropped on the next frame, in the same batch
        as everyone followed: a frame that runs the detector then runs no extra landmark
        inference, and a newcomer is confirmed one frame later. With nobody followed (a
        photo, everyone lost) they are cropped now: nobody is then found a frame late.
        """
        boxes = [self._region_box(r) for r in regions]
        taken = {
            j for _, j in match([self._region_box(tr.region) for tr in live], boxes, MATCH_MIN_IOU)
        }
        free = [j for j in range(len(regions)) if j not in taken]
        room = self.max_people - len(live)
        chosen: list[Region] = []
        for j in free:  # best detection first
            if room <= 0 or len(chosen) >= room + MAX_EXTRA_TRIES:
                break
            # The same person found again (whole frame and a tile): not worth a crop.
            if any(_same_place(boxes[j], self._region_box(tr.region), first_look) for tr in live):
                continue
            chosen.append(regions[j])
        if live:
            self._pending = chosen
            return
        self._confirm(chosen, self._follow_all(frame_bgr, chosen, timings), live)

    def _confirm(
        self,
        candidates: list[Region],
        results: list[tuple[Skeleton, Region] | None],
        live: list[_Track[Region]],
    ) -> None:
        """Follow the candidates the landmark model confirms (best first): the person lost
        there (:meth:`_lost_here`, with their id), else a new person."""
        for region, got in zip(candidates, results, strict=True):
            if len(live) >= self.max_people:
                break
            if not _another_body(got, live):
                continue
            track = self._lost_here(self._region_box(region))
            if track is None:
                track = _Track(self._next_id, got[1], got[0], OneEuroFilter(self.smoothing))
                self._next_id += 1
                self._tracks.append(track)
            track.skeleton, track.region, track.lost_frames = got[0], got[1], 0
            live.append(track)

    def _lost_here(self, box: Box) -> _Track[Region] | None:
        """The person lost at ``box`` (their last region's IoU >= ``RESUME_MIN_IOU``), the
        most recently lost first: when two people merge (a hug) and the one followed slips
        out of their crop, the body found there is theirs rather than that of someone lost
        there earlier (the matching cascade of DeepSORT, by time since last seen)."""
        lost = [tr for tr in self._tracks if tr.lost_frames]
        for age in sorted({tr.lost_frames for tr in lost}):
            overlaps = [
                (box_iou(box, self._region_box(tr.region)), tr)
                for tr in lost
                if tr.lost_frames == age
            ]
            iou, track = max(overlaps, key=lambda o: o[0])
            if iou >= RESUME_MIN_IOU:
                return track
        return None

    # --- the model-specific parts -----------------------------------------------------------

    def _detect(self, frame_bgr: NDArray[np.uint8], look: int | None) -> list[Region]:
        """The regions of the people the detector finds, best first.

        Args:
            frame_bgr: the frame.
            look: a detector that looks at a frame in several ways (whole, tiles) does
                only this one (modulo their number); every one when None.
        """
        raise NotImplementedError

    def _detect_ahead(self, frame_bgr: NDArray[np.uint8], look: int | None) -> list[Region]:
        """:meth:`_detect` on the detector's own thread, with people followed
        (:mod:`server.vision.estimation.detect_ahead`); a model may give it a detector of its own."""
        return self._detect(frame_bgr, look)

    def _follow(
        self, frame_bgr: NDArray[np.uint8], region: Region, timings: dict[str, float]
    ) -> tuple[Skeleton, Region] | None:
        """The skeleton in ``region`` and the region to follow it into next, or None."""
        raise NotImplementedError

    def _follow_all(
        self, frame_bgr: NDArray[np.uint8], regions: list[Region], timings: dict[str, float]
    ) -> list[tuple[Skeleton, Region] | None]:
        """:meth:`_follow` on each region, in order; a model that takes a batch of crops
        overrides it to run them in one inference."""
        return [self._follow(frame_bgr, region, timings) for region in regions]

    def _region_box(self, region: Region) -> Box:
        """The axis-aligned box of a region, frame pixels."""
        raise NotImplementedError

    def _shift(self, region: Region, dx: float, dy: float) -> Region | None:
        """The region moved by (dx, dy) times its size; None: this model does not search
        (a lost person is then only found again by the detector)."""
        del region, dx, dy
        return None


class SkeletonIds:
    """Ids for skeletons that come without any (a skeleton file, the simulated child, an
    estimator that does not track): each frame's skeletons are matched to the last frame's
    by the IoU of their boxes; an unmatched one gets a new id, never reused."""

    def __init__(self) -> None:
        self._last: list[Person] = []
        self._next_id = 1

    def assign(self, skeletons: list[Skeleton]) -> list[Person]:
        """The people of one frame, lowest id first."""
        boxes = [skeleton_box(sk) for sk in skeletons]
        pairs = {j: i for i, j in match([p.box for p in self._last], boxes, MATCH_MIN_IOU)}
        people = []
        for j, sk in enumerate(skeletons):
            if j in pairs:
                person_id = self._last[pairs[j]].id
            else:
                person_id, self._next_id = self._next_id, self._next_id + 1
            people.append(Person(person_id, sk, boxes[j]))
        self._last = sorted(people, key=lambda p: p.id)
        return self._last
