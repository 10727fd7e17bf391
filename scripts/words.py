"""Bring the translation catalogues up to the sources, or check them (server/i18n/gathering.py).

    .venv/bin/python scripts/words.py update   # new words into locale/*/LC_MESSAGES/comptine.po
    .venv/bin/python scripts/words.py check    # what is untranslated; exit 1 if anything is

After ``update``, fill in each new entry's ``msgstr`` (a plural message has one per form) and
run ``check``; the tests run the same check.
"""

from __future__ import annotations

import argparse
import sys

from server.i18n.gathering import problems, update


def main() -> int:
    """The command line."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("action", choices=("update", "check"))
    args = parser.parse_args()
    if args.action == "update":
        for language, left in update().items():
            print(f"{language}: {left} word(s) to translate")
        return 0
    found = problems()
    for problem in found:
        print(problem)
    print(f"{len(found)} problem(s)")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
