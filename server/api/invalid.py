"""The 422 for a request that fails validation, always JSON that a client can read.

FastAPI's own answer echoes the refused input; when that input is NaN or Infinity (which
Python's JSON parser accepts) the echo cannot be written as JSON and the client got a 500
and a reset connection instead of the field's name. Here a non-finite number is echoed as
its text.
"""

from __future__ import annotations

import math
from typing import Any

from fastapi import FastAPI, Request
from fastapi.encoders import jsonable_encoder
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse


def json_safe(value: Any) -> Any:
    """``value`` with every non-finite float replaced by its text ("nan", "inf")."""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    return value


async def _invalid(_request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, RequestValidationError)
    return JSONResponse({"detail": json_safe(jsonable_encoder(exc.errors()))}, status_code=422)


def add_validation_handler(app: FastAPI) -> None:
    """Answer validation failures with a 422 that names the field, whatever the input."""
    app.add_exception_handler(RequestValidationError, _invalid)
