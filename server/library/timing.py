"""A line's gesture timed to its words: the robot moves while it sings, and stops with it.

Takes a gesture as written (``rhymes/poses.yaml``, at speed 1) and how long the line's words
last (its recording's span, or the text-to-speech estimate); gives a :class:`Timed`: the
gesture the robot plays and when, from the gesture's start, the words begin:

- a movement (a gesture whose keyframes repeat a cycle) reaches its first posture, then the
  words begin, sung over the cycles; it goes on for as many cycles as the words need, each
  at its written pace, so a long line is not a slowed-down clap;
- any other gesture (a static pose's reach, a bow) starts with the words and is slowed so
  that it ends with them, at most :data:`MAX_SLOWER` times slower (a reach stretched further
  reads as hesitation); a pose is then held.

A gesture longer than its words is left as written (the movement goes on a little after the
last word): cutting it would show the child half a movement, and speeding it up would break
the speed cap. Slowing a gesture or repeating its
cycle never makes a joint faster than written, and the result is checked against Pepper's
envelope again as any gesture is (:class:`~server.library.gestures.Gesture`).
"""

from __future__ import annotations

from dataclasses import dataclass

from server.library.gestures import Gesture, Keyframe

CHARS_PER_S = 12.0  # a slow, clear voice for children: the estimate, not a measure
MAX_SLOWER = 2.0  # the slowest a reach is stretched to meet its words
MAX_CYCLES = 12  # a bound on the cycles added, whatever the words say
_SAME = 1e-6  # radians: two keyframes at the same angles are the same posture


@dataclass(frozen=True)
class Timed:
    """A line's gesture timed to its words, at speed 1.

    Attributes:
        gesture: what the robot plays.
        words_at_s: seconds from the gesture's start to the first word.
    """

    gesture: Gesture
    words_at_s: float

    @property
    def duration_s(self) -> float:
        """Seconds the gesture lasts (the words end within it, or it ends before them)."""
        return self.gesture.duration_s


def speech_duration_s(text: str, chars_per_s: float = CHARS_PER_S) -> float:
    """How long saying ``text`` takes, roughly: a slow, clear voice for children."""
    return 0.4 + len(text) / chars_per_s


def timed_to_words(gesture: Gesture, words_s: float) -> Timed:
    """The gesture the robot plays while saying words that last ``words_s`` seconds.

    Args:
        gesture: the line's gesture as written, at speed 1.
        words_s: how long the line's words last; 0 or less leaves the gesture as written.
    """
    period = cycle_length(gesture)
    if period is not None:
        words_at = gesture.keyframes[0].t  # the reach into the movement, then the words
        return Timed(_repeated(gesture, period, words_at + words_s), words_at)
    if words_s <= gesture.duration_s:
        return Timed(gesture, 0.0)
    factor = min(words_s / gesture.duration_s, MAX_SLOWER)
    slowed = [Keyframe(t=kf.t * factor, angles=dict(kf.angles)) for kf in gesture.keyframes]
    return Timed(Gesture(keyframes=slowed), 0.0)


def cycle_length(gesture: Gesture) -> int | None:
    """How many keyframes a movement's cycle has, or None for a gesture that does not repeat.

    The first keyframe is the reach into the movement; from it on, a cycle of ``p`` keyframes
    repeats when every keyframe equals the one ``p`` before it at the same interval, at least
    twice over (one pass is a path, not a cycle).
    """
    frames = gesture.keyframes
    for p in range(2, len(frames) // 2 + 1):
        if all(_same(frames[i], frames[i - p]) for i in range(p, len(frames))):
            steps = [frames[i].t - frames[i - 1].t for i in range(1, len(frames))]
            if all(abs(steps[i] - steps[i - p]) < 1e-6 for i in range(p, len(steps))):
                return p
    return None


def _same(a: Keyframe, b: Keyframe) -> bool:
    return a.angles.keys() == b.angles.keys() and all(
        abs(a.angles[name] - b.angles[name]) <= _SAME for name in a.angles
    )


def _repeated(gesture: Gesture, period: int, until_s: float) -> Gesture:
    """The movement with whole cycles added until it lasts ``until_s`` seconds."""
    frames = list(gesture.keyframes)
    cycle = frames[-period:]
    # The time from one keyframe to the next, through the cycle, as written.
    steps = [frames[-period + i].t - frames[-period + i - 1].t for i in range(period)]
    added = 0
    while frames[-1].t < until_s and added < MAX_CYCLES:
        for frame, step in zip(cycle, steps, strict=True):
            frames.append(Keyframe(t=frames[-1].t + step, angles=dict(frame.angles)))
        added += 1
    return Gesture(keyframes=frames)
