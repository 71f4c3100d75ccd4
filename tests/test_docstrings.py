"""Every docstring example in the installed package runs and prints what it shows."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import antpath

# __main__ would run the command on import
MODULES = sorted(m.name for m in pkgutil.walk_packages(antpath.__path__, "antpath.") if m.name != "antpath.__main__")


@pytest.mark.parametrize("name", ["antpath", *MODULES])
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples in {name} failed"
