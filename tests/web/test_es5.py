"""Every script the tablet page loads is ES5: Pepper's tablet runs an old Android WebView.

esprima 4 parses up to ES2017, so parsing alone proves little: the AST is walked and any
later syntax (arrow functions, classes, let/const, template literals, ...) or a global of a
later standard (Promise, fetch, ...) fails the test with the file and line.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import Any

import esprima
import pytest
from fastapi.testclient import TestClient

from server.paths import WEB_DIR

FORBIDDEN_NODES = {
    "ArrowFunctionExpression": "arrow function",
    "ClassDeclaration": "class",
    "ClassExpression": "class",
    "TemplateLiteral": "template literal",
    "TaggedTemplateExpression": "tagged template",
    "SpreadElement": "spread",
    "RestElement": "rest parameter",
    "ObjectPattern": "destructuring",
    "ArrayPattern": "destructuring",
    "AssignmentPattern": "default parameter",
    "ForOfStatement": "for-of",
    "AwaitExpression": "await",
    "YieldExpression": "yield",
    "MetaProperty": "new.target",
    "ImportDeclaration": "import",
    "ExportNamedDeclaration": "export",
    "ExportDefaultDeclaration": "export",
}
FORBIDDEN_GLOBALS = {"Promise", "fetch", "Symbol", "Map", "Set", "WeakMap", "Proxy", "Reflect"}


def _nodes(node: Any) -> Iterator[dict[str, Any]]:
    if isinstance(node, dict):
        if "type" in node:
            yield node
        for value in node.values():
            yield from _nodes(value)
    elif isinstance(node, list):
        for item in node:
            yield from _nodes(item)


def es5_violations(source: str) -> list[str]:
    """What in ``source`` is not ES5, one "line N: feature" string per finding."""
    tree = esprima.parseScript(source, {"loc": True}).toDict()
    found: list[str] = []
    for node in _nodes(tree):
        kind = node["type"]
        line = (node.get("loc") or {}).get("start", {}).get("line", "?")
        what = FORBIDDEN_NODES.get(kind)
        if kind == "VariableDeclaration" and node.get("kind") != "var":
            what = node["kind"]
        elif kind in ("FunctionDeclaration", "FunctionExpression"):
            if node.get("async"):
                what = "async function"
            elif node.get("generator"):
                what = "generator"
        elif kind == "Property" and (node.get("shorthand") or node.get("method")):
            what = "shorthand property or method"
        elif kind == "Property" and node.get("computed"):
            what = "computed property name"
        elif kind == "BinaryExpression" and node.get("operator") == "**":
            what = "exponent operator"
        elif kind == "Identifier" and node.get("name") in FORBIDDEN_GLOBALS:
            what = f"identifier {node['name']}"
        if what:
            found.append(f"line {line}: {what}")
    return found


def tablet_scripts(client: TestClient) -> list[str]:
    """The /static scripts the rendered tablet page loads, in order."""
    page = client.get("/tablet")
    assert page.status_code == 200
    return re.findall(r'<script[^>]*\ssrc="/static/([^"]+\.js)"', page.text)


def word_scripts(client: TestClient) -> list[str]:
    """The catalogue scripts (/words/<language>.js) the rendered tablet page loads."""
    page = client.get("/tablet")
    return re.findall(r'<script[^>]*\ssrc="(/words/[a-z]+\.js)"', page.text)


def test_tablet_loads_scripts_and_only_local_ones(client: TestClient) -> None:
    page = client.get("/tablet").text
    scripts = tablet_scripts(client)
    assert "tablet.js" in scripts and "words.js" in scripts
    # Inline or remote scripts would escape the check below.
    assert len(re.findall(r"<script", page)) == len(scripts) + len(word_scripts(client))


def test_every_tablet_script_is_es5(client: TestClient) -> None:
    for name in tablet_scripts(client):
        source = (WEB_DIR / "static" / name).read_text(encoding="utf-8")
        assert es5_violations(source) == [], name


@pytest.mark.parametrize("language", ["en", "fr"])
def test_the_catalogue_the_tablet_reads_is_es5(client: TestClient, language: str) -> None:
    assert word_scripts(client), "the tablet loads its words"
    served = client.get(f"/words/{language}.js")
    assert served.status_code == 200
    assert es5_violations(served.text) == [], language


@pytest.mark.parametrize(
    ("source", "feature"),
    [
        ("var f = function (x) { return x; }; f(1);", None),
        ("var f = (x) => x;", "arrow function"),
        ("class A {}", "class"),
        ("var s = `hi`;", "template literal"),
        ("let a = 1;", "let"),
        ("const a = 1;", "const"),
        ("async function f() {}", "async function"),
        ("function* g() {}", "generator"),
        ("f(...args);", "spread"),
        ("var {a} = b;", "destructuring"),
        ("var [a] = b;", "destructuring"),
        ("for (var x of xs) {}", "for-of"),
        ("function f(a = 1) {}", "default parameter"),
        ("var o = {a};", "shorthand property or method"),
        ("var o = {m() {}};", "shorthand property or method"),
        ("var p = new Promise(function () {});", "identifier Promise"),
        ("fetch('/api/health');", "identifier fetch"),
        ("var x = 2 ** 3;", "exponent operator"),
    ],
)
def test_checker_catches_later_syntax(source: str, feature: str | None) -> None:
    found = es5_violations(source)
    if feature is None:
        assert found == []
    else:
        assert any(feature in f for f in found), found
