"""Run the Examples in the docstrings of the sim package."""

from __future__ import annotations

import doctest

import pytest

from brushdesign.sim import compare, run


@pytest.mark.parametrize("module", [compare, run])
def test_sim_docstring_examples(module):
    """Reference: the hand-computed values written in each docstring's Examples
    (Richardson's limit of 7, 5, 4 is 3; the comparison rule)."""
    result = doctest.testmod(module)
    assert result.attempted >= 1 and result.failed == 0
