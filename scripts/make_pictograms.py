"""Draw one pictogram per pose of the library, and the tablet's cues, as SVG files.

    python scripts/make_pictograms.py [--rhymes DIR] [--out DIR]

A friendly stick figure seen from the front, driven by the pose's gesture (its last keyframe;
for a movement, the keyframe furthest from where the gesture starts) through the same
forward kinematics as the on-screen robot,
overridden by the pose's ``figure`` where a child's body bends further than Pepper's. Arms
that point at the viewer vanish in a front view: such a pose is drawn turned (its figure's
``turn``), with an arrow past the hands saying where they reach. Big, thick, high-contrast
shapes: readable by a child at 1 m from a 10-inch tablet. The tablet's cues are drawn here
too, in the same style: the reward star (praise), the waving hand ("your turn") and three
stars (all done). A movement also gets a picture that moves, ``<id>-moving.svg``: its two
most different keyframes in turn (CSS inside the SVG, nothing for the tablet to run or
download; still where the reader asks for reduced motion), which the tablet shows for the
line; the reports keep the still one. The output is committed (web/static/pictograms); run this again after
editing rhymes/poses.yaml.
"""

from __future__ import annotations

import argparse
import logging
import math
import sys
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO_ROOT))

from server.library.poses import Pose, load_poses  # noqa: E402
from server.paths import PICTOGRAMS_DIR, RHYMES_DIR  # noqa: E402
from server.robot.kinematics import (  # noqa: E402
    HEAD_CENTRE,
    HEAD_RADIUS,
    HIP_HALF_WIDTH,
    HIP_Z,
    SHOULDER_HALF_WIDTH,
    Vec3,
    arm_points,
    project_front,
)

logger = logging.getLogger(__name__)

SIZE = 400
SCALE = 265.0  # pixels per metre
ORIGIN = (SIZE / 2, 158.0)  # where the point between the shoulders lands
FEET_Z = -0.75
INK = "#1d2b53"
SHIRT = "#2f80ed"
TROUSERS = "#27408b"
SKIN = "#ffd29d"
BACKGROUND = "#fff4d6"
ACCENT = "#ff7a1a"
LIMB = 30
OUTLINE = 8
# An arm whose hand is this much of its length nearer the viewer than its shoulder, in a front
# view, points at the viewer: the pictogram then shows where it reaches with an arrow.
REACH_DEPTH = 0.6
REACH_ROOM = 60  # pixels the figure moves away from its arrow, to leave the arrow room


def _xy(p: Vec3, turn: float) -> tuple[float, float]:
    right, up, _ = project_front(p, turn)
    return round(ORIGIN[0] + right * SCALE, 1), round(ORIGIN[1] - up * SCALE, 1)


def _limb(points: list[tuple[float, float]], colour: str, width: int = LIMB) -> str:
    d = " ".join(f"{x},{y}" for x, y in points)
    outline = (
        f'<polyline points="{d}" fill="none" stroke="{INK}" stroke-width="{width + OUTLINE}" '
        'stroke-linecap="round" stroke-linejoin="round"/>'
    )
    inner = (
        f'<polyline points="{d}" fill="none" stroke="{colour}" stroke-width="{width}" '
        'stroke-linecap="round" stroke-linejoin="round"/>'
    )
    return outline + inner


def _circle(c: tuple[float, float], r: float, fill: str, stroke_width: int = 6) -> str:
    return (
        f'<circle cx="{c[0]}" cy="{c[1]}" r="{round(r, 1)}" fill="{fill}" '
        f'stroke="{INK}" stroke-width="{stroke_width}"/>'
    )


def _head(turn: float) -> str:
    cx, cy = _xy(HEAD_CENTRE, turn)
    r = HEAD_RADIUS * SCALE
    shift = math.sin(turn) * r * 0.35  # the face follows the turn a little
    eye_y = cy - r * 0.12
    parts = [_circle((cx, cy), r, SKIN, 7)]
    for dx in (-0.38, 0.38):
        parts.append(
            f'<circle cx="{round(cx + dx * r + shift, 1)}" cy="{round(eye_y, 1)}" '
            f'r="{round(r * 0.12, 1)}" fill="{INK}"/>'
        )
    mx, my = cx + shift, cy + r * 0.3
    parts.append(
        f'<path d="M {round(mx - r * 0.4, 1)} {round(my, 1)} Q {round(mx, 1)} '
        f'{round(my + r * 0.35, 1)} {round(mx + r * 0.4, 1)} {round(my, 1)}" fill="none" '
        f'stroke="{INK}" stroke-width="7" stroke-linecap="round"/>'
    )
    return "".join(parts)


def _body(turn: float) -> str:
    squeeze = math.cos(turn)
    corners = [
        (0.0, SHOULDER_HALF_WIDTH * squeeze, 0.02),
        (0.0, HIP_HALF_WIDTH * squeeze, HIP_Z),
        (0.0, -HIP_HALF_WIDTH * squeeze, HIP_Z),
        (0.0, -SHOULDER_HALF_WIDTH * squeeze, 0.02),
    ]
    pts = " ".join(f"{x},{y}" for x, y in (_xy(c, 0.0) for c in corners))
    legs = []
    for side in (1, -1):
        hip = (0.0, side * HIP_HALF_WIDTH * 0.6 * squeeze, HIP_Z)
        foot = (0.0, side * HIP_HALF_WIDTH * 0.9 * squeeze, FEET_Z)
        legs.append(_limb([_xy(hip, 0.0), _xy(foot, 0.0)], TROUSERS, LIMB + 4))
    torso = (
        f'<polygon points="{pts}" fill="{SHIRT}" stroke="{INK}" stroke-width="{OUTLINE}" '
        'stroke-linejoin="round"/>'
    )
    return "".join(legs) + torso


def _distance(a: dict[str, float], b: dict[str, float]) -> float:
    return sum(abs(a[j] - b.get(j, 0.0)) for j in a if "Shoulder" in j or "Elbow" in j)


def _frames(pose: Pose) -> list[dict[str, float]]:
    """The postures a pose's picture shows: a held pose's last keyframe; a movement's two
    most different keyframes (its first and the one furthest from it), the further from
    the start of the gesture first (the still picture's)."""
    keyframes = [dict(kf.angles) for kf in pose.gesture.keyframes]
    if pose.kind != "movement" or len(keyframes) < 2:
        frames = [keyframes[-1]]
    else:
        far = max(keyframes, key=lambda k: _distance(k, keyframes[0]))
        frames = [far, keyframes[0]]
    if pose.figure is not None:
        for frame in frames:
            frame.update(pose.figure.angles)
    return frames


def _pose_angles(pose: Pose) -> dict[str, float]:
    return _frames(pose)[0]


def _arms(pose: Pose, turn: float, raised: bool, angles: dict[str, float] | None = None) -> str:
    """The arms whose hands are above the head's centre (``raised``) or the others."""
    angles = angles if angles is not None else _pose_angles(pose)
    arms = []
    for side in ("L", "R"):
        shoulder, elbow, hand = arm_points(angles, side)
        if (hand[2] > HEAD_CENTRE[2]) != raised:
            continue
        depth = project_front(hand, turn)[2] + project_front(elbow, turn)[2]
        arms.append((depth, side, [_xy(p, turn) for p in (shoulder, elbow, hand)]))
    parts = []
    for _, side, (s, e, h) in sorted(arms):  # the farther arm first
        finger = pose.figure is not None and pose.figure.finger == side
        # Nearer hands look bigger: the only depth cue a flat front view has.
        near = 1.0 + 1.2 * max(0.0, project_front(arm_points(angles, side)[2], turn)[2])
        parts.append(_limb([s, e, h], SHIRT))
        if finger:
            parts.append(_limb([h, (h[0], h[1] - 52)], SKIN, 13))
        parts.append(_circle(h, LIMB * (0.6 if finger else 0.75) * near, SKIN))
    return "".join(parts)


def _motion_marks(pose: Pose, turn: float) -> str:
    """Two circular arrows around the hands: this pose is a movement."""
    angles = _pose_angles(pose)
    hands = [_xy(arm_points(angles, side)[2], turn) for side in ("L", "R")]
    cx = (hands[0][0] + hands[1][0]) / 2
    cy = (hands[0][1] + hands[1][1]) / 2
    r = 70
    arc = (
        f'<path d="M {cx - r} {cy} A {r} {r} 0 1 1 {cx} {cy + r}" fill="none" '
        f'stroke="{ACCENT}" stroke-width="12" stroke-linecap="round"/>'
    )
    tip = (
        f'<polygon points="{cx - 18},{cy + r - 16} {cx + 10},{cy + r} {cx - 18},{cy + r + 16}" '
        f'fill="{ACCENT}"/>'
    )
    return arc + tip


def _reaching(pose: Pose) -> bool:
    """Whether a held pose's arms both point at the viewer (forward, towards the child); a
    movement has its own marks."""
    if pose.kind != "static":
        return False
    angles = _pose_angles(pose)
    for side in ("L", "R"):
        shoulder, _, hand = arm_points(angles, side)
        length = math.dist(shoulder, hand)
        if (
            length == 0
            or project_front(hand)[2] - project_front(shoulder)[2] < REACH_DEPTH * length
        ):
            return False
    return True


def _reach_arrow(pose: Pose, turn: float) -> str:
    """A big arrow past the nearer hand, along the arm: "reach out this way"."""
    angles = _pose_angles(pose)
    side = max(("L", "R"), key=lambda s: project_front(arm_points(angles, s)[2], turn)[2])
    shoulder, _, hand = (_xy(p, turn) for p in arm_points(angles, side))
    dx, dy = hand[0] - shoulder[0], hand[1] - shoulder[1]
    norm = math.hypot(dx, dy) or 1.0
    ux, uy = dx / norm, dy / norm
    start = (hand[0] + ux * 42, hand[1] + uy * 42)
    tip = (hand[0] + ux * 120, hand[1] + uy * 120)
    base = (tip[0] - ux * 34, tip[1] - uy * 34)
    wing = (-uy * 26, ux * 26)
    head = " ".join(
        f"{round(x, 1)},{round(y, 1)}"
        for x, y in (
            tip,
            (base[0] + wing[0], base[1] + wing[1]),
            (base[0] - wing[0], base[1] - wing[1]),
        )
    )
    return (
        f'<line x1="{round(start[0], 1)}" y1="{round(start[1], 1)}" x2="{round(base[0], 1)}" '
        f'y2="{round(base[1], 1)}" stroke="{ACCENT}" stroke-width="16" stroke-linecap="round"/>'
        f'<polygon points="{head}" fill="{ACCENT}" stroke="{ACCENT}" stroke-width="6" '
        'stroke-linejoin="round"/>'
    )


def _svg(title: str, body: str) -> str:
    return (
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {SIZE} {SIZE}" '
        f'width="{SIZE}" height="{SIZE}" role="img" aria-label="{title}">'
        f"<title>{title}</title>"
        f'<rect x="6" y="6" width="{SIZE - 12}" height="{SIZE - 12}" rx="48" '
        f'fill="{BACKGROUND}" stroke="{INK}" stroke-width="6"/>'
        f"{body}</svg>\n"
    )


def _figure(pose: Pose, turn: float, angles: dict[str, float] | None = None) -> str:
    # Raised hands go behind the head: hands on the head then rest on it, not on the face.
    return (
        _body(turn)
        + _arms(pose, turn, True, angles)
        + _head(turn)
        + _arms(pose, turn, False, angles)
    )


# The moving picture: each posture shown in turn, half the beat each (a beat of the slow
# song, about 1.2 s), switched rather than faded so the child sees two clear pictures.
MOVING_STYLE = (
    "<style>"
    "@keyframes first{0%,49.9%{opacity:1}50%,100%{opacity:0}}"
    "@keyframes second{0%,49.9%{opacity:0}50%,100%{opacity:1}}"
    ".first{animation:first 1.2s infinite}"
    ".second{opacity:0;animation:second 1.2s infinite}"
    "@media (prefers-reduced-motion:reduce){.first,.second{animation:none}}"
    "</style>"
)


def render_moving(pose: Pose) -> str:
    """The SVG text of a movement's moving picture: its two postures in turn."""
    turn = pose.figure.turn if pose.figure is not None else 0.0
    first, second = _frames(pose)[:2]
    body = (
        MOVING_STYLE
        + f'<g class="first">{_figure(pose, turn, first)}</g>'
        + f'<g class="second">{_figure(pose, turn, second)}</g>'
    )
    return _svg(pose.label("en").replace("'", ""), body)


def render_pose(pose: Pose) -> str:
    """The SVG text of one pose's pictogram."""
    turn = pose.figure.turn if pose.figure is not None else 0.0
    body = _figure(pose, turn)
    if pose.kind == "movement":
        body += _motion_marks(pose, turn)
    if _reaching(pose):
        body += _reach_arrow(pose, turn)
        shift = -REACH_ROOM if turn >= 0 else REACH_ROOM
        body = f'<g transform="translate({shift} 0)">{body}</g>'
    return _svg(pose.label("en").replace("'", ""), body)


def _star(cx: float, cy: float, outer: float, *, face: bool) -> str:
    """A five-pointed yellow star, smiling if ``face``."""
    inner = outer * 75 / 170
    pts = []
    for i in range(10):
        r = outer if i % 2 == 0 else inner
        a = -math.pi / 2 + i * math.pi / 5
        pts.append(f"{round(cx + r * math.cos(a), 1)},{round(cy + r * math.sin(a), 1)}")
    width = f"{max(6.0, outer / 17):.3g}"
    star = (
        f'<polygon points="{" ".join(pts)}" fill="#ffd23f" stroke="{INK}" '
        f'stroke-width="{width}" stroke-linejoin="round"/>'
    )
    if not face:
        return star
    k = outer / 170
    return star + (
        f'<circle cx="{round(cx - 28 * k, 1)}" cy="{round(cy - 10 * k, 1)}" r="{11 * k:g}" '
        f'fill="{INK}"/>'
        f'<circle cx="{round(cx + 28 * k, 1)}" cy="{round(cy - 10 * k, 1)}" r="{11 * k:g}" '
        f'fill="{INK}"/>'
        f'<path d="M {round(cx - 38 * k, 1)} {round(cy + 22 * k, 1)} Q {round(cx, 1)} '
        f'{round(cy + 62 * k, 1)} {round(cx + 38 * k, 1)} {round(cy + 22 * k, 1)}" fill="none" '
        f'stroke="{INK}" stroke-width="{width}" stroke-linecap="round"/>'
    )


def _dots(dots: tuple[tuple[int, int, int], ...]) -> str:
    return "".join(f'<circle cx="{x}" cy="{y}" r="{r}" fill="{ACCENT}"/>' for x, y, r in dots)


def _bare_svg(title: str, body: str) -> str:
    """An SVG with no card behind it (the page frames it)."""
    return (
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {SIZE} {SIZE}" '
        f'width="{SIZE}" height="{SIZE}" role="img" aria-label="{title}">'
        f"<title>{title}</title>{body}</svg>\n"
    )


def render_reward() -> str:
    """The SVG text of the reward picture: a big smiling star."""
    sparkles = _dots(((60, 70, 14), (345, 85, 11), (330, 330, 15), (70, 320, 10)))
    return _svg("Bravo", sparkles + _star(SIZE / 2, SIZE / 2 + 10, 170, face=True))


def render_your_turn() -> str:
    """The "your turn" cue: an open hand, raised and waving (two motion arcs beside it)."""
    fingers = []
    # (x of the finger's middle, its top, its tilt in degrees): a slightly fanned open hand.
    for x, top, tilt in ((146, 78, -12), (186, 52, -4), (226, 50, 4), (264, 72, 12)):
        fingers.append(
            f'<rect x="{x - 19}" y="{top}" width="38" height="150" rx="19" fill="{SKIN}" '
            f'stroke="{INK}" stroke-width="8" transform="rotate({tilt} {x} 220)"/>'
        )
    thumb = (
        f'<rect x="100" y="176" width="38" height="120" rx="19" fill="{SKIN}" stroke="{INK}" '
        'stroke-width="8" transform="rotate(-34 138 296)"/>'
    )
    palm = (
        f'<rect x="118" y="170" width="170" height="170" rx="64" fill="{SKIN}" stroke="{INK}" '
        'stroke-width="8"/>'
    )
    # The palm covers the fingers' and thumb's roots: redraw its fill without the outline
    # over them so they join the palm.
    joint = f'<rect x="126" y="176" width="154" height="100" rx="40" fill="{SKIN}"/>'
    waves = "".join(
        f'<path d="M {x} 90 Q {x + dx} 150 {x} 210" fill="none" stroke="{ACCENT}" '
        'stroke-width="14" stroke-linecap="round"/>'
        for x, dx in ((70, -34), (40, -44), (330, 34), (360, 44))
    )
    return _bare_svg("Your turn", waves + "".join(fingers) + thumb + palm + joint)


def render_all_done() -> str:
    """The end of the game: three stars, the middle one big and smiling, and confetti."""
    confetti = _dots(
        ((40, 60, 12), (120, 30, 9), (290, 34, 10), (366, 70, 13), (30, 250, 9), (372, 262, 10))
    )
    stars = (
        _star(88, 220, 78, face=False)
        + _star(312, 220, 78, face=False)
        + _star(200, 200, 128, face=True)
    )
    return _bare_svg("All done", confetti + stars)


CUES = {"reward": render_reward, "your_turn": render_your_turn, "all_done": render_all_done}


def write_all(rhymes_dir: Path, out_dir: Path) -> list[Path]:
    """Write every pose's pictogram and the tablet's cues (reward.svg, ...) into ``out_dir``.

    Returns:
        The files written.

    Raises:
        SystemExit: the pose library has errors (they are printed first).
    """
    poses, errors, _ = load_poses(rhymes_dir / "poses.yaml")
    for error in errors:
        print(error, file=sys.stderr)
    if errors:
        raise SystemExit(1)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for pose_id, pose in poses.items():
        path = out_dir / f"{pose_id}.svg"
        path.write_text(render_pose(pose), encoding="utf-8")
        written.append(path)
        if pose.kind == "movement":
            moving = out_dir / f"{pose_id}-moving.svg"
            moving.write_text(render_moving(pose), encoding="utf-8")
            written.append(moving)
    for name, render in CUES.items():
        path = out_dir / f"{name}.svg"
        path.write_text(render(), encoding="utf-8")
        written.append(path)
    return written


def main() -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rhymes", type=Path, default=RHYMES_DIR, help="folder with poses.yaml")
    parser.add_argument("--out", type=Path, default=PICTOGRAMS_DIR)
    args = parser.parse_args()
    for path in write_all(args.rhymes, args.out):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
