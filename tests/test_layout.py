"""The layout's rules, checked on the source: layers, one home for errors, short functions.

See the README's "Layout" section: argparse only in ``cli/``, matplotlib only in ``viz/``,
every exception class in ``errors.py``, ``Cell`` defined once, no function over 80 lines.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "antpath"
MODULES = sorted(SRC.rglob("*.py"))
MAX_FUNCTION_LINES = 80


def tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(), filename=str(path))


def imported(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(tree(path)):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def rel(path: Path) -> str:
    return path.relative_to(SRC).as_posix()


def test_the_source_tree_is_found():
    assert len(MODULES) > 30 and (SRC / "errors.py").is_file()


@pytest.mark.parametrize(("library", "home"), [("argparse", "cli/"), ("matplotlib", "viz/")])
def test_libraries_stay_in_their_layer(library, home):
    outside = [rel(p) for p in MODULES if library in imported(p) and not rel(p).startswith(home)]
    assert outside == [], f"{library} imported outside {home}: {outside}"


def test_every_exception_class_lives_in_errors_py():
    stray = []
    for path in MODULES:
        if rel(path) == "errors.py":
            continue
        for node in ast.walk(tree(path)):
            if isinstance(node, ast.ClassDef):
                bases = {getattr(b, "id", getattr(b, "attr", "")) for b in node.bases}
                if any(b.endswith(("Error", "Exception")) or b in {"AntpathError", "NoPath"} for b in bases):
                    stray.append(f"{rel(path)}:{node.name}")
    assert stray == []


def test_cell_is_defined_once():
    defining = [rel(p) for p in MODULES
                for node in tree(p).body
                if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "Cell" for t in node.targets)]
    assert defining == ["grid.py"]


def test_no_function_is_longer_than_80_lines():
    long = []
    for path in MODULES:
        for node in ast.walk(tree(path)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                lines = node.end_lineno - node.lineno + 1
                if lines > MAX_FUNCTION_LINES:
                    long.append(f"{rel(path)}:{node.name} ({lines} lines)")
    assert long == []
