"""The pages' templates, in the language each page is shown in.

One Jinja2 environment per language, with its catalogue installed for Jinja2's i18n extension:
``{{ _("Start") }}`` in a template is the catalogue's word, escaped, and
``{{ _("robot: {name}").format(name=robot) }}`` fills in its value (escaped too). Every page
gets ``language``, and its scripts read the same catalogue from ``/words/<language>.js``
(``web/static/words.js``).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from typing import Any

from fastapi import Request
from fastapi.responses import HTMLResponse
from fastapi.templating import Jinja2Templates
from jinja2 import Environment, FileSystemLoader, select_autoescape

from server.i18n.catalogue import known_language, translations
from server.paths import WEB_DIR


@functools.cache
def templates_for(language: str) -> Jinja2Templates:
    """The templates with ``language``'s words (English for a language without a catalogue)."""
    environment = Environment(
        loader=FileSystemLoader(WEB_DIR / "templates"),
        autoescape=select_autoescape(),
        extensions=["jinja2.ext.i18n"],
    )
    environment.install_gettext_translations(  # type: ignore[attr-defined]  # the extension's
        translations(known_language(language)), newstyle=True
    )
    return Jinja2Templates(env=environment)


def render(
    request: Request,
    name: str,
    context: Mapping[str, Any],
    *,
    language: str,
    status_code: int = 200,
) -> HTMLResponse:
    """Template ``name`` in ``language`` (given to it as ``language``)."""
    language = known_language(language)
    values = {"language": language, **context}
    return templates_for(language).TemplateResponse(request, name, values, status_code=status_code)
