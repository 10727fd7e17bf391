"""The estimator interface: configuration, the factory, and a dropped-in top-down model."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np
import pytest
from pydantic import TypeAdapter, ValidationError

from server.paths import SHARED_DATA_DIR
from server.vision.estimation.estimator import (
    BlazePoseConfig,
    EstimatorConfig,
    ModelLoadError,
    OnnxTopDownConfig,
    PoseEstimator,
    config_from_spec,
)
from server.vision.estimation.estimators import load_estimator
from server.vision.estimation.onnx_topdown import decode_heatmaps, decode_simcc
from server.vision.skeleton import Joint

onnx = pytest.importorskip("onnx")
from onnx import TensorProto, helper, numpy_helper  # noqa: E402

MPII_PHOTO = SHARED_DATA_DIR / "keypoints-gt" / "mpii" / "005808361.jpg"
needs_photo = pytest.mark.skipif(not MPII_PHOTO.is_file(), reason=f"{MPII_PHOTO} absent")


def _constant_model(path: Path, outputs: dict[str, np.ndarray], in_hw: tuple[int, int]) -> Path:
    """An ONNX model whose outputs are constants (plus 0 x the input, so it uses it)."""
    h, w = in_hw
    nodes = [helper.make_node("ReduceMean", ["input"], ["m"], keepdims=0)]
    outs = []
    for name, value in outputs.items():
        nodes += [
            helper.make_node("Mul", ["m", "zero"], [f"{name}_z"]),
            helper.make_node("Add", [f"{name}_c", f"{name}_z"], [name]),
        ]
        outs.append(helper.make_tensor_value_info(name, TensorProto.FLOAT, list(value.shape)))
    inits = [numpy_helper.from_array(np.array(0.0, np.float32), "zero")] + [
        numpy_helper.from_array(v.astype(np.float32), f"{n}_c") for n, v in outputs.items()
    ]
    graph = helper.make_graph(
        nodes,
        "constant",
        [helper.make_tensor_value_info("input", TensorProto.FLOAT, [1, 3, h, w])],
        outs,
        inits,
    )
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    onnx.save(model, str(path))
    return path


def _heatmaps() -> np.ndarray:
    """17 COCO heatmaps of 48x64 with one peak each: nose in the centre, the rest spread."""
    hm = np.zeros((1, 17, 64, 48), np.float32)
    for k in range(17):
        hm[0, k, 10 + 2 * k, 8 + 2 * k] = 0.9
    hm[0, 0] = 0.0
    hm[0, 0, 32, 24] = 0.9  # nose: centre of the crop
    hm[0, 5] = 0.0
    hm[0, 5, 16, 24] = 0.8  # left shoulder: straight above the nose
    return hm


def test_configs_are_picked_by_their_type_field() -> None:
    adapter: TypeAdapter[BlazePoseConfig | OnnxTopDownConfig] = TypeAdapter(EstimatorConfig)
    assert isinstance(adapter.validate_python({"type": "blazepose"}), BlazePoseConfig)
    top = adapter.validate_python({"type": "onnx-topdown", "model_path": "m.onnx"})
    assert isinstance(top, OnnxTopDownConfig)
    assert top.mapping()[Joint.RIGHT_SHOULDER] == 6  # COCO-17 right shoulder
    with pytest.raises(ValidationError):
        adapter.validate_python({"type": "openpose"})
    with pytest.raises(ValidationError):
        adapter.validate_python({"type": "blazepose", "threads": 0})


def test_every_setting_documents_itself() -> None:
    for model in (BlazePoseConfig, OnnxTopDownConfig):
        for name, f in model.model_fields.items():
            assert f.title and f.description, f"{model.__name__}.{name}"


def test_the_cli_model_spec_picks_the_backend(tmp_path: Path) -> None:
    assert isinstance(config_from_spec(None), BlazePoseConfig)
    assert isinstance(config_from_spec("blazepose"), BlazePoseConfig)
    spec = config_from_spec(str(tmp_path / "rtmpose.onnx"))
    assert isinstance(spec, OnnxTopDownConfig)
    with pytest.raises(ModelLoadError, match="unknown pose model 'openpose'"):
        config_from_spec("openpose")


def test_a_missing_top_down_model_is_named(tmp_path: Path) -> None:
    with pytest.raises(ModelLoadError, match="absent.onnx"):
        load_estimator(OnnxTopDownConfig(model_path=tmp_path / "absent.onnx"))


def test_a_top_down_model_with_unexpected_outputs_is_refused(tmp_path: Path) -> None:
    path = _constant_model(tmp_path / "odd.onnx", {"y": np.zeros((1, 17))}, (256, 192))
    with pytest.raises(ModelLoadError, match=r"odd\.onnx is not a top-down keypoint model"):
        load_estimator(OnnxTopDownConfig(model_path=path))


def test_a_layout_beyond_the_model_keypoints_is_refused(tmp_path: Path) -> None:
    path = _constant_model(tmp_path / "hm.onnx", {"hm": _heatmaps()}, (256, 192))
    layout = [0, -1, 6, 8, 10, 5, 7, 9, 12, 14, 16, 11, 13, 15, 2, 1, 4, 30]
    with pytest.raises(ModelLoadError, match="needs index 30"):
        load_estimator(OnnxTopDownConfig(model_path=path, keypoint_layout=layout))


@needs_photo
def test_a_dropped_in_coco17_model_gives_coco18_skeletons_in_image_pixels(
    tmp_path: Path,
) -> None:
    path = _constant_model(tmp_path / "hm.onnx", {"hm": _heatmaps()}, (256, 192))
    est = load_estimator(OnnxTopDownConfig(model_path=path))
    assert isinstance(est, PoseEstimator)
    image = np.asarray(cv2.imread(str(MPII_PHOTO)), np.uint8)
    people = est.estimate(image)
    assert len(people) == 2, "both curlers in the photo"
    sk = min(people, key=lambda p: math.dist(p.point(Joint.NOSE) or (0, 0), (974.0, 446.0)))
    nose, shoulder = sk.point(Joint.NOSE), sk.point(Joint.LEFT_SHOULDER)
    assert nose is not None and shoulder is not None
    # The crop is centred on the detector's hip centre (ground truth hips ~(974, 446)).
    assert math.dist(nose, (974.0, 446.0)) < 60.0  # whole frame or a half: a few px apart
    assert shoulder[0] == pytest.approx(nose[0], abs=2.0)
    assert shoulder[1] < nose[1] - 50.0
    assert sk.point(Joint.NECK) is not None  # derived from the two shoulders
    # Keypoints were spread: the next frame follows them without the detector.
    runs = est.detector_runs
    assert len(est.estimate(image)) == 2
    assert est.detector_runs == runs
    est.reset()
    est.estimate(image)
    assert est.detector_runs > runs


def test_heatmap_decoding_finds_the_peak_with_a_quarter_pixel_shift() -> None:
    hm = np.zeros((2, 8, 6), np.float32)
    hm[0, 3, 2] = 1.0
    hm[0, 3, 3] = 0.5  # right neighbour higher than the left one
    hm[1, 0, 0] = 0.7  # on the border: no shift
    xy, conf = decode_heatmaps(hm)
    assert xy[0] == pytest.approx((2.25, 3.0))
    assert xy[1] == pytest.approx((0.0, 0.0))
    assert conf == pytest.approx((1.0, 0.7))


def test_simcc_decoding_divides_by_the_split_ratio() -> None:
    sx = np.zeros((1, 384), np.float32)
    sy = np.zeros((1, 512), np.float32)
    sx[0, 100], sy[0, 300] = 0.9, 0.6
    xy, conf = decode_simcc(sx, sy, 2.0)
    assert xy[0] == pytest.approx((50.0, 150.0))
    assert conf[0] == pytest.approx(0.6)


def test_a_simcc_model_loads(tmp_path: Path) -> None:
    outs = {"simcc_x": np.zeros((1, 17, 384)), "simcc_y": np.zeros((1, 17, 512))}
    path = _constant_model(tmp_path / "rtm.onnx", outs, (256, 192))
    est = load_estimator(OnnxTopDownConfig(model_path=path))
    assert est.name == "onnx-topdown"
    assert est.estimate(np.zeros((480, 640, 3), np.uint8)) == []
