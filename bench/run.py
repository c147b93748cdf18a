#!/usr/bin/env python
"""Benchmarks: the C++ core against the NumPy reference, side by side in one process.

    python bench/run.py            # full run (a few minutes on 2 cores)
    python bench/run.py --quick    # under a minute: fewer repeats, smaller reference cases
    python bench/run.py --json out.json

Each case runs the same inputs through ``beamequip`` (the core) and
``beamequip.reference``; the table gives the median wall time of each, the speed-up
(reference / core) and the cost per unit (per step, per oscillator-sample, per
configuration). Where the reference is too slow to run a case in full, it runs a smaller
instance of the same kernel and its time is scaled by the unit count (marked ``~``).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from dataclasses import asdict, dataclass, field
from typing import Any, Callable

import numpy as np

import beamequip as core
import beamequip.reference as ref
from beamequip import paper


@dataclass
class Result:
    case: str
    unit: str
    core_units: float
    core_s: float
    ref_units: float | None = None
    ref_s: float | None = None
    notes: str = ""
    extra: dict = field(default_factory=dict)

    @property
    def core_per_unit(self) -> float:
        return self.core_s / self.core_units

    @property
    def ref_per_unit(self) -> float | None:
        return None if self.ref_s is None else self.ref_s / self.ref_units

    @property
    def speedup(self) -> float | None:
        r = self.ref_per_unit
        return None if r is None else r / self.core_per_unit


def median_time(fn: Callable[[], Any], repeats: int, min_time: float = 0.0) -> float:
    """Median wall time of fn() over `repeats` runs (at least one run past min_time)."""
    times = []
    t_start = time.perf_counter()
    while len(times) < repeats or (time.perf_counter() - t_start < min_time and len(times) < 50):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def make_system(mod, m: int, n: int):
    """m items, item r tuned to beam mode r + 1 at one of its antinodes (γ = 0.001, so the
    pairs stay disjoint); item 0 is the paper's item at L/4 tuned to mode 1, γ = 0.01 (as in
    bench/cpp/bench_core.cpp)."""
    beam = mod.Beam(paper.EI, paper.RHOA, paper.L)
    items = []
    for r in range(m):
        k = r + 1
        x = paper.L / 4 if r == 0 else paper.L * (2 * (k // 3) + 1) / (2.0 * k)
        items.append(mod.Equipment.tuned(beam, k, 0.01 if r == 0 else 0.001, x, 0.0, 0.001))
    return mod.System(beam, items, n)


def bench_modes(q: bool) -> list[Result]:
    out = []
    for m, n in [(1, 20), (10, 50)]:
        rep = 5 if q else 20
        c = median_time(lambda: make_system(core, m, n).modes(), rep, 0.2)
        r = median_time(lambda: make_system(ref, m, n).modes(), rep, 0.2)
        out.append(Result(f"assembly + modes() m={m} n={n}", "config", 1, c, 1, r))
    return out


def bench_perturbation(q: bool) -> list[Result]:
    out = []
    for m, n in [(1, 20), (10, 50)]:
        sc, sr = make_system(core, m, n), make_system(ref, m, n)
        rep = 5 if q else 20
        c = median_time(lambda: sc.modes(method="perturbation"), rep, 0.2)
        r = median_time(lambda: sr.modes(method="perturbation"), rep, 0.2)
        ce = median_time(lambda: sc.modes(), rep, 0.2)
        out.append(Result(f"modes(perturbation) m={m} n={n}", "config", 1, c, 1, r,
                          notes=f"core exact modes() {fmt_time(ce)}: {ce / c:.1f}x the perturbation time",
                          extra={"core_exact_s": ce}))
    return out


def bench_newmark(q: bool) -> list[Result]:
    out = []
    for m, n, steps, ref_steps in [(1, 20, 40000, 4000 if q else 40000), (10, 50, 40000, 2000 if q else 10000)]:
        sc, sr = make_system(core, m, n), make_system(ref, m, n)
        lc, lr = paper.load(impl=core), paper.load(impl=ref)
        dt = 1e-4
        c = median_time(lambda: sc.peak_response(lc, method="newmark", dt=dt, t_end=steps * dt), 3 if q else 7)
        r = median_time(lambda: sr.peak_response(lr, method="newmark", dt=dt, t_end=ref_steps * dt), 1 if q else 3)
        out.append(Result(f"newmark peak m={m} n={n} dt=1e-4", "step", steps, c, ref_steps, r,
                          notes="" if ref_steps == steps else "~"))
    return out


def bench_exact(q: bool) -> list[Result]:
    """Exact propagator cost per step, set-up excluded: (T(s steps) − T(1 step))/(s − 1)."""
    out = []
    dt = 1e-4
    for n, s2, r2 in [(20, 40000, 4000), (200, 40000, 400)]:
        sc, sr = make_system(core, 1, n), make_system(ref, 1, n)
        lc, lr = paper.load(impl=core), paper.load(impl=ref)
        rep = 3 if q else 5
        c1 = median_time(lambda: sc.peak_response(lc, method="exact", dt=dt, t_end=dt), rep)
        c2 = median_time(lambda: sc.peak_response(lc, method="exact", dt=dt, t_end=s2 * dt), rep)
        r1t = median_time(lambda: sr.peak_response(lr, method="exact", dt=dt, t_end=dt), 1)
        r2t = median_time(lambda: sr.peak_response(lr, method="exact", dt=dt, t_end=r2 * dt), 1)
        nm = median_time(lambda: sc.peak_response(lc, method="newmark", dt=dt, t_end=s2 * dt), rep)
        out.append(Result(f"exact propagator per step m=1 n={n}", "step", s2 - 1, c2 - c1,
                          r2 - 1, r2t - r1t,
                          notes=f"set-up {fmt_time(c1)}; core Newmark {fmt_time(nm / s2)}/step",
                          extra={"core_setup_s": c1, "core_newmark_per_step_s": nm / s2}))
    return out


def bench_peaks(q: bool) -> list[Result]:
    """peak_response by "spectrum", "exact" and "newmark" for the same configuration: the
    paper's item (m = 1, n = 20), dt = 1e-4, Newmark over the benchmark's 40 000 steps and over
    System.default_t_end (the window that contains the beat maximum)."""
    sc = make_system(core, 1, 20)
    sr = make_system(ref, 1, 20)
    lc, lr = paper.load(impl=core), paper.load(impl=ref)
    rep = 5 if q else 15
    spec = median_time(lambda: sc.peak_response(lc, method="spectrum"), rep, 0.3)
    spec_r = median_time(lambda: sr.peak_response(lr, method="spectrum"), rep, 0.3)
    t_def = sc.default_t_end(lc)
    ex = median_time(lambda: sc.peak_response(lc, method="exact", dt=1e-4), rep)
    nm_def = median_time(lambda: sc.peak_response(lc, method="newmark", dt=1e-4), rep)
    nm_40k = median_time(lambda: sc.peak_response(lc, method="newmark", dt=1e-4, t_end=4.0), 3)
    return [
        Result("peak_response spectrum (m=1 n=20)", "config", 1, spec, 1, spec_r,
               notes=f"newmark/spectrum: {nm_40k / spec:.0f}x (40 000 steps), "
                     f"{nm_def / spec:.0f}x (default window {t_def:.2f} s); "
                     f"exact/spectrum: {ex / spec:.0f}x",
               extra={"exact_s": ex, "newmark_default_s": nm_def, "newmark_40k_s": nm_40k,
                      "default_t_end": t_def}),
    ]


def bench_sweep(q: bool) -> list[Result]:
    """Fig. 3 sweep (spectrum + exact) on one and two threads."""
    s = make_system(core, 1, 20)
    lc = paper.load(impl=core)
    alphas = np.linspace(-0.3, 0.3, 24 if q else 61)
    rep = 3 if q else 5
    t1 = median_time(lambda: core.sweep(s, lc, detuning=alphas, threads=1), rep)
    t2 = median_time(lambda: core.sweep(s, lc, detuning=alphas, threads=2), rep)
    return [Result(f"sweep {alphas.size} detunings, 1 thread", "config", alphas.size, t1),
            Result(f"sweep {alphas.size} detunings, 2 threads", "config", alphas.size, t2,
                   notes=f"two threads {t1 / t2:.2f}x one thread", extra={"speedup_2_threads": t1 / t2})]


def bench_spectrum(q: bool) -> list[Result]:
    ns, nw = 20000, 1000
    t = np.linspace(0.0, 2.0, ns)
    p = np.where(t <= 0.05, 1.0, 0.0)
    w = np.linspace(10.0, 3000.0, nw)
    lc, lr = core.ImpactLoad.sampled(t, p, 90.0), ref.ImpactLoad.sampled(t, p, 90.0)
    nw_ref = 20 if q else 100
    w_ref = np.linspace(10.0, 3000.0, nw_ref)
    c = median_time(lambda: core.response_spectrum(lc, w, 0.05), 3 if q else 5)
    r = median_time(lambda: ref.response_spectrum(lr, w_ref, 0.05), 1 if q else 3)
    res = [Result(f"response spectrum {nw} w x {ns} samples", "oscillator-sample", ns * nw, c,
                  ns * nw_ref, r, notes="~")]
    # The same record with noise on every sample: no knot merges, every piece sloped.
    rng = np.random.default_rng(1)
    pn = p + 0.01 * rng.standard_normal(ns)
    lcn, lrn = core.ImpactLoad.sampled(t, pn, 90.0), ref.ImpactLoad.sampled(t, pn, 90.0)
    nw_n = 100 if q else 1000
    cn = median_time(lambda: core.response_spectrum(lcn, w[:nw_n], 0.05), 1 if q else 3)
    rn = median_time(lambda: ref.response_spectrum(lrn, w_ref[:10], 0.05), 1)
    res.append(Result(f"response spectrum, noisy record, {nw_n} w x {ns}", "oscillator-sample",
                      ns * nw_n, cn, ns * 10, rn, notes="~"))
    try:
        import eqsig  # noqa: F401  (optional `bench` extra)
    except ImportError:
        res[0].notes += " (eqsig not installed)"
    else:
        res.append(bench_eqsig("same pulse", t, p, w, c, lc))
        res.append(bench_eqsig("same noisy record", t, pn, w[:nw_n], cn, lcn))
    return res


def bench_eqsig(what, t, p, w, core_s, lc) -> Result:
    """eqsig's Nigam–Jennings spectrum of the same samples (the 'reference' column is eqsig)."""
    import eqsig

    dt = t[1] - t[0]
    periods = 2 * np.pi / w
    e = median_time(lambda: eqsig.sdof.pseudo_response_spectra(p, dt, periods, xi=0.05), 1)
    sd_e = eqsig.sdof.pseudo_response_spectra(p, dt, periods, xi=0.05)[0]
    sd_c = core.response_spectrum(lc, w, 0.05).SD
    diff = float(np.max(np.abs(sd_e - sd_c) / sd_c))
    return Result(f"eqsig pseudo_response_spectra ({what}, {w.size} w)", "oscillator-sample",
                  t.size * w.size, core_s, t.size * w.size, e,
                  notes=f"ref column = eqsig; largest relative SD difference {diff:.2e}")


CASES = {
    "modes": bench_modes,
    "perturbation": bench_perturbation,
    "newmark": bench_newmark,
    "exact": bench_exact,
    "spectrum": bench_spectrum,
    "peaks": bench_peaks,
    "sweep": bench_sweep,
}


def fmt_time(s: float | None) -> str:
    if s is None:
        return "-"
    for unit, f in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if s >= f:
            return f"{s / f:.3g} {unit}"
    return f"{s / 1e-9:.3g} ns"


def main(argv: list[str] | None = None) -> int:
    import warnings

    # The m = 10, n = 50 case of issue 5 uses dt = 1e-4 for items up to mode 10, which the
    # AccuracyWarning rightly calls coarse; the benchmark measures speed, not accuracy.
    warnings.simplefilter("ignore", core.AccuracyWarning)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="finish in under a minute")
    ap.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    ap.add_argument("--only", nargs="*", choices=sorted(CASES), help="run only these cases")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    results: list[Result] = []
    for name, fn in CASES.items():
        if args.only and name not in args.only:
            continue
        results.extend(fn(args.quick))
    head = f"{'case':46} {'unit':>17} {'core median':>12} {'core/unit':>10} {'ref/unit':>10} {'speed-up':>9}"
    print(head)
    print("-" * len(head))
    for r in results:
        sp = "-" if r.speedup is None else f"{r.speedup:.1f}x"
        print(f"{r.case:46} {r.unit:>17} {fmt_time(r.core_s):>12} {fmt_time(r.core_per_unit):>10} "
              f"{fmt_time(r.ref_per_unit):>10} {sp:>9}  {r.notes}")
    info = {
        "machine": platform.machine(), "processor": platform.processor(),
        "cpus": os.cpu_count(), "python": sys.version.split()[0], "numpy": np.__version__,
        "build": core.build_info(), "quick": args.quick,
        "total_s": time.perf_counter() - t0,
    }
    print(f"\n{info['cpus']} CPUs, {info['machine']}, Python {info['python']}, NumPy {info['numpy']}, "
          f"Eigen {info['build']['eigen_version']} ({info['build']['eigen_source']}); "
          f"{info['total_s']:.1f} s")
    if args.json:
        rows = []
        for r in results:
            d = asdict(r)
            d.update(core_per_unit=r.core_per_unit, ref_per_unit=r.ref_per_unit, speedup=r.speedup)
            rows.append(d)
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"info": info, "results": rows}, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
