"""The pages' templates, in the language each page is shown in.

One Jinja2 environment per language, with its catalogue installed for Jinja2's i18n extension:
``{{ _("Start") }}`` in a template is the catalogue's word, escaped, and
``{{ _("robot: {name}").format(name=robot) }}`` fills in its value (escaped too). Every page
gets ``language``, and its scripts read the same catalogue from ``/words/<language>.js``
(``web/static/words.js``). Numbers and days go through the filters ``number`` and
``moment`` (server/i18n/formats.py): ``{{ latency | number(1) }}`` is 1,5 on a French page.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from datetime import datetime
from typing import Any

from fastapi import Request
from fastapi.responses import HTMLResponse
from fastapi.templating import Jinja2Templates
from jinja2 import Environment, FileSystemLoader, select_autoescape

from server.i18n.catalogue import known_language, translations
from server.i18n.formats import moment_text, number_text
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
    environment.filters["number"] = functools.partial(_number, language=language)
    environment.filters["moment"] = functools.partial(_moment, language=language)
    return Jinja2Templates(env=environment)


def _number(value: float | None, digits: int = 0, *, language: str) -> str:
    """``{{ x | number(1) }}``: the number as the page's language writes it ("—" for none)."""
    return "—" if value is None else number_text(value, language, digits)


def _moment(value: datetime, *, language: str) -> str:
    """``{{ when | moment }}``: a day and a time as the page's language writes them."""
    return moment_text(value, language)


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
