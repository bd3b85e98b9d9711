"""The ``papa`` command line.

Each module in this package (other than this one) is a subcommand and defines
``register(subparsers) -> None``, which adds its parser and sets ``func`` to a callable
taking the parsed arguments and returning the exit status. Modules are discovered, so a new
subcommand is one new file. Every module is imported to build the parser, so at module level
a subcommand imports only the standard library, ``cli._common`` and ``errors``; what its
``func`` needs is imported inside it. ``papa --help`` then starts as fast as Python itself
(``tests/cli/test_startup.py`` checks that no analysis package is loaded).
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence

from papa_analysis import __version__
from papa_analysis.errors import PapaError


def build_parser() -> argparse.ArgumentParser:
    """Return the ``papa`` parser with every discovered subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="papa",
        description="Reproduce the PAPA pick-and-place study on recorded or simulated data.",
        epilog="Run 'papa COMMAND --help' for a command's options and an example.",
    )
    parser.add_argument("--version", action="version", version=f"papa-analysis {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``papa`` command line and return its exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return int(args.func(args))
    except PapaError as exc:
        print(f"papa {args.command}: error: {exc}", file=sys.stderr)
        return 1
