"""``brushdesign spec [--fields | --schema | --markdown | --example NAME | --list]``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from brushdesign.errors import InputError


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "spec",
        help="the spec reference: fields, JSON Schema, bundled examples",
        description="Everything a spec may hold, generated from the schema the loader uses: "
        "--fields lists every field with its unit, default and meaning; --schema prints a "
        "JSON Schema for editors (YAML language server); --example NAME writes a bundled "
        "spec into the current folder (or -o FILE).",
    )
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--fields", action="store_true", help="every field, unit, default, meaning")
    what.add_argument("--schema", action="store_true", help="JSON Schema of a spec file")
    what.add_argument(
        "--markdown",
        action="store_true",
        help="the reference as Markdown (docs/spec.md is this output)",
    )
    what.add_argument("--list", action="store_true", help="names of the bundled specs")
    what.add_argument("--example", metavar="NAME", help="write the bundled spec NAME.yaml")
    parser.add_argument(
        "-o",
        "--output",
        metavar="FILE",
        help="with --example: the file to write (default ./NAME.yaml)",
    )
    parser.add_argument(
        "--force", action="store_true", help="with --example: replace an existing file"
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from brushdesign.spec import reference

    if args.fields:
        sys.stdout.write(reference.fields_text())
    elif args.schema:
        sys.stdout.write(json.dumps(reference.json_schema(), indent=2) + "\n")
    elif args.markdown:
        sys.stdout.write(reference.markdown())
    elif args.list:
        sys.stdout.write("".join(f"{name}\n" for name in reference.bundled_specs()))
    else:
        name = args.example[:-5] if args.example.endswith(".yaml") else args.example
        try:
            text = reference.bundled_spec_text(name)
        except KeyError:
            names = ", ".join(reference.bundled_specs()) or "none installed"
            raise InputError(f"--example: no bundled spec {name!r} (bundled: {names})") from None
        target = Path(args.output) if args.output else Path(f"{name}.yaml")
        if target.exists() and not args.force:
            raise InputError(f"{target}: exists; pass --force to replace it")
        target.write_text(text, encoding="utf-8")
        print(f"wrote {target}; run 'brushdesign optimize {target}'")
    return 0
