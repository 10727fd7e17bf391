#!/usr/bin/env python3
"""Build the poses: check the library, draw the pictograms, train the shipped classifier.

0. Check (``--check`` stops here, in seconds): the pose library loads; every pose has the
   parts it names (its generator, docs/poses.md); a few samples of each static pose are
   drawn and must score high against the pose's own target; the pictograms are drawn
   (scripts/make_pictograms.py, into web/static/pictograms).
1. Generate the synthetic skeletons (server.vision.synthetic, fixed seed) and write them as
   OpenPose JSON to a temporary folder, negatives as ``none/<family>/``.
2. Train through the same code as `comptine train` (server.commands.poses.train_from_dir):
   stratified 5-fold cross-validation, then a fit on everything, written to
   models/classifiers/mains-en-lair.json.
3. Measure: a fresh synthetic test set (another seed); real skeletons when ../shared/data
   is present (evaluation only, never training): the pose-classification-kit and
   kinect-poses-dev (by pose, by source motion, by subject); the rolling-hands recogniser
   on synthetic clips.
4. Write models/classifiers/mains-en-lair.md, the model card, with every figure measured
   here and each pose's definition from rhymes/poses.yaml.

Usage: python scripts/build_classifier.py [--check] [--seed N] [--folds K] [--out PATH]
"""

from __future__ import annotations

import argparse
import logging
import platform
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

REPO_ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO_ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import eval_by_group  # noqa: E402
import kit_to_openpose  # noqa: E402
import make_pictograms  # noqa: E402
import numpy as np  # noqa: E402
import sklearn  # noqa: E402

from server.commands.poses import load_labelled, train_from_dir  # noqa: E402
from server.library.loading import load_library  # noqa: E402
from server.library.poses import POSES_FILE  # noqa: E402
from server.paths import MODELS_DIR, PICTOGRAMS_DIR, RHYMES_DIR, SHARED_DATA_DIR  # noqa: E402
from server.vision.recognition.classifier import PoseClassifier  # noqa: E402
from server.vision.recognition.evaluation import Evaluation, evaluate_labelled  # noqa: E402
from server.vision.recognition.movement import RollingHandsRecogniser  # noqa: E402
from server.vision.recognition.similarity import likeness  # noqa: E402
from server.vision.recognition.training import FitOptions  # noqa: E402
from server.vision.synthetic import (  # noqa: E402
    SyntheticConfig,
    generate_pose,
    generate_pose_dataset,
    write_dataset,
)
from server.vision.synthetic.check import generator_errors  # noqa: E402
from server.vision.synthetic.generators import POSE_SPECS  # noqa: E402
from server.vision.synthetic.poses import NEGATIVE_SPECS  # noqa: E402
from server.vision.synthetic.sequences import generate_sequences  # noqa: E402

logger = logging.getLogger("build_classifier")
NAME = "mains-en-lair"
TEST_SEED_OFFSET = 1000


# The check's bar, tests/vision/recognition/test_similarity.py's: of a static pose's samples (its seed),
# nine in ten can be judged and eight in ten of those score 0.8 or more against its target.
CHECK_SEED = 11
CHECK_SAMPLES = 150
CHECK_JUDGED = 0.9
CHECK_SHARE = 0.8


def check_library(rhymes_dir: Path, pictograms: Path) -> int:
    """Step 0: the library loads, each pose has its parts, its samples fit its target, and
    the pictograms are drawn. Prints one line per pose (or each error); returns the exit
    code (0: ready to train)."""
    library = load_library(rhymes_dir)
    errors = library.errors + generator_errors(rhymes_dir / POSES_FILE, library.poses)
    for error in errors:
        print(error)
    if errors:
        print(f"{len(errors)} error(s): fix them, then build again (docs/poses.md)")
        return 1
    make_pictograms.write_all(rhymes_dir, pictograms)
    config = SyntheticConfig(seed=CHECK_SEED)
    failed = 0
    for pose in library.poses.values():
        held = pose.target.pose_target() if pose.target is not None else None
        if pose.kind != "static" or held is None:
            print(f"{pose.id}: {pose.kind}, generator {pose.generator}, pictogram drawn")
            continue
        found = [
            likeness(sk, held, mirror_ok=True)
            for sk in generate_pose(pose.id, CHECK_SAMPLES, config)
        ]
        scores = [f.score for f in found if f is not None]
        share = float(np.mean([s >= 0.8 for s in scores])) if scores else 0.0
        ok = len(scores) >= CHECK_JUDGED * CHECK_SAMPLES and share >= CHECK_SHARE
        failed += not ok
        print(
            f"{pose.id}: static, generator {pose.generator}, pictogram drawn, "
            f"{len(scores)} of {CHECK_SAMPLES} samples judged, {_pct(share)} of them score "
            "0.8+ against its target"
            + ("" if ok else ": under the bar, the generator or the target is off")
        )
    return 1 if failed else 0


def movement_figures(seed: int) -> dict[str, dict[str, float]]:
    """Share of synthetic clips on which the rolling-hands score passes 0.5 in the last second."""
    out: dict[str, list[bool]] = {}
    for seq in generate_sequences(seed, 120, 240):
        rec = RollingHandsRecogniser()
        scores = [(t, rec.update(t, sk)) for t, sk in seq.frames]
        end = scores[-1][0]
        fired = any(s >= 0.5 for t, s in scores if t >= end - 1.0)
        out.setdefault(seq.kind, []).append(fired)
    return {k: {"clips": len(v), "fired": round(float(np.mean(v)), 4)} for k, v in out.items()}


def kit_figures(clf: PoseClassifier, tmp: Path) -> dict[str, Any] | None:
    """`comptine evaluate` figures on the kit, overall (main classes) and per kit class."""
    kit = kit_to_openpose.kit_dir()
    if not kit.is_dir():
        logger.warning("no kit at %s: real-data figures left out", kit)
        return None
    classes = {**kit_to_openpose.MAIN_CLASSES, **kit_to_openpose.EXTRA_CLASSES}
    kit_to_openpose.convert(tmp / "byclass", classes, kit=kit, by_class=True)
    kit_to_openpose.convert(tmp / "main", kit_to_openpose.MAIN_CLASSES, kit=kit, by_class=False)
    per_class: dict[str, Any] = {}
    for kit_class in classes:
        ev = evaluate_labelled(clf, load_labelled(tmp / "byclass" / kit_class))
        per_class[kit_class] = {"target": classes[kit_class], **ev.to_dict()}
    main = evaluate_labelled(clf, load_labelled(tmp / "main"))
    return {"main": main.to_dict(), "per_class": per_class}


def dev_figures(clf: PoseClassifier, out: Path) -> dict[str, Any] | None:
    """kinect-poses-dev (real adults, Kinect): overall, by source motion and by subject."""
    dev = SHARED_DATA_DIR / "kinect-poses-dev"
    if not (dev / "index.csv").is_file():
        logger.warning("no kinect-poses-dev at %s: its figures left out", dev)
        return None
    overall = evaluate_labelled(clf, load_labelled(dev)).to_dict()
    # The breakdown loads the model by path: the one just fitted, not the shipped file.
    clf.save(out)
    return {
        "overall": overall,
        "motion": eval_by_group.breakdown(str(out), dev, "motion"),
        "subject": eval_by_group.breakdown(str(out), dev, "subject"),
    }


def _pooled_recall(pooled: dict[str, Any], label: str) -> float:
    labels, m = pooled["labels"], np.asarray(pooled["confusion"])
    i = labels.index(label)
    return float(m[i, i] / m[i].sum()) if m[i].sum() else 0.0


def _pct(v: float) -> str:
    return f"{100 * v:.2f} %"


def _answers(ev: dict[str, Any]) -> str:
    row = np.asarray(ev["confusion"]).sum(axis=0)
    parts = [f"{lab} {int(n)}" for lab, n in zip(ev["labels"], row, strict=True) if n]
    return ", ".join(parts)


def _confusion_table(ev: Evaluation | dict[str, Any]) -> list[str]:
    d = ev if isinstance(ev, dict) else ev.to_dict()
    labels, m = d["labels"], d["confusion"]
    lines = ["| truth \\ answer | " + " | ".join(labels) + " |", "|---" * (len(labels) + 1) + "|"]
    for lab, row in zip(labels, m, strict=True):
        if sum(row):
            lines.append(f"| {lab} | " + " | ".join(str(v) for v in row) + " |")
    return lines


def _doc(fn: Any) -> str:
    """A generator function's docstring as one paragraph (the variants it draws)."""
    return " ".join((fn.__doc__ or "").split())


def definitions_section() -> list[str]:
    """Each pose's definition (rhymes/poses.yaml) and what the generator draws for it."""
    library = load_library(RHYMES_DIR)
    lines = [
        "## What counts: the pose definitions",
        "Each pose's `definition` in `rhymes/poses.yaml` (quoted here), and what its "
        "generator (`server/vision/synthetic/generators.py`, the entry the pose's `generator` "
        "names) draws for it; the generator holds the definition as a test too: a pose sample "
        "is redrawn until it satisfies its definition, a negative until it satisfies none.",
        "",
        "| pose | definition (rhymes/poses.yaml) | variants drawn (generator) |",
        "|---|---|---|",
    ]
    for pose in library.poses.values():
        spec = POSE_SPECS.get(pose.id)
        if spec is None:
            drawn = (
                f"a movement: its recogniser (`{pose.generator}`, server/vision/recognition/"
                "moves/) judges a window of frames; its clips are synthetic sequences"
            )
        else:
            drawn = _doc(spec.active)
            if spec.other is not spec.active:
                drawn += f" Other arm: {_doc(spec.other)}"
        lines.append(f"| `{pose.id}` | {pose.definition} | {drawn} |")
    lines.append("")
    return lines


MODEL_CARD_PROSE = [
    "## Why these variants (the generator's account)",
    "- **People and children**: half the people are children (3-10 years: big head, short "
    "arms), half adults, 6 % per-segment variation.",
    "- **Camera**: pinhole, focal 480-720 px, 1.2-3.5 m; the robot's head camera (about 1.1 m "
    "up) looks down at a small child and up at an adult: pitch -12 to +18 degrees; tilt sd 4.",
    "- **Body**: turned away from the camera (sd 20 degrees, up to 55); 35 % twist the "
    "shoulders over the pelvis (up to 45 degrees: what rests on the pelvis, hands on the "
    "hips or the lap, turns the other way); 35 % lean sideways (up to 25 degrees) or bend "
    "forward (up to 25, as in a squat); walking past is side on (55-90 degrees).",
    "- **Estimators differ**: a 2D model's nose is the nose, Kinect's is its head joint (35 % "
    "of people get a nose up to a third of a head higher); shoulder points rise with raised "
    "arms (up to a third of a shoulder width) and slide in by 0-22 % (Kinect's do not "
    "slide); hands on hips target the waist's side, not the hip joint (Kinect's hips are "
    "higher and narrower); wrists are wrist joints. Missing joints: wrists 4 %, hips out of "
    "view 15 %, hidden hands in crossed arms 20 %, foreshortened arms forward 8 %.",
    "- **arms_forward**: straight (six in ten; from 30 degrees under to 35 over the trunk's "
    "horizontal, straight ahead or a little out, the forearm turning in for the hands "
    "together) or rounded (four in ten, about level: the elbow 10-40 degrees out, the "
    "forearm turning back in, a little under or over the upper arm: a hug, holding a big "
    "ball; the elbow bent up to about 60 degrees, which the definition's test allows). "
    "Reaching forward protracts the shoulder blades: the shoulder points come forward and "
    "in by up to 12 % of the shoulder width each, so arms held out in front have narrower "
    "shoulders (the 2D scale then comes from the head). Arms held lower than the "
    "definition (reaching down, swinging forward for balance) are the `none/low_forward` "
    "family, so they no longer fall between the families and the pose.",
    "- **hands_on_shoulders** (no real recordings): the hand on its own shoulder or the top "
    "of the upper arm, the wrist up to 7 % of the height inside and 9 % in front of the "
    "shoulder; the elbow down, out or a little forward but never raised, because a raised "
    "elbow is a wing and an elbow pointing at the camera looks like an arm held forward "
    "(its definition asks the elbow to hang a third of the upper arm under the shoulder).",
    "- **finger_on_lips** (no real recordings): one hand, the index finger on the lips, so "
    "the wrist is a hand's length (6.5-10 % of the height) under the mouth, tilted up to 35 "
    "degrees to the side; the other arm at rest; trained with the right hand, the left is "
    "recognised through the mirror.",
    "- **rolling_hands** (a movement, no real recordings): forearms in front of the chest, "
    "the wrists circling around each other in anti-phase, the circle's plane from sagittal "
    "to frontal, either direction; its negatives are what children do instead: drumming "
    "is not simulated here (see `server/vision/recognition/movement.py`), waving, clapping, walking "
    "past or toward the robot, fidgeting, holding any static pose.",
    "",
    "## Rejection (`none`), and why",
    "- Every negative family is redrawn while it satisfies any pose's definition, so `none` "
    "never learns a legitimate variant (a Y is not a `none`, a T is); the random families "
    'stay clear of every definition by wider margins (they stand for "clearly no pose"; '
    "the near misses have families of their own).",
    "- A family whose arms differ (one arm up, the other out) is split by side "
    "(`_r`, `_l`): one Gaussian on both sides has its mean between them, on a symmetric "
    "pose (a Y between right-up-left-out and left-up-right-out) that it then claims.",
    "- Class priors: each family weighs its share of the negatives (in poses' sample "
    "counts), so the families add up to one `none` mixture as it was drawn rather than 40 "
    "classes each as likely as a pose.",
    "- Typicality threshold: the 1 % quantile of each pose's own cross-fitted samples, so "
    "it is calibrated on the widened distribution.",
    "- BlazePose extras, when present (`server/vision/recognition/evidence.py`): depth rules arms "
    "forward in or out, the index tip must be near the mouth for finger_on_lips, the hand "
    "near its shoulder for hands_on_shoulders. COCO-18 files have none and are judged in 2D.",
    "",
    "## Adding a pose",
    "`docs/poses.md`, step by step: the entry in `rhymes/poses.yaml` (labels, `definition`, "
    "target, kind, `generator`, `near_body`, gesture), its generator in "
    "`server/vision/synthetic/generators.py` (its arms and its definition as a test), then "
    "`python scripts/build_classifier.py` (`--check`: the check and the pictograms only). "
    "The build is seeded: the same command rebuilds this file and the model bit for bit on "
    "the same library versions. Until then a rhyme asking for the pose is refused at load "
    "with a sentence naming the rhyme, the line and the pose.",
    "",
]


def dev_section(dev: dict[str, Any] | None) -> list[str]:
    """kinect-poses-dev figures (evaluation only)."""
    if dev is None:
        return ["### Real skeletons: kinect-poses-dev", "- Not measured: it was absent.", ""]
    o = dev["overall"]
    lines = [
        "### Real skeletons: kinect-poses-dev (14 adults, Kinect v1; evaluation only, never trained on)",
        "`comptine evaluate --model mains-en-lair --data ../shared/data/kinect-poses-dev`: "
        f"{o['n']} skeletons, accuracy {_pct(o['accuracy'])}, recall "
        + ", ".join(f"{k} {_pct(v)}" for k, v in o["recall"].items()),
        "",
        *_confusion_table(o),
        "",
        "By source motion (`python scripts/eval_by_group.py --data "
        "../shared/data/kinect-poses-dev --by motion`):",
        "",
        "| motion | truth | files | recall | other answers |",
        "|---|---|---|---|---|",
    ]
    for row in dev["motion"]:
        others = ", ".join(f"{k} {v}" for k, v in row["answers"].items() if k != row["label"])
        lines.append(
            f"| {row['motion']} | {row['label']} | {row['n']} | {_pct(row['recall'])} | {others} |"
        )
    lines += [
        "",
        "By subject (`--by subject`), the lowest recall of each pose over the subjects:",
        "",
    ]
    worst: dict[str, tuple[float, str]] = {}
    for row in dev["subject"]:
        if row["label"] not in worst or row["recall"] < worst[row["label"]][0]:
            worst[row["label"]] = (row["recall"], str(row["subject"]))
    lines += [
        "| truth | lowest subject recall | subject |",
        "|---|---|---|",
        *(f"| {k} | {_pct(v[0])} | {v[1]} |" for k, v in sorted(worst.items())),
        "",
    ]
    return lines


def model_card(info: dict[str, Any]) -> str:
    """The markdown model card."""
    cfg, cv, counts = info["config"], info["cv"], info["counts"]
    lines = [
        f"# `{NAME}`: the shipped pose classifier of *Mains en l'air*",
        "",
        "Written by `scripts/build_classifier.py` (do not edit by hand; re-run the script).",
        "",
        "## What it is",
        f"- One scikit-learn `GaussianMixture` (full covariance) per static pose "
        f"({', '.join(info['pose_ids'])}), components chosen by BIC, and one per family of "
        f"negative poses (`none/<family>`, {info['n_families']} families) so that near-misses "
        "(one hand on the hip, one arm raised, a salute) lose to their own family.",
        "- Features: `robust_features` (neck origin, shoulder-width units, shoulder line "
        "levelled, missing joints marginalised out of each Gaussian); no hip, eye or ear, "
        "so Kinect skeletons (no face points) and people cut at the waist work alike.",
        "- Rejection (`none`): the best class must be a pose, with posterior >= "
        f"{info['min_posterior']}, and typical of the pose: the chi-square tail probability of "
        "its Mahalanobis distance to the nearest component must reach the pose's threshold, "
        f"calibrated (by {info['calibration_folds']}-fold cross-fitting) at the "
        f"{100 * info['reject_quantile']:.1f} % quantile of the pose's own samples.",
        "- Mirror imitation: `classify` scores the skeleton and its mirror image and keeps the "
        "better; `finger_on_lips` is trained with the right hand only, so a left hand is "
        "recognised through the mirror (`mirrored: true`).",
        "- The movements (`rolling_hands`, `wave`, `clap`, ...) are not in this file: each has "
        "a recogniser (server/vision/recognition/moves/) scoring a window of frames, combined "
        "per frame by `server.vision.recognition.recogniser.Recogniser`; a static pose counts "
        "only while the arms are held still (server/vision/recognition/stillness.py).",
        "- File format: JSON parameters only (weights, means, covariances, thresholds, "
        "priors), no pickle.",
        "",
        *definitions_section(),
        *MODEL_CARD_PROSE,
        "## Training data (synthetic, reproducible)",
        f"- Generator: `server.vision.synthetic`, seed {cfg['seed']}, {cfg['samples_per_pose']} "
        f"skeletons per pose, {cfg['negatives']} negatives; children {100 * cfg['child_fraction']:.0f} %.",
        "- A parametric body: child (about 4 years: big head, short arms) to adult proportions "
        "with 6 % per-segment variation; arms by forward kinematics (free poses) or two-bone IK "
        "toward body targets (head, shoulders, waist, lips); head turned, nodded, tilted.",
        f"- Camera: pinhole, focal 480-720 px, {cfg['view']['image_size'][0]}x{cfg['view']['image_size'][1]}, "
        f"distance {cfg['view']['distance_m'][0]}-{cfg['view']['distance_m'][1]} m, body turned "
        f"(sd {cfg['view']['yaw_sd_deg']} deg, at most {cfg['view']['max_yaw_deg']}), camera "
        f"tilt sd {cfg['view']['roll_sd_deg']} deg, pitch {cfg['view']['pitch_deg'][0]} to "
        f"{cfg['view']['pitch_deg'][1]} deg, {100 * cfg['view']['lean_share']:.0f} % leaning "
        f"(up to {cfg['view']['max_lean_deg']} deg) or bent (up to {cfg['view']['max_bend_deg']}); "
        "joint noise 1-5 % of the shoulder width, points outside the image missing.",
        "- Samples per label: " + ", ".join(f"{k} {v}" for k, v in counts.items()),
        f"- Components chosen by BIC: {info['components']}",
        "",
        "## Figures (measured by this script)",
        f"Built in {info['seconds']:.0f} s on {info['platform']}, scikit-learn {sklearn.__version__}, "
        f"numpy {np.__version__}.",
        "",
        f"### Cross-validation on the synthetic set ({cv['folds']}-fold, stratified)",
        f"- Train accuracy {_pct(cv['train_accuracy'])}, test accuracy {_pct(cv['test_accuracy'])} "
        f"(sd over folds {_pct(cv['test_accuracy_std'])}); labels include `none`.",
        f"- Test accuracy on the pose samples only (what the study's 94.59 % measures): "
        f"{_pct(cv['test_pose_accuracy'])}.",
        "",
        "Pooled held-out folds:",
        "",
        *_confusion_table(cv["test_pooled"]),
        "",
        'The three poses with no real recordings (their variants: see "Why these variants"): '
        + ", ".join(
            f"{p} {_pct(_pooled_recall(cv['test_pooled'], p))}"
            for p in ("hands_on_shoulders", "finger_on_lips")
        )
        + " recall in the pooled held-out folds; rolling_hands (a movement) fired on "
        + f"{_pct(info['movement']['rolling_hands']['fired'])} of its synthetic clips "
        + "(the negative clips: the rolling hands table below).",
        "",
        f"### A fresh synthetic test set (seed {cfg['seed'] + TEST_SEED_OFFSET}, never trained on)",
        f"- Accuracy {_pct(info['synthetic_test']['accuracy'])}; recall "
        + ", ".join(f"{k} {_pct(v)}" for k, v in info["synthetic_test"]["recall"].items()),
        "",
    ]
    lines += dev_section(info.get("dev"))
    kit = info.get("kit")
    if kit is None:
        lines += ["### Real skeletons", "- Not measured: ../shared/data was absent.", ""]
    else:
        main = kit["main"]
        lines += [
            "### Real skeletons: pose-classification-kit (people never seen; evaluation only)",
            "`comptine evaluate --model mains-en-lair --data DIR` on the kit converted by "
            "`scripts/kit_to_openpose.py` (BODY_25, y flipped, 320 px per kit unit).",
            "",
            f"- Matching classes (Yoga_UpwardSalute → hands_up; Stand, T, Seated → none): "
            f"{main['n']} skeletons, accuracy {_pct(main['accuracy'])}, recall "
            + ", ".join(f"{k} {_pct(v)}" for k, v in main["recall"].items()),
            "",
            "| kit class | target | skeletons | correct | answers |",
            "|---|---|---|---|---|",
        ]
        for kit_class, ev in kit["per_class"].items():
            lines.append(
                f"| {kit_class} | {ev['target']} | {ev['n']} | {_pct(ev['accuracy'])} | {_answers(ev)} |"
            )
        lines += [
            "",
            "Stand_LeftArmRaised, Stand_RightArmRaised, Traffic_*, MilitarySalute are informative "
            "extras (none of them is a pose of the rhyme, so `none` is right).",
            "",
        ]
    lines += [
        "### Rolling hands (movement recogniser, synthetic clips of 3 s, 10-30 fps)",
        "Share of clips on which the score reaches 0.5 during the last second:",
        "",
        "| clip | clips | fired |",
        "|---|---|---|",
        *(f"| {k} | {v['clips']} | {_pct(v['fired'])} |" for k, v in info["movement"].items()),
        "",
        "## Reproduce",
        "```",
        "python scripts/build_classifier.py            # regenerates this file and the model",
        "python scripts/kit_to_openpose.py /tmp/kit     # real skeletons, outside the repository",
        f"comptine evaluate --model {NAME} --data /tmp/kit",
        f"comptine evaluate --model {NAME} --data ../shared/data/kinect-poses-dev --json",
        "python scripts/eval_by_group.py --data ../shared/data/kinect-poses-dev --by motion",
        "python scripts/eval_by_group.py --data ../shared/data/kinect-poses-dev --by subject",
        "```",
        "",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Check, draw the pictograms, then generate, train, measure, write the model and its
    card; returns the exit code."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--folds", type=int, default=3)
    parser.add_argument("--samples-per-pose", type=int, default=600)
    parser.add_argument("--negatives", type=int, default=6000)
    parser.add_argument("--out", type=Path, default=MODELS_DIR / "classifiers" / f"{NAME}.json")
    parser.add_argument(
        "--check",
        action="store_true",
        help="check the library and draw the pictograms only, without training (seconds)",
    )
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s", stream=sys.stderr)
    code = check_library(RHYMES_DIR, PICTOGRAMS_DIR)
    if code or args.check:
        return code
    start = time.monotonic()
    config = SyntheticConfig(
        seed=args.seed, samples_per_pose=args.samples_per_pose, negatives=args.negatives
    )
    # The families are one shape each by construction (asymmetric ones split by side):
    # two components at most keeps the build quick without losing anything BIC would keep.
    options = FitOptions(seed=args.seed, max_none_components=2)
    with tempfile.TemporaryDirectory(prefix="comptine-build-") as tmp_name:
        tmp = Path(tmp_name)
        written = write_dataset(generate_pose_dataset(config), tmp / "train")
        logger.info("wrote %s synthetic skeleton files", written)
        meta = {
            "name": NAME,
            "generator": {"module": "server.vision.synthetic", **config.to_dict()},
        }
        clf, cv = train_from_dir(
            tmp / "train", args.out, folds=args.folds, options=options, metadata=meta
        )
        assert cv is not None
        test_cfg = SyntheticConfig(
            seed=args.seed + TEST_SEED_OFFSET, samples_per_pose=200, negatives=2000
        )
        synthetic_test = evaluate_labelled(clf, generate_pose_dataset(test_cfg)).to_dict()
        kit = kit_figures(clf, tmp / "kit")
        dev = dev_figures(clf, tmp / "model" / f"{NAME}.json")
    movement = movement_figures(args.seed)
    training = clf.metadata["training"]
    info = {
        "config": config.to_dict(),
        "cv": cv.to_dict(),
        "counts": training["samples"],
        "components": training["components"],
        "pose_ids": list(clf.pose_ids),
        "n_families": len(NEGATIVE_SPECS),
        "min_posterior": options.min_posterior,
        "reject_quantile": options.reject_quantile,
        "calibration_folds": options.calibration_folds,
        "synthetic_test": synthetic_test,
        "kit": kit,
        "dev": dev,
        "movement": movement,
        "seconds": time.monotonic() - start,
        "platform": f"{platform.system()} {platform.machine()}, Python {platform.python_version()}",
    }
    # The figures go into the model file too, so `comptine` can show where it came from.
    clf.metadata["figures"] = {
        "cross_validation": {k: v for k, v in cv.to_dict().items() if k != "test_pooled"},
        "synthetic_test": {k: synthetic_test[k] for k in ("n", "accuracy", "recall")},
        "kit": None if kit is None else {k: kit["main"][k] for k in ("n", "accuracy", "recall")},
        "kinect_poses_dev": None
        if dev is None
        else {k: dev["overall"][k] for k in ("n", "accuracy", "recall")},
        "rolling_hands": movement,
    }
    clf.save(args.out)
    card = args.out.with_suffix(".md")
    card.write_text(model_card(info), encoding="utf-8")
    logger.info("wrote %s and %s in %.0f s", args.out, card, info["seconds"])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
