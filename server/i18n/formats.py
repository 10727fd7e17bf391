"""Numbers, days and times as each language writes them (Babel's locale data).

French writes 0,25 and 24/12/2026; English numbers are Babel's, and its days are ISO
(2026-12-24), the form researchers' tools read without asking which of day and month comes
first. Times are on the 24-hour clock in both (a clinic's schedule, not "10:07 AM").
"""

from __future__ import annotations

from datetime import datetime
from typing import Final

from babel.dates import format_datetime, format_skeleton
from babel.numbers import format_decimal

from server.i18n.catalogue import known_language

# Days written by a fixed pattern rather than the locale's own (English: ISO, see above).
_DAY_PATTERNS: Final = {"en": ("yyyy-MM-dd", "MM-dd")}


def number_text(value: float, language: str, digits: int = 0) -> str:
    """``value`` with ``digits`` decimals as ``language`` writes it (0,25; 1 234,5)."""
    pattern = "#,##0" + ("." + "0" * digits if digits > 0 else "")
    return format_decimal(value, format=pattern, locale=known_language(language))


def date_text(when: datetime, language: str, *, year: bool = True) -> str:
    """A day: 2026-12-24 in English, 24/12/2026 in French (without ``year``: 12-24, 24/12)."""
    language = known_language(language)
    if language in _DAY_PATTERNS:
        with_year, without = _DAY_PATTERNS[language]
        return format_datetime(when, with_year if year else without, locale=language)
    return format_skeleton("yMMdd" if year else "MMdd", when, locale=language)


def time_text(when: datetime, language: str) -> str:
    """A time of day on the 24-hour clock: 10:07."""
    return format_datetime(when, "HH:mm", locale=known_language(language))


def moment_text(when: datetime, language: str) -> str:
    """A day and a time: 2026-12-24 10:07, 24/12/2026 10:07."""
    return f"{date_text(when, language)} {time_text(when, language)}"
