"""Sub-command summaries without importing the sub-command modules.

``brushdesign --help`` lists every sub-command with its one-line help.  Importing
each module for that would load the whole pipeline (CasADi, scipy, trimesh,
plotly, ...).  :func:`summary` reads the ``help=`` text of the module's
``subparsers.add_parser(NAME, help=...)`` call from its source instead; only
the sub-command that runs is imported.
"""

from __future__ import annotations

import ast
import importlib.util


def summary(name: str) -> str | None:
    """The help line of ``brushdesign.cli.<name>``, or None when it cannot be read."""
    try:
        found = importlib.util.find_spec(f"brushdesign.cli.{name}")
    except (ImportError, ValueError):
        return None
    if found is None or not found.origin or not found.origin.endswith(".py"):
        return None
    try:
        with open(found.origin, encoding="utf-8") as handle:
            tree = ast.parse(handle.read(), filename=found.origin)
    except (OSError, SyntaxError, ValueError):
        return None
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr == "add_parser"
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and node.args[0].value == name
        ):
            for keyword in node.keywords:
                if keyword.arg == "help" and isinstance(keyword.value, ast.Constant):
                    return str(keyword.value.value)
    return None


def command_in(argv: list[str], commands: tuple[str, ...]) -> str | None:
    """The sub-command named in ``argv`` (the first word that is not an option)."""
    for word in argv:
        if not word.startswith("-"):
            return word if word in commands else None
    return None
