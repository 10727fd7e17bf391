"""Training of the pose classifier: BIC-chosen Gaussian mixtures, calibrated rejection.

Only `comptine train` and scripts/build_classifier.py need this module (and scikit-learn);
the game loads and scores models with :mod:`server.vision.recognition.classifier` alone.

Each pose id (and each rejection class ``none`` or ``none/<kind>``) gets a full-covariance
scikit-learn GaussianMixture whose number of components is chosen by BIC. A pose's rejection
threshold is a low quantile (``reject_quantile``) of the typicality of its own samples, each
measured under mixtures fitted without it (cross-fitting), so the threshold is not flattered
by samples the mixture has already seen.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from server.vision.recognition.classifier import FloatArray, Mixture, PoseClassifier, is_negative
from server.vision.recognition.features import FeatureKind, compute_features, feature_dim
from server.vision.skeleton import Skeleton

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class FitOptions:
    """How :func:`fit_classifier` fits and calibrates.

    Attributes:
        feature_kind: "robust" (default) or "paper".
        seed: seeds the calibration split and the mixtures' initialisation.
        max_components: the most components BIC may choose for a pose.
        max_none_components: the same for each rejection class (a family of negatives).
        reject_quantile: share of a pose's own held-out samples that its typicality
            threshold rejects (lower: fewer misses, more false poses).
        min_posterior: the posterior a pose needs over all classes, `none` included.
        calibration_folds: the thresholds are calibrated by cross-fitting: each class is
            split in this many folds and every sample is scored by mixtures fitted without
            its fold; then the mixtures are refitted on everything.
        reg_covar: added to covariance diagonals (feature units squared): a floor on the
            spread, so a pose is never narrower than ~3 % of a shoulder width.
        family_priors: give each negative family a prior equal to its sample count over
            the poses' mean count (the families then add up to one `none` mixture as it
            was drawn); otherwise every class, family or pose, is equally likely.
    """

    feature_kind: FeatureKind = "robust"
    seed: int = 0
    max_components: int = 6
    max_none_components: int = 4
    reject_quantile: float = 0.01
    min_posterior: float = 0.5
    calibration_folds: int = 3
    reg_covar: float = 1e-3
    family_priors: bool = True


def _complete_rows(x: FloatArray) -> FloatArray:
    return x[~np.isnan(x).any(axis=1)]


def fit_mixture(
    x: FloatArray, max_components: int, options: FitOptions
) -> tuple[Mixture, list[float]]:
    """A full-covariance mixture on the complete rows of ``x``, components chosen by BIC.

    Args:
        x: (N, D) features, NaN where a joint is missing (those rows are left out).
        max_components: the most components to try.
        options: ``reg_covar`` and ``seed`` are used.

    Returns:
        the mixture and the BIC of each component count tried (1, 2, ...).

    Raises:
        ValueError: when there are too few complete samples to fit a Gaussian.
    """
    from sklearn.mixture import GaussianMixture  # heavy import, only when fitting

    rows = _complete_rows(x)
    dim = x.shape[1]
    if rows.shape[0] < 3:
        raise ValueError(f"needs at least 3 complete samples, got {rows.shape[0]}")
    # Keep about two samples per covariance dimension and component, or BIC overfits.
    k_max = max(1, min(max_components, rows.shape[0] // (2 * dim)))
    best: Any = None
    bics: list[float] = []
    for k in range(1, k_max + 1):
        gm = GaussianMixture(
            n_components=k,
            covariance_type="full",
            reg_covar=options.reg_covar,
            random_state=options.seed,
            max_iter=300,
        ).fit(rows)
        bics.append(float(gm.bic(rows)))
        if best is None or bics[-1] < min(bics[:-1], default=math.inf):
            best = gm
        elif len(bics) - 1 - int(np.argmin(bics)) >= 2:
            break  # BIC got worse twice in a row: more components will not pay
    mix = Mixture(
        np.asarray(best.weights_, dtype=np.float64),
        np.asarray(best.means_, dtype=np.float64),
        np.asarray(best.covariances_, dtype=np.float64),
    )
    return mix, bics


def features_of(
    skeletons: list[Skeleton], kind: FeatureKind
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """(N, D) features (NaN rows where nothing can be computed) and which rows are usable."""
    x = np.full((len(skeletons), feature_dim(kind)), np.nan)
    ok = np.zeros(len(skeletons), dtype=bool)
    for i, sk in enumerate(skeletons):
        f = compute_features(sk, kind)
        if f is not None:
            x[i], ok[i] = f, True
    return x, ok


def _component_limit(label: str, options: FitOptions) -> int:
    return options.max_none_components if is_negative(label) else options.max_components


def calibrate_thresholds(
    feats: dict[str, FloatArray], pose_ids: tuple[str, ...], options: FitOptions
) -> tuple[dict[str, float], dict[str, list[int]]]:
    """Rejection thresholds by cross-fitting, and the component counts BIC chose.

    Each class is split (seeded) into ``calibration_folds`` folds; every sample's typicality
    is measured under mixtures fitted without its fold, and a pose's threshold is the
    ``reject_quantile`` of its own samples' typicality.

    Args:
        feats: usable (N, D) features per label, rejection classes included.
        pose_ids: the labels that get a threshold, in report order.
        options: fitting options.

    Returns:
        the log typicality threshold per pose id, and per label the component count BIC
        chose on each fold.

    Raises:
        ValueError: when a fold leaves a class too few samples to fit.
    """
    rng = np.random.default_rng(options.seed)
    folds = {
        label: rng.permutation(x.shape[0]) % options.calibration_folds for label, x in feats.items()
    }
    own_typ: dict[str, list[FloatArray]] = {label: [] for label in pose_ids}
    chosen_k: dict[str, list[int]] = {label: [] for label in feats}
    for fold in range(options.calibration_folds):
        trial = {}
        for label, x in feats.items():
            limit = _component_limit(label, options)
            trial[label] = fit_mixture(x[folds[label] != fold], limit, options)[0]
            chosen_k[label].append(trial[label].n_components)
        probe = PoseClassifier(
            pose_ids=pose_ids,
            mixtures=trial,
            thresholds=dict.fromkeys(pose_ids, -math.inf),
            feature_kind=options.feature_kind,
            min_posterior=options.min_posterior,
        )
        for ci, label in enumerate(pose_ids):
            batch = probe.score_features(feats[label][folds[label] == fold])
            own_typ[label].append(batch.log_typicality[batch.valid, ci])
    thresholds: dict[str, float] = {}
    for label in pose_ids:
        own = np.concatenate(own_typ[label])
        thresholds[label] = (
            float(np.quantile(own, options.reject_quantile)) if own.size else -math.inf
        )
    return thresholds, chosen_k


def class_priors(
    feats: dict[str, FloatArray], pose_ids: tuple[str, ...], options: FitOptions
) -> dict[str, float]:
    """Relative prior per rejection class (poses get 1), see ``FitOptions.family_priors``."""
    if not options.family_priors:
        return {}
    per_pose = float(np.mean([feats[p].shape[0] for p in pose_ids]))
    return {
        label: max(x.shape[0], 1) / per_pose for label, x in feats.items() if is_negative(label)
    }


def fit_classifier(
    data: dict[str, list[Skeleton]],
    options: FitOptions | None = None,
    metadata: dict[str, Any] | None = None,
) -> PoseClassifier:
    """Fit one mixture per label and calibrate the rejection thresholds.

    The thresholds come from :func:`calibrate_thresholds`; then every mixture is refitted
    on all its samples with the component count BIC chose most often over the folds.

    Args:
        data: skeletons per label; ``"none"`` (or families ``"none/<kind>"``) hold
            negatives for rejection.
        options: fitting options.
        metadata: stored in the model file (the training facts are added to it).

    Returns:
        the fitted classifier, its training facts in ``metadata["training"]``.

    Raises:
        ValueError: no pose labels, or a class with too few usable skeletons.
    """
    options = options or FitOptions()
    pose_ids = tuple(label for label in data if not is_negative(label))
    if not pose_ids:
        raise ValueError("training data holds no pose label (only `none` or nothing)")
    feats: dict[str, FloatArray] = {}
    for label, skeletons in data.items():
        x, ok = features_of(skeletons, options.feature_kind)
        feats[label] = x[ok]
        if feats[label].shape[0] < 2 * options.calibration_folds:
            raise ValueError(
                f"class {label!r} has {feats[label].shape[0]} usable skeletons; "
                f"at least {2 * options.calibration_folds} needed"
            )
    thresholds, chosen_k = calibrate_thresholds(feats, pose_ids, options)
    final: dict[str, Mixture] = {}
    components: dict[str, int] = {}
    for label, x in feats.items():
        # The most frequent BIC choice over the calibration folds (ties: the smaller).
        k = max(sorted(set(chosen_k[label])), key=chosen_k[label].count)
        final[label] = fit_mixture(x, k, options)[0]
        components[label] = final[label].n_components
    priors = class_priors(feats, pose_ids, options)
    info = dict(metadata or {})
    info["training"] = {
        "samples": {label: int(x.shape[0]) for label, x in feats.items()},
        "components": components,
        "options": {
            "seed": options.seed,
            "max_components": options.max_components,
            "max_none_components": options.max_none_components,
            "reject_quantile": options.reject_quantile,
            "min_posterior": options.min_posterior,
            "calibration_folds": options.calibration_folds,
            "reg_covar": options.reg_covar,
            "family_priors": options.family_priors,
        },
    }
    logger.info("fitted %s poses, components %s", len(pose_ids), components)
    return PoseClassifier(
        pose_ids=pose_ids,
        mixtures=final,
        thresholds=thresholds,
        feature_kind=options.feature_kind,
        min_posterior=options.min_posterior,
        metadata=info,
        priors=priors,
    )
