"""docs/cli.md is the argument parser's own help, word for word."""

from __future__ import annotations

from pathlib import Path

from shgen.cli import command_reference

ROOT = Path(__file__).resolve().parents[2]


def test_the_command_reference_is_the_parsers_help() -> None:
    assert (ROOT / "docs" / "cli.md").read_text(encoding="utf-8") == command_reference(), (
        "docs/cli.md is stale: run .venv/bin/python scripts/figures.py --cli"
    )
