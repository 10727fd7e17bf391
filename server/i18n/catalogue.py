"""The translation catalogues: ``locale/<language>/LC_MESSAGES/comptine.po``, one per language
besides English (the language the words are written in, in the code and the templates).

``scripts/words.py update`` gathers the words from the Python modules, the templates and the
pages' scripts (``babel.cfg``) into each catalogue; a translator fills in the new entries. The
server reads the ``.po`` files themselves, compiling them in memory, so no compiled file can lag
behind its source.
"""

from __future__ import annotations

import functools
import gettext
import io
from collections.abc import Mapping
from pathlib import Path
from typing import Final

from babel.messages.catalog import Catalog
from babel.messages.mofile import write_mo
from babel.messages.pofile import read_po
from babel.support import Translations

from server.paths import LOCALE_DIR

DOMAIN: Final = "comptine"
SOURCE_LANGUAGE: Final = "en"
# The languages of the pages and of the robot's sentences; each but English has a catalogue.
LANGUAGES: Final = ("en", "fr")


def N_(message: str) -> str:  # noqa: N802 (gettext's own name for "mark, translate later")
    """Marks ``message`` for the catalogue where it is defined; it is translated where used."""
    return message


def known_language(language: str | None) -> str:
    """``language`` when the catalogues have it, else English."""
    return language if language in LANGUAGES else SOURCE_LANGUAGE


def catalogue_path(language: str, root: Path = LOCALE_DIR) -> Path:
    """Where ``language``'s catalogue lives."""
    return root / language / "LC_MESSAGES" / f"{DOMAIN}.po"


@functools.cache
def catalogue(language: str) -> Catalog:
    """``language``'s catalogue as Babel reads it (empty for English)."""
    if language == SOURCE_LANGUAGE:
        return Catalog(locale=SOURCE_LANGUAGE, domain=DOMAIN)
    with catalogue_path(language).open("rb") as file:
        return read_po(file, locale=language, domain=DOMAIN)


@functools.cache
def translations(language: str) -> gettext.NullTranslations:
    """The gettext translations of ``language`` (English: the words as written).

    Fuzzy entries (a translation the catalogue's update guessed) are left out: the page shows
    the English words rather than a guess.
    """
    language = known_language(language)
    if language == SOURCE_LANGUAGE:
        return gettext.NullTranslations()
    buffer = io.BytesIO()
    write_mo(buffer, catalogue(language), use_fuzzy=False)
    buffer.seek(0)
    return Translations(buffer, domain=DOMAIN)


def translate(language: str, message: str, /, **values: object) -> str:
    """``message`` in ``language``, its ``{placeholders}`` filled in from ``values``."""
    text = translations(language).gettext(message)
    return text.format(**values) if values else text


def translate_plural(language: str, singular: str, plural: str, n: int, /, **values: object) -> str:
    """The form of ``singular``/``plural`` for ``n`` in ``language``, filled in (``n`` too)."""
    return translations(language).ngettext(singular, plural, n).format(n=n, **values)


def script_messages(language: str) -> dict[str, str | list[str]]:
    """Every translated entry of ``language``'s catalogue, for the pages' scripts: the message
    to its translation, or a plural message (by its singular) to its forms."""
    language = known_language(language)
    if language == SOURCE_LANGUAGE:
        return {}
    table: dict[str, str | list[str]] = {}
    for message in catalogue(language):
        if not message.id or message.fuzzy or not message.string:
            continue
        if isinstance(message.id, tuple | list):
            forms = list(message.string)
            if all(forms):
                table[str(message.id[0])] = [str(form) for form in forms]
        else:
            table[str(message.id)] = str(message.string)
    return table


def plural_rule(language: str) -> str:
    """The catalogue's plural rule, a C expression of ``n`` that JavaScript reads as it is
    ("(n > 1)" in French): which of a plural message's forms fits ``n``."""
    return catalogue(known_language(language)).plural_expr


def words(language: str, keys: Mapping[str, str]) -> dict[str, str]:
    """``keys`` (a key to its English words) with each value in ``language``."""
    gettext_ = translations(language).gettext
    return {key: gettext_(text) for key, text in keys.items()}
