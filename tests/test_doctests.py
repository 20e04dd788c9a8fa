"""Run the Examples in the docstrings of the spec and physics packages as tests."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest


@pytest.mark.parametrize("package", ["brushdesign.spec", "brushdesign.physics"])
def test_docstring_examples(package, monkeypatch, specs_dir):
    """Reference: the hand-computed values written in each docstring's Examples."""
    monkeypatch.chdir(specs_dir.parent)  # examples load specs/*.yaml
    failed, attempted = 0, 0
    for info in pkgutil.iter_modules(importlib.import_module(package).__path__):
        module = importlib.import_module(f"{package}.{info.name}")
        result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
        failed += result.failed
        attempted += result.attempted
    assert attempted >= 3
    assert failed == 0
