"""Shared fixtures: the implementations under test.

``impl`` runs a test once per implementation of the API in ``docs/api.md``:

* ``reference`` — :mod:`beamequip.reference`, the pure-NumPy twin (always);
* ``core`` — the C++-backed :mod:`beamequip` package, when
  ``import beamequip; beamequip._core`` works; skipped (not failed) otherwise.
"""

from __future__ import annotations

import importlib
from types import ModuleType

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
