"""The translation catalogue for the pages' scripts: ``/words/<language>.js`` (public, like the
login page that reads it; words are no secret). It sets ``COMPTINE_WORDS``, which
``web/static/words.js`` reads: a script file rather than JSON, so the tablet's old WebView reads
it with a plain ``<script src>``, before the scripts that use it, under the pages' CSP."""

from __future__ import annotations

import functools
import json
import logging

from fastapi import APIRouter, HTTPException
from fastapi.responses import Response

from server.i18n.catalogue import LANGUAGES, plural_rule, script_messages

logger = logging.getLogger(__name__)

router = APIRouter(include_in_schema=False)


@functools.cache
def _script(language: str) -> str:
    messages = json.dumps(script_messages(language), ensure_ascii=False, sort_keys=True)
    return (
        "window.COMPTINE_WORDS = {"
        f'"language": {json.dumps(language)}, '
        f'"plural": function (n) {{ return +({plural_rule(language)}); }}, '
        f'"messages": {messages}}};\n'
    )


@router.get("/words/{language}.js")
def words(language: str) -> Response:
    """``language``'s words for the pages' scripts (404 for a language without a catalogue)."""
    if language not in LANGUAGES:
        raise HTTPException(404, f"no words for language {language!r}: there are {LANGUAGES}")
    return Response(
        _script(language),
        media_type="text/javascript; charset=utf-8",
        headers={"Cache-Control": "no-cache"},
    )
