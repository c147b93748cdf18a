"""bench/run.py's report keeps the sections written by hand below its marker when it rewrites
docs/performance.md (the Monte Carlo run and the instruction counts are not produced by it)."""

from __future__ import annotations

import importlib.util
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import pytest

RUN = Path(__file__).resolve().parents[2] / "bench" / "run.py"


@pytest.fixture(scope="module")
def run() -> Iterator[ModuleType]:
    spec = importlib.util.spec_from_file_location("bench_run", RUN)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["bench_run"] = module  # its dataclasses look their module up there
    try:
        spec.loader.exec_module(module)
        yield module
    finally:
        del sys.modules["bench_run"]


def test_marker_and_what_follows_are_kept(run: ModuleType, tmp_path: Path) -> None:
    doc = tmp_path / "performance.md"
    tail = f"{run.KEEP_MARKER}\n\n## By hand\n\ncounts\n"
    doc.write_text("# Performance\n\nold tables\n\n" + tail, encoding="utf-8")
    assert run.kept_sections(str(doc)) == tail


def test_nothing_kept_without_the_marker_or_the_file(run: ModuleType, tmp_path: Path) -> None:
    doc = tmp_path / "performance.md"
    assert run.kept_sections(str(doc)) == ""
    doc.write_text("# Performance\n\n## Monte Carlo\n", encoding="utf-8")
    assert run.kept_sections(str(doc)) == ""


def test_the_repository_report_has_the_marker(run: ModuleType) -> None:
    # the hand-written sections of docs/performance.md sit below the marker, so that the next
    # regeneration keeps them
    doc = RUN.parents[1] / "docs" / "performance.md"
    kept = run.kept_sections(str(doc))
    assert "## Monte Carlo" in kept
    assert "## Where the envelope estimate's time goes" in kept
