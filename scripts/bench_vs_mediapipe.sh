#!/usr/bin/env bash
# Side-by-side speed of mediapipe's solutions.pose (model_complexity=1) and Comptine's
# BlazePose on onnxruntime, on the same decoded frames.
#
# mediapipe 0.10.14 is installed in a virtual environment of its own, outside the repository:
# it needs opencv-contrib-python (which overwrites the project's opencv-python-headless) and
# protobuf < 5 (which breaks onnx >= 1.23). The repository is imported via PYTHONPATH.
#
# Usage: scripts/bench_vs_mediapipe.sh [VIDEO] [--frames N] [--rounds N] [--from-scratch] [--json]
#   VIDEO defaults to ../shared/data/videos/mmpose_demo.mp4
# Environment: MP_BENCH_DIR (default ${TMPDIR:-/tmp}/comptine-mp-bench), PYTHON (python3.11).
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MP_BENCH_DIR="${MP_BENCH_DIR:-${TMPDIR:-/tmp}/comptine-mp-bench}"
PYTHON="${PYTHON:-python3.11}"
VENV="$MP_BENCH_DIR/venv"

case "$MP_BENCH_DIR" in
  "$REPO"|"$REPO"/*) echo "MP_BENCH_DIR must be outside the repository" >&2; exit 2 ;;
esac
if [ ! -x "$VENV/bin/python" ]; then
  mkdir -p "$MP_BENCH_DIR"
  "$PYTHON" -m venv "$VENV"
  "$VENV/bin/pip" install --quiet --upgrade pip
fi
"$VENV/bin/pip" install --quiet "mediapipe==0.10.14" "numpy<2" "onnxruntime>=1.17" "pydantic>=2.6"

VIDEO="$REPO/../shared/data/videos/mmpose_demo.mp4"
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then VIDEO="$1"; shift; fi
export GLOG_minloglevel=2 TF_CPP_MIN_LOG_LEVEL=2
PYTHONPATH="$REPO${PYTHONPATH:+:$PYTHONPATH}" exec "$VENV/bin/python" \
  "$REPO/scripts/bench_vs_mediapipe.py" "$VIDEO" "$@"
