"""A movement's picture moves on the tablet (its two most different postures in turn, CSS
inside the SVG) and stays still in the reports; a held pose's picture never moves."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from server.library.loading import load_library
from server.paths import PICTOGRAMS_DIR, RHYMES_DIR

LIBRARY = load_library(RHYMES_DIR)
SVG = "{http://www.w3.org/2000/svg}"


def test_every_movement_has_a_picture_that_shows_two_postures_in_turn() -> None:
    for pose in LIBRARY.poses.values():
        if pose.kind != "movement":
            assert pose.line_picture == pose.pictogram
            assert not (PICTOGRAMS_DIR / f"{pose.id}-moving.svg").exists()
            continue
        assert pose.line_picture.endswith(f"/{pose.id}-moving.svg")
        root = ET.parse(PICTOGRAMS_DIR / f"{pose.id}-moving.svg").getroot()
        groups = [g.get("class") for g in root.iter(f"{SVG}g") if g.get("class")]
        assert groups == ["first", "second"], pose.id
        style = "".join(s.text or "" for s in root.iter(f"{SVG}style"))
        assert "animation" in style and "prefers-reduced-motion" in style
        first, second = (
            ET.tostring(g) for g in root.iter(f"{SVG}g") if g.get("class") in ("first", "second")
        )
        if pose.id != "bow":  # the figure does not bend at the hips: a bow's arms stay alike
            assert first != second, f"{pose.id}: two postures, not one twice"


def test_a_movement_line_shows_the_moving_picture_and_the_reports_the_still_one() -> None:
    rhyme = LIBRARY.rhymes["tourne-petit-moulin"]
    line = next(li for li in rhyme.lines if LIBRARY.poses[li.pose].kind == "movement")
    assert LIBRARY.picture_url(rhyme, line).endswith("-moving.svg")
    assert LIBRARY.poses[line.pose].pictogram.endswith(f"/{line.pose}.svg")
