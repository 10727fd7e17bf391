"""`comptine classify`, `train` and `evaluate` as a user runs them."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from types import ModuleType

import pytest

from server.cli import main
from server.paths import REPO_ROOT, SHARED_DATA_DIR
from server.vision.synthetic import SyntheticConfig, generate_pose_dataset, write_dataset

KIT = SHARED_DATA_DIR / "pose-classification-kit"


@pytest.fixture(scope="module")
def data_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("poses")
    cfg = SyntheticConfig(
        seed=8,
        samples_per_pose=30,
        negatives=150,
        poses=("hands_up", "hands_on_hips", "arms_crossed"),
    )
    write_dataset(generate_pose_dataset(cfg, negative_families=False), root)
    (root / "hands_up" / "corrupt.json").write_text("{oops")
    (root / "hands_up" / "empty.json").write_text('{"people": []}')
    (root / "hands_up" / "not-a-skeleton.json").write_text(
        '{"people": [{"pose_keypoints_2d": [1, 2]}]}'
    )
    return root


def _json_lines(out: str) -> list[dict[str, object]]:
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def test_classify_skips_a_corrupt_file_by_name(
    data_dir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rc = main(["classify", "--model", "mains-en-lair", str(data_dir / "hands_up")])
    out, err = capsys.readouterr()
    assert rc == 0
    assert "corrupt.json" in err and "empty.json" in err and "not-a-skeleton.json" in err
    assert "Traceback" not in err
    assert "hands_up_00000.json" in out and "hands_up" in out


def test_classify_json_stdout_is_only_json(
    data_dir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    files = [str(p) for p in sorted((data_dir / "hands_up").glob("hands_up_*.json"))[:4]]
    assert main(["classify", "--json", *files, str(data_dir / "hands_up" / "corrupt.json")]) == 0
    rows = _json_lines(capsys.readouterr().out)
    assert len(rows) == 4  # 4 good files, the corrupt one skipped
    for row in rows:
        assert set(row) >= {"file", "person", "label", "confidence", "scores", "mirrored"}


def test_classify_with_an_unknown_model_names_it(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    assert main(["classify", "--model", "no-such-model", str(tmp_path)]) == 2
    assert "no-such-model" in capsys.readouterr().err


def test_train_reports_cross_validation_and_writes_a_model(
    data_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "model.json"
    assert (
        main(["train", "--data", str(data_dir), "--out", str(out), "--folds", "3", "--json"]) == 0
    )
    captured = capsys.readouterr()
    (row,) = _json_lines(captured.out)
    cv = row["cross_validation"]
    assert isinstance(cv, dict) and cv["folds"] == 3
    assert 0.7 <= float(cv["test_accuracy"]) <= 1.0 and 0.7 <= float(cv["train_accuracy"]) <= 1.0
    assert "corrupt.json" in captured.err
    assert out.is_file()
    assert main(["evaluate", "--model", str(out), "--data", str(data_dir), "--json"]) == 0
    (ev,) = _json_lines(capsys.readouterr().out)
    labels, confusion = ev["labels"], ev["confusion"]
    assert isinstance(labels, list) and isinstance(confusion, list)
    assert "none" in labels and float(str(ev["accuracy"])) > 0.8
    assert len(confusion) == len(labels)


def test_evaluate_prints_recall_and_confusion(
    data_dir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["evaluate", "--model", "mains-en-lair", "--data", str(data_dir)]) == 0
    out = capsys.readouterr().out
    assert "accuracy" in out and "recall hands_up" in out and "confusion" in out


def test_train_on_a_missing_folder_is_an_error_not_a_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert (
        main(["train", "--data", str(tmp_path / "absent"), "--out", str(tmp_path / "m.json")]) == 1
    )
    assert "absent" in capsys.readouterr().err


def _kit_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "kit_to_openpose", REPO_ROOT / "scripts" / "kit_to_openpose.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.shared_data
@pytest.mark.skipif(not KIT.is_dir(), reason=f"real skeletons not present at {KIT}")
def test_shipped_model_on_real_people(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    kit = _kit_module()
    kit.convert(
        tmp_path, {"Yoga_UpwardSalute": "hands_up", "Stand": "none"}, kit=KIT, by_class=False
    )
    assert main(["evaluate", "--model", "mains-en-lair", "--data", str(tmp_path), "--json"]) == 0
    (ev,) = _json_lines(capsys.readouterr().out)
    recall = ev["recall"]
    assert isinstance(recall, dict)
    # Measured 88 % and 99.8 % (models/classifiers/mains-en-lair.md); floors a bit under.
    assert recall["hands_up"] >= 0.8
    assert recall["none"] >= 0.95
