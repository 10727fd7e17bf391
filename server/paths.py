"""Where the project's shipped files live: models, rhymes and web assets.

They sit beside the package in the repository (and in the Docker image, which copies the
repository), so the defaults below work from a clone; settings can point elsewhere.
"""

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
MODELS_DIR = REPO_ROOT / "models"
RHYMES_DIR = REPO_ROOT / "rhymes"
WEB_DIR = REPO_ROOT / "web"
SHARED_DATA_DIR = REPO_ROOT.parent / "shared" / "data"
PICTOGRAMS_DIR = WEB_DIR / "static" / "pictograms"  # one per pose (scripts/make_pictograms.py)
LOCALE_DIR = REPO_ROOT / "locale"  # the translation catalogues (server/i18n/catalogue.py)
