"""The layout's promises: the twin stands alone, each constant and rule has one source, errors
and warnings carry their parts, and the rough edges a new user hit stay fixed (issue 14)."""

from __future__ import annotations

import math
import os
import pickle
import re
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import beamequip
import beamequip._core as _core
import beamequip.reference as ref
from beamequip import AccuracyWarning, InvalidArgumentError, paper

ROOT = Path(__file__).resolve().parents[2]
EI, RHOA, L = paper.EI, paper.RHOA, paper.L


def _run(code: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ)
    pkg = str(Path(beamequip.__file__).resolve().parent.parent)
    env["PYTHONPATH"] = os.pathsep.join([pkg] + [p for p in [env.get("PYTHONPATH")] if p])
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120
    )


# ------------------------------------------------------------------ the twin stands alone
def test_reference_imports_and_runs_without_the_core() -> None:
    """``beamequip._core`` made unimportable: the twin still imports and computes."""
    r = _run(
        "import sys\n"
        "sys.modules['beamequip._core'] = None\n"
        "import beamequip.reference as r\n"
        "b = r.Beam(1.728e10, 0.3729, 120.0)\n"
        "s = r.System(b, [r.Equipment.tuned(b, 1, 0.01, 30.0)], 10)\n"
        "print(round(float(s.modes().frequencies[0]), 2))\n"
        "print(s.peak_estimate(r.ImpactLoad.rectangular(1.0, 0.05, 90.0))[0].formula)\n"
        "print('beamequip._core' in sys.modules and sys.modules['beamequip._core'] is not None)\n"
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["140.3", "tuned", "False"]


def test_importing_the_reference_does_not_load_the_core() -> None:
    r = _run("import sys\nimport beamequip.reference\nprint('beamequip._core' in sys.modules)")
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "False"


def test_product_code_never_imports_the_twin() -> None:
    """Nothing under python/beamequip/ outside reference/ imports it (the test oracle)."""
    pattern = re.compile(
        r"^\s*(from\s+(\.|beamequip\.)reference\b|import\s+beamequip\.reference\b"
        r"|from\s+(\.|beamequip)\s+import\s+.*\breference\b)",
        re.M,
    )
    pkg = ROOT / "python" / "beamequip"
    files = sorted(pkg.glob("*.py"))
    assert len(files) > 5
    for path in files:
        assert not pattern.search(path.read_text(encoding="utf-8")), path


# ------------------------------------------------------------------ one source per constant
CONSTANTS = (
    "PI",
    "NODE_TOLERANCE",
    "DEFAULT_TUNING_THRESHOLD",
    "ALPHA_MAX",
    "VALIDATED_MASS_RATIO",
    "VALIDATED_DAMPING",
    "STEPS_PER_PERIOD",
    "MAX_EIGENVALUE_SPREAD",
    "TRUNCATION_FACTOR",
    "ENVELOPE_TOLERANCE",
    "ENVELOPE_WARNING",
    "SPECTRUM_GUARD",
    "GROUP_COUPLING",
    "RESONANT",
    "DOMINANT_SHARE",
    "FIRST_ORDER_MARGIN",
    "PARTICIPATION",
    "REFINE_REGIONS",
    "NEAR_DOUBLE",
    "CANCELLATION",
    "UNCOUPLED",
    "MODAL_CONDITION_FLOOR",
    "NEAR_CLAMPED_END",
    "NEAR_PINNED_END",
    "MAX_STEPS",
    "MAX_COUNT",
    "POLISH_ACCEPTANCE",
    "POLISH_SEPARATION",
)


@pytest.mark.parametrize("name", CONSTANTS)
def test_constants_agree(name: str) -> None:
    assert getattr(_core, name) == getattr(ref, name)  # bit for bit


def test_alpha_max_and_pi_are_what_they_claim() -> None:
    assert ref.ALPHA_MAX == 6.0 - 4.0 * math.sqrt(2.0)
    assert ref.PI == math.pi


def test_method_lists_agree() -> None:
    for name in ("MODE_METHODS", "PEAK_METHODS", "ESTIMATE_METHODS", "RESPONSE_METHODS"):
        assert tuple(getattr(_core, name)) == tuple(getattr(ref, name)), name
    assert beamequip.PEAK_METHODS == ("newmark", "exact", "spectrum", "envelope")


def test_version_has_one_source() -> None:
    """pyproject.toml's version is the package's and the core's (scikit-build-core passes it)."""
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    line = next(ln for ln in text.splitlines() if ln.startswith("version = "))
    version = line.split('"')[1]
    assert beamequip.__version__ == version
    assert beamequip.build_info()["version"] == version


# ------------------------------------------------------------------ structured errors
ERRORS = [
    ("EI", lambda I: I.Beam(-2.5, RHOA, L), "EI", -2.5, None),
    (
        "item x",
        lambda I: I.System(
            I.Beam(EI, RHOA, L),
            [I.Equipment(1.0, 1.0, 0.0, 10.0), I.Equipment(1.0, 1.0, 0.0, 130.0)],
            3,
        ),
        "equipment[1].x",
        130.0,
        1,
    ),
    ("method", lambda I: paper.system(impl=I).modes(method="foo"), "method", "'foo'", None),
    (
        "n_modes below a tuned mode",
        lambda I: I.System(
            I.Beam(EI, RHOA, L), [I.Equipment.tuned(I.Beam(EI, RHOA, L), 12, 0.01, 36.0)], 10
        ).modes(method="perturbation"),
        "n_modes",
        10.0,
        0,
    ),
    ("n_modes 1.5", lambda I: I.System(I.Beam(EI, RHOA, L), [], 1.5), "n_modes", 1.5, None),
    (
        "closed form damping",
        lambda I: I.System(
            I.Beam(EI, RHOA, L), [I.Equipment(0.01, 225.0, 2.5 * math.sqrt(2.25), 30.0)], 4
        ).response(I.ImpactLoad.rectangular(1.0, 0.05, 90.0), [0.0, 0.01], method="closed_form"),
        "equipment[0].damping_ratio",
        1.25,
        0,
    ),
]


@pytest.mark.parametrize(
    "call, parameter, value, item", [e[1:] for e in ERRORS], ids=[e[0] for e in ERRORS]
)
def test_errors_carry_parameter_value_and_item(impl, call, parameter, value, item) -> None:
    with pytest.raises(InvalidArgumentError) as info:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            call(impl)
    e = info.value
    assert isinstance(e, ValueError)
    assert e.parameter == parameter and e.item == item
    assert e.value == value if isinstance(value, str) else e.value == pytest.approx(value)
    assert str(e) == f"{e.parameter} must be {e.requirement}, got {e.shown}"


@pytest.mark.parametrize("call", [e[1] for e in ERRORS], ids=[e[0] for e in ERRORS])
def test_core_and_twin_errors_agree(call) -> None:
    got = []
    for I in (beamequip, ref):
        with pytest.raises(InvalidArgumentError) as info:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", AccuracyWarning)
                call(I)
        got.append(
            (info.value.parameter, info.value.requirement, info.value.shown, info.value.item)
        )
    assert got[0] == got[1]


def test_error_pickles() -> None:
    e = InvalidArgumentError("EI", "positive and finite", -1.0, item=None)
    f = pickle.loads(pickle.dumps(e))
    assert (f.parameter, f.value, str(f)) == ("EI", -1.0, str(e))


def test_warnings_carry_rule_and_item(impl) -> None:
    s = paper.system(mass_ratio=0.2, impl=impl)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        s.modes(method="perturbation")
    w = [r.message for r in rec if isinstance(r.message, AccuracyWarning)]
    assert [(x.rule, x.item) for x in w] == [("mass_ratio", 0)]
    assert rec[0].filename == __file__  # attributed to the caller


# ------------------------------------------------------------------ what a new user hit
def test_a_single_item_without_a_list_is_a_one_line_type_error(impl) -> None:
    b = impl.Beam(EI, RHOA, L)
    with pytest.raises(TypeError) as info:
        impl.System(b, impl.Equipment.tuned(b, 1, 0.01, 30.0), 20)
    assert str(info.value) == (
        "equipment must be a list of Equipment, got a single Equipment (write [item])"
    )


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda I: I.System(I.Beam(EI, RHOA, L), [], 2.5), "n_modes"),
        (lambda I: I.Beam(EI, RHOA, L).frequencies(2.5), "n"),
        (lambda I: I.Equipment.tuned(I.Beam(EI, RHOA, L), 1.5, 0.01, 30.0), "mode"),
        (lambda I: I.ImpactLoad.half_sine(1.0, 0.05, 90.0, n_segments=1.5), "n_segments"),
    ],
)
def test_non_integral_counts_are_one_line_errors(impl, call, name) -> None:
    with pytest.raises(InvalidArgumentError) as info:
        call(impl)
    assert info.value.parameter == name and "\n" not in str(info.value)
    assert str(info.value).endswith("must be an integer >= 1, got 1.5") or "2.5" in str(info.value)


def test_integral_float_counts_are_accepted(impl) -> None:
    b = impl.Beam(EI, RHOA, L)
    s = impl.System(b, [impl.Equipment.tuned(b, 1.0, 0.01, 30.0)], 20.0)
    assert s.n_modes == 20 and len(b.frequencies(3.0)) == 3


def test_automatic_n_modes(impl) -> None:
    """n_modes=None: the truncation rule W4 (Ω_n >= 3 max ω_r, 3·2π/t_rise), so the automatic
    system never draws the truncation warning, and one mode fewer would."""
    b = impl.Beam(EI, RHOA, L)
    item = impl.Equipment.tuned(b, 1, 0.01, 30.0)
    fast = impl.ImpactLoad.half_sine(1.0, 0.004, 90.0)  # rise time 4 ms / pi
    s = impl.System(b, [item], load=fast)
    n = s.n_modes
    assert n == impl.required_n_modes(b, [item], fast) and n > 2
    for k, warned in ((n, False), (n - 1, True)):
        with warnings.catch_warnings(record=True) as rec:
            warnings.simplefilter("always")
            impl.System(b, [item], k).peak_response(fast, method="spectrum")
        assert any(getattr(r.message, "rule", "") == "truncation" for r in rec) == warned
    # without a load: the items alone (3 x 147.5 rad/s needs Omega_2)
    assert impl.System(b, [item]).n_modes == 2
    assert impl.System(b, []).n_modes == 1


def test_truncation_tail_agrees_and_is_the_tail_sum() -> None:
    for n in (1, 2, 5, 20, 3000):
        assert _core.truncation_tail(n) == pytest.approx(ref.truncation_tail(n), rel=1e-13, abs=0.0)
    exact = sum(i**-4.0 for i in range(3, 200001)) / (math.pi**4 / 90)
    assert ref.truncation_tail(2) == pytest.approx(exact, rel=1e-9, abs=0.0)


def test_equipment_from_frequency(impl) -> None:
    e = impl.Equipment.from_frequency(mass=60.0, frequency=13.0, damping_ratio=0.03, x=2.0)
    w = 2 * math.pi * 13.0
    assert e.stiffness == pytest.approx(60.0 * w * w, rel=1e-15, abs=0.0)
    assert e.damping_ratio == pytest.approx(0.03, rel=1e-14, abs=0.0)
    f = impl.Equipment.from_frequency(mass=60.0, omega=w, damping_ratio=0.03, x=2.0)
    assert f.frequency == pytest.approx(e.frequency, rel=1e-15, abs=0.0)
    for kw in ({}, {"frequency": 13.0, "omega": w}):
        with pytest.raises(InvalidArgumentError):
            impl.Equipment.from_frequency(mass=60.0, x=2.0, **kw)
    with pytest.raises(InvalidArgumentError, match="frequency must be positive"):
        impl.Equipment.from_frequency(mass=60.0, frequency=-1.0, x=2.0)


def test_units_inconsistency_is_named(impl) -> None:
    """examples/steel_floor_si.toml with L = 6000 (mm): the message names the cause."""
    b = impl.Beam(1.698e7, 159.0, 6000.0)
    s = impl.System(
        b,
        [impl.Equipment.from_frequency(mass=1.5, frequency=60.0, damping_ratio=0.02, x=4500.0)],
        30,
    )
    with pytest.raises(InvalidArgumentError) as info:
        s.modes()
    msg = str(info.value)
    assert info.value.parameter == "K"
    assert "the units look inconsistent" in msg and "equipment[0]" in msg
    assert "much stiffer" not in msg
    assert info.value.shown != "1e+12"


def test_a_spread_just_beyond_the_limit_does_not_print_as_the_limit() -> None:
    from beamequip.reference.system import _format_beyond

    assert _format_beyond(1.0000004e12, 1e12) == "1.0000004e+12"
    assert _format_beyond(2e12, 1e12) == "2e+12"


def test_rules_are_shared(impl) -> None:
    b = impl.Beam(EI, RHOA, L)
    assert b.is_node(2, L / 2) and not b.is_node(1, L / 4)
    with pytest.raises(InvalidArgumentError, match="away from the nodes of mode 2"):
        impl.Equipment.tuned(b, 2, 0.01, L / 2)
    np.testing.assert_equal(
        ref.Beam(EI, RHOA, L).is_node(3, 40.0), beamequip.Beam(EI, RHOA, L).is_node(3, 40.0)
    )


def _signature_names(params: str) -> tuple[str, ...]:
    """The parameters of a pybind11 signature line's "(...)", each name with "=" if it has a
    default ("*" for the keyword-only marker): commas inside [] and () belong to the types."""
    parts, depth, cur = [], 0, ""
    for ch in params:
        if ch in "[(":
            depth += 1
        elif ch in "])":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    parts.append(cur)
    return tuple(
        p.split(":")[0].split("=")[0].strip() + ("=" if "=" in p else "")
        for p in parts
        if p.strip()
    )


def _stub_names(fn: Any) -> tuple[str, ...]:
    """The same for a stub's ``def``."""
    a = fn.args
    pos = a.posonlyargs + a.args
    first_default = len(pos) - len(a.defaults)
    names = [x.arg + ("=" if i >= first_default else "") for i, x in enumerate(pos)]
    if a.vararg:
        names.append("*" + a.vararg.arg)
    elif a.kwonlyargs:
        names.append("*")
    names += [
        x.arg + ("=" if d is not None else "")
        for x, d in zip(a.kwonlyargs, a.kw_defaults, strict=True)
    ]
    if a.kwarg:
        names.append("**" + a.kwarg.arg)
    return tuple(names)


def test_the_stubs_have_the_core_signatures() -> None:
    """Every function and method of _core.pyi takes the parameters (names, order, defaults,
    keyword-only) that the compiled one's signature line gives, overload for overload: a stub
    without a parameter makes a type checker reject a documented call."""
    import ast

    tree = ast.parse((ROOT / "python" / "beamequip" / "_core.pyi").read_text(encoding="utf-8"))
    owners: list[tuple[Any, list[Any]]] = []
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            owners.append((_core, [node]))
        elif isinstance(node, ast.ClassDef):
            owners.append((getattr(_core, node.name), node.body))
    checked = 0
    for owner, body in owners:
        stubs: dict[str, set[tuple[str, ...]]] = {}
        for fn in body:
            if isinstance(fn, ast.FunctionDef):
                stubs.setdefault(fn.name, set()).add(_stub_names(fn))
        for name, sigs in stubs.items():
            obj = getattr(owner, name)
            if isinstance(obj, property):
                continue
            lines = (obj.__doc__ or "").splitlines()
            pattern = rf"(?:\d+\. )?{re.escape(name)}\((.*)\)(?: -> .*)?"
            found = {_signature_names(m[1]) for ln in lines if (m := re.fullmatch(pattern, ln))}
            assert found == sigs, f"{getattr(owner, '__name__', '')}.{name}"
            checked += 1
    assert checked >= 30  # the functions and methods (37 today): the loop reached them


def test_the_stubs_cover_the_core() -> None:
    """python/beamequip/_core.pyi names what beamequip._core has (and nothing else)."""
    import ast

    tree = ast.parse((ROOT / "python" / "beamequip" / "_core.pyi").read_text(encoding="utf-8"))
    stub: dict[str, set[str]] = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            stub[node.name] = {
                n.name if isinstance(n, ast.FunctionDef) else n.target.id  # type: ignore[attr-defined]
                for n in node.body
                if isinstance(n, ast.FunctionDef | ast.AnnAssign)
            }
            for base in node.bases:  # inherited members (Beam(Structure))
                if isinstance(base, ast.Name) and base.id in stub:
                    stub[node.name] |= stub[base.id]
        elif isinstance(node, ast.FunctionDef):
            stub[node.name] = set()
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            stub[node.target.id] = set()
        elif isinstance(node, ast.ImportFrom) and node.module in ("_errors", "_warnings"):
            stub.update({a.asname or a.name: set() for a in node.names})
    public = {n for n in dir(_core) if not n.startswith("_")}
    assert set(stub) == public
    for name, members in stub.items():
        obj = getattr(_core, name)
        if isinstance(obj, type) and members:
            have = {a for a in dir(obj) if not a.startswith("_")}
            assert members - {"__init__"} == have, name
