"""Build hooks of the documentation site (mkdocs ``hooks:``).

``cli.md`` holds the marker ``<!-- thickflow-help -->``; at build time it is replaced by the help
of ``thickflow`` and of each of its subcommands, taken from the installed parser, so the CLI
reference cannot drift from the code. ``cli_reference()`` is importable without mkdocs (the tests
use it).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os

MARKER = "<!-- thickflow-help -->"
WIDTH = "100"        # argparse wraps its help to $COLUMNS


def _help(argv):
    """The text ``thickflow <argv> --help`` prints."""
    from thickflow_events.cli import main

    out = io.StringIO()
    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = WIDTH
    try:
        with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):
            main([*argv, "--help"])
    finally:
        if old is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = old
    return out.getvalue().rstrip()


def subcommands():
    """The names of the subcommands of ``thickflow``, in the parser's order."""
    from thickflow_events.cli import _parser

    parser, _ = _parser()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return list(action.choices)
    return []


def cli_reference() -> str:
    """Markdown: the help of ``thickflow`` and of each subcommand, as code blocks."""
    parts = ["## `thickflow`", "", "```text", _help([]), "```"]
    for name in subcommands():
        parts += ["", f"## `thickflow {name}`", "", "```text", _help([name]), "```"]
    return "\n".join(parts) + "\n"


def on_page_markdown(markdown, page, config, files):
    """Replace the marker of the CLI reference by the parser's help."""
    if MARKER in markdown:
        return markdown.replace(MARKER, cli_reference())
    return markdown
