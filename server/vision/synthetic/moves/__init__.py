"""Synthetic takes of the library's movements beyond the moulinet, one generator each:
people.py draws the person, the camera and the take every generator shares (its docstring
says what varies and why); hand.py, arms.py and body.py the movements."""

from __future__ import annotations

from server.vision.synthetic.moves.arms import clap, climb, flap, swim
from server.vision.synthetic.moves.body import bow, jump, jumping_jacks, march, touch_toes
from server.vision.synthetic.moves.hand import beckon, knock, wave
from server.vision.synthetic.moves.people import MoveGenerator

MOVE_GENERATORS: dict[str, MoveGenerator] = {
    "wave": wave,
    "clap": clap,
    "flap": flap,
    "swim": swim,
    "jump": jump,
    "march": march,
    "climb": climb,
    "beckon": beckon,
    "jumping_jacks": jumping_jacks,
    "bow": bow,
    "touch_toes": touch_toes,
    "knock": knock,
}
"""Each movement's generator, by the generator name its pose entry gives
(rhymes/poses.yaml); the moulinet's is in sequences.py."""
