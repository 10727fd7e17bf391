#!/usr/bin/env bash
# Convert BlazePose (full) from the mediapipe 0.10.14 wheel to ONNX under models/blazepose/.
#
# The heavy conversion tools (tensorflow-cpu, tf2onnx, ai-edge-litert, onnx, onnxruntime) go
# into a throw-away virtual environment outside the repository, never into the project's
# dependencies. Works offline from the wheel once the packages are in pip's reach.
#
# Usage: scripts/convert_blazepose.sh [CHECK_IMAGE]
#   CHECK_IMAGE  a real photo for the ONNX vs TFLite comparison
#                (default: ../shared/data/keypoints-gt/coco/000000000785.jpg when present)
# Environment: CONVERT_DIR (default ${TMPDIR:-/tmp}/comptine-convert), PYTHON (default python3.11).
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CONVERT_DIR="${CONVERT_DIR:-${TMPDIR:-/tmp}/comptine-convert}"
PYTHON="${PYTHON:-python3.11}"
IMAGE="${1:-$REPO/../shared/data/keypoints-gt/coco/000000000785.jpg}"
VENV="$CONVERT_DIR/venv"

case "$CONVERT_DIR" in
  "$REPO"|"$REPO"/*) echo "CONVERT_DIR must be outside the repository" >&2; exit 2 ;;
esac
mkdir -p "$CONVERT_DIR/wheel"

if [ ! -x "$VENV/bin/python" ]; then
  "$PYTHON" -m venv "$VENV"
  "$VENV/bin/pip" install --quiet --upgrade pip
fi
"$VENV/bin/pip" install --quiet \
  "tensorflow-cpu==2.22.*" "tf2onnx==1.17.*" "onnx==1.23.*" "onnxruntime>=1.17" \
  "ai-edge-litert==2.3.*" "opencv-python-headless>=4.9" "numpy>=1.26"

WHEEL="$(ls "$CONVERT_DIR"/wheel/mediapipe-0.10.14-*.whl 2>/dev/null | head -n1 || true)"
if [ -z "$WHEEL" ]; then
  "$VENV/bin/pip" download --quiet --no-deps --dest "$CONVERT_DIR/wheel" "mediapipe==0.10.14"
  WHEEL="$(ls "$CONVERT_DIR"/wheel/mediapipe-0.10.14-*.whl | head -n1)"
fi

IMAGE_ARGS=()
if [ -f "$IMAGE" ]; then IMAGE_ARGS=(--image "$IMAGE"); fi
export TF_CPP_MIN_LOG_LEVEL=2
"$VENV/bin/python" "$REPO/scripts/convert_blazepose.py" \
  --wheel "$WHEEL" --out "$REPO/models/blazepose" "${IMAGE_ARGS[@]}"
