"""Gathering the words to translate from the sources into the catalogues, and checking that
every one of them is translated (``scripts/words.py``; the tests call :func:`problems`).

The mapping of ``babel.cfg`` says which extractor reads which files: Babel's own for Python and
JavaScript, Jinja2's for the templates.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path

from babel.messages.catalog import Catalog, Message
from babel.messages.extract import DEFAULT_KEYWORDS, extract_from_dir
from babel.messages.frontend import parse_mapping_cfg
from babel.messages.pofile import read_po, write_po

from server.i18n.catalogue import DOMAIN, LANGUAGES, SOURCE_LANGUAGE, catalogue_path
from server.paths import LOCALE_DIR, REPO_ROOT

MAPPING = REPO_ROOT / "babel.cfg"
# gettext's plural rule for French (two forms: 0 and 1 singular), not CLDR's three.
PLURAL_FORMS = {"fr": (2, "(n > 1)")}
_PLACEHOLDER = re.compile(r"\{(\w*)\}|%\((\w+)\)s")
# Babel's own gettext names, and the server's: translate(language, message, **values) and
# translate_plural(language, singular, plural, n, **values) (server/i18n/catalogue.py).
KEYWORDS = {**DEFAULT_KEYWORDS, "translate": (2,), "_t": (2,), "translate_plural": (2, 3)}
_METHODS = {"jinja2": "jinja2.ext:babel_extract"}


def gathered(root: Path = REPO_ROOT) -> Catalog:
    """Every word the sources mark for translation, with where each is used."""
    with MAPPING.open(encoding="utf-8") as file:
        method_map, options_map = parse_mapping_cfg(file)  # type: ignore[no-untyped-call]
    method_map = [(pattern, _METHODS.get(method, method)) for pattern, method in method_map]
    template = Catalog(domain=DOMAIN, project="Comptine")
    for filename, lineno, message, comments, context in extract_from_dir(
        root, method_map, options_map, keywords=KEYWORDS, strip_comment_tags=True
    ):
        template.add(
            message,
            None,
            [(filename, lineno)],
            auto_comments=comments,
            context=context,
        )
    return template


def _read(language: str, root: Path) -> Catalog:
    path = catalogue_path(language, root)
    if path.exists():
        with path.open("rb") as file:
            return read_po(file, locale=language, domain=DOMAIN)
    catalog = Catalog(locale=language, domain=DOMAIN, project="Comptine")
    return catalog


def update(root: Path = REPO_ROOT, locale_dir: Path = LOCALE_DIR) -> dict[str, int]:
    """Brings each catalogue up to the sources: new words added untranslated, words no longer
    used dropped. Returns each language's count of words still to translate."""
    template = gathered(root)
    left: dict[str, int] = {}
    for language in LANGUAGES:
        if language == SOURCE_LANGUAGE:
            continue
        catalog = _read(language, locale_dir)
        catalog.update(template, no_fuzzy_matching=True, update_creation_date=False)
        if language in PLURAL_FORMS:
            count, rule = PLURAL_FORMS[language]
            catalog.mime_headers = [("Plural-Forms", f"nplurals={count}; plural={rule};")]
        catalog.fuzzy = False  # the header: a fuzzy one would be left out with its plural rule
        path = catalogue_path(language, locale_dir)
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("wb") as file:
            write_po(
                file,
                catalog,
                width=100,
                sort_output=True,
                ignore_obsolete=True,
                include_lineno=False,
            )
        left[language] = sum(1 for _ in _untranslated(catalog))
    return left


def _untranslated(catalog: Catalog) -> Iterator[Message]:
    for message in catalog:
        if not message.id:
            continue
        strings = message.string if isinstance(message.string, tuple | list) else [message.string]
        if message.fuzzy or not all(strings):
            yield message


def _placeholders(text: str) -> set[str]:
    return {a or b for a, b in _PLACEHOLDER.findall(text)}


def problems(root: Path = REPO_ROOT, locale_dir: Path = LOCALE_DIR) -> list[str]:
    """What keeps the catalogues from covering the sources, one sentence each: a word the
    sources use that a catalogue lacks or leaves untranslated (or fuzzy), a translation whose
    ``{placeholders}`` differ from its message's."""
    template = gathered(root)
    found: list[str] = []
    for language in LANGUAGES:
        if language == SOURCE_LANGUAGE:
            continue
        catalog = _read(language, locale_dir)
        where = catalogue_path(language, locale_dir).relative_to(locale_dir.parent)
        for message in template:
            if not message.id:
                continue
            entry = catalog.get(message.id, message.context)
            used = ", ".join(f"{f}:{n}" for f, n in message.locations[:2])
            if entry is None:
                found.append(f"{where}: no entry for {message.id!r} (used in {used})")
                continue
            ids = message.id if isinstance(message.id, tuple | list) else [message.id]
            strings = entry.string if isinstance(entry.string, tuple | list) else [entry.string]
            if entry.fuzzy or not all(strings):
                found.append(f"{where}: {ids[0]!r} is not translated (used in {used})")
                continue
            wanted = set().union(*(_placeholders(str(i)) for i in ids))
            for text in map(str, strings):
                if _placeholders(text) - wanted - {"n"}:
                    found.append(f"{where}: {ids[0]!r}: {text!r} has placeholders it is not given")
                elif _placeholders(text) | ({"n"} if len(ids) > 1 else set()) < wanted:
                    found.append(f"{where}: {ids[0]!r}: {text!r} leaves out a placeholder")
    return found
