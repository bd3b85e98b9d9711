"""docs/api.md is the reference page of the current public API (issue 15)."""

from __future__ import annotations

import runpy
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GENERATOR = runpy.run_path(str(ROOT / "docs" / "api_reference.py"))


def test_the_committed_page_is_current():
    committed = (ROOT / "docs" / "api.md").read_text()
    assert committed == GENERATOR["page"](), (
        "docs/api.md is out of date: run .venv/bin/python docs/api_reference.py"
    )


def test_every_public_function_is_on_the_page_with_its_signature():
    from papa_analysis.events import movement_segments
    from papa_analysis.io import load_dataset

    text = GENERATOR["page"]()
    for func in (load_dataset, movement_segments):
        assert f"`{func.__name__}{GENERATOR['signature'](func)}`" in text
    assert "Iterable[str] | None = None" in text  # annotations unquoted
    assert " at 0x" not in text


def test_a_class_lists_its_methods():
    text = GENERATOR["page"]()
    assert "### `Signatures`" in text and "- `without_empty(self) -> Signatures`" in text
