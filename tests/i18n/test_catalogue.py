"""The French catalogue covers every word the sources mark, and the app serves it: the pages'
scripts get it from /words/fr.js (its messages and French plurals), the pages say their
language, and the server's own translate and translate_plural give French (English for "en").
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from typing import Any

import pytest
from fastapi.testclient import TestClient

from server.i18n import gathering
from server.i18n.catalogue import translate, translate_plural
from server.paths import WEB_DIR
from tests.api.helpers import receive_until

# A word and a plural the catalogue has, with their French.
WORD, FRENCH_WORD = "Cancel", "Annuler"
ONE, MANY = "({n} change)", "({n} changes)"
FRENCH_FORMS = {0: "(0 modification)", 1: "(1 modification)", 2: "(2 modifications)"}
NODE = shutil.which("node")


def test_every_gathered_word_is_translated_with_the_same_placeholders() -> None:
    found = gathering.problems()
    if found:
        pytest.fail(f"{len(found)} problems:\n" + "\n".join(found), pytrace=False)


def _run_in_node(script: str) -> Any:
    """What the page's scripts make of /words/fr.js: it, then web/static/words.js, in node."""
    assert NODE is not None
    words_js = (WEB_DIR / "static" / "words.js").read_text(encoding="utf-8")
    program = "\n".join(
        [
            "var window = globalThis;",
            script,
            words_js,
            "console.log(JSON.stringify({",
            "  language: Words.language,",
            f"  word: _({json.dumps(WORD)}),",
            f"  raw: window.COMPTINE_WORDS.messages[{json.dumps(WORD)}],",
            "  rule: [0, 1, 2, 10].map((n) => Number(window.COMPTINE_WORDS.plural(n))),",
            f"  forms: [0, 1, 2].map((n) => ngettext({json.dumps(ONE)}, {json.dumps(MANY)}, n)),",
            "}));",
        ]
    )
    ran = subprocess.run(
        [NODE, "-"], input=program, capture_output=True, text=True, timeout=60, check=False
    )
    assert ran.returncode == 0, ran.stderr
    return json.loads(ran.stdout)


def _read_in_python(script: str) -> dict[str, Any]:
    """The same, read from the script's text: its JSON messages and its plural rule."""
    messages = re.search(r'"messages": (\{.*\})\};\s*$', script, re.DOTALL)
    rule = re.search(r"return \+\((.*?)\); \}", script)
    assert messages and rule, script[:300]
    table = json.loads(messages.group(1))
    expression = rule.group(1)
    assert re.fullmatch(r"[n0-9<>=!() ]+", expression), expression  # no C's ?: here

    def index(n: int) -> int:
        return int(eval(expression, {}, {"n": n}))  # noqa: S307 (the rule's digits and n)

    forms = table[ONE]
    return {
        "language": re.search(r'"language": "(\w+)"', script).group(1),  # type: ignore[union-attr]
        "word": table[WORD],
        "raw": table[WORD],
        "rule": [index(n) for n in (0, 1, 2, 10)],
        "forms": [forms[index(n)].format(n=n) for n in (0, 1, 2)],
    }


def test_the_french_words_script_has_the_catalogue_and_french_plurals(
    anonymous: TestClient,
) -> None:
    answer = anonymous.get("/words/fr.js")  # public: the login page reads it
    assert answer.status_code == 200, answer.text
    assert answer.headers["content-type"].startswith("text/javascript")
    seen = _run_in_node(answer.text) if NODE else _read_in_python(answer.text)
    assert seen["language"] == "fr"
    assert seen["raw"] == seen["word"] == FRENCH_WORD, seen
    assert seen["rule"] == [0, 0, 1, 1], seen  # French: 0 and 1 take the singular
    assert seen["forms"] == list(FRENCH_FORMS.values()), seen


def test_the_python_reading_of_the_words_script_agrees_with_node(anonymous: TestClient) -> None:
    if NODE is None:
        pytest.skip("no node to compare with")
    script = anonymous.get("/words/fr.js").text
    assert _read_in_python(script) == _run_in_node(script)


def test_there_are_no_words_for_a_language_without_a_catalogue(anonymous: TestClient) -> None:
    assert anonymous.get("/words/xx.js").status_code == 404
    english = anonymous.get("/words/en.js")
    assert english.status_code == 200 and '"messages": {}' in english.text


def _html_lang(html: str) -> str:
    found = re.search(r"<html\b[^>]*\blang=\"([^\"]*)\"", html)
    return found.group(1) if found else "(no lang)"


def test_the_pages_say_their_language(client: TestClient, anonymous: TestClient) -> None:
    made = client.post("/api/children", json={"display_name": "Léa"})
    assert made.status_code == 201, made.text
    child = made.json()["id"]
    pages = [
        "/dashboard",
        "/children",
        "/account",
        "/account/password",
        "/docs",
        f"/children/{child}/personalise",
        f"/reports/children/{child}",
    ]
    wrong: dict[str, str] = {}
    for path in pages:
        for lang in ("fr", "en"):
            page = client.get(f"{path}?lang={lang}")
            assert page.status_code == 200, (path, page.status_code)
            if _html_lang(page.text) != lang:
                wrong[f"{path}?lang={lang}"] = _html_lang(page.text)
    for lang in ("fr", "en"):
        login = anonymous.get(f"/login?lang={lang}")
        assert login.status_code == 200
        if _html_lang(login.text) != lang:
            wrong[f"/login?lang={lang}"] = _html_lang(login.text)
    assert not wrong, f"pages whose <html lang> is not the language asked: {wrong}"


def test_the_servers_own_words_are_french_in_french_and_english_in_english() -> None:
    assert translate("fr", WORD) == FRENCH_WORD
    assert translate("en", WORD) == WORD
    for n, text in FRENCH_FORMS.items():
        assert translate_plural("fr", ONE, MANY, n) == text
    assert [translate_plural("en", ONE, MANY, n) for n in (0, 1, 2)] == [
        "(0 changes)",
        "(1 change)",
        "(2 changes)",
    ]


def test_a_refusal_carries_its_words_which_the_catalogue_says_in_french(client: TestClient) -> None:
    """What api.js shows a French page: the refusal's sentence and its values, translated."""
    missing = client.get("/api/children/999")
    assert missing.status_code == 404
    body = missing.json()
    assert body["detail"] == "no child 999", "every client still reads the English detail"
    words = body["words"]
    assert words == {"text": "no child {child_id}", "values": {"child_id": "999"}}
    assert translate("fr", words["text"], **words["values"]) == "aucun enfant 999"
    # A game command refused in the session's state: its words, values and all.
    session = client.post("/api/sessions", json={"child_name": "Léa", "rhyme_id": "mains-en-lair"})
    assert session.status_code == 201, session.text
    refused = client.post(f"/api/sessions/{session.json()['session_id']}/repeat")
    assert refused.status_code == 409
    words = refused.json()["words"]
    assert words["text"] == "cannot {verb}: the session is {status}"
    values = {name: translate("fr", value) for name, value in words["values"].items()}
    assert translate("fr", words["text"], **values) == (
        "impossible (répéter la ligne) : la séance est prête"
    )
    # The same refusal over the dashboard's socket carries its words too.
    with client.websocket_connect("/ws/dashboard") as ws:
        ws.send_json(
            {
                "topic": "command",
                "payload": {"action": "repeat", "session_id": session.json()["session_id"]},
            }
        )
        error = receive_until(ws, "error")
    assert error["words"] == words
