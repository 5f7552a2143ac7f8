"""Imports point one way: down the layers of docs/layout.md, with no cycles (deferred imports count)."""

from __future__ import annotations

import ast
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SRC = ROOT / "src"
LAYOUT = ROOT / "docs" / "layout.md"


def modules() -> dict[str, Path]:
    """Every module of the package by dotted name (a package by its own name)."""
    found = {}
    for path in sorted((SRC / "fuzzypass").rglob("*.py")):
        parts = list(path.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        found[".".join(parts)] = path
    return found


def imports(name: str, path: Path, known: dict[str, Path]) -> Iterator[tuple[str, int]]:
    """The fuzzypass modules that ``name`` imports anywhere in its file, with the line."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "fuzzypass":
                    yield alias.name, node.lineno
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "fuzzypass":
                continue
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                yield (sub if sub in known else target), node.lineno


def layer_table() -> list[tuple[str, list[str]]]:
    text = LAYOUT.read_text()
    section = text.split("\n## Layers\n", 1)[1].split("\n## ", 1)[0]
    rows = []
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 2 and re.match(r"^\d+ ", cells[0]):
            rows.append((cells[0], re.findall(r"`([a-z_.]+)`", cells[1].split("(")[0])))
    return rows


def layer_of(name: str, table: list[tuple[str, list[str]]]) -> int | None:
    """The layer of a module: the longest name in the table that is it or a package holding it."""
    best: tuple[int, int] | None = None
    for index, (_, names) in enumerate(table):
        for entry in names:
            full = "fuzzypass" if entry == "fuzzypass" else f"fuzzypass.{entry}"
            holds = name == full or (entry != "fuzzypass" and name.startswith(full + "."))
            if holds and (best is None or len(full) > best[1]):
                best = (index, len(full))
    return None if best is None else best[0]


@pytest.fixture(scope="module")
def graph() -> dict[str, set[tuple[str, int]]]:
    known = modules()
    return {
        name: {(t, line) for t, line in imports(name, path, known) if t != name}
        for name, path in known.items()
    }


def test_the_table_places_every_module_and_names_only_modules_that_exist() -> None:
    table = layer_table()
    assert len(table) >= 8
    known = modules()
    unplaced = sorted(name for name in known if layer_of(name, table) is None)
    assert unplaced == []
    named = {entry for _, names in table for entry in names}
    missing = sorted(e for e in named if e != "fuzzypass" and f"fuzzypass.{e}" not in known)
    assert missing == []


def test_no_import_points_up_a_layer(graph: dict[str, set[tuple[str, int]]]) -> None:
    table = layer_table()
    up = []
    for name, targets in graph.items():
        mine = layer_of(name, table)
        for target, line in targets:
            theirs = layer_of(target, table)
            if mine is not None and theirs is not None and theirs > mine:
                up.append(f"{name}:{line} imports {target} ({table[mine][0]} -> {table[theirs][0]})")
    assert sorted(up) == [], "imports that point up:\n" + "\n".join(sorted(up))


def test_no_import_cycle(graph: dict[str, set[tuple[str, int]]]) -> None:
    edges = {name: {t for t, _ in targets if t in graph} for name, targets in graph.items()}
    # Tarjan's strongly connected components, iteratively
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    cycles = []
    counter = 0
    for root in sorted(edges):
        if root in index:
            continue
        work = [(root, iter(sorted(edges[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on.add(root)
        while work:
            node, it = work[-1]
            nxt = next(it, None)
            if nxt is not None:
                if nxt not in index:
                    index[nxt] = low[nxt] = counter
                    counter += 1
                    stack.append(nxt)
                    on.add(nxt)
                    work.append((nxt, iter(sorted(edges[nxt]))))
                elif nxt in on:
                    low[node] = min(low[node], index[nxt])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    top = stack.pop()
                    on.discard(top)
                    component.append(top)
                    if top == node:
                        break
                if len(component) > 1:
                    cycles.append(sorted(component))
    assert cycles == [], "import cycles: " + "; ".join(" <-> ".join(c) for c in cycles)


def test_the_walk_sees_deferred_and_type_checking_imports(tmp_path: Path) -> None:
    source = tmp_path / "m.py"
    source.write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from fuzzypass.cli import main\n"
        "def f():\n    import fuzzypass.web.app\n    from . import util\n"
    )
    known = {"fuzzypass.util": source, "fuzzypass.web.app": source}
    got = {t for t, _ in imports("fuzzypass.geometry", source, known)}
    assert got == {"fuzzypass.cli", "fuzzypass.web.app", "fuzzypass.util"}


def test_no_private_name_is_imported_from_another_module() -> None:
    known = modules()
    crossing = []
    for name, path in known.items():
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("fuzzypass"):
                private = [
                    a.name for a in node.names if a.name.startswith("_") and not a.name.startswith("__")
                ]
                if private:
                    crossing.append(f"{name}:{node.lineno} takes {', '.join(private)} from {node.module}")
    assert crossing == [], "private names across modules:\n" + "\n".join(crossing)
