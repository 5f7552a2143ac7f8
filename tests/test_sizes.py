"""Sizes that keep the code readable: no file over 600 lines and no function over 80, Python and JavaScript.

A Python kernel that is honestly one piece may reach 120 lines when its docstring says why, in
words that include "one piece".
"""

from __future__ import annotations

import ast
import re
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "src" / "fuzzypass"
STATIC = PACKAGE / "web" / "static"
MAX_FILE, MAX_FUNCTION, MAX_KERNEL = 600, 80, 120


def python_functions(path: Path) -> Iterator[tuple[str, int, int, str]]:
    """(name, first line, length in lines, docstring) of every function and method in a file."""
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            first = min([node.lineno, *(d.lineno for d in node.decorator_list)])
            yield (
                node.name,
                first,
                (node.end_lineno or node.lineno) - first + 1,
                ast.get_docstring(node) or "",
            )


_KEYWORDS = {"if", "for", "while", "switch", "catch", "with", "function", "return", "else"}
_METHOD = re.compile(r"^\s*(?:static\s+)?(?:async\s+)?\*?([A-Za-z_$][\w$]*)\s*\([^()]*\)\s*\{\s*$")
_REGEX_BEFORE = set("(,=:[!&|?{};+-*%<>~^") | {""}


def _after_keyword(out: list[str]) -> bool:
    """Whether the code so far ends with a keyword after which ``/`` starts a regex literal."""
    tail = "".join(out[-12:]).rstrip()
    return re.search(r"(?:^|[^\w$])(?:return|typeof|case|in|of|yield|await|void|delete)$", tail) is not None


def js_code(text: str) -> str:
    """The text with comments, strings, template literals and regex literals blanked (newlines kept)."""
    out: list[str] = []
    i, n = 0, len(text)
    last = ""  # the last significant character of code, to tell a regex literal from a division
    while i < n:
        ch = text[i]
        two = text[i : i + 2]
        if two == "//":
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif two == "/*":
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif ch in "'\"`" or (ch == "/" and (last in _REGEX_BEFORE or _after_keyword(out))):
            j = i + 1
            in_class = False
            while j < n:
                c = text[j]
                if c == "\\":
                    j += 2
                    continue
                if ch == "/" and c == "[":
                    in_class = True
                elif ch == "/" and c == "]":
                    in_class = False
                elif c == ch and not in_class:
                    break
                elif ch == "`" and text.startswith("${", j):
                    depth, j = 1, j + 2
                    while j < n and depth:
                        depth += {"{": 1, "}": -1}.get(text[j], 0)
                        j += 1
                    continue
                elif c == "\n" and ch != "`":
                    break
                j += 1
            out.append(ch + re.sub(r"[^\n]", " ", text[i + 1 : j]) + ch)
            i = j + 1
            last = "a"
        else:
            out.append(ch)
            if not ch.isspace():
                last = ch
            i += 1
    return "".join(out)


def js_functions(path: Path) -> Iterator[tuple[str, int, int]]:
    """(name, first line, length in lines) of every function, arrow function with a body, and method."""
    code = js_code(path.read_text())
    lines = code.splitlines()
    opens: list[tuple[int, str | None]] = []  # (line, function name or None) per open brace
    line_no = 1
    for index, ch in enumerate(code):
        if ch == "\n":
            line_no += 1
        elif ch == "{":
            line = lines[line_no - 1]
            before = line[: index - code.rfind("\n", 0, index) - 1]
            name = None
            fn = re.search(r"function\s*\*?\s*([A-Za-z_$][\w$]*)?\s*\([^()]*\)\s*$", before)
            arrow = re.search(
                r"(?:([A-Za-z_$][\w$]*)\s*=\s*)?(?:async\s*)?(?:\([^()]*\)|[A-Za-z_$][\w$]*)\s*=>\s*$", before
            )
            method = _METHOD.match(line)
            if fn:
                name = fn.group(1) or "(anonymous function)"
            elif arrow:
                name = arrow.group(1) or "(arrow function)"
            elif method and method.group(1) not in _KEYWORDS and before.rstrip().endswith(")"):
                name = method.group(1)
            opens.append((line_no, name))
        elif ch == "}" and opens:
            start, name = opens.pop()
            if name is not None:
                yield name, start, line_no - start + 1


def test_no_python_file_or_function_too_long() -> None:
    too_long = []
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(ROOT)
        count = len(path.read_text().splitlines())
        if count > MAX_FILE:
            too_long.append(f"{rel}: {count} lines")
        for name, line, length, doc in python_functions(path):
            kernel = length <= MAX_KERNEL and "one piece" in " ".join(doc.split())
            if length > MAX_FUNCTION and not kernel:
                too_long.append(f"{rel}:{line} {name}: {length} lines")
    assert too_long == [], "over the limits:\n" + "\n".join(too_long)


def test_no_javascript_file_or_function_too_long() -> None:
    too_long = []
    scripts = sorted(STATIC.rglob("*.js"))
    assert scripts
    for path in scripts:
        rel = path.relative_to(ROOT)
        count = len(path.read_text().splitlines())
        if count > MAX_FILE:
            too_long.append(f"{rel}: {count} lines")
        too_long += [
            f"{rel}:{line} {name}: {n} lines" for name, line, n in js_functions(path) if n > MAX_FUNCTION
        ]
    assert too_long == [], "over the limits:\n" + "\n".join(too_long)


def test_the_javascript_measure_finds_each_kind_of_function(tmp_path: Path) -> None:
    source = tmp_path / "m.js"
    body = "\n".join(["  x += 1;"] * 3)
    source.write_text(
        f"export function named(a, b) {{\n{body}\n}}\n"
        f"const arrow = (a) => {{\n  const s = '}}' + \"{{\" + `${{a}}}}`; // }} {{\n{body}\n}};\n"
        f"class K {{\n  method(x) {{\n    if (x) {{ return /[}}]/.test(x); }}\n{body}\n  }}\n}}\n"
        "const f = function () { return 1 / 2; };\n"
    )
    got = {name: n for name, _, n in js_functions(source)}
    assert got == {"named": 5, "arrow": 6, "method": 6, "(anonymous function)": 1}
