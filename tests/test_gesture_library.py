"""The gestures made outside the lines (rhymes/gestures.yaml) and the attention sound."""

from __future__ import annotations

import importlib.util
from pathlib import Path

from server.game.session.getters import SOUND_FILE, WAVE_GESTURE
from server.library.gestures import load_gestures
from server.library.loading import load_library
from server.paths import REPO_ROOT, RHYMES_DIR
from server.robot.backends.naoqi.motion import plan_gesture
from server.safety.envelope import JOINT_LIMITS


def test_the_shipped_wave_loads_within_limits_and_under_the_speed_cap() -> None:
    library = load_library(RHYMES_DIR)
    assert library.errors == []
    wave = library.gestures[WAVE_GESTURE]
    assert wave.duration_s <= 4.0, "a short gesture"
    plan = plan_gesture(wave, 1.0)
    assert plan.duration_s == wave.duration_s, "authored under the cap: nothing stretched"
    for joint, angles in zip(plan.names, plan.angles, strict=True):
        low, high = JOINT_LIMITS[joint]
        assert all(low <= a <= high for a in angles), joint


def test_a_broken_gesture_is_refused_naming_the_file_and_the_field(tmp_path: Path) -> None:
    path = tmp_path / "gestures.yaml"
    path.write_text(
        "gestures:\n"
        "  wave:\n"
        "    keyframes:\n"
        "      - {t: 0.2, angles: {RShoulderPitch: -1.5}}\n"
        "  nod:\n"
        "    keyframes:\n"
        "      - {t: 1.0, angles: {HeadPitch: 0.2}}\n",
        encoding="utf-8",
    )
    gestures, errors = load_gestures(path)
    assert list(gestures) == ["nod"], "the good one still loads"
    (error,) = errors
    text = str(error)
    assert "gestures.yaml" in text and "gestures.wave" in text and "speed cap" in text
    assert load_gestures(tmp_path / "none.yaml") == ({}, []), "no file: no gestures, no error"


def test_the_committed_chime_is_what_the_script_writes(tmp_path: Path) -> None:
    spec = importlib.util.spec_from_file_location(
        "make_chime", REPO_ROOT / "scripts" / "make_chime.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    out = tmp_path / "chime.wav"
    module.write(out)
    assert out.read_bytes() == SOUND_FILE.read_bytes(), "stale: run scripts/make_chime.py"
    assert SOUND_FILE.stat().st_size < 40_000, "a small file"
