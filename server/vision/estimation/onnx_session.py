"""Opening onnxruntime sessions for pose models, with start-up checks.

All pose models run on the CPU provider with a few intra-op threads and spinning off:
with two sessions sharing two cores, spinning worker threads starve each other (the
from-scratch frame time rose from 27 to 41-45 ms in /work/shared/notes/pose-models.md).
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import onnxruntime as ort

from server.vision.estimation.estimator import ModelLoadError

logger = logging.getLogger(__name__)

# A dimension that must match, or None for "any" (a dynamic or don't-care size).
Shape = Sequence[int | None]


def open_session(path: Path, *, threads: int, what: str) -> ort.InferenceSession:
    """An inference session on ``path``.

    Args:
        path: the ONNX file.
        threads: intra-op threads.
        what: what the model is, for error messages (e.g. "BlazePose detector").

    Raises:
        ModelLoadError: the file is missing or onnxruntime cannot load it.
    """
    if not path.is_file():
        raise ModelLoadError(f"{what} model file not found: {path}")
    so = ort.SessionOptions()
    so.intra_op_num_threads = threads
    so.inter_op_num_threads = 1
    so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    so.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
    so.add_session_config_entry("session.intra_op.allow_spinning", "0")
    so.add_session_config_entry("session.inter_op.allow_spinning", "0")
    so.log_severity_level = 3
    try:
        session = ort.InferenceSession(str(path), so, providers=["CPUExecutionProvider"])
    except Exception as exc:  # onnxruntime raises several unrelated exception types
        raise ModelLoadError(f"{what} model file {path} cannot be loaded: {exc}") from exc
    logger.debug("loaded %s from %s", what, path)
    return session


def _dims(shape: Sequence[Any]) -> tuple[int | None, ...]:
    return tuple(d if isinstance(d, int) else None for d in shape)


def _matches(actual: tuple[int | None, ...], expected: Shape) -> bool:
    if len(actual) != len(expected):
        return False
    return all(e is None or a is None or a == e for a, e in zip(actual, expected, strict=True))


def check_input(session: ort.InferenceSession, path: Path, what: str, expected: Shape) -> str:
    """The name of the session's single input, checked against ``expected``.

    Raises:
        ModelLoadError: the model has not one input of that shape.
    """
    inputs = session.get_inputs()
    if len(inputs) != 1 or not _matches(_dims(inputs[0].shape), expected):
        got = [(i.name, i.shape) for i in inputs]
        raise ModelLoadError(
            f"{path} is not a {what} model: expected one input of shape "
            f"{list(expected)}, found {got}"
        )
    return str(inputs[0].name)


def find_outputs(
    session: ort.InferenceSession, path: Path, what: str, expected: Sequence[Shape]
) -> list[str]:
    """Output names matching each expected shape, in the order of ``expected``.

    Raises:
        ModelLoadError: some expected output is absent.
    """
    outputs = [(str(o.name), _dims(o.shape)) for o in session.get_outputs()]
    names: list[str] = []
    for shape in expected:
        found = [n for n, s in outputs if _matches(s, shape) and n not in names]
        if not found:
            raise ModelLoadError(
                f"{path} is not a {what} model: no output of shape {list(shape)} "
                f"(outputs: {[(n, list(s)) for n, s in outputs]})"
            )
        names.append(found[0])
    return names
