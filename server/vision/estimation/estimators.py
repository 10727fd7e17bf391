"""Build the configured pose estimator (server/vision/estimation/estimator.py says what one is).

Backends are imported only when chosen, so that importing the interface stays light and the
backends may use it without a cycle.
"""

from __future__ import annotations

from server.vision.estimation.estimator import BlazePoseConfig, OnnxTopDownConfig, PoseEstimator
from server.vision.skeleton import DEFAULT_CONFIDENCE_THRESHOLD


def load_estimator(
    config: BlazePoseConfig | OnnxTopDownConfig | None = None,
    *,
    threshold: float = DEFAULT_CONFIDENCE_THRESHOLD,
) -> PoseEstimator:
    """Build the configured estimator, opening and warming up its models.

    Args:
        config: which backend and model files; BlazePose with the shipped models by default.
        threshold: joint confidence under which a joint is missing in the skeletons.

    Returns:
        A ready estimator.

    Raises:
        ModelLoadError: a model file is missing, unreadable or has the wrong inputs/outputs.
    """
    config = config or BlazePoseConfig()
    if isinstance(config, BlazePoseConfig):
        from server.vision.estimation.blazepose import BlazePoseEstimator

        return BlazePoseEstimator(config, threshold=threshold)
    from server.vision.estimation.onnx_topdown import OnnxTopDownEstimator

    return OnnxTopDownEstimator(config, threshold=threshold)
