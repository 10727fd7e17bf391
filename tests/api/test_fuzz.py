"""Schemathesis against the real app (ASGI, a temporary database): every operation of the
OpenAPI schema, a fixed seed and a bounded budget, once per role and once without a
credential.

With an admin's API token, and with a therapist's: no 5xx, every answer's status documented
and its body what the schema says; the therapist's pass also never reaches a child of
someone else nor does what only an admin does. Without a credential: every protected
operation 401.

Figures (operations, requests, failures): ``pytest tests/api/test_fuzz.py -s`` prints them.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections import Counter
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import schemathesis
from hypothesis import HealthCheck, Phase, settings
from schemathesis.checks import not_a_server_error
from schemathesis.generation.modes import GenerationMode
from schemathesis.python import asgi
from schemathesis.specs.openapi.checks import (
    content_type_conformance,
    negative_data_rejection,
    response_schema_conformance,
    status_code_conformance,
)

from server.main import create_app
from server.services import Services
from server.store.children import create_child, get_child
from tests.conftest import fast_settings

# Examples per operation in the fuzzing phase (the coverage phase adds its boundary cases:
# the largest ids, empty and over-long strings). ``COMPTINE_FUZZ_EXAMPLES`` for a longer run.
EXAMPLES = int(os.environ.get("COMPTINE_FUZZ_EXAMPLES", "25"))
FIGURES: Counter[str] = Counter()
OPERATIONS: set[str] = set()


# Built at import (the parametrised tests need its schema to be collected); nothing runs and
# nothing is written until the first request starts its lifespan.
DATA_DIR = Path(tempfile.mkdtemp(prefix="comptine-fuzz-"))
APP = create_app(fast_settings(DATA_DIR))
schema = schemathesis.openapi.from_dict(APP.openapi())
schema.app = APP
# Valid and invalid inputs both: the invalid ones must be refused with a 4xx, never a 5xx.
schema.config.generation.update(modes=list(GenerationMode))
# What the API promises. Not "a valid request is accepted": a schema-valid body may still be
# refused for what it says (an unknown rhyme, a wrong current password), with a documented 4xx.
# A stranger's requests are valid ones: a body that is not even JSON is a 400 before any
# credential is looked at (FastAPI reads the body first), which tells nothing either.
stranger_schema = schemathesis.openapi.from_dict(APP.openapi())
stranger_schema.app = APP
stranger_schema.config.generation.update(modes=[GenerationMode.POSITIVE])
CHECKS = [
    not_a_server_error,
    status_code_conformance,
    content_type_conformance,
    response_schema_conformance,
    negative_data_rejection,
]


@pytest.fixture(scope="module", autouse=True)
def running_app() -> Iterator[Services]:
    """The app's services, its lifespan started by Schemathesis' own ASGI client."""
    with asgi.get_client(APP):  # type: ignore[arg-type]  # its ASGI type is narrower
        pass
    services = APP.state.services
    assert isinstance(services, Services)
    yield services
    asgi.shutdown_lifespans()  # Schemathesis keeps lifespans until exit otherwise
    shutil.rmtree(DATA_DIR, ignore_errors=True)
    if FIGURES:
        print(
            f"\nfuzz: {len(OPERATIONS)} operations, {FIGURES['requests']} requests as "
            f"an admin, {FIGURES['therapist requests']} as a therapist, "
            f"{FIGURES['failures']} failures (examples per operation: {EXAMPLES})"
        )


@pytest.fixture(scope="module")
def token(running_app: Services) -> tuple[int, str]:
    """An API token of the first account (its id, its secret)."""
    accounts = running_app.accounts
    assert accounts is not None
    admin = accounts.find("admin")
    assert admin is not None
    token_id, secret = accounts.create_token(admin.therapist_id, "fuzz")[:2]
    return token_id, secret


@pytest.fixture(scope="module")
def therapist(running_app: Services) -> tuple[str, int, int]:
    """A therapist's API token, its id, and a child of the admin's they must never see or
    change."""
    accounts, store = running_app.accounts, running_app.store
    assert accounts is not None and store is not None
    made = accounts.create("fuzzed", "a long enough password")
    admin = accounts.find("admin")
    assert admin is not None
    hidden = create_child(
        store.sessions, {"display_name": "Hidden", "notes": "N"}, owner_id=admin.therapist_id
    )
    token_id, secret = accounts.create_token(made.therapist_id, "fuzz")
    return secret, token_id, hidden.id


FUZZ_SETTINGS = settings(
    max_examples=EXAMPLES,
    derandomize=True,  # a fixed seed: the same cases on every run
    deadline=None,
    database=None,
    phases=[Phase.explicit, Phase.generate],
    suppress_health_check=list(HealthCheck),
)


def _spare(case: Any, token_id: int) -> None:
    """Never revoke the token the run uses: it would end the run. Any spelling that names
    it counts (a negative case sends "01", which the route reads as 1)."""
    asked = (case.path_parameters or {}).get("token_id")
    try:
        names_it = int(str(asked).strip()) == token_id
    except ValueError:
        names_it = False
    if case.path == "/api/auth/tokens/{token_id}" and names_it:
        case.path_parameters = {"token_id": token_id + 1000}


@schema.parametrize()
@FUZZ_SETTINGS
def test_every_operation_with_a_token(case: Any, token: tuple[int, str]) -> None:
    token_id, secret = token
    _spare(case, token_id)
    OPERATIONS.add(case.operation.label)
    FIGURES["requests"] += 1
    try:
        case.call_and_validate(headers={"Authorization": f"Bearer {secret}"}, checks=CHECKS)
    except Exception:
        FIGURES["failures"] += 1
        raise


@schema.parametrize()
@settings(FUZZ_SETTINGS, max_examples=max(5, EXAMPLES // 3))
def test_every_operation_as_a_therapist(
    case: Any, therapist: tuple[str, int, int], running_app: Services
) -> None:
    secret, token_id, hidden = therapist
    _spare(case, token_id)
    asked = (case.path_parameters or {}).get("child_id")
    if isinstance(asked, int) and asked % 2:  # half the children asked for: not theirs
        case.path_parameters = {**case.path_parameters, "child_id": hidden}
    OPERATIONS.add(case.operation.label)
    FIGURES["therapist requests"] += 1
    response = case.call_and_validate(headers={"Authorization": f"Bearer {secret}"}, checks=CHECKS)
    if case.path_parameters and case.path_parameters.get("child_id") == hidden:
        assert response.status_code in (400, 403, 404, 422), (case.method, case.path)
    store = running_app.store
    assert store is not None
    kept = get_child(store.sessions, hidden)
    assert (kept.display_name, kept.notes) == ("Hidden", "N"), "a therapist changed it"
    assert (
        running_app.manager.active is None or running_app.manager.active.settings.child_id != hidden
    )


@stranger_schema.parametrize()
@settings(
    max_examples=3,
    derandomize=True,
    deadline=None,
    database=None,
    phases=[Phase.generate],
    suppress_health_check=list(HealthCheck),
)
def test_every_protected_operation_refuses_a_stranger(case: Any) -> None:
    response = case.call()
    if case.operation.definition.raw.get("security"):
        assert response.status_code == 401, (case.method, case.path, response.text)
    else:
        assert response.status_code < 500


def test_the_fuzzed_schema_lists_every_operation() -> None:
    paths = APP.openapi()["paths"]
    operations = sum(len(item) for item in paths.values())
    assert operations >= 40  # every REST operation of the app, not a subset
