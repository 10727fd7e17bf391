"""Fire rates of the rolling-hands recogniser on synthetic clips, per clip family.

A clip "fires" when the score reaches 0.5 at some frame of its last second (the clips are
3 s long, the recogniser's window 2 s). Rolling clips are drawn at several speeds, loop
sizes, loop-plane angles and body sizes; the negatives are every other movement kind of
:mod:`server.vision.synthetic.sequences`.

Usage: .venv/bin/python scripts/movement_rates.py [--clips 200] [--seed 0] [--json]
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from server.vision.recognition.movement import RollingHandsRecogniser  # noqa: E402
from server.vision.synthetic import sequences as seqs  # noqa: E402
from server.vision.synthetic.body import ViewRange  # noqa: E402
from server.vision.synthetic.clips import Sequence  # noqa: E402

Maker = Callable[[np.random.Generator, float], Sequence]


def fired(seq: Sequence, threshold: float = 0.5) -> bool:
    """Whether the score reaches ``threshold`` during the clip's last second."""
    rec = RollingHandsRecogniser()
    end = seq.frames[-1][0]
    return any(rec.update(t, sk) >= threshold and t >= end - 1.0 for t, sk in seq.frames)


def _rolling(**kw: object) -> Maker:
    return lambda rng, d: seqs.rolling_hands(rng, d, **kw)  # type: ignore[arg-type]


FAMILIES: dict[str, Maker] = {
    "rolling (all)": _rolling(),
    "rolling slow (1.0-1.6 s a turn)": _rolling(period_s=(1.0, 1.6)),
    "rolling fast (0.35-0.5 s a turn)": _rolling(period_s=(0.35, 0.5)),
    "rolling small loops (r 0.025-0.04 h)": _rolling(radius=(0.025, 0.04)),
    "rolling facing the camera (0-30 deg)": _rolling(plane_turn_deg=(0.0, 30.0)),
    "rolling turned 50-70 deg": _rolling(plane_turn_deg=(50.0, 70.0)),
    "rolling edge-on 80-90 deg (not expected)": _rolling(plane_turn_deg=(80.0, 90.0)),
    "rolling, body turned (yaw sd 30, up to 40 deg)": _rolling(
        view=ViewRange(yaw_sd_deg=30.0, max_yaw_deg=40.0)
    ),
    "rolling far away (2.5-3.5 m)": _rolling(view=ViewRange(distance_m=(2.5, 3.5))),
    "rolling children": _rolling(child_fraction=1.0),
    "rolling adults": _rolling(child_fraction=0.0),
    "drum": seqs.drum,
    "clap": seqs.clap,
    "wave": seqs.wave,
    "fidget": seqs.fidget,
    "still": seqs.still,
    "walk_past": lambda rng, d: seqs.walk(rng, d, past=True),
    "walk_toward": lambda rng, d: seqs.walk(rng, d, past=False),
}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clips", type=int, default=200, help="clips per family")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    args = parser.parse_args()
    rates: dict[str, float] = {}
    for i, (name, make) in enumerate(FAMILIES.items()):
        rng = np.random.default_rng([args.seed, i])
        rates[name] = float(np.mean([fired(make(rng, 3.0)) for _ in range(args.clips)]))
    if args.json:
        print(json.dumps({"clips": args.clips, "seed": args.seed, "fired": rates}, indent=2))
    else:
        print(f"| clip family ({args.clips} clips of 3 s, seed {args.seed}) | fired |")
        print("|---|---|")
        for name, rate in rates.items():
            print(f"| {name} | {100 * rate:.1f} % |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
