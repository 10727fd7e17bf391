"""`comptine pose detect` and `comptine pose bench`.

``detect`` prints every person's id, box and COCO-18 keypoints for still images. ``bench`` times the whole
per-frame path of the game on a real video: decode (resized to the camera size), pose
estimation (detector and landmark model apart), skeleton, features and classification, and
prints p50/p95 latency, fps, peak memory, people per frame and a per-stage breakdown
(everyone in view is followed; one of them is classified, as the game does for its child).
"""

from __future__ import annotations

import argparse
import json
import logging
import queue
import resource
import statistics
import sys
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from server.vision.estimation.estimator import ModelLoadError, PoseEstimator, config_from_spec
from server.vision.estimation.estimators import load_estimator
from server.vision.observation import Person
from server.vision.skeleton import Skeleton

logger = logging.getLogger(__name__)


# On a still photo a missed person cannot be found on the next frame, and time does not
# matter: the detector's candidates down to this score are tried (the landmark model confirms
# each). BlazePose's detector, made for one prominent person, scores a second one at 0.3-0.5
# (the crowdpose photos); a live camera keeps mediapipe's 0.5, which finds fewer ghosts.
STILL_MIN_DETECTION_SCORE = 0.25


def _load(spec: str | None, *, still: bool = False) -> PoseEstimator | None:
    try:
        config = config_from_spec(spec)
        if still:
            config = config.model_copy(update={"min_detection_score": STILL_MIN_DETECTION_SCORE})
        return load_estimator(config)
    except ModelLoadError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return None


# --- detect ----------------------------------------------------------------------------------


def detect(args: argparse.Namespace) -> int:
    """Keypoints of every person in each image; 1 when some image could not be read."""
    estimator = _load(args.model, still=True)
    if estimator is None:
        return 2
    failed = 0
    for path in args.images:
        image = cv2.imread(str(path), cv2.IMREAD_COLOR) if path.is_file() else None
        if image is None:
            print(f"error: cannot read image {path}", file=sys.stderr)
            failed += 1
            continue
        estimator.reset()  # still images are unrelated: no tracking across them
        people = estimator.track(np.asarray(image, dtype=np.uint8))
        if args.json:
            record = {
                "image": str(path),
                "width": int(image.shape[1]),
                "height": int(image.shape[0]),
                "people": [
                    {
                        "id": p.id,
                        "box": [round(v, 1) for v in p.box],
                        "keypoints": p.skeleton.to_dict(),
                    }
                    for p in people
                ],
            }
            print(json.dumps(record), flush=True)
        else:
            _print_people(path, people)
    return 1 if failed else 0


def _print_people(path: Path, people: list[Person]) -> None:
    print(f"{path}: {len(people)} {'person' if len(people) == 1 else 'people'}")
    for person in people:
        print(f"  person {person.id}:")
        for name, value in person.skeleton.to_dict().items():
            if value is None:
                print(f"    {name:<15} missing")
            else:
                x, y, c = value
                print(f"    {name:<15} x={x:7.1f}  y={y:7.1f}  conf={c:.2f}")


# --- bench -----------------------------------------------------------------------------------


def fitted(width: int, height: int, box: tuple[int, int]) -> tuple[int, int]:
    """``width`` x ``height`` scaled to fit within ``box``, keeping its shape: a camera of
    that size sees the scene smaller, never squeezed (a 16:9 clip squeezed to 4:3 makes
    everyone a quarter thinner, and two people touching one blob)."""
    scale = min(box[0] / width, box[1] / height)
    return max(1, round(width * scale)), max(1, round(height * scale))


class VideoFrames:
    """Frames of a video file scaled to fit the camera size (its shape kept), looping at
    the end.

    Raises:
        OSError: the video cannot be opened or has no frame.
    """

    def __init__(self, path: Path, width: int, height: int) -> None:
        self.path = path
        self._cap = cv2.VideoCapture(str(path))
        if not self._cap.isOpened():
            raise OSError(f"cannot open video {path}")
        native = (
            int(self._cap.get(cv2.CAP_PROP_FRAME_WIDTH)),
            int(self._cap.get(cv2.CAP_PROP_FRAME_HEIGHT)),
        )
        self.size = fitted(*native, (width, height)) if min(native) > 0 else (width, height)
        self.loops = 0
        self.last_rewind_ms = 0.0

    def read(self) -> NDArray[np.uint8]:
        """The next frame, resized; after the last one, the first again.

        ``last_rewind_ms`` is the time the read spent rewinding (0 when it did not): a live
        camera never rewinds, so the benchmark leaves it out of the decode figures.
        """
        self.last_rewind_ms = 0.0
        ok, frame = self._cap.read()
        if not ok:
            t0 = time.perf_counter()
            # Reopen rather than seek: seeking some containers to 0 is unreliable.
            self._cap.release()
            self._cap = cv2.VideoCapture(str(self.path))
            ok, frame = self._cap.read()
            if not ok:
                raise OSError(f"no frame can be decoded from {self.path}")
            self.loops += 1
            self.last_rewind_ms = (time.perf_counter() - t0) * 1000.0
        if (frame.shape[1], frame.shape[0]) != self.size:
            frame = cv2.resize(frame, self.size, interpolation=cv2.INTER_LINEAR)
        return np.asarray(frame, dtype=np.uint8)

    def close(self) -> None:
        self._cap.release()


def _threaded(frames: VideoFrames, count: int, decode_ms: list[float]) -> Iterator[Any]:
    """Decode ahead on a worker thread, as a camera thread does; yields the frames."""
    q: queue.Queue[NDArray[np.uint8] | BaseException] = queue.Queue(maxsize=2)

    def work() -> None:
        try:
            for _ in range(count):
                t0 = time.perf_counter()
                frame = frames.read()
                decode_ms.append((time.perf_counter() - t0) * 1000.0 - frames.last_rewind_ms)
                q.put(frame)
        except BaseException as exc:  # handed to the consumer, which re-raises it
            q.put(exc)

    worker = threading.Thread(target=work, name="bench-decode", daemon=True)
    worker.start()
    for _ in range(count):
        item = q.get()
        if isinstance(item, BaseException):
            raise item
        yield item
    worker.join()


@dataclass
class BenchResult:
    """Per-frame figures of one benchmark run (milliseconds)."""

    total: list[float] = field(default_factory=list)
    stages: dict[str, list[float]] = field(default_factory=dict)
    wall_s: float = 0.0
    detector_runs: int = 0
    warmup_detector_runs: int = 0
    people_frames: int = 0
    people_counts: dict[int, int] = field(default_factory=dict)
    by_people: dict[int, list[float]] = field(default_factory=dict)
    ids: set[int] = field(default_factory=set)
    labels: dict[str, int] = field(default_factory=dict)

    def add(self, stage: str, ms: float) -> None:
        self.stages.setdefault(stage, []).append(ms)


def _percentile(values: list[float], q: float) -> float:
    return float(np.percentile(np.asarray(values), q)) if values else float("nan")


def _load_classifier(spec: str) -> Callable[[Skeleton], str] | None:
    """``clf.classify`` of the named classifier, or None (with a warning) when unavailable."""
    try:
        from server.vision.recognition.classifier import load_classifier
    except ImportError as exc:
        logger.warning(
            "classification not timed: server.vision.recognition.classifier missing (%s)", exc
        )
        return None
    try:
        clf = load_classifier(spec)
    except Exception as exc:  # any load failure: bench the rest, say so
        logger.warning("classification not timed: cannot load classifier %s: %s", spec, exc)
        return None

    def classify(sk: Skeleton) -> str:
        return str(clf.classify(sk).label)

    return classify


def _load_features() -> Callable[[Skeleton], object] | None:
    try:
        from server.vision.recognition.features import robust_features
    except ImportError as exc:
        logger.warning("features not timed: %s", exc)
        return None
    return robust_features


def run_bench(
    estimator: PoseEstimator,
    frames: VideoFrames,
    *,
    count: int,
    warmup: int,
    features: Callable[[Skeleton], object] | None,
    classify: Callable[[Skeleton], str] | None,
    decode_thread: bool = False,
) -> BenchResult:
    """Time ``count`` frames after ``warmup`` untimed ones.

    With ``decode_thread`` the next frame is decoded on a worker thread while the current one
    is processed (as the camera thread does in the server); the per-frame time then includes
    any wait for the frame, and ``decode`` is the worker's own time.
    """
    result = BenchResult()
    decode_ms: list[float] = []
    runs_before = estimator.detector_runs
    for _ in range(warmup):
        estimator.estimate(frames.read())
    result.warmup_detector_runs = estimator.detector_runs - runs_before
    runs_before = estimator.detector_runs
    if decode_thread:
        source: Iterator[NDArray[np.uint8]] = _threaded(frames, count, decode_ms)
    else:
        source = (frames.read() for _ in range(count))
    start = time.perf_counter()
    t_prev = start
    rewinds_s = 0.0
    for _ in range(count):
        t0 = time.perf_counter()
        frame = next(source)
        t1 = time.perf_counter()
        if not decode_thread:
            rewind_ms = frames.last_rewind_ms
            decode_ms.append((t1 - t0) * 1000.0 - rewind_ms)
            t_prev += rewind_ms / 1000.0  # not part of the frame's cost
            rewinds_s += rewind_ms / 1000.0
        else:
            result.add("wait for frame", (t1 - t0) * 1000.0)
        people = estimator.track(frame)
        for stage, ms in estimator.last_timings.items():
            result.add(stage, ms)
        t2 = time.perf_counter()
        result.people_counts[len(people)] = result.people_counts.get(len(people), 0) + 1
        result.ids.update(p.id for p in people)
        # The game classifies its one child; the lowest id stands for it here.
        sk = people[0].skeleton if people else None
        if sk is not None:
            result.people_frames += 1
        if features is not None:
            if sk is not None:
                features(sk)
            t3 = time.perf_counter()
            result.add("features", (t3 - t2) * 1000.0)
            t2 = t3
        if classify is not None:
            label = classify(sk) if sk is not None else "none"
            result.labels[label] = result.labels.get(label, 0) + 1
            result.add("classify", (time.perf_counter() - t2) * 1000.0)
        t_end = time.perf_counter()
        # Per frame: from the end of the previous frame, so waits for decode count.
        result.total.append((t_end - t_prev) * 1000.0)
        result.by_people.setdefault(len(people), []).append(result.total[-1])
        t_prev = t_end
    result.wall_s = time.perf_counter() - start - rewinds_s
    result.detector_runs = estimator.detector_runs - runs_before
    result.stages = {"decode": decode_ms, **result.stages}
    return result


def bench(args: argparse.Namespace) -> int:
    """Benchmark the per-frame path on a video."""
    if args.frames < 1 or args.warmup < 0:
        print("error: --frames must be >= 1 and --warmup >= 0", file=sys.stderr)
        return 2
    try:
        frames = VideoFrames(args.video, args.width, args.height)
        frames.read()  # fail now on an undecodable file
    except OSError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    estimator = _load(args.model)
    if estimator is None:
        return 2
    features = _load_features()
    classify = _load_classifier(args.classifier)
    # Inline decode by default: the frame then pays for its own decode, the stricter figure
    # (a decode thread measured slower here: it competes with inference for the 2 cores).
    decode_thread = bool(getattr(args, "decode_thread", False))
    try:
        result = run_bench(
            estimator,
            frames,
            count=args.frames,
            warmup=args.warmup,
            features=features,
            classify=classify,
            decode_thread=decode_thread,
        )
    except OSError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    finally:
        frames.close()
    summary = _summary(args, estimator, result, decode_thread, classify is not None, frames.size)
    if args.json:
        print(json.dumps(summary), flush=True)
    else:
        _print_summary(summary)
    return 0


def _summary(
    args: argparse.Namespace,
    estimator: PoseEstimator,
    result: BenchResult,
    decode_thread: bool,
    classified: bool,
    frames_size: tuple[int, int],
) -> dict[str, Any]:
    # ru_maxrss is in kilobytes on Linux.
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    stages = {
        name: {
            "p50_ms": round(_percentile(v, 50), 2),
            "p95_ms": round(_percentile(v, 95), 2),
            "mean_ms": round(statistics.fmean(v), 2) if v else None,
        }
        for name, v in result.stages.items()
    }
    return {
        "video": str(args.video),
        "estimator": estimator.name,
        # The frames' size: the video's shape, fitted within --width x --height.
        "width": frames_size[0],
        "height": frames_size[1],
        "frames": len(result.total),
        "warmup": args.warmup,
        "decode_thread": decode_thread,
        "p50_ms": round(_percentile(result.total, 50), 2),
        "p95_ms": round(_percentile(result.total, 95), 2),
        "max_ms": round(max(result.total), 2),
        "fps": round(len(result.total) / result.wall_s, 1) if result.wall_s > 0 else None,
        "peak_rss_mb": round(peak_mb, 1),
        "detector_runs": result.detector_runs,
        "warmup_detector_runs": result.warmup_detector_runs,
        "frames_with_person": result.people_frames,
        "people_per_frame": {str(k): v for k, v in sorted(result.people_counts.items())},
        "mean_people": round(
            sum(k * v for k, v in result.people_counts.items()) / max(len(result.total), 1), 2
        ),
        "person_ids": len(result.ids),
        "by_people": {
            str(k): {
                "frames": len(v),
                "p50_ms": round(_percentile(v, 50), 2),
                "p95_ms": round(_percentile(v, 95), 2),
            }
            for k, v in sorted(result.by_people.items())
        },
        "classified": classified,
        "labels": result.labels,
        "stages": stages,
    }


def _print_summary(s: dict[str, Any]) -> None:
    print(
        f"{s['video']}: {s['frames']} frames at {s['width']}x{s['height']} "
        f"({s['estimator']}, {s['warmup']} warm-up frames, "
        f"decode {'on its own thread' if s['decode_thread'] else 'inline'})"
    )
    print(
        f"per frame: p50 {s['p50_ms']:.1f} ms, p95 {s['p95_ms']:.1f} ms, max {s['max_ms']:.1f} ms;"
        f" {s['fps']} fps"
    )
    print(f"peak memory (RSS): {s['peak_rss_mb']:.0f} MB")
    print(
        f"detector ran on {s['detector_runs']} of {s['frames']} timed frames "
        f"({s['warmup_detector_runs']} in the warm-up); person found on {s['frames_with_person']}"
    )
    counts = ", ".join(f"{k}: {v}" for k, v in s["people_per_frame"].items())
    print(
        f"people per frame: mean {s['mean_people']:.2f} (frames by count {counts}); "
        f"{s['person_ids']} person ids given"
    )
    for k, st in s["by_people"].items():
        print(
            f"  frames with {k} {'person' if k == '1' else 'people'}: {st['frames']}, "
            f"p50 {st['p50_ms']:.1f} ms, p95 {st['p95_ms']:.1f} ms"
        )
    if not s["classified"]:
        print("classification: not timed (classifier unavailable, see the warning above)")
    elif s["labels"]:
        print("labels: " + ", ".join(f"{k} {v}" for k, v in sorted(s["labels"].items())))
    print(f"{'stage':<16}{'p50 ms':>8}{'p95 ms':>8}{'mean ms':>9}")
    for name, st in s["stages"].items():
        mean = st["mean_ms"]
        print(
            f"{name:<16}{st['p50_ms']:>8.2f}{st['p95_ms']:>8.2f}"
            f"{(mean if mean is not None else float('nan')):>9.2f}"
        )
