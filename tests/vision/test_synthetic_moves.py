"""The movements' clip generators (server/vision/synthetic/moves/): valid skeletons, takes
that vary, and each definition of rhymes/poses.yaml kept as a fact measured on the clips
(in the image, as a camera would see them: lengths in shoulder widths)."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest
from numpy.typing import NDArray

from server.vision.skeleton import Joint
from server.vision.synthetic.clips import MOVEMENT_VIEW, Sequence
from server.vision.synthetic.moves import MOVE_GENERATORS
from server.vision.synthetic.sequences import generate_sequences

N = 12  # takes per movement
Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
# The movements' viewpoints with the camera level (within 5 degrees) and far (5-6 m, a
# nearly parallel projection): a height in the room (a fist at the shoulders, a knee
# lifted) is then a height in the image. The clips' own cameras see a point brought
# forward higher or lower than it is: looking down 20 degrees, as a robot's head camera
# does at a child, a fist held 0.2 of the height in front at shoulder height shows up to
# half a shoulder width under the shoulder; and a knee lifted 45 degrees moves up and
# forward along the ray of a camera at neck height 1.5-2 heights away, so that it hardly
# moves in the image at all.
LEVEL = dataclasses.replace(
    MOVEMENT_VIEW, pitch_deg=(-5.0, 5.0), distance_m=(5.0, 6.0), min_shoulder_px=18.0
)


@functools.cache
def _takes(name: str, n: int = N, lead: float | None = None, level: bool = False) -> list[Sequence]:
    """``n`` takes, seeded; with ``lead``, the still start lasts exactly that long; with
    ``level``, the camera is level (:data:`LEVEL`)."""
    rng = np.random.default_rng([0, 99])
    make = MOVE_GENERATORS[name]
    view = LEVEL if level else None
    if lead is None:
        return [make(rng, 3.0, view) for _ in range(n)]
    return [make(rng, 3.0, view, lead_s=(lead, lead)) for _ in range(n)]


class Track:
    """A clip as arrays: times, joints (NaN where not seen), the shoulder width, the onset."""

    def __init__(self, seq: Sequence) -> None:
        self.t = np.array([t for t, _ in seq.frames])
        xy = np.full((len(seq.frames), 18, 2), np.nan)
        for i, (_, sk) in enumerate(seq.frames):
            if sk is not None:
                xy[i, sk.present] = sk.keypoints[sk.present, :2]
        self.xy = xy
        width = np.hypot(*(xy[:, Joint.LEFT_SHOULDER] - xy[:, Joint.RIGHT_SHOULDER]).T)
        still = self.t < 0.9
        self.sw = float(np.nanmedian(width[still]))

    def j(self, joint: Joint, axis: int) -> Array:
        """One coordinate of a joint, in shoulder widths."""
        return np.asarray(self.xy[:, int(joint), axis] / self.sw)

    def still(self, joint: Joint, axis: int) -> float:
        """The joint's coordinate in the still start (the first 0.9 s)."""
        return float(np.nanmedian(self.j(joint, axis)[self.t < 0.9]))


def rises(values: Array, low: float, high: float) -> int:
    """How many times the track went from at or under ``low`` to at or over ``high``."""
    count, armed = 0, False
    for v in values[np.isfinite(values)]:
        if v <= low:
            armed = True
        elif v >= high and armed:
            count, armed = count + 1, False
    return count


def both_ways(values: Array, amplitude: float) -> int:
    """Out-and-back swings of at least ``amplitude`` about the track's median."""
    mid = float(np.nanmedian(values))
    return rises(values, mid - amplitude / 2, mid + amplitude / 2)


R, L = 0, 1
WRIST = (Joint.RIGHT_WRIST, Joint.LEFT_WRIST)
ELBOW = (Joint.RIGHT_ELBOW, Joint.LEFT_ELBOW)
SHOULDER = (Joint.RIGHT_SHOULDER, Joint.LEFT_SHOULDER)
HIP = (Joint.RIGHT_HIP, Joint.LEFT_HIP)
KNEE = (Joint.RIGHT_KNEE, Joint.LEFT_KNEE)
ANKLE = (Joint.RIGHT_ANKLE, Joint.LEFT_ANKLE)
X, Y = 0, 1  # image axes; y grows downwards


def _moving_side(tr: Track) -> int:
    """The side whose wrist moves most (relative to its shoulder)."""
    spread = []
    for s in (R, L):
        rel = np.stack([tr.j(WRIST[s], a) - tr.j(SHOULDER[s], a) for a in (X, Y)], axis=1)
        rel = rel[np.isfinite(rel).all(axis=1)]
        spread.append(float(rel.std(axis=0).sum()) if len(rel) > 2 else 0.0)
    return int(np.argmax(spread))


def _in_view(tr: Track, *joints: Joint) -> bool:
    """Whether the joints were seen in most of the movement (some takes lose a hand
    off the image edge: a real camera's view, not the movement)."""
    m = _moving(tr)
    return all(float(np.mean(np.isfinite(tr.xy[m, int(j), 0]))) > 0.6 for j in joints)


def _share(flags: list[bool]) -> float:
    return float(np.mean(flags))


# --- every generator ---------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(MOVE_GENERATORS))
def test_clips_are_valid_timed_skeletons_starting_still(name: str) -> None:
    for seq in _takes(name, 6):
        assert seq.label == name and seq.kind.startswith(f"{name}/")
        times = [t for t, _ in seq.frames]
        assert times == sorted(times) and times[0] < 0.1 and times[-1] > 3.5
        fps = (len(times) - 1) / (times[-1] - times[0])
        assert 9.0 < fps < 31.0
        seen = [sk for _, sk in seq.frames if sk is not None]
        assert len(seen) > 0.85 * len(times)
        for sk in seen:
            kp = sk.keypoints
            assert kp.shape == (18, 3) and np.isfinite(kp).all()
            pres = sk.present
            assert (kp[pres, 0] >= 0).all() and (kp[pres, 0] < 640).all()
            assert (kp[pres, 1] >= 0).all() and (kp[pres, 1] < 480).all()
        both = [sk.present[[Joint.RIGHT_SHOULDER, Joint.LEFT_SHOULDER]].all() for sk in seen]
        assert np.mean(both) > 0.9
        tr = Track(seq)
        # The still start: no wrist travels more than a fraction of a shoulder width.
        early = tr.t < 0.9
        for w in WRIST:
            for axis in (X, Y):
                v = tr.j(w, axis)[early]
                v = v[np.isfinite(v)]
                if len(v) > 3:
                    assert np.ptp(v) < 0.5, (seq.kind, w)


@pytest.mark.parametrize("name", sorted(MOVE_GENERATORS))
def test_takes_vary_and_a_seed_gives_the_same_takes(name: str) -> None:
    a = _takes(name, 8)
    rng = np.random.default_rng([0, 99])
    b = [MOVE_GENERATORS[name](rng, 3.0, None) for _ in range(8)]
    for x, y in zip(a, b, strict=True):
        assert x.kind == y.kind and len(x.frames) == len(y.frames)
        for (t1, s1), (t2, s2) in zip(x.frames, y.frames, strict=True):
            assert t1 == t2 and (s1 is None) == (s2 is None)
            if s1 is not None and s2 is not None:
                np.testing.assert_array_equal(s1.keypoints, s2.keypoints)
    tracks = [Track(s) for s in a]
    # Different people and distances (shoulder widths in pixels), frame rates, lengths.
    assert np.ptp([tr.sw for tr in tracks]) > 15
    assert len({len(s.frames) for s in a}) > 4
    # Mirrored or either-handed takes: the moving (or leading) side is not always the same.
    if name in {"wave", "beckon", "knock"}:
        assert len({_moving_side(tr) for tr in _tracks(name, 12)}) == 2


def _tracks(name: str, n: int = N, level: bool = False) -> list[Track]:
    """Takes with a still start of 1 s: the movement is under way 1.5 s in; with ``level``,
    seen by a level camera."""
    return [Track(s) for s in _takes(name, n, 1.0, level)]


def test_generate_sequences_draws_every_movement_and_keeps_the_moulinets_clips() -> None:
    old = generate_sequences(3, 2, 7, moves=0)
    new = generate_sequences(3, 2, 7)
    assert {s.label for s in old} == {"rolling_hands", "none"}
    assert {s.label for s in new} == {"rolling_hands", "none", *MOVE_GENERATORS}
    assert sum(s.label == "clap" for s in new) == 2
    for x, y in zip(old, new[: len(old)], strict=True):
        assert x.kind == y.kind and [t for t, _ in x.frames] == [t for t, _ in y.frames]


# --- each definition, measured -----------------------------------------------------------


def _moving(tr: Track) -> Mask:
    return np.asarray(tr.t > 1.5, dtype=np.bool_)  # after the still start and the arms' way in


def test_wave_a_raised_hand_swings_side_to_side_at_least_twice() -> None:
    for tr in _tracks("wave"):
        s = _moving_side(tr)
        if not _in_view(tr, WRIST[s]):
            continue
        m = _moving(tr)
        wy, sy, ey = tr.j(WRIST[s], Y), tr.j(SHOULDER[s], Y), tr.j(ELBOW[s], Y)
        late = np.isfinite(wy) & np.isfinite(sy) & (tr.t > 1.5)
        # Raised: at or over the shoulder (y up is smaller), over the elbow.
        assert np.mean(wy[late] < sy[late] + 0.15) > 0.8
        ok = late & np.isfinite(ey)
        assert np.mean(wy[ok] < ey[ok] + 0.1) > 0.9
        dx = (tr.j(WRIST[s], X) - tr.j(SHOULDER[s], X))[m]
        assert both_ways(dx, 0.25) >= 2


def test_clap_the_wrists_meet_and_part_again_at_least_twice() -> None:
    for tr in _tracks("clap"):
        d = np.hypot(*(tr.xy[:, Joint.LEFT_WRIST] - tr.xy[:, Joint.RIGHT_WRIST]).T) / tr.sw
        d = d[tr.t > 1.0]
        assert rises(-d, -0.45, -0.35) >= 2  # met (under 0.35) after being apart
        assert rises(d, 0.35, 0.45) >= 2  # and parted again


def test_flap_both_hands_rise_to_the_shoulders_and_fall_together_at_least_twice() -> None:
    for tr in _tracks("flap"):
        if not _in_view(tr, *WRIST):
            continue
        heights = [tr.j(SHOULDER[s], Y) - tr.j(WRIST[s], Y) for s in (R, L)]  # up positive
        for h in heights:
            assert rises(h, -0.5, -0.1) >= 2
        ok = np.isfinite(heights[0]) & np.isfinite(heights[1]) & (tr.t > 1.5)
        assert np.corrcoef(heights[0][ok], heights[1][ok])[0, 1] > 0.7


def test_swim_the_hands_stroke_at_least_twice() -> None:
    for tr in _tracks("swim"):
        if not _in_view(tr, *WRIST):
            continue
        for s in (R, L):
            strokes = max(
                both_ways((tr.j(WRIST[s], axis) - tr.j(SHOULDER[s], axis))[_moving(tr)], 0.4)
                for axis in (X, Y)
            )
            assert strokes >= 2


def test_climb_the_hands_reach_above_the_head_in_turn() -> None:
    # A level camera: one looking up at the lower hand, held forward, sees it higher.
    for tr in _tracks("climb", level=True):
        if not _in_view(tr, *WRIST):
            continue
        nose = tr.j(Joint.NOSE, Y)
        above = [nose - tr.j(WRIST[s], Y) for s in (R, L)]  # the wrist over the nose
        for a in above:
            assert np.nanmax(a) > 0.2 and both_ways(a[_moving(tr)], 0.4) >= 2
        ok = np.isfinite(above[0]) & np.isfinite(above[1])
        one_up = ok & ((above[0] > 0.6) | (above[1] > 0.6))
        assert np.mean(np.abs(above[0][one_up] - above[1][one_up]) > 0.3) > 0.8


def test_beckon_one_forearm_drawn_in_and_out_at_least_twice() -> None:
    for tr in _tracks("beckon"):
        s = _moving_side(tr)
        m = _moving(tr)
        rel = [(tr.j(WRIST[s], a) - tr.j(SHOULDER[s], a))[m] for a in (X, Y)]
        assert max(both_ways(r, 0.2) for r in rel) >= 2
        # The other hand stays at rest.
        other = tr.j(WRIST[1 - s], Y)[m] - tr.j(SHOULDER[1 - s], Y)[m]
        assert np.nanstd(other) < 0.15


def test_knock_a_fist_held_up_at_shoulder_or_head_height() -> None:
    for tr in _tracks("knock", level=True):
        m = _moving(tr)
        s = int(
            np.argmin([np.nanmedian((tr.j(WRIST[k], Y) - tr.j(SHOULDER[k], Y))[m]) for k in (R, L)])
        )
        if not _in_view(tr, WRIST[s]):
            continue
        late = tr.t > 1.5
        wy, sy, ny = tr.j(WRIST[s], Y), tr.j(SHOULDER[s], Y), tr.j(Joint.NOSE, Y)
        ok = late & np.isfinite(wy) & np.isfinite(sy) & np.isfinite(ny)
        assert np.mean((wy[ok] < sy[ok] + 0.35) & (wy[ok] > ny[ok] - 0.6)) > 0.85


def test_jump_the_hips_and_feet_rise_above_where_they_stood() -> None:
    for tr in _tracks("jump"):
        for side in (R, L):
            hip = tr.still(HIP[side], Y) - tr.j(HIP[side], Y)  # up positive
            assert np.nanmax(hip) > 0.12
        ankle = [tr.still(ANKLE[s], Y) - tr.j(ANKLE[s], Y) for s in (R, L)]
        if np.isfinite(ankle[0]).sum() > 0.5 * len(tr.t):  # the feet in the image
            both_up = np.fmin(ankle[0], ankle[1])
            assert np.nanmax(both_up) > 0.1


def test_march_the_knees_lift_in_turn_each_at_least_twice() -> None:
    for tr in _tracks("march", level=True):
        # The knee, or the foot below it, rises (seen by a level camera: one looking down
        # at a knee coming forward sees it rise less, or drop).
        lift = [
            np.fmax(
                tr.still(KNEE[s], Y) - tr.j(KNEE[s], Y), tr.still(ANKLE[s], Y) - tr.j(ANKLE[s], Y)
            )
            for s in (R, L)
        ]
        for up in lift:
            assert rises(up, 0.04, 0.12) >= 2
        # In turn: while one knee is up, the other is down. (Not a correlation of the two
        # tracks: each is flat half the time, and the estimator's noise on a small, far
        # figure hides an anti-correlation that is there.)
        ok = np.isfinite(lift[0]) & np.isfinite(lift[1]) & (tr.t > 1.5)
        one_up = ok & (np.fmax(lift[0], lift[1]) > 0.15)
        assert one_up.sum() > 5
        assert np.mean(np.abs(lift[0][one_up] - lift[1][one_up]) > 0.1) > 0.8
        neck = tr.j(Joint.NECK, X)
        assert np.nanmax(np.abs(neck - tr.still(Joint.NECK, X))) < 0.5  # in place


def test_jumping_jacks_arms_up_as_the_feet_go_apart_at_least_twice() -> None:
    for tr in _tracks("jumping_jacks"):
        nose = tr.j(Joint.NOSE, Y)
        for s in (R, L):
            assert rises(nose - tr.j(WRIST[s], Y), -0.5, 0.1) >= 2  # over the head and down
        apart = np.abs(tr.j(ANKLE[L], X) - tr.j(ANKLE[R], X))
        up = nose - (tr.j(WRIST[R], Y) + tr.j(WRIST[L], Y)) / 2
        ok = np.isfinite(apart) & np.isfinite(up) & (tr.t > 1.5)
        if ok.sum() > 10:  # the feet in the image
            assert np.corrcoef(apart[ok], up[ok])[0, 1] > 0.4
            assert both_ways(apart[np.isfinite(apart)], 0.3) >= 2


def test_bow_the_neck_goes_down_and_up_the_wrists_above_the_knees() -> None:
    for tr in _tracks("bow"):
        drop = tr.j(Joint.NECK, Y) - tr.still(Joint.NECK, Y)  # down positive
        assert np.nanmax(drop) > 0.25
        deepest = int(np.nanargmax(drop))
        assert np.nanmin(drop[deepest:]) < 0.12  # and back up
        for s in (R, L):
            w, k = tr.j(WRIST[s], Y), np.fmax(tr.j(KNEE[R], Y), tr.j(KNEE[L], Y))
            ok = np.isfinite(w) & np.isfinite(k)
            # Above the knees in the room; the camera looking down shows a hand held forward
            # a little lower.
            assert (w[ok] < k[ok] + 0.1).all()


def test_touch_toes_a_wrist_goes_below_the_knees_and_the_body_comes_back_up() -> None:
    for tr in _tracks("touch_toes"):
        knee = np.fmin(tr.j(KNEE[R], Y), tr.j(KNEE[L], Y))  # the higher knee
        low = np.fmax(tr.j(WRIST[R], Y), tr.j(WRIST[L], Y)) - knee
        assert np.nanmax(low) > 0.1
        drop = tr.j(Joint.NECK, Y) - tr.still(Joint.NECK, Y)
        deepest = int(np.nanargmax(drop))
        assert np.nanmin(drop[deepest:]) < 0.15


def test_whole_body_takes_show_the_legs() -> None:
    for name in ("jump", "march", "jumping_jacks", "bow", "touch_toes"):
        shown: list[bool] = []
        for tr in _tracks(name):
            knees = np.isfinite(tr.xy[:, list(KNEE), 0]).all(axis=1)
            shown.append(float(np.mean(knees)) > 0.8)
        assert _share(shown) > 0.8, name
