"""Which person in view is the session's child: chosen once, never switched silently.

Rules (the dashboard is told of each change by a :class:`ChildNotice`):

- **Default**: with no child chosen yet, the first frame with anybody in view takes the
  person in front of the robot: the one nearest the middle of the picture, among those not
  far smaller than the largest (someone in the background). When a session starts it
  chooses again this way, unless the therapist picked someone who is in view.
- **Therapist's pick**: :meth:`ChildLock.pick` with a person id in view (a click on their
  skeleton in the dashboard's live view) makes them the child from the next frame on.
- **Lost**: when the child's track vanishes the child is *not in view* (the game's attention
  pause applies), even if others are: their skeletons are never given as the child's.
- **Re-acquired automatically** only when exactly one person has appeared since the child
  was lost (a track id newer than every id seen before the loss), they appeared within
  one child-size of where the child was last seen, and their body matches the child's
  (server/vision/child/body_match.py: their size there): the child walking back in.
  Anybody already in view when the child left (the therapist beside them) is never taken.
- **The lock never transfers**: the tracker may give a lost id back to whoever turns up at
  the same place, or keep it on whoever steps into the child's place in the frame the child
  leaves. An id whose body changes size from one frame to the next, torso and shoulders
  alike (server/vision/child/body_match.py), is someone else; when the child's id comes back after more than
  :data:`GAP_FRAMES` frames, it is the child again only if the body matches too. Otherwise (an adult stepping
  in, the child's body not measurable) nobody is judged and the dashboard asks whether this
  is the child; the therapist's pick settles it. In every other case the child stays lost
  until the therapist picks.
- **A pick that cannot be honoured** (the person left before the next frame) is said so
  (``child_pick_failed``).
"""

from __future__ import annotations

import concurrent.futures
import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass, field

from server.i18n.catalogue import N_
from server.snapshot import Snapshot
from server.vision.child.body_match import BodyMemory
from server.vision.observation import Box, ChildState, Person, box_centre, box_size

# Re-acquisition radius, in the child's last box size (its larger side).
REACQUIRE_RADIUS = 1.0
# The child's id missing for more than this many frames: who comes back is checked.
GAP_FRAMES = 3
# Someone less than this share of the largest person's size is in the background.
BACKGROUND_SHARE = 0.5
# Two bodies whose lowest points lie within this share of the largest person's size stand
# about as near the camera.
SAME_DEPTH = 0.1


@dataclass(frozen=True, slots=True)
class ChildNotice:
    """A change of who the child is, for the dashboard's alerts.

    Attributes:
        kind: ``child_chosen``, ``child_picked``, ``child_lost`` or ``child_reacquired``.
        message: one sentence for the therapist, in English (marked for the catalogue), its
            ``{person}`` filled in from ``values``.
        values: the sentence's values.
    """

    kind: str
    message: str
    values: dict[str, object] = field(default_factory=dict)

    @property
    def text(self) -> str:
        """The sentence filled in."""
        return self.message.format(**self.values)


def someone_near(people: Sequence[Person], child_id: int | None) -> bool:
    """Whether another person is within a child's size of the child (guiding their arms,
    holding them): the robot then moves nothing near them (server/game/prompting/guided.py)."""
    child = next((p for p in people if p.id == child_id), None)
    if child is None:
        return False
    (cx, cy), reach = box_centre(child.box), max(box_size(child.box), 1.0)
    for other in people:
        if other.id == child_id:
            continue
        ox, oy = box_centre(other.box)
        if math.hypot(ox - cx, oy - cy) <= reach:
            return True
    return False


def default_child(people: Sequence[Person], image_width: float | None = None) -> Person | None:
    """The person in front of the robot, None when nobody.

    Among those at least :data:`BACKGROUND_SHARE` of the largest's size (the others are in the
    background): the one nearest the middle of the picture (the camera looks where the robot
    faces). When the picture's width is not known (skeletons replayed or simulated), the one
    nearest the camera: whose body reaches lowest in the picture, where the floor is nearest,
    not the largest (an adult beside a child is larger, not nearer); of two about as near,
    the one in view first.
    """
    if not people:
        return None
    largest = max(box_size(p.box) for p in people)
    near = [p for p in people if box_size(p.box) >= BACKGROUND_SHARE * largest]
    if image_width is None:
        lowest = max(p.box[3] for p in near)
        level = [p for p in near if lowest - p.box[3] <= SAME_DEPTH * largest]
        return min(level, key=lambda p: p.id)
    return min(near, key=lambda p: abs(box_centre(p.box)[0] - image_width / 2))


class ChildLock:
    """The session's child among the people in view (module docstring for the rules).

    :meth:`choose` runs on the pipeline thread once per frame; :meth:`pick` and
    :meth:`follow_state` come from the event loop. Thread-safe.
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._child_id: int | None = None
        self._state: ChildState = "waiting"
        self._picked = False
        self._pending_pick: int | None = None
        self._pick_answer: concurrent.futures.Future[bool] | None = None
        self._rechoose = False
        self._session: str | None = None
        self._last_box: Box | None = None
        self._newest_before_loss = 0
        self._newest_seen = 0
        self._in_view: frozenset[int] = frozenset()
        self._body = BodyMemory()
        self._missing = 0  # frames since the child was last in view
        self._asked: int | None = None  # the candidate the dashboard was asked about

    @property
    def child_id(self) -> int | None:
        """The child's person id, None before anybody was chosen."""
        return self._child_id

    @property
    def state(self) -> ChildState:
        """``locked`` (in view), ``lost`` or ``waiting`` (nobody chosen yet)."""
        return self._state

    def in_view(self) -> frozenset[int]:
        """The ids of the people on the latest frame."""
        return self._in_view

    def pick(self, person_id: int) -> concurrent.futures.Future[bool]:
        """The therapist says this person is the child (applied from the next frame).

        Returns:
            Settled on the next frame: True when the pick took effect, False when the
            person had left by then (or a newer pick replaced this one).

        Raises:
            KeyError: nobody with this id is in view.
        """
        answer: concurrent.futures.Future[bool] = concurrent.futures.Future()
        with self._lock:
            if person_id not in self._in_view:
                raise KeyError(person_id)
            self._pending_pick = person_id
            replaced, self._pick_answer = self._pick_answer, answer
        if replaced is not None:
            replaced.set_result(False)
        return answer

    def follow_state(self, state: Snapshot) -> None:
        """The game's state: a session that starts playing chooses its child (the default)."""
        session, status = state.session_id, state.status
        if status == "running" and session is not None and session != self._session:
            with self._lock:
                self._session = str(session)
                self._rechoose = True

    def choose(
        self, people: Sequence[Person], image_width: float | None = None
    ) -> tuple[Person | None, list[ChildNotice]]:
        """The child among this frame's people (None when not in view) and what changed.

        Args:
            people: everyone in view on this frame.
            image_width: the picture's width in pixels, for who is in front of the robot.
        """
        by_id = {p.id: p for p in people}
        with self._lock:
            self._in_view = frozenset(by_id)
            pick, self._pending_pick = self._pending_pick, None
            answer, self._pick_answer = self._pick_answer, None
            rechoose, self._rechoose = self._rechoose, False
        notices: list[ChildNotice] = []
        if pick is not None and pick not in by_id:
            notices.append(
                ChildNotice(
                    "child_pick_failed",
                    N_(
                        "Person {person} left the view before the pick took effect: pick again "
                        "once they are back.",
                    ),
                    {"person": pick},
                )
            )
        if pick is not None and pick in by_id:
            self._lock_on(by_id[pick], picked=True)
            notices.append(
                ChildNotice(
                    "child_picked",
                    N_(
                        "Person {person} is the child now (picked on the live view).",
                    ),
                    {"person": pick},
                )
            )
        if answer is not None:  # after the lock: whoever reads the lock on the answer sees it
            answer.set_result(pick in by_id)
        # Who was followed before a new session chose again: the same person chosen again
        # is no news (the therapist saw "taken as the child" when it happened).
        before: int | None = None
        if answer is None and rechoose and not (self._picked and self._child_id in by_id):
            before = self._child_id
            self._child_id, self._state, self._picked = None, "waiting", False
        child: Person | None = None
        if self._child_id is None:
            child = default_child(people, image_width)
            if child is not None:
                self._lock_on(child, picked=False)
            if child is not None and child.id != before:
                notices.append(
                    ChildNotice(
                        "child_chosen",
                        N_(
                            "Person {person}, in front of the robot, is taken as the child; "
                            "click another skeleton on the live view to change.",
                        ),
                        {"person": child.id},
                    )
                )
        elif self._child_id in by_id and self._body.jumped(by_id[self._child_id].skeleton):
            # The id went to a body of another size from one frame to the next: someone else
            # took the child's place in the picture (and the tracker's id with it).
            self._state = "lost"
            self._ask(by_id[self._child_id], notices)
        elif self._child_id in by_id and self._missing <= GAP_FRAMES:
            child = by_id[self._child_id]
            self._state, self._last_box = "locked", child.box
        elif self._child_id in by_id:
            # The id is back after a gap: the tracker may have handed it to someone else.
            child = self._confirm(by_id[self._child_id], notices)
        else:
            if self._state == "locked":
                self._state = "lost"
                self._newest_before_loss = self._newest_seen
                notices.append(
                    ChildNotice(
                        "child_lost",
                        N_(
                            "The child (person {person}) is out of view: the game waits "
                            "for them. Others in view are not judged; pick the child on the live "
                            "view if they are back under another number.",
                        ),
                        {"person": self._child_id},
                    )
                )
            child = self._reacquire(people, notices)
            if child is not None:
                notices.append(
                    ChildNotice(
                        "child_reacquired",
                        N_(
                            "Person {person} came into view where the child left and is taken "
                            "as the child; pick on the live view if that is wrong.",
                        ),
                        {"person": child.id},
                    )
                )
        self._newest_seen = max([self._newest_seen, *by_id])
        if child is not None:
            self._missing = 0
            self._body.remember(child.skeleton)
        else:
            self._missing += 1
        return child, notices

    def _lock_on(self, person: Person, *, picked: bool, same_child: bool = False) -> None:
        if not same_child:
            self._body.clear()  # chosen or picked afresh: their size from now on
        self._child_id, self._state, self._picked = person.id, "locked", picked
        self._last_box = person.box
        self._asked = None
        self._missing = 0

    def _confirm(self, person: Person, notices: list[ChildNotice]) -> Person | None:
        """The child's id is back after a gap: the child if the body matches, else ask."""
        if self._body.matches(person.skeleton):
            self._state, self._last_box, self._asked = "locked", person.box, None
            return person
        self._state = "lost"
        self._ask(person, notices)
        return None

    def _ask(self, person: Person, notices: list[ChildNotice]) -> None:
        """Ask the therapist, once per candidate, whether ``person`` is the child."""
        if self._asked == person.id:
            return
        self._asked = person.id
        notices.append(
            ChildNotice(
                "child_unconfirmed",
                N_(
                    "Is person {person} the child? They are where the child left but do not "
                    "look like them (their size there): nobody is judged until you click the child's "
                    "skeleton on the live view.",
                ),
                {"person": person.id},
            )
        )

    def _reacquire(self, people: Sequence[Person], notices: list[ChildNotice]) -> Person | None:
        """The only newcomer since the loss, if they appeared near the child's last place and
        their body matches the child's (else the therapist is asked)."""
        newcomers = [p for p in people if p.id > self._newest_before_loss]
        if len(newcomers) != 1 or self._last_box is None:
            return None
        person = newcomers[0]
        (x0, y0), (x1, y1) = box_centre(self._last_box), box_centre(person.box)
        if math.hypot(x1 - x0, y1 - y0) > REACQUIRE_RADIUS * max(box_size(self._last_box), 1.0):
            return None
        if not self._body.matches(person.skeleton):
            self._ask(person, notices)
            return None
        # The same child under a new number: their print goes on.
        self._lock_on(person, picked=self._picked, same_child=True)
        return person
