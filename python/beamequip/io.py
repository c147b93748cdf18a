"""Input files: a system, its impact load and the analysis settings, described in TOML.

The format is documented in ``docs/toml.md``; ``examples/*.toml`` are complete files.
:func:`load_system` returns the core's objects; :func:`read_input` also returns the labels
(title, unit label, item names) that the command line prints.

Every problem with a file raises :class:`InputError`, a ``ValueError`` whose message is one
line ``<file>: <key>: <what>``: the key is the dotted TOML path (``beam.EI``,
``equipment[2].x`` — items counted from 1 in file order, as everywhere in the command line,
``load.csv``, ...). An error of the core names its parameter (``InvalidArgumentError``): the
key is the one that parameter came from (:func:`input_error`) and the core's requirement and
value follow it.
"""

from __future__ import annotations

import difflib
import math
import sys
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._core import DEFAULT_TUNING_THRESHOLD

__all__ = [
    "Analysis",
    "DISTRIBUTIONS",
    "Distribution",
    "Input",
    "InputError",
    "PEAK_METHODS",
    "UNIT_PRESETS",
    "input_error",
    "item_label",
    "load_system",
    "parse_input",
    "read_input",
    "read_load_csv",
]

PEAK_METHODS: tuple[str, ...] = ("spectrum", "exact", "newmark")
"""Peak methods of ``[analysis] methods`` (those of ``System.peak_response``, in the order the
command line prints them)."""

LOAD_KINDS: tuple[str, ...] = ("rectangular", "half_sine", "triangular", "sampled")

UNIT_PRESETS: dict[str, dict[str, str]] = {
    "SI": {"length": "m", "force": "N", "mass": "kg", "EI": "N·m²", "rhoA": "kg/m"},
    "imperial": {
        "length": "in",
        "force": "lb",
        "mass": "lb·s²/in",
        "EI": "lb·in²",
        "rhoA": "lb·s²/in²",
    },
}
"""Unit labels of ``[beam] units = "SI"`` or ``"imperial"`` (any other string is taken as the
length unit; the numbers are never converted — units only label the output)."""


class InputError(ValueError):
    """A bad input file: ``str(err)`` is ``"<file>: <key>: <what>"``."""

    def __init__(self, file: str | Path, key: str, what: str) -> None:
        self.file = str(file)
        self.key = key
        self.what = what
        super().__init__(f"{self.file}: {key}: {what}")


def item_label(r: int, name: str = "") -> str:
    """Item r (0-based) as the command line names it: counted from 1 in file order, with its
    name: ``"item 2 (pump)"``, or ``"item 2"``."""
    return f"item {r + 1} ({name})" if name else f"item {r + 1}"


def relabel(text: str, item_names: Sequence[str]) -> str:
    """A core message in the command line's terms: every ``equipment[r]`` (the Python API's
    0-based index) becomes :func:`item_label` of r."""
    for r in range(len(item_names) - 1, -1, -1):  # equipment[10] before equipment[1]
        text = text.replace(f"equipment[{r}]", item_label(r, item_names[r]))
    return text


# The TOML key each parameter of the core comes from (the rest: "equipment").
_CORE_KEYS: dict[str, str] = {
    "EI": "beam.EI",
    "rhoA": "beam.rhoA",
    "L": "beam.L",
    "supports": "beam.supports",
    "K": "beam",
    "beam_damping_ratio": "beam.damping_ratio",
    "n_modes": "analysis.n_modes",
    "tuning_threshold": "analysis.tuning_threshold",
    "dt": "analysis.dt",
    "t_end": "analysis.t_end",
    "load.x": "load.x",
    "x_p": "load.x",
}
# Parameters of one item (InvalidArgumentError.item set) and the item's TOML key for them.
_ITEM_KEYS: dict[str, str] = {"gamma": "mass_ratio", "g": "x", "pairs": ""}


def input_error(
    path: str | Path,
    exc: Exception,
    item_names: Sequence[str] = (),
    keys: dict[str, str] | None = None,
    default: str = "equipment",
) -> InputError:
    """An error of the core as an :class:`InputError` under the TOML key its parameter came
    from: ``keys`` (the parameters of the constructor just called) first, then the
    system-wide parameters, then the item the error names (``equipment[k].<field>``, k from
    1); ``default`` otherwise. When the key names the parameter the text is
    ``"must be <requirement>, got <value>"``, else the whole message; items are named as
    :func:`item_label` does."""
    from ._errors import InvalidArgumentError

    if not isinstance(exc, InvalidArgumentError):
        return InputError(path, default, relabel(str(exc), item_names))
    name = exc.parameter.split("[", 1)[0]
    # the caller's own parameters: each key names its parameter
    key: str | None = (keys or {}).get(name)
    from_caller = key is not None
    if key is None:
        # a system-wide parameter keeps its key also where the error names the item that
        # needs it (n_modes too few for the mode an item is tuned to)
        key = _CORE_KEYS.get(exc.parameter, _CORE_KEYS.get(name))
    if key is None and exc.item is not None:
        field = (
            exc.parameter.split("].", 1)[1] if "]." in exc.parameter else _ITEM_KEYS.get(name, name)
        )
        key = f"equipment[{exc.item + 1}]" + (f".{field}" if field else "")
    if key is None:
        return InputError(path, default, relabel(str(exc), item_names))
    named = (
        from_caller
        or key.rsplit(".", 1)[-1] in (name, _ITEM_KEYS.get(name))
        or key == _CORE_KEYS.get(name)
    )
    what = f"must be {exc.requirement}, got {exc.shown}" if named else str(exc)
    return InputError(path, key, relabel(what, item_names))


DISTRIBUTIONS: dict[str, tuple[str, ...]] = {
    "uniform": ("low", "high"),
    "normal": ("mean", "std"),
    "lognormal": ("median", "sigma"),
    "truncnormal": ("mean", "std", "low", "high"),
    "triangular": ("low", "mode", "high"),
}
"""The distributions of ``[vary]`` and their parameters (docs/toml.md)."""


@dataclass(frozen=True)
class Distribution:
    """One ``[vary]`` entry: ``dist`` (a key of ``DISTRIBUTIONS``) and its parameters, in the
    file's units."""

    dist: str
    params: dict[str, float]

    def problem(self) -> str:
        """What is wrong with the parameters, or ""."""
        p = self.params
        if self.dist in ("uniform", "truncnormal", "triangular") and not p["low"] < p["high"]:
            return f"low must be < high, got low = {p['low']:.6g}, high = {p['high']:.6g}"
        if self.dist in ("normal", "truncnormal") and not p["std"] > 0:
            return f"std must be positive, got {p['std']:.6g}"
        if self.dist == "lognormal" and not (p["median"] > 0 and p["sigma"] > 0):
            return (
                f"median and sigma must be positive, got median = {p['median']:.6g}, "
                f"sigma = {p['sigma']:.6g}"
            )
        if self.dist == "triangular" and not p["low"] <= p["mode"] <= p["high"]:
            return f"mode must be in [low, high], got {p['mode']:.6g}"
        return ""

    def scaled(self, factor: float) -> Distribution:
        """The distribution of factor × X (e.g. Hz → rad/s): every location and spread
        parameter times ``factor`` (a lognormal's sigma is a shape: kept)."""
        return Distribution(
            self.dist, {k: v if k == "sigma" else v * factor for k, v in self.params.items()}
        )

    def frozen(self) -> Any:
        """The ``scipy.stats`` frozen distribution (``rvs(size=, random_state=)``)."""
        try:
            from scipy import stats
        except ImportError:
            raise ImportError(
                "[vary] distributions need scipy: python -m pip install 'beamequip[cluster]'"
            ) from None
        p = self.params
        if self.dist == "uniform":
            return stats.uniform(p["low"], p["high"] - p["low"])
        if self.dist == "normal":
            return stats.norm(p["mean"], p["std"])
        if self.dist == "lognormal":
            return stats.lognorm(p["sigma"], scale=p["median"])
        if self.dist == "truncnormal":
            a, b = ((p[k] - p["mean"]) / p["std"] for k in ("low", "high"))
            return stats.truncnorm(a, b, loc=p["mean"], scale=p["std"])
        c = (p["mode"] - p["low"]) / (p["high"] - p["low"])
        return stats.triang(c, loc=p["low"], scale=p["high"] - p["low"])

    def __str__(self) -> str:
        args = ", ".join(f"{k} = {v:.6g}" for k, v in self.params.items())
        return f"{self.dist}({args})"


@dataclass(frozen=True)
class Analysis:
    """The ``[analysis]`` table: how the system is analysed.

    Attributes
    ----------
    n_modes : int or None
        Beam modes retained; None (the default): the automatic choice of
        ``System(n_modes=None, load=...)`` from the items and the load (``required_n_modes``).
    dt : float
        Newmark step and sampling interval of exact histories and peaks [s] (default 1e-4).
    t_end : float or None
        End of the time window [s]; None: ``System.default_t_end(load)`` (the window that
        contains the beat maximum of a tuned pair).
    methods : tuple of str
        Peak methods reported by ``beamequip peak`` and computed by ``beamequip sweep``:
        any of "spectrum" (the estimate of §4), "exact", "newmark" (default spectrum, exact).
    tuning_threshold : float
        τ of the tuned-pair rule |α| <= τ γ^{1/2} (§3.1), default the core's 3.
    """

    n_modes: int | None = None
    dt: float = 1e-4
    t_end: float | None = None
    methods: tuple[str, ...] = ("spectrum", "exact")
    tuning_threshold: float = DEFAULT_TUNING_THRESHOLD

    def window(self, system: Any, load: Any) -> float:
        """t_end, or the system's default window for this load when t_end is None [s]."""
        return float(system.default_t_end(load)) if self.t_end is None else float(self.t_end)


@dataclass(frozen=True)
class Input:
    """Everything an input file describes.

    ``system``, ``load`` (core objects), ``analysis``; ``title`` (top-level ``title``, else
    the file's stem), ``units`` (the unit labels: ``length``, ``force``, ``mass``, ``EI``,
    ``rhoA``), ``item_names`` (``[[equipment]] name``, default "item k"), ``path``.
    """

    system: Any
    load: Any
    analysis: Analysis
    title: str
    units: dict[str, str]
    item_names: tuple[str, ...]
    path: Path
    raw: dict[str, Any] = field(repr=False, default_factory=dict)
    vary: dict[str, Distribution] = field(default_factory=dict)
    """The ``[vary]`` table (``beamequip montecarlo``): parameter → distribution."""


# ----------------------------------------------------------------------------- reading
def _toml_module() -> Any:
    if sys.version_info >= (3, 11):
        import tomllib

        return tomllib
    try:
        import tomli
    except ImportError:  # pragma: no cover - only on Python 3.10 without tomli
        raise ImportError(
            "reading TOML on Python 3.10 needs the 'tomli' package: python -m pip install tomli"
        ) from None
    return tomli  # pragma: no cover


def load_system(path: str | Path) -> tuple[Any, Any, Analysis]:
    """Read a TOML input file: ``(System, ImpactLoad, Analysis)``.

    Raises
    ------
    InputError
        The file cannot be read, is not valid TOML, or a key is missing, unknown, of the
        wrong type or has a bad value. The message names the file and the key.
    """
    inp = read_input(path)
    return inp.system, inp.load, inp.analysis


def read_input(path: str | Path) -> Input:
    """Read a TOML input file with its labels (see :class:`Input`)."""
    p = Path(path)
    tomllib = _toml_module()
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise InputError(p, "file", f"cannot read: {exc.strerror or exc}") from None
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise InputError(p, "file", f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(p, "TOML syntax", str(exc)) from None
    return parse_input(data, p)


def parse_input(
    data: dict[str, Any], path: str | Path = "<input>", base_dir: str | Path | None = None
) -> Input:
    """Build an :class:`Input` from already-parsed TOML data (``path`` names it in errors;
    ``base_dir`` resolves ``load.csv``, default the file's directory)."""
    p = Path(path)
    base = Path(base_dir) if base_dir is not None else p.parent
    return _Parser(p, base).parse(data)


# ----------------------------------------------------------------------------- parser
_TOP_KEYS = ("title", "beam", "structure", "equipment", "load", "analysis", "vary")
_BEAM_KEYS = ("EI", "rhoA", "L", "supports", "units", "damping_ratio")
_STRUCTURE_KINDS = ("beam", "modal")
_MODAL_KEYS = ("kind", "file", "units", "damping_ratio")
_PHYSICAL_KEYS = ("name", "mass", "stiffness", "frequency", "damping", "damping_ratio", "x")
_TUNED_KEYS = ("name", "mode", "mass_ratio", "x", "detuning", "damping_ratio")
_LOAD_KEYS = {
    "rectangular": ("kind", "amplitude", "duration", "x"),
    "triangular": ("kind", "amplitude", "duration", "x"),
    "half_sine": ("kind", "amplitude", "duration", "x", "n_segments"),
    "sampled": ("kind", "x", "csv", "t", "p", "scale"),
}
_ANALYSIS_KEYS = ("n_modes", "dt", "t_end", "methods", "tuning_threshold")


def _type_name(v: Any) -> str:
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, int):
        return "an integer"
    if isinstance(v, float):
        return "a number"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list):
        return "an array"
    if isinstance(v, dict):
        return "a table"
    return type(v).__name__


def _show(v: Any) -> str:
    if isinstance(v, str):
        return repr(v)
    if isinstance(v, (list, dict)):
        return _type_name(v)
    return str(v).lower() if isinstance(v, bool) else f"{v!r}"


class _Parser:
    def __init__(self, path: Path, base: Path) -> None:
        self.path = path
        self.base = base
        self.names: list[str] = []  # the item names read so far
        self.where = "beam"  # the table of the structure: [beam] or [structure]

    # -- helpers
    def fail(self, key: str, what: str) -> InputError:
        return InputError(self.path, key, what)

    def check_keys(
        self, table: dict[str, Any], allowed: Iterable[str], where: str, context: str = ""
    ) -> None:
        allowed = tuple(allowed)
        for k in table:
            if k not in allowed:
                key = f"{where}.{k}" if where else k
                hint = difflib.get_close_matches(k, allowed, n=1, cutoff=0.6)
                msg = f"unknown key{context}"
                if hint:
                    msg += f" (did you mean '{hint[0]}'?)"
                else:
                    msg += f" (allowed: {', '.join(allowed)})"
                raise self.fail(key, msg)

    def table(
        self, data: dict[str, Any], name: str, required: bool = True
    ) -> dict[str, Any] | None:
        if name not in data:
            if required:
                raise self.fail(name, f"missing table [{name}]")
            return None
        v = data[name]
        if not isinstance(v, dict):
            raise self.fail(name, f"must be a table [{name}], got {_type_name(v)}")
        return v

    def number(
        self,
        t: dict[str, Any],
        key: str,
        where: str,
        default: Any = ...,
        check: Callable[[float], bool] | None = None,
        requirement: str = "",
    ) -> Any:
        full = f"{where}.{key}"
        if key not in t:
            if default is ...:
                raise self.fail(full, "missing (required)")
            return default
        v = t[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.fail(full, f"must be a number, got {_type_name(v)} {_show(v)}")
        v = float(v)
        if not math.isfinite(v):
            raise self.fail(full, f"must be finite, got {v:g}")
        if check is not None and not check(v):
            raise self.fail(full, f"must be {requirement}, got {v:.6g}")
        return v

    def integer(
        self, t: dict[str, Any], key: str, where: str, default: Any = ..., minimum: int = 1
    ) -> Any:
        full = f"{where}.{key}"
        if key not in t:
            if default is ...:
                raise self.fail(full, "missing (required)")
            return default
        v = t[key]
        if isinstance(v, bool) or not isinstance(v, int):
            if isinstance(v, float) and v.is_integer():
                v = int(v)
            else:
                raise self.fail(full, f"must be an integer, got {_type_name(v)} {_show(v)}")
        if v < minimum:
            raise self.fail(full, f"must be >= {minimum}, got {v}")
        return v

    def string(
        self,
        t: dict[str, Any],
        key: str,
        where: str,
        default: Any = ...,
        choices: Sequence[str] | None = None,
    ) -> Any:
        full = f"{where}.{key}" if where else key
        if key not in t:
            if default is ...:
                raise self.fail(full, "missing (required)")
            return default
        v = t[key]
        if not isinstance(v, str):
            raise self.fail(full, f"must be a string, got {_type_name(v)} {_show(v)}")
        if choices is not None and v not in choices:
            hint = difflib.get_close_matches(v, choices, n=1, cutoff=0.6)
            extra = f" (did you mean '{hint[0]}'?)" if hint else ""
            raise self.fail(
                full, f"must be one of {', '.join(repr(c) for c in choices)}; got {v!r}{extra}"
            )
        return v

    def core(
        self, keys: dict[str, str], default_key: str, fn: Callable[..., Any], *args: Any, **kw: Any
    ) -> Any:
        """Call a core constructor; its error names its parameter (InvalidArgumentError):
        report it under the TOML key that parameter came from."""
        try:
            return fn(*args, **kw)
        except ValueError as exc:
            raise input_error(self.path, exc, self.names, keys, default_key) from None

    # -- sections
    def parse(self, data: dict[str, Any]) -> Input:
        import beamequip as be

        self.check_keys(data, _TOP_KEYS, "", " at the top level")
        title = self.string(data, "title", "", default=self.path.stem)
        beam, zb, units = self.structure(data, be)

        analysis = self.analysis(self.table(data, "analysis", required=False) or {})

        eq = data.get("equipment", [])
        if isinstance(eq, dict):
            eq = [eq]  # a single [equipment] table is accepted as one item
        if not isinstance(eq, list) or not all(isinstance(e, dict) for e in eq):
            raise self.fail(
                "equipment", "must be an array of tables [[equipment]], got " + _type_name(eq)
            )
        items = []
        names = self.names
        for k, e in enumerate(eq, start=1):
            item, name = self.equipment(e, f"equipment[{k}]", beam, be)
            items.append(item)
            names.append(name)

        load_t = self.table(data, "load")
        assert load_t is not None
        load = self.load(load_t, beam, be)

        system = self.core(
            {"beam_damping_ratio": f"{self.where}.damping_ratio"},
            "equipment",
            be.System,
            beam,
            items,
            analysis.n_modes,
            zb,
            load=load,
        )
        if analysis.t_end is not None and analysis.t_end < analysis.dt:
            raise self.fail(
                "analysis.t_end", f"must be >= dt ({analysis.dt:.6g}), got {analysis.t_end:.6g}"
            )
        vary = self.vary(self.table(data, "vary", required=False) or {})
        return Input(system, load, analysis, title, units, tuple(names), self.path, data, vary)

    def structure(self, data: dict[str, Any], be: Any) -> tuple[Any, float, dict[str, str]]:
        """The primary structure: ``[beam]`` (a beam), or ``[structure]`` with ``kind`` "beam"
        (the same keys) or "modal" (modal data from a CSV or NPZ file); its uniform damping
        ratio and the unit labels."""
        if "beam" in data and "structure" in data:
            raise self.fail("structure", "give [beam] or [structure], not both")
        where = "structure" if "structure" in data else "beam"
        self.where = where
        t = self.table(data, where)
        assert t is not None
        kind = self.string(t, "kind", where, default="beam", choices=_STRUCTURE_KINDS)
        if where == "beam" and "kind" in t:
            raise self.fail("beam.kind", "unknown key (kind belongs to a [structure] table)")
        zb = self.number(
            t,
            "damping_ratio",
            where,
            default=0.0,
            check=lambda v: 0 <= v < 1,
            requirement="in [0, 1)",
        )
        units = _units(self.string(t, "units", where, default=""))
        if kind == "modal":
            self.check_keys(t, _MODAL_KEYS, where, " for kind = 'modal'")
            return self.modal(t, where, be), zb, units
        allowed = _BEAM_KEYS + (("kind",) if where == "structure" else ())
        self.check_keys(t, allowed, where)
        positive = (lambda v: v > 0), "positive"
        EI = self.number(t, "EI", where, check=positive[0], requirement=positive[1])
        rhoA = self.number(t, "rhoA", where, check=positive[0], requirement=positive[1])
        L = self.number(t, "L", where, check=positive[0], requirement=positive[1])
        supports = self.string(t, "supports", where, default="pinned-pinned", choices=be.SUPPORTS)
        keys = {k: f"{where}.{k}" for k in ("EI", "rhoA", "L", "supports")}
        return self.core(keys, where, be.Beam, EI, rhoA, L, supports), zb, units

    def modal(self, t: dict[str, Any], where: str, be: Any) -> Any:
        """A ModalStructure from ``file`` (CSV or NPZ, relative to the input file)."""
        from .modal_data import read_modal_data

        name = self.string(t, "file", where)
        path = (self.base / name) if not Path(name).is_absolute() else Path(name)
        key = f"{where}.file"
        try:
            w, points, zeta = read_modal_data(path)
        except OSError as exc:
            raise self.fail(key, f"cannot read {name}: {exc.strerror or exc}") from None
        except ValueError as exc:
            raise self.fail(key, f"{name}: {exc}") from None
        try:
            return be.ModalStructure(w, points, zeta)
        except ValueError as exc:
            raise self.fail(key, f"{name}: {exc}") from None

    def point(self, t: dict[str, Any], where: str, structure: Any) -> Any:
        """``x`` of an item or of the load: a coordinate in [0, L] along a beam, the name of
        one of the points of a modal structure."""
        if not hasattr(structure, "L"):
            names = list(structure.points)
            x = self.string(t, "x", where, choices=names)
            return x
        L = structure.L
        return self.number(
            t, "x", where, check=lambda v: 0 <= v <= L, requirement=f"in [0, L] = [0, {L:.6g}]"
        )

    def equipment(self, e: dict[str, Any], where: str, beam: Any, be: Any) -> tuple[Any, str]:
        name = self.string(e, "name", where, default="")
        tuned = "mode" in e or "mass_ratio" in e
        x = self.point(e, where, beam)
        keys = {
            n: f"{where}.{n}"
            for n in (
                "mass",
                "stiffness",
                "damping",
                "x",
                "mode",
                "mass_ratio",
                "detuning",
                "damping_ratio",
            )
        }
        if tuned:
            self.check_keys(e, _TUNED_KEYS, where, " for an item given by mode and mass_ratio")
            mode = self.integer(e, "mode", where)
            if mode > 10_000:
                raise self.fail(f"{where}.mode", f"must be <= 10000, got {mode}")
            gamma = self.number(
                e, "mass_ratio", where, check=lambda v: v > 0, requirement="positive"
            )
            alpha = self.number(
                e,
                "detuning",
                where,
                default=0.0,
                check=lambda v: abs(v) < 2,
                requirement="in (-2, 2)",
            )
            xi = self.number(
                e,
                "damping_ratio",
                where,
                default=0.0,
                check=lambda v: v >= 0,
                requirement="non-negative",
            )
            item = self.core(keys, where, be.Equipment.tuned, beam, mode, gamma, x, alpha, xi)
        else:
            self.check_keys(e, _PHYSICAL_KEYS, where)
            mass = self.number(e, "mass", where, check=lambda v: v > 0, requirement="positive")
            if "stiffness" in e and "frequency" in e:
                raise self.fail(f"{where}.frequency", "give stiffness or frequency, not both")
            if "stiffness" in e:
                k = self.number(
                    e, "stiffness", where, check=lambda v: v > 0, requirement="positive"
                )
            elif "frequency" in e:
                f = self.number(
                    e,
                    "frequency",
                    where,
                    check=lambda v: v > 0,
                    requirement="positive (natural frequency in Hz)",
                )
                k = None
            else:
                raise self.fail(
                    f"{where}.stiffness",
                    "missing: give stiffness, or frequency [Hz] "
                    "(or mode and mass_ratio for an item tuned to a beam mode)",
                )
            if "damping" in e and "damping_ratio" in e:
                raise self.fail(f"{where}.damping_ratio", "give damping or damping_ratio, not both")
            if k is None:  # by frequency [Hz]: the core's k = m (2 pi f)^2
                k = self.core(
                    keys, where, be.Equipment.from_frequency, mass=mass, frequency=f, x=x
                ).stiffness
            if "damping_ratio" in e:
                xi = self.number(
                    e, "damping_ratio", where, check=lambda v: v >= 0, requirement="non-negative"
                )
                item = self.core(
                    keys,
                    where,
                    be.Equipment.from_frequency,
                    mass=mass,
                    omega=math.sqrt(k / mass),
                    damping_ratio=xi,
                    x=x,
                )
            else:
                c = self.number(
                    e,
                    "damping",
                    where,
                    default=0.0,
                    check=lambda v: v >= 0,
                    requirement="non-negative",
                )
                item = self.core(keys, where, be.Equipment, mass, k, c, x)
        return item, name

    def load(self, t: dict[str, Any], structure: Any, be: Any) -> Any:
        kind = self.string(t, "kind", "load", choices=LOAD_KINDS)
        self.check_keys(t, _LOAD_KEYS[kind], "load", f" for kind = '{kind}'")
        x = self.point(t, "load", structure)
        keys = {
            "amplitude": "load.amplitude",
            "duration": "load.duration",
            "x": "load.x",
            "n_segments": "load.n_segments",
            "t": "load.t",
            "p": "load.p",
        }
        if kind != "sampled":
            A = self.number(t, "amplitude", "load")
            td = self.number(t, "duration", "load", check=lambda v: v > 0, requirement="positive")
            if kind == "half_sine":
                n = self.integer(t, "n_segments", "load", default=256)
                return self.core(keys, "load", be.ImpactLoad.half_sine, A, td, x, n)
            fn = be.ImpactLoad.rectangular if kind == "rectangular" else be.ImpactLoad.triangular
            return self.core(keys, "load", fn, A, td, x)
        scale = self.number(t, "scale", "load", default=1.0)
        has_csv, has_t, has_p = "csv" in t, "t" in t, "p" in t
        if has_csv and (has_t or has_p):
            raise self.fail("load.csv", "give csv or inline t and p, not both")
        if has_csv:
            name = self.string(t, "csv", "load")
            csv_path = (self.base / name) if not Path(name).is_absolute() else Path(name)
            try:
                times, values = read_load_csv(csv_path)
            except (OSError, ValueError) as exc:
                what = (
                    f"cannot read {name}: {exc.strerror or exc}"
                    if isinstance(exc, OSError)
                    else f"{name}: {exc}"
                )
                raise self.fail("load.csv", what) from None
            key = "load.csv"
        else:
            if not has_t:
                raise self.fail(
                    "load.t",
                    'missing: a sampled load needs csv = "file.csv" or '
                    "inline arrays t = [...] and p = [...]",
                )
            if not has_p:
                raise self.fail("load.p", "missing (the force values for load.t)")
            times = self.array(t, "t", "load")
            values = self.array(t, "p", "load")
            key = ""
        values = [scale * v for v in values]
        if key:
            return self.core({}, key, be.ImpactLoad.sampled, times, values, x)
        return self.core(keys, "load", be.ImpactLoad.sampled, times, values, x)

    def array(self, t: dict[str, Any], key: str, where: str) -> list[float]:
        v = t[key]
        full = f"{where}.{key}"
        if not isinstance(v, list):
            raise self.fail(full, f"must be an array of numbers, got {_type_name(v)} {_show(v)}")
        out = []
        for i, a in enumerate(v):
            if isinstance(a, bool) or not isinstance(a, (int, float)):
                raise self.fail(f"{full}[{i}]", f"must be a number, got {_type_name(a)} {_show(a)}")
            out.append(float(a))
        return out

    def vary(self, t: dict[str, Any]) -> dict[str, Distribution]:
        """``[vary]``: each key a parameter of ``beamequip.monte_carlo``, each value an inline
        table ``{ dist = "...", <its parameters> }`` (``DISTRIBUTIONS``)."""
        from ._core import VARIATION_PARAMETERS

        self.check_keys(t, VARIATION_PARAMETERS, "vary")
        out: dict[str, Distribution] = {}
        for name, spec in t.items():
            where = f"vary.{name}"
            if not isinstance(spec, dict):
                raise self.fail(
                    where,
                    'must be a table { dist = "uniform", low = ..., high = ... }, got '
                    + _type_name(spec),
                )
            dist = self.string(spec, "dist", where, choices=tuple(DISTRIBUTIONS))
            keys = DISTRIBUTIONS[dist]
            self.check_keys(spec, ("dist",) + keys, where, f" for dist = '{dist}'")
            params = {k: self.number(spec, k, where) for k in keys}
            bad = Distribution(dist, params).problem()
            if bad:
                raise self.fail(where, bad)
            out[name] = Distribution(dist, params)
        return out

    def analysis(self, t: dict[str, Any]) -> Analysis:
        self.check_keys(t, _ANALYSIS_KEYS, "analysis")
        d = Analysis()
        n_modes = self.integer(t, "n_modes", "analysis", default=d.n_modes)
        if n_modes is not None and n_modes > 2000:
            raise self.fail("analysis.n_modes", f"must be <= 2000, got {n_modes}")
        dt = self.number(
            t, "dt", "analysis", default=d.dt, check=lambda v: v > 0, requirement="positive"
        )
        t_end = self.number(
            t, "t_end", "analysis", default=None, check=lambda v: v > 0, requirement="positive"
        )
        tau = self.number(
            t,
            "tuning_threshold",
            "analysis",
            default=d.tuning_threshold,
            check=lambda v: v > 0,
            requirement="positive",
        )
        methods: tuple[str, ...] = d.methods
        if "methods" in t:
            m = t["methods"]
            if isinstance(m, str):
                m = [m]
            if not isinstance(m, list) or not m:
                raise self.fail(
                    "analysis.methods",
                    'must be a non-empty array of strings, e.g. ["spectrum", "exact"]',
                )
            for i, name in enumerate(m):
                if not isinstance(name, str) or name not in PEAK_METHODS:
                    raise self.fail(
                        f"analysis.methods[{i}]",
                        f"must be one of {', '.join(repr(c) for c in PEAK_METHODS)}; "
                        f"got {_show(name)}",
                    )
            methods = tuple(dict.fromkeys(m))
        return Analysis(n_modes, dt, t_end, methods, tau)


def _units(label: str) -> dict[str, str]:
    if label in UNIT_PRESETS:
        return dict(UNIT_PRESETS[label], label=label)
    if label:
        return {
            "length": label,
            "force": "force",
            "mass": "mass",
            "EI": "force·length²",
            "rhoA": "mass/length",
            "label": label,
        }
    return {
        "length": "length",
        "force": "force",
        "mass": "mass",
        "EI": "force·length²",
        "rhoA": "mass/length",
        "label": "",
    }


def read_load_csv(path: str | Path) -> tuple[list[float], list[float]]:
    """Two columns t [s], p [force] from a CSV file.

    Separators: comma, semicolon, tab or spaces. Blank lines and lines starting with ``#`` are
    skipped; the first remaining line may be a header (e.g. ``t,p``). Times must be strictly
    increasing and >= 0.

    Raises
    ------
    OSError
        The file cannot be read.
    ValueError
        ``"line <n>: <what>"`` for the first bad line.
    """
    text = Path(path).read_text(encoding="utf-8-sig")
    times: list[float] = []
    values: list[float] = []
    first = True
    for n, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        for sep in (",", ";", "\t"):
            if sep in s:
                cols = [c.strip() for c in s.split(sep)]
                break
        else:
            cols = s.split()
        try:
            nums = [float(c) for c in cols]
        except ValueError:
            if first:  # a header line
                first = False
                if len(cols) != 2:
                    raise ValueError(f"line {n}: expected 2 columns t,p, got {len(cols)}") from None
                continue
            raise ValueError(f"line {n}: not a number in {s!r}") from None
        first = False
        if len(nums) != 2:
            raise ValueError(f"line {n}: expected 2 columns t,p, got {len(nums)}")
        tv, pv = nums
        if not (math.isfinite(tv) and math.isfinite(pv)):
            raise ValueError(f"line {n}: values must be finite, got {s!r}")
        if not times and tv < 0:
            raise ValueError(f"line {n}: t must be >= 0, got {tv:.6g}")
        if times and tv <= times[-1]:
            raise ValueError(
                f"line {n}: t must be strictly increasing, got {tv:.6g} after {times[-1]:.6g}"
            )
        times.append(tv)
        values.append(pv)
    if len(times) < 2:
        raise ValueError(f"needs at least 2 rows of t,p, got {len(times)}")
    return times, values
