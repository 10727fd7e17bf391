"""The whole library: the poses, the gestures and every rhyme folder, loaded together.

Takes a rhymes folder (``poses.yaml``, ``gestures.yaml`` and one folder per rhyme); gives a
:class:`RhymeLibrary`: everything that loaded, the errors of what was refused (a broken rhyme
or pose is refused on its own; everything else still loads), and the lookups the game needs.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from server.library.files import RhymeError
from server.library.gestures import GESTURES_FILE, Gesture, load_gestures
from server.library.poses import PICTOGRAM_URL, POSES_FILE, Pose, load_pose_file
from server.library.rhymes import RHYME_FILE, Line, Recognisable, Rhyme, load_rhyme
from server.library.timing import Timed, speech_duration_s, timed_to_words

logger = logging.getLogger(__name__)

REWARD_PICTURE_URL = "/static/pictograms/reward.svg"  # the tablet's praise (make_pictograms)

# The movements of the whole body (the legs or the trunk: the recognisers of
# server/vision/recognition/moves/body.py); a rhyme asking for one is of level 3.
WHOLE_BODY_MOVEMENTS = frozenset({"jump", "march", "jumping_jacks", "bow", "touch_toes"})
LEVELS = (1, 2, 3)


@dataclass
class RhymeLibrary:
    """Every rhyme and pose that loaded, and the errors of those refused."""

    root: Path
    rhymes: dict[str, Rhyme] = field(default_factory=dict)
    poses: dict[str, Pose] = field(default_factory=dict)
    errors: list[RhymeError] = field(default_factory=list)
    gestures: dict[str, Gesture] = field(default_factory=dict)  # from gestures.yaml

    # Fix key -> language -> the sentence the robot says (the ``fixes`` table of poses.yaml).
    fixes: dict[str, dict[str, str]] = field(default_factory=dict)

    def fix_phrases(self, language: str) -> dict[str, str]:
        """Every fix key's sentence in ``language`` (English where that language has none)."""
        return {key: table.get(language) or table["en"] for key, table in self.fixes.items()}

    def fix_phrase(self, key: str | None, language: str) -> str | None:
        """The sentence for fix ``key`` in ``language`` (English when that language has
        none); None for no key or one the table lacks."""
        table = self.fixes.get(key) if key is not None else None
        if table is None:
            return None
        return table.get(language) or table.get("en")

    def coaching(self, pose_id: str, language: str) -> dict[str, str]:
        """The pose's coaching phrases in ``language``: the sentence of each fix key its
        coaching may use (English where that language has none).

        Raises:
            KeyError: no such pose loaded.
        """
        phrases = self.fix_phrases(language)
        return {key: phrases[key] for key in self.poses[pose_id].fix_keys if key in phrases}

    def rhyme(self, rhyme_id: str) -> Rhyme:
        """The rhyme with this id.

        Raises:
            KeyError: no such rhyme loaded (unknown, or refused: see ``errors``).
        """
        return self.rhymes[rhyme_id]

    def level(self, rhyme: Rhyme) -> int:
        """How demanding the rhyme is for the child, 1 to 3, from its lines' poses alone.

        * 1: static poses only: each line is one held position, shown whole in one picture;
        * 2: some movements (at most half of the lines), all of the arms or hands;
        * 3: mostly movements (more than half of the lines), or any whole-body movement
          (:data:`WHOLE_BODY_MOVEMENTS`: a jump, marching, a bow, touching the toes).

        Why: a held pose is the easiest to imitate (the picture shows all of it, the child
        has the line's whole time to find it); a movement must be copied in time and
        repeated; a whole-body one also asks for balance, room to move and the legs in the
        camera's view. It is a guide for choosing a rhyme, not a measure of the child.
        """
        kinds = [self.poses[line.pose].kind for line in rhyme.lines]
        moves = kinds.count("movement")
        if moves == 0:
            return 1
        whole_body = any(line.pose in WHOLE_BODY_MOVEMENTS for line in rhyme.lines)
        return 3 if whole_body or 2 * moves > len(kinds) else 2

    def listing(self, rhyme: Rhyme) -> dict[str, Any]:
        """The rhyme as ``comptine rhymes list --json`` gives it (the contract other tools
        read): ``id``, ``title``, ``language``, ``source`` (where its text comes from),
        ``level`` (:meth:`level`, 1 to 3), ``shown_s`` (:meth:`shown_s`) and its ``lines``, each with its ``words``,
        ``pose`` (the gesture's id) and ``kind`` (``static`` or ``movement``)."""
        return {
            "id": rhyme.id,
            "title": rhyme.title,
            "language": rhyme.language,
            "source": rhyme.source,
            "level": self.level(rhyme),
            "shown_s": round(self.shown_s(rhyme), 1),
            "lines": [
                {"words": line.words, "pose": line.pose, "kind": self.poses[line.pose].kind}
                for line in rhyme.lines
            ],
        }

    def gesture_for(self, line: Line) -> Gesture:
        """The line's own gesture, or its pose's."""
        return line.gesture or self.poses[line.pose].gesture

    def words_s(self, rhyme: Rhyme, line: Line) -> float:
        """How long the line's words last: its recording's span, or the words said by
        text-to-speech; 0 for a recording of unknown length."""
        audio = self.audio_for(rhyme, line)
        if audio is None:
            return speech_duration_s(line.words)
        _, start_s, end_s = audio
        return end_s - (start_s or 0.0) if end_s is not None else 0.0

    def timed_line(self, rhyme: Rhyme, line: Line) -> Timed:
        """The line's gesture timed to its words (:func:`~server.library.timing.timed_to_words`;
        a recording of unknown length leaves the gesture as written)."""
        return timed_to_words(self.gesture_for(line), self.words_s(rhyme, line))

    def shown_s(self, rhyme: Rhyme) -> float:
        """Seconds the robot takes to sing and show every line once: the demonstrations
        alone, without the child's turns, the praise or the prompts."""
        total = 0.0
        for line in rhyme.lines:
            timed = self.timed_line(rhyme, line)
            total += max(timed.duration_s, timed.words_at_s + self.words_s(rhyme, line))
        return total

    def picture_url(self, rhyme: Rhyme, line: Line) -> str:
        """URL of the line's picture: its own file under /rhymes/<id>/, or its pose's (a
        movement's moving picture)."""
        if line.picture:
            return f"/rhymes/{rhyme.id}/{line.picture}"
        pose = self.poses.get(line.pose)
        return pose.line_picture if pose is not None else PICTOGRAM_URL.format(pose_id=line.pose)

    def audio_for(self, rhyme: Rhyme, line: Line) -> tuple[Path, float | None, float | None] | None:
        """(file, start_s, end_s) of the line's audio, or None when it is spoken by TTS."""
        if line.audio is None:
            return None
        name = line.audio.file or rhyme.song
        if name is None:
            return None
        return self.root / rhyme.id / name, line.audio.start, line.audio.end


def load_library(rhymes_dir: Path, recognisable: Recognisable | None = None) -> RhymeLibrary:
    """Load the pose library and every rhyme folder under ``rhymes_dir``.

    A rhyme or pose with errors is left out and its errors listed in ``errors``; a missing
    ``poses.yaml`` is one error (and then every rhyme's poses are unknown). With
    ``recognisable``, a rhyme asking for a pose the recogniser cannot tell is refused too.
    """
    poses, fixes, errors, refused = load_pose_file(rhymes_dir / POSES_FILE)
    gestures, gesture_errors = load_gestures(rhymes_dir / GESTURES_FILE)
    library = RhymeLibrary(
        root=rhymes_dir,
        poses=poses,
        errors=errors + gesture_errors,
        fixes=fixes,
        gestures=gestures,
    )
    if not rhymes_dir.is_dir():
        library.errors.append(RhymeError(rhymes_dir, "", "no such rhymes folder"))
        return library
    for folder in sorted(p for p in rhymes_dir.iterdir() if (p / RHYME_FILE).is_file()):
        rhyme, rhyme_errors = load_rhyme(folder, poses, refused, recognisable)
        library.errors.extend(rhyme_errors)
        if rhyme is not None:
            library.rhymes[rhyme.id] = rhyme
        else:
            logger.warning("rhyme %s refused: %d error(s)", folder.name, len(rhyme_errors))
    return library
