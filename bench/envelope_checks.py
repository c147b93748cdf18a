#!/usr/bin/env python
"""Checks of the envelope estimate on seeded random realistic systems
(``beamequip.random_systems``), the numbers docs/performance.md quotes:

    python bench/envelope_checks.py errors --seeds 1001-1010     # ~10 s
    python bench/envelope_checks.py margin --seeds 100-119       # ~10 s
    python bench/envelope_checks.py records --seeds 500-519 --out A.npy [--against B.npy]
    python bench/envelope_checks.py critical --seeds 1-50     # ~15 s
    python bench/envelope_checks.py damping                   # ~10 s
    python bench/envelope_checks.py supports --seeds 1-10     # ~30 s
    python bench/envelope_checks.py limits                    # ~10 s
    python bench/envelope_checks.py exact --seeds 0           # ~2 min
    python bench/envelope_checks.py identical --seeds 10-100  # ~10 s

``errors``: estimate/exact − 1 of the envelope estimate of every item, and bound/exact
(``compare_estimates``, 60 systems a seed).

``margin``: what kFirstOrderMargin covers. Each pole of the first-order model
(``pole_model(system, load.x)``) against the same pole refined to its exact root
(``refine=True``): the ratio exact/first-order of |residue| where the exact w|R| is at least
1e-3 of the item's largest, by kind of pole; and the pole–item pairs the margin would leave
out (first-order w|R| times 8 below 1 % of the item's largest) while the exact one is above
0.3 % of it, with the envelope's error on those items. Only beam modes' poles count there:
the poles of item modes are refined whatever their first-order bound.

``records``: the estimate, bound and time of every ``peak_estimate(method="envelope")`` record
of those systems and of the paper's system at γ = 0.001, 0.01, 0.1 over 21 detunings, saved to
``--out`` (.npy); with ``--against`` an earlier file, the largest relative difference of each
column. Run before and after a change that should not move the estimates (a speed-up).

``critical``: as ``errors``, on ``near_critical_systems(60, seed)`` (items damped near
critically), with the count of systems that took the exact model (``fallback``).

``supports``: as ``errors``, on the same draws on the other support cases
(``realistic_systems(60, seed, supports=OTHER_SUPPORTS)``: clamped, clamped–pinned and cantilever
beams, one drawn for each system), by support case, for §4 and the envelope.

``limits``: two limits of docs/derivation.md Part IV §5, by example: a tuned pair whose damping
is within a relative 1e-8 of the pair's exceptional point (its two poles coalesce), and items
within a few 1e-6 L of a support (cases a search outside the random sets found; both now take
the exact model, the ``modes`` column). The envelope estimate against the exact peak and against
Newmark (dt 1e-6 s, in physical coordinates: near a clamped end the modal exact solution loses
its digits).

``exact``: the core's ``method="exact"`` (complex modes, polished) against the twin's (an
exponential of the physical state matrix), the relative difference of every item's peak
against its own, on the systems of ``tests/python/test_weak_coupling.py`` and more of the same
kind: the four found near-support systems, ``near_support_systems(30, seed)`` on the clamped
beams and on the pinned one, for each seed, and ``realistic_systems(20, seed)`` (dt of
``reference_dt``, t_end at most 1 s as in the test: the twin's exponential is the slow one).
The largest and the median difference of each set. It uses the public API only, so it also
runs with an older package installed.

``identical``: m identical items at one point (the paper's item, γ = 0.01, ξ = 0.001, at L/4,
tuned to mode 1; m from the seed range's ends and the tens between, or 200 with --seeds 200),
whose relative modes share one root: wall time of the default envelope call, of
``modes="exact"`` and of ``method="exact"`` (dt 1e-4), one call each, and the envelope's largest
error against the exact peak.

``damping``: the first-order closed form (``response(method="closed_form")``) and §4
(``method="spectrum"``) against the exact peak, for items of growing damping ratio on the
paper's beam (20 modes, the rectangular pulse of the benchmarks): three tuned items and a
detuned one. What the damping advisory W8 (``VALIDATED_DAMPING``) rests on.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

import beamequip as core
import beamequip.reference as twin
from beamequip import _core, paper
from beamequip.random_systems import (
    compare_estimates,
    exact_peaks,
    found_near_support_systems,
    near_critical_systems,
    near_support_systems,
    realistic_systems,
    reference_dt,
)

COUNT = 60  # systems a seed
FIRST_ORDER_MARGIN = 8.0  # kFirstOrderMargin (constants.hpp), the margin under test
TOLERANCE = 0.01  # the envelope's default tolerance


def _seeds(text: str) -> list[int]:
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def errors(seeds: list[int]) -> None:
    rows = [r for s in seeds for r in compare_estimates(COUNT, s)]
    err = np.array([r["envelope_error"] for r in rows])
    ratio = np.array([r["bound_ratio"] for r in rows])
    print(f"{len(rows)} items of {COUNT * len(seeds)} systems (seeds {seeds[0]}-{seeds[-1]})")
    print(
        f"envelope error: min {err.min():+.3%}, median {np.median(err):+.2e}, max {err.max():+.3%}"
    )
    print(f"|error| > 5 %: {(abs(err) > 0.05).sum()}, > 10 %: {(abs(err) > 0.10).sum()}")
    print(f"bound/exact: min {ratio.min():.4f}; below 1: {(ratio < 1.0).sum()}")


OTHER_SUPPORTS = ("clamped-clamped", "clamped-pinned", "clamped-free")


def supports(seeds: list[int]) -> None:
    rows = [r for s in seeds for r in compare_estimates(COUNT, s, supports=OTHER_SUPPORTS)]
    print(f"{len(rows)} items of {COUNT * len(seeds)} systems (seeds {seeds[0]}-{seeds[-1]})")
    print(
        "| supports | items | envelope: min / median / max | beyond ±1 % / ±5 % "
        "| bound/exact, min | §4: min / max | §4 beyond ±10 % | §4 refused |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for name in OTHER_SUPPORTS:
        sel = [r for r in rows if r["supports"] == name]
        e = np.array([r["envelope_error"] for r in sel])
        b = np.array([r["bound_ratio"] for r in sel])
        sp = np.array([r["spectrum_error"] for r in sel])
        ok = sp[~np.isnan(sp)]
        print(
            f"| {name} | {e.size} | {e.min():+.3%} / {np.median(e):+.1e} / {e.max():+.3%} "
            f"| {(abs(e) > 0.01).sum()} / {(abs(e) > 0.05).sum()} | {b.min():.4f} "
            f"| {ok.min():+.1%} / {ok.max():+.1%} | {(abs(ok) > 0.10).sum()} "
            f"| {int(np.isnan(sp).sum())} |"
        )


def limits(_seeds: list[int]) -> None:
    import warnings

    def row(name: str, system: Any, load: Any) -> None:
        with warnings.catch_warnings():  # the advice is not what this shows
            warnings.simplefilter("ignore", _core.AccuracyWarning)
            est = system.peak_estimate(load, method="envelope")
            ex = system.peak_response(load, method="exact", dt=1e-5)
            nm = system.peak_response(load, method="newmark", dt=1e-6)
        for r, e in enumerate(est):
            print(
                f"| {name} | {r} | {e.estimate:.4e} | {ex[r]:.4e} | {nm[r]:.4e} "
                f"| {e.estimate / nm[r] - 1:+.2%} | {e.modes} |"
            )

    print("| case | item | envelope | exact | Newmark | envelope/Newmark − 1 | modes |")
    print("|---|---|---|---|---|---|---|")
    b = _core.Beam(1.728e10, 0.3729, 120.0)
    load = _core.ImpactLoad.rectangular(1.0, 0.05, 90.0)
    zeta_ep = 0.09972759200621464  # the pair's exceptional point, to 16 digits
    for d in (0.0, 1e-10, 3e-10, 1e-9, 1e-8):
        item = _core.Equipment.tuned(b, 1, 0.01, 30.0, -0.009246360375151773, zeta_ep * (1 + d))
        row(
            f"tuned pair, ζ at (1 + {d:g}) × its exceptional point's",
            _core.System(b, [item], 20),
            load,
        )
    for case in found_near_support_systems():
        row(case.description, case.system, case.load)

    # what the two rules rest on (docs/derivation.md Part IV §5): the exact pole model beside the
    # refined one, which pole_model(refine=True) gives without either rule
    print()
    print("| tuned pair, ζ at (1 + d) × its exceptional point's | d | pair's distance / \\|s\\| |")
    print("|---|---|---|")
    for d in (0.0, 1e-10, 3e-10, 1e-9, 1e-8):
        item = _core.Equipment.tuned(b, 1, 0.01, 30.0, -0.009246360375151773, zeta_ep * (1 + d))
        p = np.asarray(_core.pole_model(_core.System(b, [item], 20), 90.0, modes="exact").poles)
        w1 = float(b.frequencies(1)[0])
        pa, pb = p[np.argsort(np.abs(np.abs(p) - w1))[:2]]
        print(f"| | {d:g} | {abs(pa - pb) / abs(pa):.2e} |")
    print()
    print(
        "| near-support case | beam modes' poles within 1e-7 of their uncoupled pole: distance "
        "/ \\|s\\| where the refined residue is off by more than 1e-3 of the item's largest "
        "(failed), and where not (held) | the worst pole: mode, distance, refined root's error, "
        "Re s refined / exact, residue error refined / first order |"
    )
    print("|---|---|---|")
    for case in found_near_support_systems():
        s, m = case.system, case.system.n_equipment
        xp = case.load.x
        first = _core.pole_model(s, xp)
        refined = _core.pole_model(s, xp, refine=True)
        exact = _core.pole_model(s, xp, modes="exact")
        Pe, Re = np.asarray(exact.poles), np.asarray(exact.residues)
        W, Z = np.asarray(s.structure.frequencies(s.n_modes)), np.asarray(s.damping_ratios)
        failed, held, worst = [], [], None
        for j, st in enumerate(refined.states):
            if st < m or refined.weights[j] != 2.0:
                continue
            sj = complex(refined.poles[j])
            s0 = W[st - m] * complex(-Z[st - m], np.sqrt(1.0 - Z[st - m] ** 2))
            dist = abs(sj - s0) / abs(sj)
            k = int(np.argmin(np.abs(Pe - sj)))
            scale = np.abs(Re).max(axis=1)
            err = float(np.max(np.abs(np.asarray(refined.residues)[:, j] - Re[:, k]) / scale))
            if dist < 1e-7:
                (failed if err > 1e-3 else held).append(dist)
            if worst is None or err > worst[0]:
                jf = int(np.argmin(np.abs(np.asarray(first.poles) - sj)))
                err1 = float(np.max(np.abs(np.asarray(first.residues)[:, jf] - Re[:, k]) / scale))
                worst = (
                    err,
                    st - m + 1,
                    dist,
                    abs(sj - Pe[k]) / abs(sj),
                    sj.real,
                    Pe[k].real,
                    err1,
                )
        span = f"{min(failed):.1e} … {max(failed):.1e}" if failed else "none"
        top = f"{max(held):.1e}" if held else "none"
        e, mode, dist, root, re1, re2, e1 = worst
        print(
            f"| {case.description} | failed {span}; held up to {top} | mode {mode}, {dist:.1e}, "
            f"{root:.1e}, {re1:.2e} / {re2:.2e}, {e:.1e} / {e1:.1e} |"
        )


def critical(seeds: list[int]) -> None:
    import warnings

    err, ratio, exact_model = [], [], 0
    for seed in seeds:
        for case in near_critical_systems(COUNT, seed):
            with warnings.catch_warnings():  # n = 3 and 10 truncate on purpose (W4)
                warnings.simplefilter("ignore", _core.AccuracyWarning)
                ex = exact_peaks(case)
                est = case.system.peak_estimate(case.load, method="envelope")
            exact_model += est[0].modes == "exact"
            err += [e.estimate / x - 1.0 for e, x in zip(est, ex, strict=True)]
            ratio += [e.bound / x for e, x in zip(est, ex, strict=True)]
    e, b = np.array(err), np.array(ratio)
    print(f"{e.size} items of {COUNT * len(seeds)} systems (seeds {seeds[0]}-{seeds[-1]})")
    print(f"envelope error: min {e.min():+.3%}, median {np.median(e):+.2e}, max {e.max():+.3%}")
    print(f"|error| > 1 %: {(abs(e) > 0.01).sum()}, > 5 %: {(abs(e) > 0.05).sum()}")
    print(f"bound/exact: min {b.min():.4f}; below 1: {(b < 1.0).sum()}")
    print(f"systems through the exact model: {exact_model}")


def damping(_seeds: list[int]) -> None:
    import warnings

    b = _core.Beam(1.728e10, 0.3729, 120.0)
    w1 = float(b.frequencies(1)[0])
    load = _core.ImpactLoad.rectangular(1.0, 0.05, 90.0)
    items = {
        "tuned to mode 1, gamma 0.01": lambda z: _core.Equipment.tuned(b, 1, 0.01, 30.0, 0.0, z),
        "tuned to mode 1, gamma 0.001": lambda z: _core.Equipment.tuned(b, 1, 0.001, 30.0, 0.0, z),
        "tuned to mode 2, gamma 0.001": lambda z: _core.Equipment.tuned(b, 2, 0.001, 30.0, 0.0, z),
        "detuned, 2.5 Omega_1": lambda z: _core.Equipment(
            0.4, 0.4 * (2.5 * w1) ** 2, 2 * z * 0.4 * 2.5 * w1, 40.0
        ),
    }
    ratios = (0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5)
    print("closed form / §4 against the exact peak, by the item's damping ratio")
    print("| item | " + " | ".join(f"{z:g}" for z in ratios) + " |")
    print("|---|" + "---|" * len(ratios))
    for name, item in items.items():
        cells = []
        for z in ratios:
            s = _core.System(b, [item(z)], 20)
            t = np.linspace(0.0, s.default_t_end(load), 20001)
            with warnings.catch_warnings():  # the advice is what this measures, not news
                warnings.simplefilter("ignore", _core.AccuracyWarning)
                ex = np.abs(s.response(load, t, method="exact").equipment_displacement[:, 0])
                cf = np.abs(s.response(load, t, method="closed_form").equipment_displacement[:, 0])
                sp = s.peak_response(load, method="spectrum")[0]
            cells.append(f"{cf.max() / ex.max() - 1:+.1%} / {sp / ex.max() - 1:+.1%}")
        print(f"| {name} | " + " | ".join(cells) + " |")


def margin(seeds: list[int]) -> None:
    kinds: dict[str, list[float]] = {}
    left_out: list[tuple[Any, int]] = []  # (case, item) with at least one such pair
    shares: list[float] = []  # the exact term / the item's largest, of those pairs
    accepted = pairs = risky = 0
    for seed in seeds:
        for case in realistic_systems(COUNT, seed):
            try:
                first = _core.pole_model(case.system, case.load.x, "perturbation", 3.0, False)
                exact = _core.pole_model(case.system, case.load.x, "perturbation", 3.0, True)
            except ValueError:  # the perturbation analysis refuses the system
                continue
            accepted += 1
            w = np.asarray(exact.weights)
            for r in range(case.system.n_equipment):
                cf = w * np.abs(np.asarray(first.residues)[r])
                ce = w * np.abs(np.asarray(exact.residues)[r])
                scale = ce.max()
                before = risky
                for j in range(len(w)):
                    pairs += 1
                    if ce[j] >= 1e-3 * scale and cf[j] > 0.0:
                        kind = ("single" if first.groups[j] < 0 else "Ritz group") + (
                            " beam mode"
                            if first.states[j] >= case.system.n_equipment
                            else " item mode"
                        )
                        kinds.setdefault(kind, []).append(ce[j] / cf[j])
                    # the poles of item modes are refined whatever their first-order bound
                    beam_pole = first.states[j] >= case.system.n_equipment
                    if beam_pole and cf[j] * FIRST_ORDER_MARGIN < TOLERANCE * scale < ce[j] / 0.3:
                        risky += 1
                        shares.append(ce[j] / scale)
                if risky > before:
                    left_out.append((case, r))
    print(f"{accepted} of {COUNT * len(seeds)} systems accepted, {pairs} pole-item pairs")
    for kind, q in sorted(kinds.items()):
        print(
            f"{kind:22s} exact/first-order |residue|: {min(q):.3f} to {max(q):.4g} ({len(q)} poles)"
        )
    print(
        f"pairs the margin leaves out with the exact term above 0.3 % of the item's largest: "
        f"{risky}, on {len(left_out)} items"
        + (f" (the exact term {min(shares):.2%} to {max(shares):.2%} of it)" if shares else "")
    )
    errs = []
    for case, r in left_out:
        est = case.system.peak_response(case.load, method="envelope")[r]
        errs.append(est / exact_peaks(case)[r] - 1.0)
    if errs:
        print(f"  the envelope's error on those items: {min(errs):+.3%} to {max(errs):+.3%}")


def exact(seeds: list[int]) -> None:
    clamped = ("clamped-free", "clamped-pinned", "clamped-clamped")
    sets: list[tuple[str, Any]] = [("found near-support systems", found_near_support_systems)]
    for s in seeds:
        sets += [
            (
                f"near_support_systems(30, seed={s}), clamped",
                lambda impl, s=s: near_support_systems(30, s, impl, supports=clamped),
            ),
            (
                f"near_support_systems(30, seed={s}), pinned",
                lambda impl, s=s: near_support_systems(30, s, impl),
            ),
            (f"realistic_systems(20, seed={s})", lambda impl, s=s: realistic_systems(20, s, impl)),
        ]
    print("| set | items | core exact vs twin exact: largest / median relative difference |")
    print("|---|---|---|")
    for name, draw in sets:
        diffs = []
        for c, t in zip(draw(core), draw(twin), strict=True):
            dt = reference_dt(c.system)
            t_end = min(float(c.system.default_t_end(c.load)), 1.0)
            got = np.asarray(c.system.peak_response(c.load, method="exact", dt=dt, t_end=t_end))
            want = np.asarray(t.system.peak_response(t.load, method="exact", dt=dt, t_end=t_end))
            diffs.extend(np.abs(got - want) / want)
        d = np.asarray(diffs)
        print(f"| {name} | {d.size} | {d.max():.2g} / {np.median(d):.2g} |", flush=True)


def records(seeds: list[int], out: str, against: str | None) -> None:
    cases = [(c.system, c.load) for s in seeds for c in realistic_systems(COUNT, s)]
    cases += [
        (paper.system(1, gamma, alpha), paper.load())
        for gamma in (0.001, 0.01, 0.1)
        for alpha in np.linspace(-0.3, 0.3, 21)
    ]
    rows = [
        (e.estimate, e.bound, e.time)
        for system, load in cases
        for e in system.peak_estimate(load, method="envelope")
    ]
    table = np.array(rows)
    np.save(out, table)
    print(f"{len(rows)} records of {len(cases)} systems written to {out}")
    if against:
        old = np.load(against)
        if old.shape != table.shape:
            print(f"not comparable: {old.shape} records against {table.shape}")
            return
        rel = np.abs(table - old) / np.maximum(np.abs(old), np.finfo(float).tiny)
        for name, col in zip(("estimate", "bound", "time"), rel.T, strict=True):
            print(f"{name}: largest relative difference {col.max():.3g}")


def identical(seeds: list[int]) -> None:
    import time
    import warnings

    beam = paper.beam()
    load = paper.load()
    counts = sorted({seeds[0], seeds[-1], *[m for m in seeds if m % 10 == 0]})
    print("| items | envelope (default) | modes='exact' | method='exact' | envelope error, max |")
    print("|---|---|---|---|---|")
    for m in counts:
        item = core.Equipment.tuned(beam, 1, 0.01, paper.X_QUARTER, 0.0, 0.001)
        system = core.System(beam, [item] * m, 20)
        times = []
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the clusters' accuracy advice is not measured here
            for kw in ({"method": "envelope"}, {"method": "envelope", "modes": "exact"}):
                t0 = time.perf_counter()
                env = np.asarray(system.peak_response(load, **kw))
                times.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            ex = np.asarray(system.peak_response(load, method="exact", dt=1e-4))
            times.append(time.perf_counter() - t0)
        err = float(np.max(np.abs(env / ex - 1.0)))
        print(f"| {m} | {times[0]:.3g} s | {times[1]:.3g} s | {times[2]:.3g} s | {err:.2e} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "check",
        choices=[
            "errors",
            "margin",
            "records",
            "critical",
            "damping",
            "supports",
            "limits",
            "exact",
            "identical",
        ],
    )
    ap.add_argument("--seeds", default="1001-1010", help="a seed or a range lo-hi")
    ap.add_argument("--out", default="envelope_records.npy", help="records: the file to write")
    ap.add_argument("--against", help="records: an earlier file to compare with")
    a = ap.parse_args()
    if a.check == "records":
        records(_seeds(a.seeds), a.out, a.against)
    else:
        checks = {
            "errors": errors,
            "margin": margin,
            "critical": critical,
            "damping": damping,
            "supports": supports,
            "limits": limits,
            "exact": exact,
            "identical": identical,
        }
        checks[a.check](_seeds(a.seeds))


if __name__ == "__main__":
    main()
