"""Shared fixtures: the implementations under test, and a run's progress as an event.

``impl`` runs a test once per implementation of the API in ``docs/api.md``:

* ``reference`` — :mod:`beamequip.reference`, the pure-NumPy twin (always);
* ``core`` — the C++-backed :mod:`beamequip` package, when
  ``import beamequip; beamequip._core`` works; skipped (not failed) otherwise.
"""

from __future__ import annotations

import importlib
import threading
from collections.abc import Callable
from types import ModuleType
from typing import Any

import pytest

import beamequip.reference as _reference


def _load_core() -> tuple[ModuleType | None, str]:
    """The C++-backed package, or None and the reason it is not available."""
    try:
        importlib.import_module("beamequip._core")  # the compiled extension
        pkg = importlib.import_module("beamequip")
    except ImportError as exc:
        return None, f"C++ core beamequip._core not available ({exc})"
    return pkg, ""


@pytest.fixture(scope="session")
def reference() -> ModuleType:
    """The pure-NumPy reference implementation."""
    return _reference


@pytest.fixture(scope="session")
def core() -> ModuleType:
    """The C++-backed package (skips the test when it is not built)."""
    pkg, why = _load_core()
    if pkg is None:
        pytest.skip(why)
    return pkg


@pytest.fixture(params=["reference", "core"], scope="session")
def impl(request: pytest.FixtureRequest) -> ModuleType:
    """Each available implementation in turn (the core is skipped if not built)."""
    if request.param == "reference":
        return _reference
    return request.getfixturevalue("core")


@pytest.fixture
def progress_event(monkeypatch: pytest.MonkeyPatch) -> Callable[[int], threading.Event]:
    """``progress_event(n)``: an event set once a run of the core's pool (local or on a
    cluster) reports ``n`` configurations done. A test that sends Ctrl-C after it lands inside
    the run on a machine of any speed, where a fixed delay from the call can fall before the
    first sample on a loaded one."""
    from beamequip import _parallel

    original = _parallel.ProgressBar.set
    watched: list[tuple[int, threading.Event]] = []

    def set_and_watch(self: Any, done: int) -> None:
        original(self, done)
        for at_least, event in watched:
            if done >= at_least:
                event.set()

    monkeypatch.setattr(_parallel.ProgressBar, "set", set_and_watch)

    def make(at_least: int) -> threading.Event:
        event = threading.Event()
        watched.append((at_least, event))
        return event

    return make
