"""Static pose classifier at run time: load a model file, score skeletons, decide.

Each pose id (and `none`, when negatives are given) has a Gaussian mixture, fitted by
:mod:`server.vision.recognition.training` (the only place scikit-learn is needed). Scoring is done with
numpy from the saved parameters, which also lets a missing joint be *marginalised* (its rows
and columns are dropped from each Gaussian) instead of being guessed.

A skeleton gets a pose only if all of these hold, otherwise `none`:
- the pose is the most likely class, `none` included (the negatives' mixture);
- its posterior is at least ``min_posterior`` (a margin over the runner-up);
- it is *typical* of the pose: the chi-square tail probability of its Mahalanobis distance
  to the nearest component is at least the pose's threshold, calibrated as a low quantile
  of the pose's own held-out samples when it was trained (``reject_quantile``).

Model files are JSON (parameters only, never pickles), rebuilt by :meth:`PoseClassifier.load`.
"""

from __future__ import annotations

import json
import logging
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from server.jsonfile import read_json
from server.paths import MODELS_DIR
from server.vision.recognition.evidence import ruled_out
from server.vision.recognition.features import (
    FEATURE_KINDS,
    FeatureKind,
    compute_features,
    feature_dim,
)
from server.vision.skeleton import Skeleton

logger = logging.getLogger(__name__)

NONE_LABEL = "none"
NEGATIVE_PREFIX = NONE_LABEL + "/"
FORMAT_NAME = "comptine-pose-classifier"
FORMAT_VERSION = 1
CLASSIFIERS_DIR = MODELS_DIR / "classifiers"
FloatArray = NDArray[np.float64]


def is_negative(label: str) -> bool:
    """Whether a training label is a rejection class: ``none`` or a family ``none/<kind>``.

    Negatives may be split into families (standing, T-pose, one arm raised, ...), each with
    its own mixture: a sharp model of each family rejects near-misses of a pose (one hand on
    the hip) far better than one broad `none` mixture.
    """
    return label == NONE_LABEL or label.startswith(NEGATIVE_PREFIX)


def coarse_label(label: str) -> str:
    """A label with negative families folded into ``none``."""
    return NONE_LABEL if is_negative(label) else label


class ClassifierLoadError(RuntimeError):
    """A classifier name or file that cannot be loaded; the message names it."""


@dataclass(frozen=True)
class PoseScores:
    """The verdict on one skeleton.

    Attributes:
        label: a pose id, or ``"none"`` when no pose is recognised (or it was rejected).
        confidence: for a pose, its score; for ``"none"``, one minus the best pose score.
        scores: per pose id, in [0, 1]: the posterior, discounted when the skeleton is
            unusual for that pose (it halves at the rejection threshold).
        mirrored: the label came from the mirror image of the skeleton (mirror imitation).
    """

    label: str
    confidence: float
    scores: dict[str, float]
    mirrored: bool = False


@dataclass(frozen=True)
class Mixture:
    """Parameters of one full-covariance Gaussian mixture, scored with numpy.

    Attributes:
        weights: (K,) mixing weights.
        means: (K, D).
        covariances: (K, D, D).
    """

    weights: FloatArray
    means: FloatArray
    covariances: FloatArray
    _cache: dict[bytes, tuple[FloatArray, FloatArray, FloatArray]] = field(
        default_factory=dict, repr=False, compare=False
    )

    @property
    def n_components(self) -> int:
        """Number of Gaussian components."""
        return int(self.weights.shape[0])

    def _factors(self, observed: NDArray[np.bool_]) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Inverse Cholesky factors and log-determinants of the observed marginals."""
        key = observed.tobytes()
        hit = self._cache.get(key)
        if hit is None:
            cov = self.covariances[:, observed][:, :, observed]
            chol = np.linalg.cholesky(cov)
            inv = np.linalg.inv(chol)
            logdet = 2.0 * np.log(np.diagonal(chol, axis1=1, axis2=2)).sum(axis=1)
            hit = (inv, logdet, self.means[:, observed])
            self._cache[key] = hit
        return hit

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready parameters."""
        return {
            "covariance_type": "full",
            "weights": self.weights.tolist(),
            "means": self.means.tolist(),
            "covariances": self.covariances.tolist(),
        }

    @classmethod
    def from_dict(cls, doc: dict[str, Any], dim: int) -> Mixture:
        """Rebuild from :meth:`to_dict` output.

        Raises:
            ValueError: on a shape or value that does not make a valid mixture.
        """
        if doc.get("covariance_type", "full") != "full":
            raise ValueError(f"unsupported covariance_type {doc.get('covariance_type')!r}")
        weights = np.asarray(doc["weights"], dtype=np.float64)
        means = np.asarray(doc["means"], dtype=np.float64)
        covs = np.asarray(doc["covariances"], dtype=np.float64)
        k = weights.shape[0] if weights.ndim == 1 else -1
        if k < 1 or means.shape != (k, dim) or covs.shape != (k, dim, dim):
            raise ValueError(
                f"mixture shapes weights {weights.shape}, means {means.shape}, "
                f"covariances {covs.shape} do not fit {dim} features"
            )
        if not (
            np.isfinite(weights).all() and np.isfinite(means).all() and np.isfinite(covs).all()
        ):
            raise ValueError("mixture holds a non-finite number")
        if (weights <= 0).any():
            raise ValueError("mixture weights must be positive")
        try:
            np.linalg.cholesky(covs)
        except np.linalg.LinAlgError as exc:
            raise ValueError("a covariance matrix is not positive definite") from exc
        return cls(weights / weights.sum(), means, covs)


def log_chi2_sf_even(x: FloatArray, dof: int) -> FloatArray:
    """log P(X >= x) for X ~ chi-square with an even number of degrees of freedom.

    Features come in (x, y) pairs, so the observed dimension is always even and the tail
    has the closed form ``exp(-x/2) * sum_{i<k} (x/2)^i / i!`` with ``k = dof / 2``.
    """
    if dof <= 0 or dof % 2:
        raise ValueError(f"dof must be a positive even number, got {dof}")
    half = np.maximum(np.asarray(x, dtype=np.float64), 0.0) / 2.0
    k = dof // 2
    i = np.arange(k, dtype=np.float64)
    log_fact = np.cumsum(np.concatenate([[0.0], np.log(np.arange(1, k, dtype=np.float64))]))
    log_half = np.log(np.maximum(half, 1e-300))[..., None]
    terms = np.where(i == 0, 0.0, i * log_half) - log_fact
    m = terms.max(axis=-1, keepdims=True)
    log_sum = m[..., 0] + np.log(np.exp(terms - m).sum(axis=-1))
    return np.asarray(-half + log_sum, dtype=np.float64)


@dataclass(frozen=True)
class _Stack:
    """The components of all classes side by side, for one pattern of observed features.

    Scoring every class in one vectorised pass, instead of one numpy call chain per class,
    is what keeps classification well under a millisecond per frame.
    """

    inv_chol: FloatArray  # (K, d, d) over all classes' components
    log_norm: FloatArray  # (K,) log weight - (log det + d log 2 pi) / 2
    means: FloatArray  # (K, d)
    starts: NDArray[np.intp]  # (C,) first component of each class
    dim: int

    @classmethod
    def build(cls, mixtures: list[Mixture], observed: NDArray[np.bool_]) -> _Stack:
        inv, logdet, means, logw = [], [], [], []
        for mixture in mixtures:
            m_inv, m_logdet, m_means = mixture._factors(observed)
            inv.append(m_inv)
            logdet.append(m_logdet)
            means.append(m_means)
            logw.append(np.log(mixture.weights))
        d = int(observed.sum())
        log_norm = np.concatenate(logw) - 0.5 * (np.concatenate(logdet) + d * math.log(2 * math.pi))
        sizes = [m.n_components for m in mixtures]
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.intp)
        return cls(np.concatenate(inv), log_norm, np.concatenate(means), starts, d)

    def score(self, xo: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(N, C) log-likelihood and log typicality of (N, d) observed features."""
        diff = xo[:, None, :] - self.means[None, :, :]
        z = np.einsum("kij,nkj->nki", self.inv_chol, diff)
        m2 = np.einsum("nki,nki->nk", z, z)
        terms = self.log_norm[None, :] - 0.5 * m2
        top = np.maximum.reduceat(terms, self.starts, axis=1)
        counts = np.diff(np.append(self.starts, terms.shape[1]))
        spread = np.exp(terms - np.repeat(top, counts, axis=1))
        ll = top + np.log(np.add.reduceat(spread, self.starts, axis=1))
        typ = np.maximum.reduceat(log_chi2_sf_even(m2, self.dim), self.starts, axis=1)
        return ll, typ


@dataclass(frozen=True)
class BatchScores:
    """Vectorised scores of N feature vectors (see :meth:`PoseClassifier.score_features`).

    Attributes:
        log_likelihood: (N, C) per class of ``classes``, its log prior included.
        posterior: (N, C), rows summing to 1.
        log_typicality: (N, C) log tail probability of the nearest component.
        valid: (N,) False where the features were None (nothing to judge).
    """

    classes: tuple[str, ...]
    log_likelihood: FloatArray
    posterior: FloatArray
    log_typicality: FloatArray
    valid: NDArray[np.bool_]


class PoseClassifier:
    """Gaussian mixtures per pose id (plus optional negatives), with calibrated rejection."""

    def __init__(
        self,
        *,
        pose_ids: tuple[str, ...],
        mixtures: dict[str, Mixture],
        thresholds: dict[str, float],
        feature_kind: FeatureKind = "robust",
        min_posterior: float = 0.5,
        metadata: dict[str, Any] | None = None,
        priors: dict[str, float] | None = None,
    ) -> None:
        """Build from fitted parameters (see :func:`load_classifier` and :mod:`.training`).

        Args:
            pose_ids: the poses it can answer, in report order.
            mixtures: one per pose id, and optionally rejection classes: ``"none"`` or
                families ``"none/<kind>"``.
            thresholds: per pose id, the log typicality under which it is rejected.
            feature_kind: "robust" or "paper".
            min_posterior: the posterior a pose needs over all classes.
            metadata: free-form training facts kept in the model file.
            priors: relative prior weight per class (1 when absent). Training gives each
                negative family its share of the negatives (measured in poses' sample
                counts), so that the families together are one `none` mixture whose
                components are weighted as they were drawn, not 20 classes each as
                likely as a pose.

        Raises:
            ValueError: when a pose id has no mixture or no threshold, or a prior is not
                a positive number.
        """
        missing = [p for p in pose_ids if p not in mixtures or p not in thresholds]
        if missing or not pose_ids:
            raise ValueError(f"no mixture or threshold for pose ids {missing or '(none given)'}")
        if feature_kind not in FEATURE_KINDS:
            raise ValueError(f"unknown feature kind {feature_kind!r}")
        self.pose_ids = tuple(pose_ids)
        self.mixtures = dict(mixtures)
        self.thresholds = dict(thresholds)
        self.feature_kind: FeatureKind = feature_kind
        self.min_posterior = float(min_posterior)
        self.metadata = dict(metadata or {})
        self.priors = {k: float(v) for k, v in (priors or {}).items() if k in self.mixtures}
        if any(not (math.isfinite(v) and v > 0) for v in self.priors.values()):
            raise ValueError("class priors must be positive numbers")
        self.classes: tuple[str, ...] = self.pose_ids + tuple(
            sorted(k for k in self.mixtures if is_negative(k))
        )
        self._log_prior = np.log([self.priors.get(label, 1.0) for label in self.classes])
        self._stacks: dict[bytes, _Stack] = {}

    def _stack(self, observed: NDArray[np.bool_]) -> _Stack:
        """Every class's components for one pattern of observed features, built once."""
        key = observed.tobytes()
        stack = self._stacks.get(key)
        if stack is None:
            stack = _Stack.build([self.mixtures[label] for label in self.classes], observed)
            self._stacks[key] = stack
        return stack

    # ----- scoring -------------------------------------------------------------------
    def features(self, sk: Skeleton) -> NDArray[np.float32] | None:
        """This classifier's feature vector for a skeleton (None when too little is seen)."""
        return compute_features(sk, self.feature_kind)

    def score_features(
        self, x: FloatArray, exclude: NDArray[np.bool_] | None = None
    ) -> BatchScores:
        """Scores of (N, D) feature vectors, NaN where a joint is missing.

        A row that is all NaN (or has an odd number of observed values) is not valid.

        Args:
            x: (N, D) features.
            exclude: (N, C) classes ruled out per row (e.g. by depth, see
                :mod:`server.vision.recognition.evidence`): their likelihood is zero, so the posterior
                is shared among the others. A row with every class ruled out is not valid.
        """
        x = np.asarray(x, dtype=np.float64)
        n, c = x.shape[0], len(self.classes)
        ll = np.full((n, c), -np.inf)
        typ = np.full((n, c), -np.inf)
        observed = ~np.isnan(x)
        valid = observed.any(axis=1) & (observed.sum(axis=1) % 2 == 0)
        patterns, inverse = np.unique(observed, axis=0, return_inverse=True)
        for p_idx, mask in enumerate(patterns):
            rows = np.flatnonzero((inverse.ravel() == p_idx) & valid)
            if rows.size == 0:
                continue
            ll[rows], typ[rows] = self._stack(mask).score(x[rows][:, mask])
        ll = ll + self._log_prior[None, :]
        if exclude is not None:
            ll = np.where(exclude, -np.inf, ll)
            valid &= np.isfinite(ll).any(axis=1)
        post = np.zeros((n, c))
        if valid.any():
            v = ll[valid]
            v = np.exp(v - v.max(axis=1, keepdims=True))
            post[valid] = v / v.sum(axis=1, keepdims=True)
        return BatchScores(self.classes, ll, post, typ, valid)

    def decide(self, batch: BatchScores) -> tuple[list[str], FloatArray, FloatArray]:
        """Labels, confidences (N,) and per-pose scores (N, P) from batch scores."""
        n, p = batch.posterior.shape[0], len(self.pose_ids)
        thr = np.array([self.thresholds[pid] for pid in self.pose_ids])
        post = batch.posterior[:, :p]
        # Halves at the rejection threshold, saturates at 1 once twice as typical.
        # (The exponent is capped first: a very lenient threshold must not overflow.)
        margin = np.minimum(batch.log_typicality[:, :p] - thr, 1.0)
        typ_factor = np.clip(0.5 * np.exp(margin), 0.0, 1.0)
        scores = np.where(batch.valid[:, None], post * typ_factor, 0.0)
        best = np.argmax(batch.posterior, axis=1)
        labels: list[str] = []
        conf = np.zeros(n)
        for i in range(n):
            b = int(best[i])
            ok = (
                batch.valid[i]
                and b < p
                and post[i, b] >= self.min_posterior
                and batch.log_typicality[i, b] >= thr[b]
            )
            if ok:
                labels.append(self.pose_ids[b])
                conf[i] = scores[i, b]
            else:
                labels.append(NONE_LABEL)
                conf[i] = 1.0 - (scores[i].max() if p else 0.0)
        return labels, conf, scores

    def classify_features(
        self, x: FloatArray, exclude: NDArray[np.bool_] | None = None
    ) -> list[PoseScores]:
        """Verdicts for (N, D) feature vectors (no mirror: see :meth:`classify`).

        ``exclude``: (N, C) classes ruled out per row (see :meth:`score_features`).
        """
        labels, conf, scores = self.decide(self.score_features(x, exclude))
        return [
            PoseScores(
                label=labels[i],
                confidence=float(conf[i]),
                scores={pid: float(scores[i, j]) for j, pid in enumerate(self.pose_ids)},
            )
            for i in range(len(labels))
        ]

    def classify(self, sk: Skeleton) -> PoseScores:
        """The pose of one skeleton, mirror imitation counted.

        Both the skeleton and its mirror image are scored; a pose found only in the mirror
        (or with a higher score there) is returned with ``mirrored=True``. Per-pose scores
        are the better of the two views.
        """
        return self.classify_many([sk])[0]

    def classify_many(self, skeletons: list[Skeleton]) -> list[PoseScores]:
        """:meth:`classify` for many skeletons at once (much faster than one by one).

        Poses the estimator's extra points contradict (BlazePose depth, hands, mouth: see
        :func:`server.vision.recognition.evidence.ruled_out`) are left out of both views' decision.
        """
        dim = feature_dim(self.feature_kind)
        x = np.full((2 * len(skeletons), dim), np.nan)
        exclude = np.zeros((2 * len(skeletons), len(self.classes)), dtype=bool)
        for i, sk in enumerate(skeletons):
            ruled = ruled_out(sk)
            if ruled:
                exclude[2 * i : 2 * i + 2] = [label in ruled for label in self.classes]
            for j, view in enumerate((sk, sk.mirrored())):
                f = self.features(view)
                if f is not None:
                    x[2 * i + j] = f
        both = self.classify_features(x, exclude if exclude.any() else None)
        return [_pick_view(both[2 * i], both[2 * i + 1]) for i in range(len(skeletons))]

    # ----- persistence ---------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The JSON document :meth:`save` writes."""
        return {
            "format": FORMAT_NAME,
            "version": FORMAT_VERSION,
            "feature_kind": self.feature_kind,
            "feature_dim": feature_dim(self.feature_kind),
            "pose_ids": list(self.pose_ids),
            "none_label": NONE_LABEL,
            "min_posterior": self.min_posterior,
            "classes": {
                label: {
                    **mix.to_dict(),
                    "log_typicality_threshold": self.thresholds.get(label),
                    **({"prior": self.priors[label]} if label in self.priors else {}),
                }
                for label, mix in self.mixtures.items()
            },
            "metadata": self.metadata,
        }

    def save(self, path: Path) -> None:
        """Write the model as JSON (parameters only; no pickled objects)."""
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(self.to_dict(), indent=1) + "\n", encoding="utf-8")
        logger.info("wrote classifier %s (%s poses)", path, len(self.pose_ids))

    @classmethod
    def from_dict(cls, doc: Any) -> PoseClassifier:
        """Rebuild from :meth:`to_dict` output.

        Raises:
            ValueError: when the document is not a valid classifier.
        """
        if not isinstance(doc, dict) or doc.get("format") != FORMAT_NAME:
            raise ValueError(f'not a pose classifier file (expected "format": "{FORMAT_NAME}")')
        if doc.get("version") != FORMAT_VERSION:
            raise ValueError(f"unsupported classifier version {doc.get('version')!r}")
        kind = doc.get("feature_kind")
        if kind not in FEATURE_KINDS:
            raise ValueError(f"unknown feature kind {kind!r}")
        dim = feature_dim(kind)
        try:
            pose_ids = tuple(str(p) for p in doc["pose_ids"])
            classes = doc["classes"]
            mixtures = {str(k): Mixture.from_dict(v, dim) for k, v in classes.items()}
            thresholds = {p: float(classes[p]["log_typicality_threshold"]) for p in pose_ids}
            return cls(
                pose_ids=pose_ids,
                mixtures=mixtures,
                thresholds=thresholds,
                feature_kind=kind,
                min_posterior=float(doc.get("min_posterior", 0.5)),
                metadata=doc.get("metadata") or {},
                priors={str(k): float(v["prior"]) for k, v in classes.items() if "prior" in v},
            )
        except (KeyError, TypeError, IndexError) as exc:
            raise ValueError(f"malformed classifier: missing or wrong field {exc}") from exc

    @classmethod
    def load(cls, path: Path) -> PoseClassifier:
        """Read a model file written by :meth:`save`.

        Raises:
            ClassifierLoadError: the file is missing, not JSON or not a valid classifier.
        """
        try:
            return cls.from_dict(read_json(path))
        except ValueError as exc:
            raise ClassifierLoadError(f"classifier {path}: {exc}") from exc


def _pick_view(direct: PoseScores, mirror: PoseScores) -> PoseScores:
    """The better of a skeleton's verdict and its mirror image's."""
    scores = {k: max(v, mirror.scores.get(k, 0.0)) for k, v in direct.scores.items()}
    use_mirror = mirror.label != NONE_LABEL and (
        direct.label == NONE_LABEL or mirror.confidence > direct.confidence + 1e-9
    )
    if use_mirror:
        return PoseScores(mirror.label, mirror.confidence, scores, mirrored=True)
    if direct.label == NONE_LABEL:
        return PoseScores(NONE_LABEL, 1.0 - max(scores.values(), default=0.0), scores)
    return PoseScores(direct.label, direct.confidence, scores)


def available_classifiers() -> list[str]:
    """Names of the classifiers shipped in models/classifiers."""
    return sorted(p.stem for p in CLASSIFIERS_DIR.glob("*.json"))


def load_classifier(name_or_path: str | Path) -> PoseClassifier:
    """A shipped classifier by name (e.g. "mains-en-lair") or a model file by path.

    Raises:
        ClassifierLoadError: unknown name, missing or broken file (the message names it).
    """
    text = str(name_or_path)
    path = Path(text)
    is_path = isinstance(name_or_path, Path) or "/" in text or text.endswith(".json")
    if not is_path:
        path = CLASSIFIERS_DIR / f"{text}.json"
        if not path.is_file():
            known = ", ".join(available_classifiers()) or "none shipped"
            raise ClassifierLoadError(f"unknown classifier {text!r} (known: {known})")
    elif not path.is_file():
        raise ClassifierLoadError(f"classifier file {path} does not exist")
    return PoseClassifier.load(path)
