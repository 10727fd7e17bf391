"""A refusal a page can say in its own language: an HTTP error whose reason is an English
sentence marked for the catalogue (``N_``), with the values that fill it in.

The answer is FastAPI's as ever (``{"detail": "no child 3"}``, for every client) with the
sentence as written beside it (``"words": {"text": "no child {id}", "values": {"id": "3"}}``),
which the pages' ``api.js`` translates. A game command's refusal
(:class:`~server.game.session.settings.InvalidAction`) carries its words the same way.
"""

from __future__ import annotations

from fastapi import FastAPI, HTTPException, Request
from fastapi.responses import JSONResponse, Response

from server.game.session.settings import InvalidAction


class Refusal(HTTPException):
    """An HTTP error with its reason's words.

    Args:
        status_code: the HTTP status (4xx).
        text: the reason in English, ``{placeholders}`` and all, marked with ``N_``.
        values: what fills the placeholders in.
    """

    def __init__(self, status_code: int, text: str, /, **values: object) -> None:
        given = {name: str(value) for name, value in values.items()}
        self.words: dict[str, str | dict[str, str]] = {"text": text, "values": given}
        super().__init__(status_code, text.format(**given) if given else text)

    @classmethod
    def of(cls, status_code: int, exc: InvalidAction) -> Refusal:
        """A game command's refusal, its words kept."""
        text, values = exc.words
        return cls(status_code, text, **values)


async def _refused(_request: Request, exc: Exception) -> Response:
    assert isinstance(exc, Refusal)
    return JSONResponse(
        {"detail": exc.detail, "words": exc.words},
        status_code=exc.status_code,
        headers=exc.headers,
    )


def add_refusal_handler(app: FastAPI) -> None:
    """Answer a :class:`Refusal` with its words beside FastAPI's detail."""
    app.add_exception_handler(Refusal, _refused)
