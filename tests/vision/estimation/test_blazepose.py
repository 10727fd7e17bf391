"""BlazePose on onnxruntime: real models, real photo and video, tracking, geometry."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np
import pytest
from numpy.typing import NDArray

from server.paths import SHARED_DATA_DIR
from server.vision.estimation.blazepose import BlazePoseEstimator, refine_from_heatmap
from server.vision.estimation.blazepose_decode import NUM_ANCHORS, anchors
from server.vision.estimation.crop import Roi, crop_matrix, crop_to_image, roi_from_points
from server.vision.estimation.estimator import BlazePoseConfig, ModelLoadError, PoseEstimator
from server.vision.estimation.estimators import load_estimator
from server.vision.recognition.evidence import ruled_out
from server.vision.skeleton import Joint

MPII_PHOTO = SHARED_DATA_DIR / "keypoints-gt" / "mpii" / "005808361.jpg"
VIDEO = SHARED_DATA_DIR / "videos" / "mmpose_demo.mp4"
needs_photo = pytest.mark.skipif(not MPII_PHOTO.is_file(), reason=f"{MPII_PHOTO} absent")
needs_video = pytest.mark.skipif(not VIDEO.is_file(), reason=f"{VIDEO} absent")


@pytest.fixture(scope="module")
def estimator() -> BlazePoseEstimator:
    est = load_estimator()
    assert isinstance(est, BlazePoseEstimator)
    return est


def test_the_shipped_models_load_as_a_pose_estimator(estimator: BlazePoseEstimator) -> None:
    assert isinstance(estimator, PoseEstimator)
    assert estimator.name == "blazepose"


def test_a_missing_model_file_is_named_at_load_time(tmp_path: Path) -> None:
    missing = tmp_path / "nope.onnx"
    with pytest.raises(ModelLoadError, match="nope.onnx"):
        load_estimator(BlazePoseConfig(landmark_path=missing))


def test_a_corrupt_model_file_is_named_at_load_time(tmp_path: Path) -> None:
    broken = tmp_path / "broken.onnx"
    broken.write_bytes(b"this is not an onnx model")
    with pytest.raises(ModelLoadError, match=r"broken\.onnx.*cannot be loaded"):
        load_estimator(BlazePoseConfig(detector_path=broken))


def test_a_model_of_the_wrong_shape_is_refused_at_load_time() -> None:
    landmark = BlazePoseConfig().landmark_path
    # The landmark model where the detector belongs: wrong input size.
    with pytest.raises(
        ModelLoadError, match=r"pose_landmark_full\.onnx is not a BlazePose detector"
    ):
        load_estimator(BlazePoseConfig(detector_path=landmark))


def test_a_black_or_empty_frame_has_nobody(estimator: BlazePoseEstimator) -> None:
    estimator.reset()
    assert estimator.estimate(np.zeros((480, 640, 3), np.uint8)) == []
    assert estimator.estimate(np.zeros((0, 0, 3), np.uint8)) == []
    with pytest.raises(ValueError, match="H x W x 3"):
        estimator.estimate(np.zeros((480, 640), np.uint8))


@needs_photo
def test_upper_body_joints_on_a_real_photo_are_near_the_ground_truth(
    estimator: BlazePoseEstimator,
) -> None:
    # MPII ground truth for this photo (mpii/test_mpii.json): one person annotated, 1280x720
    # (a second, seen from the back, is not).
    truth = {
        Joint.RIGHT_SHOULDER: (902.0, 253.0),
        Joint.LEFT_SHOULDER: (1067.0, 253.0),
        Joint.RIGHT_ELBOW: (798.0, 340.0),
        Joint.LEFT_ELBOW: (1167.0, 353.0),
        Joint.RIGHT_WRIST: (869.0, 214.0),
        Joint.LEFT_WRIST: (1142.0, 478.0),
    }
    torso = math.dist((902.0, 253.0), (1040.0, 454.0))  # right shoulder to left hip
    image = cv2.imread(str(MPII_PHOTO))
    estimator.reset()
    people = estimator.estimate(np.asarray(image, np.uint8))
    assert len(people) == 2, "both curlers are found"
    sk = min(
        people,
        key=lambda p: math.dist(
            p.point(Joint.RIGHT_SHOULDER) or (0, 0), truth[Joint.RIGHT_SHOULDER]
        ),
    )
    for joint, where in truth.items():
        got = sk.point(joint)
        assert got is not None, f"{joint.name} missing"
        assert math.dist(got, where) < 0.2 * torso, f"{joint.name} at {got}, truth {where}"
    assert sk.point(Joint.NECK) is not None
    extras = sk.extras or {}
    assert extras["blazepose33"].shape == (33, 3)
    # BlazePose's right index finger (20) is near the COCO right wrist.
    assert math.dist(extras["blazepose33"][20, :2], truth[Joint.RIGHT_WRIST]) < 0.3 * torso
    # Its depth comes along, and it tells this curler (one forearm up, one arm down: neither
    # stretched toward the camera) is not holding the arms forward.
    assert extras["blazepose33_z"].shape == (33, 3)
    assert np.isfinite(extras["blazepose33_z"][:, 0]).all()
    assert "arms_forward" in ruled_out(sk)


def _video_frames(count: int) -> list[np.ndarray]:
    cap = cv2.VideoCapture(str(VIDEO))
    frames: list[np.ndarray] = []
    while len(frames) < count:
        ok, frame = cap.read()
        if not ok:
            break
        frames.append(cv2.resize(frame, (640, 480)))
    cap.release()
    return frames


@needs_video
def test_a_followed_person_needs_the_detector_only_on_the_first_frame(
    estimator: BlazePoseEstimator,
) -> None:
    frames = _video_frames(5)
    assert len(frames) == 5
    estimator.reset()
    estimator.estimate(frames[0])
    runs = estimator.detector_runs
    assert runs > 0
    for frame in frames[1:]:
        people = estimator.estimate(frame)
        assert len(people) == 1
        assert people[0].point(Joint.RIGHT_SHOULDER) is not None
    assert estimator.detector_runs == runs, "the detector idles while the person is followed"
    assert set(estimator.last_timings) == {"detector", "landmarks", "postprocess"}
    assert estimator.last_timings["detector"] == 0.0

    estimator.reset()
    assert len(estimator.estimate(frames[0])) == 1
    assert estimator.detector_runs > runs
    assert estimator.last_timings["detector"] > 0.0


def test_anchors_follow_mediapipe_pose_detection_layout() -> None:
    a = anchors()
    assert a.shape == (NUM_ANCHORS, 2)
    # First grid: 28x28 cells of stride 8, two anchors per cell.
    assert a[0] == pytest.approx((0.5 / 28, 0.5 / 28))
    assert a[1] == pytest.approx(a[0])
    # Last grid: 7x7 cells of stride 32, six anchors per cell.
    assert a[-1] == pytest.approx((6.5 / 7, 6.5 / 7))


def test_an_upright_person_gives_an_unrotated_region() -> None:
    roi = roi_from_points(np.array([100.0, 200.0]), np.array([100.0, 120.0]))
    assert roi.rotation == pytest.approx(0.0)
    assert roi.size == pytest.approx(2 * 80 * 1.25)
    leaning = roi_from_points(np.array([100.0, 200.0]), np.array([180.0, 200.0]))
    assert leaning.rotation == pytest.approx(math.pi / 2)  # head to the right: turn back


def test_crop_coordinates_map_back_to_the_image() -> None:
    roi = Roi(cx=320.0, cy=240.0, size=300.0, rotation=0.4)
    m = crop_matrix(roi, 256)
    pts = np.array([[10.0, 20.0], [128.0, 128.0], [250.0, 3.0]])
    image_pts = crop_to_image(pts, roi, 256)
    back = (m[:, :2] @ image_pts.T).T + m[:, 2]
    assert back == pytest.approx(pts, abs=1e-3)
    assert image_pts[1] == pytest.approx((320.0, 240.0))


def test_heatmap_refinement_moves_a_point_to_a_confident_peak() -> None:
    heat = np.full((64, 64, 2), -10.0, np.float32)
    heat[30, 40, 0] = 10.0  # a sharp peak near landmark 0
    xy = np.array([[41.5 / 64, 31.5 / 64], [0.5, 0.5]], np.float32)
    out = refine_from_heatmap(xy, heat)
    assert out[0] == pytest.approx((40 / 64, 30 / 64), abs=1e-3)
    assert out[1] == pytest.approx(xy[1])  # no confident peak: unchanged


TWO_PEOPLE = SHARED_DATA_DIR / "videos" / "mmaction2_demo_skeleton.mp4"


@pytest.mark.skipif(not TWO_PEOPLE.is_file(), reason=f"{TWO_PEOPLE} absent")
def test_two_people_in_one_landmark_inference_are_seen_as_one_at_a_time(
    estimator: BlazePoseEstimator,
) -> None:
    """Batching the followed people's crops (for speed) must not change what is seen."""
    cap = cv2.VideoCapture(str(TWO_PEOPLE))
    ok, raw = cap.read()
    cap.release()
    assert ok
    frame: NDArray[np.uint8] = np.asarray(cv2.resize(raw, (640, 480)), np.uint8)
    estimator.reset()
    assert len(estimator.track(frame, 0.0)) == 2  # both found: their regions to follow
    rois = [tr.region for tr in estimator._tracks]
    timings = {"detector": 0.0, "landmarks": 0.0, "postprocess": 0.0}
    together = estimator._follow_all(frame, rois, timings)
    apart = [estimator._follow(frame, roi, timings) for roi in rois]
    for both, one in zip(together, apart, strict=True):
        assert both is not None and one is not None
        np.testing.assert_allclose(both[0].keypoints, one[0].keypoints, atol=1e-3)
        next_both, next_one = both[1], one[1]
        assert (next_both.cx, next_both.cy, next_both.size, next_both.rotation) == pytest.approx(
            (next_one.cx, next_one.cy, next_one.size, next_one.rotation), abs=1e-3
        )
