"""Side by side on the same frames: mediapipe's solutions.pose vs Comptine's BlazePose on ONNX.

Run by scripts/bench_vs_mediapipe.sh in a virtual environment of its own (mediapipe 0.10.14
conflicts with the project's opencv-python-headless and onnx). Both run on the SAME decoded
frames, held in memory, so decoding is left out of both figures; mediapipe is handed RGB
frames (its input format) and the conversion is counted in its time. Rounds alternate the
two so that a noisy neighbour on the machine hurts both alike.

Also prints how far our COCO-18 upper-body points are from mediapipe's on those frames.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path
from typing import Any

import cv2
import mediapipe as mp
import numpy as np

from server.vision.estimation.blazepose import BLAZEPOSE_TO_COCO18
from server.vision.estimation.estimator import BlazePoseConfig
from server.vision.estimation.estimators import load_estimator

UPPER = {
    "right_shoulder": 2,
    "right_elbow": 3,
    "right_wrist": 4,
    "left_shoulder": 5,
    "left_elbow": 6,
    "left_wrist": 7,
}


def read_frames(path: Path, count: int, width: int, height: int) -> list[np.ndarray]:
    frames: list[np.ndarray] = []
    while len(frames) < count:
        cap = cv2.VideoCapture(str(path))
        n0 = len(frames)
        while len(frames) < count:
            ok, frame = cap.read()
            if not ok:
                break
            frames.append(cv2.resize(frame, (width, height), interpolation=cv2.INTER_LINEAR))
        cap.release()
        if len(frames) == n0:
            raise SystemExit(f"no frame decoded from {path}")
    return frames


def pct(values: list[float], q: float) -> float:
    return float(np.percentile(np.asarray(values), q))


def time_mediapipe(
    frames: list[np.ndarray], warmup: int, static: bool
) -> tuple[list[float], list[np.ndarray | None]]:
    pose = mp.solutions.pose.Pose(
        static_image_mode=static, model_complexity=1, enable_segmentation=False
    )
    for f in frames[:warmup]:
        pose.process(cv2.cvtColor(f, cv2.COLOR_BGR2RGB))
    times: list[float] = []
    points: list[np.ndarray | None] = []
    h, w = frames[0].shape[:2]
    for f in frames:
        t0 = time.perf_counter()
        res = pose.process(cv2.cvtColor(f, cv2.COLOR_BGR2RGB))
        times.append((time.perf_counter() - t0) * 1000.0)
        if res.pose_landmarks is None:
            points.append(None)
        else:
            lm = res.pose_landmarks.landmark
            points.append(np.array([[p.x * w, p.y * h] for p in lm], dtype=np.float32))
    pose.close()
    return times, points


def time_ours(
    frames: list[np.ndarray], warmup: int, static: bool, threads: int
) -> tuple[list[float], list[np.ndarray | None], int]:
    est = load_estimator(BlazePoseConfig(threads=threads))
    for f in frames[:warmup]:
        est.estimate(f)
    est.reset()
    runs0 = est.detector_runs
    times: list[float] = []
    points: list[np.ndarray | None] = []
    for f in frames:
        t0 = time.perf_counter()
        if static:
            est.reset()
        people = est.estimate(f)
        times.append((time.perf_counter() - t0) * 1000.0)
        points.append(people[0].keypoints[:, :2].copy() if people else None)
    return times, points, est.detector_runs - runs0


def agreement(ours: list[np.ndarray | None], theirs: list[np.ndarray | None]) -> dict[str, float]:
    out: dict[str, float] = {}
    for name, coco in UPPER.items():
        bp = BLAZEPOSE_TO_COCO18[coco]
        d = [
            float(np.linalg.norm(o[coco] - t[bp]))
            for o, t in zip(ours, theirs, strict=True)
            if o is not None and t is not None
        ]
        out[name] = round(statistics.median(d), 1) if d else float("nan")
    return out


def summary(times: list[float]) -> dict[str, float]:
    return {
        "p50_ms": round(pct(times, 50), 2),
        "p95_ms": round(pct(times, 95), 2),
        "fps": round(1000.0 * len(times) / sum(times), 1),
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("video", type=Path)
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--warmup", type=int, default=10)
    parser.add_argument("--width", type=int, default=640)
    parser.add_argument("--height", type=int, default=480)
    parser.add_argument("--rounds", type=int, default=2, help="alternating rounds per mode")
    parser.add_argument("--threads", type=int, default=2, help="our onnxruntime threads")
    parser.add_argument(
        "--from-scratch", action="store_true", help="also time detection on every frame"
    )
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()

    frames = read_frames(args.video, args.frames, args.width, args.height)
    modes = [("tracking", False)] + ([("from scratch", True)] if args.from_scratch else [])
    results: dict[str, Any] = {
        "video": str(args.video),
        "frames": len(frames),
        "size": f"{args.width}x{args.height}",
        "mediapipe": mp.__version__,
    }
    for mode, static in modes:
        mp_times: list[float] = []
        our_times: list[float] = []
        mp_pts: list[np.ndarray | None] = []
        our_pts: list[np.ndarray | None] = []
        runs = 0
        for _ in range(args.rounds):
            t, p = time_mediapipe(frames, args.warmup, static)
            mp_times += t
            mp_pts = p
            t, p2, r = time_ours(frames, args.warmup, static, args.threads)
            our_times += t
            our_pts = p2
            runs += r
        results[mode] = {
            "mediapipe": summary(mp_times),
            "comptine": summary(our_times),
            "comptine_detector_runs": runs,
            "frames_timed_each": len(our_times),
            "median_px_distance_to_mediapipe": agreement(our_pts, mp_pts),
            "frames_with_person": {
                "mediapipe": sum(p is not None for p in mp_pts),
                "comptine": sum(p is not None for p in our_pts),
            },
        }
    if args.json:
        print(json.dumps(results))
        return 0
    print(
        f"{results['video']}: {len(frames)} frames at {results['size']} in memory (decode not timed), mediapipe {mp.__version__} solutions.pose model_complexity=1"
    )
    for mode, _ in modes:
        r = results[mode]
        print(f"[{mode}] {r['frames_timed_each']} frames each, alternating rounds")
        for who in ("mediapipe", "comptine"):
            s = r[who]
            print(
                f"  {who:<10} p50 {s['p50_ms']:6.2f} ms  p95 {s['p95_ms']:6.2f} ms  {s['fps']:6.1f} fps"
            )
        print(
            f"  comptine detector runs: {r['comptine_detector_runs']}; frames with a person: {r['frames_with_person']}"
        )
        print(
            f"  median distance of our points to mediapipe's (px): {r['median_px_distance_to_mediapipe']}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
