"""What a page shows a person, checked against the French catalogue: every visible element's own
text and its words in attributes must be a French catalogue entry, or data (numbers, dates,
names, the rhymes' own words...), listed below with the reason each is not a word to translate.

``unaccounted(page)`` collects the words in the browser and returns those neither; the tests of
tests/web/test_french_pages.py call it on each page a therapist or an admin sees.
"""

from __future__ import annotations

import html
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from functools import cache, cached_property
from typing import TYPE_CHECKING, TypedDict

from babel.messages.pofile import read_po

from server.i18n.catalogue import DOMAIN, catalogue_path
from server.library.loading import load_library
from server.paths import RHYMES_DIR

if TYPE_CHECKING:
    from playwright.sync_api import Page

# Stands for a child element inside an element's own text (its text is an item of its own).
MARK = "\ue000"

# The French catalogue's placeholders: {name} (and %(name)s, which gathering.py knows too).
_PLACEHOLDER = re.compile(r"\{\w*\}|%\(\w+\)s")
_LETTER = re.compile(r"[^\W\d_]")
_MARKUP = re.compile(r"<[^>]+>")


class Item(TypedDict):
    """One visible element, as the page's script below reports it."""

    where: str  # tag#id.class, to find it in the template
    parent: int  # the index of the nearest visible ancestor, -1 for none
    own: str  # its own text nodes, whitespace normalised, MARK for each child element
    whole: str  # its whole textContent, whitespace normalised
    children: bool  # whether it has child elements
    code: bool  # inside <code>, <pre> or <samp>
    kbd: bool  # a <kbd> key
    attrs: dict[str, str]  # title, aria-label, placeholder, alt, a button input's value...


# Runs in the page: every element the person can see (an <option> shows when its menu opens),
# with its own text and its attributes' words. The document's title is an item too (the tab).
COLLECT = """() => {
  const MARK = "\\ue000";
  // Zero-width spaces (Swagger UI's, in paths) are no text one sees.
  const norm = (s) => s.replace(/[\\u200b-\\u200d\\ufeff]/g, "").replace(/\\s+/g, " ").trim();
  const skip = new Set(["SCRIPT", "STYLE", "TEMPLATE", "NOSCRIPT"]);
  const shown = (el) => {
    const box = el.closest("select") || el;
    return box.checkVisibility({opacityProperty: true, visibilityProperty: true})
      && box.getClientRects().length > 0;
  };
  const where = (el) => {
    let name = el.tagName.toLowerCase();
    if (el.id) name += "#" + el.id;
    else if (el.classList.length) name += "." + [...el.classList].join(".");
    return name;
  };
  const root = document.body || document.documentElement;  // an SVG chart has no body
  const all = [...root.querySelectorAll("*")].filter((el) => !skip.has(el.tagName)
    && !el.closest("script, style, template, noscript") && shown(el));
  const index = new Map(all.map((el, i) => [el, i]));
  const items = all.map((el) => {
    let own = "";
    for (const node of el.childNodes) {
      if (node.nodeType === Node.TEXT_NODE) own += node.data;
      else if (node.nodeType === Node.ELEMENT_NODE) own += " " + MARK + " ";
    }
    let up = el.parentElement;
    while (up && !index.has(up)) up = up.parentElement;
    const attrs = {};
    for (const name of ["title", "aria-label", "placeholder", "alt"]) {
      const value = el.getAttribute(name);
      if (value && value.trim()) attrs[name] = norm(value);
    }
    if (el.tagName === "INPUT" && ["button", "submit", "reset"].includes(el.type) && el.value) {
      attrs.value = norm(el.value);
    }
    if ((el.tagName === "OPTGROUP" || el.tagName === "OPTION") && el.getAttribute("label")) {
      attrs.label = norm(el.getAttribute("label"));
    }
    return {
      where: where(el), parent: up ? index.get(up) : -1, own: norm(own),
      whole: norm(el.textContent), children: el.children.length > 0,
      code: !!el.closest("code, pre, samp"), kbd: el.tagName === "KBD", attrs,
    };
  });
  items.push({where: "title", parent: -1, own: norm(document.title), whole: norm(document.title),
    children: false, code: false, kbd: false, attrs: {}});
  return items;
}"""


def _normalised(text: str) -> str:
    return " ".join(text.split())


def _pattern(text: str) -> str:
    """``text`` (a catalogue entry) as a regex: its placeholders take any value."""
    text = _normalised(text.replace("%%", "%"))  # newstyle gettext writes %% as %
    return ".+?".join(re.escape(part) for part in _PLACEHOLDER.split(text))


def _without_markup(text: str) -> str:
    """An entry with inline markup (<strong>...) as the page's textContent reads it."""
    return html.unescape(_MARKUP.sub("", text))


@dataclass(frozen=True)
class French:
    """The French catalogue's entries as regexes: any entry, and those with no placeholder."""

    any_entry: re.Pattern[str]
    literal: re.Pattern[str]
    size: int


def _alternation(patterns: Iterable[str]) -> re.Pattern[str]:
    unique = sorted(set(patterns))
    return re.compile("|".join(f"(?:{p})" for p in unique) if unique else r"(?!)")


def _msgstrs() -> Iterator[str]:
    """Every translation of the French catalogue (each form of a plural), the server's
    way: fuzzy and empty entries left out (the page shows the English words then)."""
    with catalogue_path("fr").open("rb") as file:
        catalog = read_po(file, locale="fr", domain=DOMAIN)
    for message in catalog:
        if not message.id or message.fuzzy:
            continue
        strings = message.string if isinstance(message.string, tuple | list) else [message.string]
        yield from (str(s) for s in strings if s)


@cache
def french() -> French:
    """The French catalogue (read once per test run)."""
    texts = list(_msgstrs())
    variants = set(texts) | {_without_markup(t) for t in texts}
    # An entry written on several lines (a chart's label, "{n}\nsur {m}") is laid out line
    # by line, each line an element of its own.
    variants |= {line for t in texts if "\n" in t for line in t.split("\n")}
    literal = {t for t in variants if not _PLACEHOLDER.search(t) and _LETTER.search(t)}
    return French(
        any_entry=_alternation(_pattern(t) for t in variants if _normalised(t)),
        literal=_alternation(_pattern(t) for t in literal),
        size=len(texts),
    )


# ----- data: what is shown as it is, in any language --------------------------------------

# A unit written after a number: seconds, milliseconds, minutes, pixels, frames, hertz.
_UNITS = re.compile(r"(?<=\d)\s?(?:ms|min|s|px|fps|Hz)\b")
DATA_PATTERNS: list[tuple[re.Pattern[str], str]] = [
    # A day or a moment as a machine writes it (the <time> elements' ISO form, the API's).
    (
        re.compile(r"\d{4}-\d\d-\d\d(?:[T ]\d\d:\d\d(?::\d\d(?:\.\d+)?)?(?:Z|[+-]\d\d:?\d\d)?)?"),
        "ISO date",
    ),
    # A day written in French words (Babel's or Intl's long forms).
    (
        re.compile(
            r"(?:(?:lun|mar|mer|jeu|ven|sam|dim)\w*\.? )?\d{1,2}(?:er)? "
            r"(?:janv|févr|mars|avr|mai|juin|juil|août|sept|oct|nov|déc)\w*\.? \d{4}"
            r"(?:,? (?:à )?\d{1,2}:\d\d(?::\d\d)?)?"
        ),
        "French date",
    ),
    # An address: the tablet's pairing address, a link's path (/docs).
    (re.compile(r"(?:https?://|/)\S*"), "URL or path"),
    # A language named in its own words (the language menus and the reports' switch), as
    # every language menu does; with its code.
    (re.compile(r"(?:Français|English)(?: \((?:fr|en)\))?"), "language's own name"),
    # The data sheet's symbols (server/reports/words.py OUTCOME_SYMBOLS), the ABA codes the
    # CSV writes in every language (beside a label, "Avec aide (P)", they are a piece of it).
    (re.compile(r"(?:\+|P|-|NR|S)"), "a data sheet symbol"),
]
# The API docs page (Swagger UI): the API's own identifiers, shown as the code spells them.
API_DOCS_PATTERNS: list[tuple[re.Pattern[str], str]] = [
    (re.compile(r"(?i:get|post|put|patch|delete|head|options)(?: /\S*)?"), "HTTP method (a path)"),
    (
        re.compile(r"[A-Za-z][A-Za-z0-9]*(?:_+[A-Za-z0-9]+)+"),
        "a field's or a schema's snake_case name",
    ),
    (
        re.compile(r"[A-Z][a-z0-9]+(?:[A-Z][a-z0-9]*)+(?:-(?:Input|Output))?"),
        "a schema's CamelCase name",
    ),
]

# The API docs page's places that hold the API's identifiers: a schema's name (its Python
# class, "Snapshot"), a JSON Schema type keyword ("object", "string").
API_DOCS_PLACES = ("json-schema-2020-12__title", "json-schema-2020-12__attribute--primary")


@cache
def library_words() -> frozenset[str]:
    """The library's own words, shown as the rhyme files write them: every rhyme's title and
    lines (what the robot sings, in the rhyme's language), the poses' French labels (the
    pictures' names) and the robot's French coaching sentences."""
    library = load_library(RHYMES_DIR)
    words: set[str] = set()
    for rhyme in library.rhymes.values():
        words.add(rhyme.title)
        words.update(line.words for line in rhyme.lines)
    words.update(pose.label("fr") for pose in library.poses.values())
    words.update(library.fix_phrases("fr").values())
    return frozenset(_normalised(w) for w in words)


@cache
def library_sentences() -> re.Pattern[str]:
    """What the robot says at a rhyme's start and end (the rhyme's own intro and outro,
    {name} the child's), shown on the dashboard as the robot's words."""
    library = load_library(RHYMES_DIR)
    said = [t for r in library.rhymes.values() for t in (r.intro, r.outro) if t]
    return _alternation(_pattern(t) for t in said)


# Words that are data on every page: the product's name, and the stored account's name.
ALWAYS = frozenset(
    {
        "Comptine",  # the product's name
        "admin",  # the first account's username
        "Administrator",  # the first account's stored display name (server/auth/bootstrap.py)
    }
)


# What may stand around an entry in a text: brackets, and the punctuation after it.
_AROUND = "()[],.;:"


def _no_words(text: str) -> bool:
    """Only digits, punctuation, symbols and spaces, with units after numbers (12 s, 98 %)."""
    return not _LETTER.search(_UNITS.sub("", text))


@dataclass(frozen=True)
class Judge:
    """What counts as accounted for on one page."""

    names: frozenset[str]  # the test's data: the children's names and codes, usernames
    api_docs: bool = False

    @cached_property
    def _named(self) -> re.Pattern[str]:
        """The names, the library's words and the data written beside them, to take out of a
        text before seeing whether words are left in it."""
        names = sorted(self.names | ALWAYS | library_words(), key=len, reverse=True)
        return re.compile(
            "|".join(rf"(?<!\w){re.escape(n)}(?!\w)" for n in names)
            # A language's code in brackets after a name: a rhyme's "Mains en l'air (fr)".
            + r"|\((?:fr|en)\)"
            # A sample's size, as statistics write it in both languages: "n=8".
            + r"|(?<!\w)n\s?=\s?\d+"
        )

    def data(self, text: str) -> bool:
        """``text`` is data, not a word to translate."""
        if text in ALWAYS or text in library_words() or library_sentences().fullmatch(text):
            return True
        # Numbers, symbols, names and the like: "Léa (C-042)", "12 s", "98 %", "n=8".
        if _no_words(self._named.sub(" ", text)):
            return True
        patterns = DATA_PATTERNS + (API_DOCS_PATTERNS if self.api_docs else [])
        return any(p.fullmatch(text) for p, _why in patterns)

    def _one(self, text: str) -> bool:
        """An entry or data, as it is or inside brackets or punctuation: "(modifié par"."""
        bare = text.strip(_AROUND)
        return any(bool(french().any_entry.fullmatch(t)) or self.data(t) for t in {text, bare} if t)

    def accounted(self, text: str) -> bool:
        """A French catalogue entry or data, or several side by side (two sentences in one
        paragraph, "Séance" then a number): split at spaces into pieces each of them one."""
        if self._one(text):
            return True
        cuts = [i for i, c in enumerate(text) if c == " "][:200]
        ends = [*cuts, len(text)]
        reachable = {0}
        for start in [0, *(c + 1 for c in cuts)]:
            if start not in reachable:
                continue
            for end in ends:
                if end > start and self._one(text[start:end]):
                    if end == len(text):
                        return True
                    reachable.add(end + 1)
        return False

    def unaccounted(self, items: list[Item]) -> list[str]:
        """The strings of ``items`` neither French nor data, each with where it is."""
        covered: list[bool] = []
        own: list[list[str]] = []
        attributes: list[list[str]] = []
        for item in items:
            # An entry with inline markup (a <strong> inside): its parts are its words.
            inside = item["parent"] >= 0 and covered[item["parent"]]
            whole_is_entry = item["children"] and bool(french().literal.fullmatch(item["whole"]))
            covered.append(inside or whole_is_entry)
            own.append([] if inside or whole_is_entry else self._own_text(item))
            attributes.append(
                [
                    f"{value!r}  [{item['where']} @{name}]"
                    for name, value in item["attrs"].items()
                    if not self.accounted(value)
                ]
            )
        lines = [i for i, item in enumerate(items) if item["where"].split(".")[0] == "text"]
        for at, i in enumerate(lines):
            if own[i] and self._wrapped(items, lines, at):
                own[i] = []
        return list(dict.fromkeys(s for i in range(len(items)) for s in own[i] + attributes[i]))

    def _wrapped(self, items: list[Item], lines: list[int], at: int) -> bool:
        """Chart label ``lines[at]`` (SVG <text>, one a line) is accounted with the lines
        next to it: a label the chart wrapped ("3" over "sur 8")."""
        for first in range(max(at - 2, 0), at + 1):
            for last in range(max(at, first + 1), min(at + 3, len(lines))):
                text = " ".join(items[lines[k]]["own"] for k in range(first, last + 1))
                if self.accounted(text):
                    return True
        return False

    def _own_text(self, item: Item) -> list[str]:
        """The element's own text, unaccounted: its parts between child elements."""
        own = item["own"]
        parts = [p.strip() for p in own.split(MARK) if p.strip()]
        if not parts:
            return []
        if item["code"]:
            return []  # a command, a flag, a header, a token: typed as it is written
        if item["kbd"] and all(len(p) == 1 for p in parts):
            return []  # a key on the keyboard: R, S, 1, →
        if self.api_docs and any(place in item["where"] for place in API_DOCS_PLACES):
            return []
        # A child element stands where an entry's {placeholder} is, or is a piece of its own.
        if self.accounted(own) or self.accounted(own.strip(f" {MARK}")):
            return []
        return [f"{p!r}  [{item['where']}]" for p in parts if not self.accounted(p)] or [
            f"{own.replace(MARK, '…')!r}  [{item['where']}]"
        ]


def collect(page: Page) -> list[Item]:
    """Every visible element of ``page`` with its words (see COLLECT)."""
    items: list[Item] = page.evaluate(COLLECT)
    return items


def unaccounted(page: Page, judge: Judge) -> list[str]:
    """The words ``page`` shows that are neither a French catalogue entry nor data."""
    return judge.unaccounted(collect(page))


def report(found: dict[str, list[str]]) -> str:
    """The failure message: per page, each string not accounted for."""
    lines = [
        f"{sum(map(len, found.values()))} strings neither in the French catalogue "
        f"({french().size} entries) nor data, on {sum(1 for v in found.values() if v)} pages:"
    ]
    for name, strings in found.items():
        if strings:
            lines.append(f"--- {name} ({len(strings)})")
            lines.extend(f"    {s}" for s in strings)
    return "\n".join(lines)
