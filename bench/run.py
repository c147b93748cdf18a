#!/usr/bin/env python
"""Benchmarks: the C++ core against the NumPy reference and the peers, side by side in one
process.

    python bench/run.py            # full run (a few minutes on 2 cores)
    python bench/run.py --quick    # under a minute: fewer repeats, smaller reference cases
    python bench/run.py --json out.json --markdown docs/performance.md \
        --cpp-bench build/bench/cpp/beamequip_bench [--cpp-bench-native build/native/...]

Each case runs the same inputs through ``beamequip`` (the core) and a second implementation:
``beamequip.reference`` (the NumPy twin) or a peer (OpenSeesPy, eqsig, SciPy ``lfilter``;
``pip install ".[bench]"``; a missing peer is skipped with a note). The table gives the median
wall time of each, the ratio (other / core) and the cost per unit (per step, per
oscillator-sample, per configuration). Where the reference is too slow to run a case in
full, it runs a smaller instance of the same kernel and its time is scaled by the unit count
(marked ``~``). With ``--cpp-bench`` the Google Benchmark program runs in the same session
and its medians join the report; ``--markdown`` writes docs/performance.md from it all.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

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


def paired_times(
    fa: Callable[[], Any], na: int, fb: Callable[[], Any], nb: int, rounds: int
) -> tuple[float, float, float]:
    """Per-call medians of fa and fb and the median of their ratio b / a, timed in alternating
    batches (na calls of fa, then nb of fb, `rounds` times): a host whose speed drifts (a
    shared VM) slows both sides of each pair alike, so the ratio holds where the separate
    medians would not."""
    ta, tb, ratio = [], [], []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(na):
            fa()
        t1 = time.perf_counter()
        for _ in range(nb):
            fb()
        t2 = time.perf_counter()
        ta.append((t1 - t0) / na)
        tb.append((t2 - t1) / nb)
        ratio.append(tb[-1] / ta[-1])
    return statistics.median(ta), statistics.median(tb), statistics.median(ratio)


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
        out.append(
            Result(
                f"modes(perturbation) m={m} n={n}",
                "config",
                1,
                c,
                1,
                r,
                notes=f"core exact modes() {fmt_time(ce)}: {ce / c:.1f}x the perturbation time",
                extra={"core_exact_s": ce},
            )
        )
    return out


def bench_newmark(q: bool) -> list[Result]:
    out = []
    for m, n, steps, ref_steps in [
        (1, 20, 40000, 4000 if q else 40000),
        (1, 200, 40000, 400 if q else 2000),
        (10, 50, 40000, 2000 if q else 10000),
    ]:
        sc, sr = make_system(core, m, n), make_system(ref, m, n)
        lc, lr = paper.load(impl=core), paper.load(impl=ref)
        dt = 1e-4
        c = median_time(
            lambda: sc.peak_response(lc, method="newmark", dt=dt, t_end=steps * dt), 3 if q else 7
        )
        r = median_time(
            lambda: sr.peak_response(lr, method="newmark", dt=dt, t_end=ref_steps * dt),
            1 if q else 3,
        )
        out.append(
            Result(
                f"newmark peak m={m} n={n} dt=1e-4",
                "step",
                steps,
                c,
                ref_steps,
                r,
                notes="" if ref_steps == steps else "~",
            )
        )
    return out


def bench_exact(q: bool) -> list[Result]:
    """Exact propagator cost per step, set-up excluded: (T(s steps) − T(1 step))/(s − 1)."""
    out = []
    dt = 1e-4
    # n = 200: 200 000 steps, so that the stepping (~20 ms) stands out of the set-up's noise
    for n, s2, r2 in [(20, 40000, 4000), (200, 200000, 400)]:
        sc, sr = make_system(core, 1, n), make_system(ref, 1, n)
        lc, lr = paper.load(impl=core), paper.load(impl=ref)
        rep = 3 if q else 5
        c1 = median_time(lambda: sc.peak_response(lc, method="exact", dt=dt, t_end=dt), rep)
        c2 = median_time(lambda: sc.peak_response(lc, method="exact", dt=dt, t_end=s2 * dt), rep)
        r1t = median_time(lambda: sr.peak_response(lr, method="exact", dt=dt, t_end=dt), 1)
        r2t = median_time(lambda: sr.peak_response(lr, method="exact", dt=dt, t_end=r2 * dt), 1)
        nm = median_time(lambda: sc.peak_response(lc, method="newmark", dt=dt, t_end=s2 * dt), rep)
        out.append(
            Result(
                f"exact propagator per step m=1 n={n}",
                "step",
                s2 - 1,
                c2 - c1,
                r2 - 1,
                r2t - r1t,
                notes=f"set-up {fmt_time(c1)}; core Newmark {fmt_time(nm / s2)}/step",
                extra={"core_setup_s": c1, "core_newmark_per_step_s": nm / s2},
            )
        )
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
        Result(
            "peak_response spectrum (m=1 n=20)",
            "config",
            1,
            spec,
            1,
            spec_r,
            notes=f"newmark/spectrum: {nm_40k / spec:.0f}x (40 000 steps), "
            f"{nm_def / spec:.0f}x (default window {t_def:.2f} s); "
            f"exact/spectrum: {ex / spec:.0f}x",
            extra={
                "exact_s": ex,
                "newmark_default_s": nm_def,
                "newmark_40k_s": nm_40k,
                "default_t_end": t_def,
            },
        ),
    ]


def bench_envelope(q: bool) -> list[Result]:
    """The envelope estimate beside "exact" and "spectrum" from Python on the paper's system
    (m = 1, n = 20, the item's damping ratio 0.02), in one run: peak_response by each method,
    and peak_estimate(method="envelope") with its bound (every pole refined); the twin's
    envelope as the reference."""
    sc = paper.system(1, 0.01, 0.0, 0.02)
    sr = paper.system(1, 0.01, 0.0, 0.02, impl=ref)
    lc, lr = paper.load(), paper.load(impl=ref)
    rep = 5 if q else 15
    # the envelope and exact in alternating batches of about 2 ms each: their ratio is the
    # target, and it holds on a host whose speed drifts
    env, ex, ex_ratio = paired_times(
        lambda: sc.peak_response(lc, method="envelope"),
        200,
        lambda: sc.peak_response(lc, method="exact", dt=1e-4),
        4,
        rep,
    )
    env_r = median_time(lambda: sr.peak_response(lr, method="envelope"), 3 if q else 5)
    spec = median_time(lambda: sc.peak_response(lc, method="spectrum"), rep, 0.3)
    bound = median_time(lambda: sc.peak_estimate(lc, method="envelope"), rep, 0.3)
    return [
        Result(
            "peak_response envelope (paper, m=1 n=20)",
            "config",
            1,
            env,
            1,
            env_r,
            notes=f"exact/envelope: {ex_ratio:.0f}x (median of {rep} paired batches); "
            f"spectrum (with its envelope guard): {spec / env:.2f}x envelope; with the bound: "
            f"{bound / env:.1f}x envelope",
            extra={
                "exact_s": ex,
                "exact_ratio": ex_ratio,
                "spectrum_s": spec,
                "envelope_bound_s": bound,
            },
        ),
    ]


def bench_sweep(q: bool) -> list[Result]:
    """Fig. 3 sweep (spectrum + exact) on one and two threads."""
    s = make_system(core, 1, 20)
    lc = paper.load(impl=core)
    alphas = np.linspace(-0.3, 0.3, 24 if q else 61)
    rep = 3 if q else 5
    t1 = median_time(lambda: core.sweep(s, lc, detuning=alphas, threads=1), rep)
    t2 = median_time(lambda: core.sweep(s, lc, detuning=alphas, threads=2), rep)
    return [
        Result(f"sweep {alphas.size} detunings, 1 thread", "config", alphas.size, t1),
        Result(
            f"sweep {alphas.size} detunings, 2 threads",
            "config",
            alphas.size,
            t2,
            notes=f"two threads {t1 / t2:.2f}x one thread",
            extra={"speedup_2_threads": t1 / t2},
        ),
    ]


def periods_issue12() -> np.ndarray:
    """1000 periods 0.01-10 s, geometric (issue 12)."""
    return np.geomspace(0.01, 10.0, 1000)


def record_issue12(kind: str) -> tuple[np.ndarray, np.ndarray]:
    """20 000 samples at 1e-3 s: white noise, or the 0.05 s pulse with 1 % noise."""
    rng = np.random.default_rng(12)
    t = np.arange(20000) * 1e-3
    noise = rng.standard_normal(t.size)
    if kind == "white noise":
        return t, noise
    return t, np.where(t <= 0.05, 1.0, 0.0) + 0.01 * noise


def bench_spectrum(q: bool) -> list[Result]:
    """Response spectra of sampled records (xi = 5 %): the pulse of issue 5, and issue 12's
    white noise and noisy pulse against eqsig, SciPy lfilter and the NumPy reference."""
    ns, nw = 20000, 1000
    t = np.linspace(0.0, 2.0, ns)
    p = np.where(t <= 0.05, 1.0, 0.0)
    w = np.linspace(10.0, 3000.0, nw)
    lc, lr = core.ImpactLoad.sampled(t, p, 90.0), ref.ImpactLoad.sampled(t, p, 90.0)
    nw_ref = 20 if q else 100
    w_ref = np.linspace(10.0, 3000.0, nw_ref)
    c = median_time(lambda: core.response_spectrum(lc, w, 0.05), 3 if q else 5)
    r = median_time(lambda: ref.response_spectrum(lr, w_ref, 0.05), 1 if q else 3)
    res = [
        Result(
            f"response spectrum {nw} w x {ns} samples of the pulse",
            "oscillator-sample",
            ns * nw,
            c,
            ns * nw_ref,
            r,
            notes="~",
        )
    ]
    periods = periods_issue12()
    wp = 2 * np.pi / periods
    nsub = 50 if q else 200  # oscillators in the subset the slow peers run (every 1000/nsub-th)
    sub = slice(None, None, periods.size // nsub)
    for kind in ("white noise", "pulse + 1% noise"):
        tk, pk = record_issue12(kind)
        lck = core.ImpactLoad.sampled(tk, pk, 90.0)
        rep = 3 if q else 7
        # 1 and 2 threads alternate, so that both see the same share of the machine; the
        # speed-up is the median of the pairs' ratios.
        pairs = []
        for _ in range(rep):
            pairs.append(
                (
                    median_time(lambda: core.response_spectrum(lck, wp, 0.05, threads=1), 1),
                    median_time(lambda: core.response_spectrum(lck, wp, 0.05, threads=2), 1),
                )
            )
        c1 = statistics.median(a for a, _ in pairs)
        c2 = statistics.median(b for _, b in pairs)
        speedup = statistics.median(a / b for a, b in pairs)
        units = tk.size * wp.size
        res.append(
            Result(
                f"spectrum, {kind}, 1000 T x 20 000, 1 thread",
                "oscillator-sample",
                units,
                c1,
                extra={"group": kind},
            )
        )
        par = available_parallelism(kind, 3)
        res.append(
            Result(
                f"spectrum, {kind}, 2 threads",
                "oscillator-sample",
                units,
                c2,
                units,
                c1,
                notes=f"ref column = 1 thread; median of {rep} alternating "
                f"pairs {speedup:.2f}x; two single-threaded processes at once got "
                f"{par:.2f}x the work of one",
                extra={"group": kind, "speedup_2_threads": speedup, "parallelism": par},
            )
        )
        sd_core = core.response_spectrum(lck, wp, 0.05).SD
        lrk = ref.ImpactLoad.sampled(tk, pk, 90.0)
        wr = wp[:: periods.size // 5]  # 5 periods: the reference runs ~50 us per oscillator-sample
        rr = median_time(lambda: ref.response_spectrum(lrk, wr, 0.05), 1)
        res.append(
            Result(
                f"  NumPy reference, {kind}",
                "oscillator-sample",
                units,
                c1,
                tk.size * wr.size,
                rr,
                notes="~",
                extra={"group": kind},
            )
        )
        res.append(peer_eqsig(kind, tk, pk, periods, sub, c1, sd_core))
        res.append(peer_lfilter(kind, tk, pk, periods, c1, sd_core, q))
    return res


def _spectrum_once(args) -> float:
    """One single-threaded core spectrum of issue 12's record, timed (for a process pool)."""
    kind, repeats = args
    t, p = record_issue12(kind)
    load = core.ImpactLoad.sampled(t, p, 90.0)
    w = 2 * np.pi / periods_issue12()
    return median_time(lambda: core.response_spectrum(load, w, 0.05, threads=1), repeats)


def available_parallelism(kind: str, repeats: int) -> float:
    """How much of two cores this run gets: the work of two single-threaded processes running
    the same spectrum at once, over the work of one alone (2.0: two free cores; 1.0: the
    second core is busy with other developers' work). The 2-thread speed-up cannot exceed it."""
    from concurrent.futures import ProcessPoolExecutor

    one = _spectrum_once((kind, repeats))
    with ProcessPoolExecutor(2) as pool:
        both = list(pool.map(_spectrum_once, [(kind, repeats)] * 2))
    return 2.0 * one / max(both)


def peer_eqsig(kind, t, p, periods, sub, core_s, sd_core) -> Result:
    """eqsig's pseudo_response_spectra (Nigam-Jennings at the samples) on the same record,
    run on a subset of the periods (every k-th) and scaled per oscillator-sample."""
    name = f"  eqsig pseudo_response_spectra, {kind}"
    units = t.size * periods.size
    try:
        import eqsig
    except ImportError:
        return Result(
            name, "oscillator-sample", units, core_s, notes="skipped: eqsig not installed"
        )
    dt = float(t[1] - t[0])
    ps = periods[sub]
    e = median_time(lambda: eqsig.sdof.pseudo_response_spectra(p, dt, ps, xi=0.05), 1)
    sd_e = np.asarray(eqsig.sdof.pseudo_response_spectra(p, dt, ps, xi=0.05)[0])
    diff = float(np.max(np.abs(sd_e - sd_core[sub]) / sd_core[sub]))
    return Result(
        name,
        "oscillator-sample",
        units,
        core_s,
        t.size * ps.size,
        e,
        notes=f"~; ref column = eqsig; largest |SD difference| {diff:.1e}",
        extra={"peer": "eqsig"},
    )


def foh_filters(periods: np.ndarray, xi: float, dt: float) -> list[tuple[np.ndarray, np.ndarray]]:
    """(b, a) of the exact first-order-hold recurrence x_k -> x_{k+1} of the unit-mass
    oscillator for each period (scipy.signal.cont2discrete, method 'foh')."""
    from scipy.signal import cont2discrete, ss2tf

    out = []
    for T in periods:
        w = 2 * np.pi / T
        A = np.array([[0.0, 1.0], [-w * w, -2 * xi * w]])
        B = np.array([[0.0], [1.0]])
        C = np.array([[1.0, 0.0]])
        Ad, Bd, Cd, Dd, _ = cont2discrete((A, B, C, np.zeros((1, 1))), dt, method="foh")
        b, a = ss2tf(Ad, Bd, Cd, Dd)
        out.append((np.asarray(b).ravel(), np.asarray(a).ravel()))
    return out


def peer_lfilter(kind, t, p, periods, core_s, sd_core, q) -> Result:
    """SciPy lfilter on the exact first-order-hold recurrence of every oscillator, the peak
    read at the samples only (the filter coefficients are computed outside the timing)."""
    name = f"  SciPy lfilter (exact FOH recurrence), {kind}"
    units = t.size * periods.size
    try:
        from scipy.signal import lfilter
    except ImportError:
        return Result(
            name, "oscillator-sample", units, core_s, notes="skipped: SciPy not installed"
        )
    filters = foh_filters(periods, 0.05, float(t[1] - t[0]))

    def run():
        return np.array([np.abs(lfilter(b, a, p)).max() for b, a in filters])

    lf = median_time(run, 1 if q else 3)
    sd_l = run()
    # lfilter reads the samples only: the exact peaks between samples are >= its values
    low = float(np.max((sd_core - sd_l) / sd_core))
    return Result(
        name,
        "oscillator-sample",
        units,
        core_s,
        units,
        lf,
        notes=f"ref column = lfilter; its SD is up to {low:.1e} below the exact one",
        extra={"peer": "lfilter"},
    )


def bench_opensees(q: bool) -> list[Result]:
    """OpenSeesPy on the same problem: the paper's beam as 40 elastic beam-column elements
    (consistent mass), the item (gamma = 0.01, xi = 0.001, tuned to mode 1) as a node with a
    zeroLength spring-dashpot at L/4, the 0.05 s pulse at 3L/4, Newmark average acceleration,
    dt = 1e-4, 40 000 steps; the item's peak from an EnvelopeNode recorder. The pulse ends at
    t_d + dt/2: OpenSees applies the load of the step's end, so a pulse ending at t_d exactly
    loses its last step (1.3 % low). A finite-element beam, not the core's 20 modes: the
    peaks agree to the truncation of either."""
    steps, dt = (4000 if q else 40000), 1e-4
    name = f"OpenSeesPy Newmark, paper's item, {steps} steps"
    sc = make_system(core, 1, 20)
    lc = paper.load(impl=core)
    c = median_time(
        lambda: sc.peak_response(lc, method="newmark", dt=dt, t_end=steps * dt), 3 if q else 7
    )
    peak_core = float(sc.peak_response(lc, method="newmark", dt=dt, t_end=steps * dt)[0])
    try:
        import openseespy.opensees as ops
    except ImportError:
        return [Result(name, "step", steps, c, notes="skipped: openseespy not installed")]
    import tempfile

    item = sc.equipment[0]
    beam = sc.beam

    def run() -> float:
        ne = 40
        ops.wipe()
        ops.model("basic", "-ndm", 2, "-ndf", 3)
        for i in range(ne + 1):
            ops.node(i + 1, beam.L * i / ne, 0.0)
        ops.fix(1, 1, 1, 0)
        ops.fix(ne + 1, 0, 1, 0)
        ops.geomTransf("Linear", 1)
        area = 1e6  # axially rigid: only bending matters
        for i in range(ne):
            ops.element(
                "elasticBeamColumn",
                i + 1,
                i + 1,
                i + 2,
                area,
                beam.EI,
                1.0,
                1,
                "-mass",
                beam.rhoA,
                "-cMass",
            )
        at_item = ne // 4 + 1
        ops.node(ne + 2, beam.L / 4, 0.0)
        ops.fix(ne + 2, 1, 0, 1)
        ops.mass(ne + 2, 0.0, item.mass, 0.0)
        ops.uniaxialMaterial("Elastic", 1, item.stiffness, item.damping)
        ops.element("zeroLength", ne + 1, at_item, ne + 2, "-mat", 1, "-dir", 2)
        ops.timeSeries("Rectangular", 1, 0.0, 0.05 + dt / 2)
        ops.pattern("Plain", 1, 1)
        ops.load(3 * ne // 4 + 1, 0.0, 1.0, 0.0)
        with tempfile.TemporaryDirectory() as d:
            out = f"{d}/env.txt"
            ops.recorder("EnvelopeNode", "-file", out, "-node", ne + 2, "-dof", 2, "disp")
            ops.constraints("Plain")
            ops.numberer("RCM")
            ops.system("BandSPD")
            ops.test("NormDispIncr", 1e-12, 10)
            ops.algorithm("Linear", "-factorOnce")  # linear: factor K_eff once, as the core
            ops.integrator("Newmark", 0.5, 0.25)
            ops.analysis("Transient")
            ops.analyze(steps, dt)
            ops.wipe()
            return float(np.loadtxt(out)[-1])

    o = median_time(run, 1 if q else 3)
    peak_o = run()
    return [
        Result(
            name,
            "step",
            steps,
            c,
            steps,
            o,
            notes=f"ref column = OpenSeesPy; peaks: core (20 modes) {peak_core:.4e}, "
            f"OpenSees (40 elements) {peak_o:.4e} ({peak_o / peak_core - 1:+.3%})",
            extra={"peer": "opensees", "peak_core": peak_core, "peak_opensees": peak_o},
        )
    ]


CASES = {
    "modes": bench_modes,
    "perturbation": bench_perturbation,
    "newmark": bench_newmark,
    "opensees": bench_opensees,
    "exact": bench_exact,
    "spectrum": bench_spectrum,
    "peaks": bench_peaks,
    "envelope": bench_envelope,
    "sweep": bench_sweep,
}


def fmt_time(s: float | None) -> str:
    if s is None:
        return "-"
    for unit, f in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if s >= f:
            return f"{s / f:.3g} {unit}"
    return f"{s / 1e-9:.3g} ns"


def run_cpp_bench(path: str | None, repetitions: int) -> list[dict]:
    """Run the Google Benchmark program (medians of `repetitions`); [] if not given."""
    if not path:
        return []
    import subprocess

    if not os.path.exists(path):
        print(f"note: {path} not found: no C++ benchmark rows", file=sys.stderr)
        return []
    out = subprocess.run(
        [
            path,
            "--benchmark_format=json",
            f"--benchmark_repetitions={repetitions}",
            "--benchmark_report_aggregates_only=true",
        ],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    rows = json.loads(out)["benchmarks"]
    return [r for r in rows if r.get("aggregate_name") == "median"]


def cpp_row(rows: list[dict], prefix: str) -> dict | None:
    for r in rows:
        if r["run_name"].startswith(prefix):
            return r
    return None


def cpp_ns_per(rows: list[dict], prefix: str, counter: str) -> float | None:
    r = cpp_row(rows, prefix)
    return None if r is None or counter not in r else float(r[counter])


def fmt_ns(seconds: float | None) -> str:
    """A Google Benchmark per-unit counter (kIsIterationInvariantRate | kInvert: seconds)."""
    return "-" if seconds is None else fmt_time(seconds)


def machine_line(info: dict) -> str:
    b = info["build"]
    return (
        f"{info['cpus']} CPUs of `{info['cpu_model']}` ({info['machine']}), "
        f"{info['os']}, {b['compiler']} ({b['build_type']}), Eigen {b['eigen_version']} "
        f"({b['eigen_source']}), Python {info['python']}, NumPy {info['numpy']}, "
        f"peers: {info['peers']}; load average (1, 5, 15 min) {info['load']} at the start, "
        f"{info['load_end']} at the end"
    )


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def peer_versions() -> str:
    from importlib import metadata

    out = []
    for name in ("eqsig", "openseespy", "scipy"):
        try:
            out.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            out.append(f"{name} not installed")
    return ", ".join(out)


HOW = """## How the kernels work

* Newmark (`NewmarkSolver::structured`, the default): M̄ is diagonal and C̄, K̄, K_eff are each a
  diagonal plus sum_r s_r w_r w_r^T (w_r = e_r - φ(x_r)). A step is two element-wise passes over
  the N unknowns, three products with the n x m matrix φᵀ and an m x m Cholesky solve (Woodbury):
  O(mN), no allocation. The dense step (`NewmarkSolver::dense`: a dense C̄ product and two
  triangular solves) is kept as the test oracle; the two agree to 1e-12-1e-11 relative.
* Exact propagation: complex modes, O(N) per step in real arithmetic (real-output kernel
  u = Vr qr + Vi qi). Once the load has ended, modes whose whole future contribution is below
  1e-13 of the running peaks are dropped (`kModeDropTolerance`; the accumulated bound is
  tested), so decayed modes cost nothing. With an undamped beam C̄ has rank m and the complex
  modes follow from the undamped ones by Newton on a scalar secular function per mode,
  O(N²m²), verified against the completeness identities, the dense O((2N)³) eigen-solve as
  fallback; the symmetric O(N³) solve of the undamped modes (5 ms at n = 200) remains.
* Response spectrum of sampled records: each distinct sample step gets an exact 2 x 2 map per
  oscillator (a Taylor series for ωh < 1/4, where the closed form loses (ωh)⁻² of its digits);
  four oscillators advance in lockstep as Eigen arrays; a rigorous test per piece (the chord
  plus h²/8 max|x''|, and whether x' can change sign within the piece; the same for x') decides
  which pieces need the exact root search, so white noise runs at filter speed while every
  extremum between samples, and the free vibration after the record, are still found. Threads
  take groups of oscillators.
* eqsig and `lfilter` read the response at the samples only: their S_D is below the exact one
  (by up to the differences in the table, largest at the shortest periods, where a sample step
  is a sizeable part of a period).
"""


def write_markdown(
    path: str,
    results: list[Result],
    info: dict,
    cpp: list[dict],
    cpp_native: list[dict],
    cmdline: str,
) -> None:
    """docs/performance.md: the tables of this run and the targets of issue 12."""
    L = [
        "# Performance",
        "",
        f"Generated by `{cmdline}` on {info['date']}: {machine_line(info)}. "
        "Other developers share the two cores, so the ratios of one run (both sides timed "
        "side by side, medians) are what counts, not the absolute times.",
        "",
        "## `bench/run.py`: the core and the other implementation, side by side",
        "",
        "| case | unit | core / unit | other / unit | other / core |",
        "|---|---|---|---|---|",
    ]
    for r in results:
        sp = "-" if r.speedup is None else f"{r.speedup:.3g}x"
        note = f" ({r.notes})" if r.notes else ""
        L.append(
            f"| {r.case.strip()}{note} | {r.unit} | {fmt_time(r.core_per_unit)} | "
            f"{fmt_time(r.ref_per_unit)} | {sp} |"
        )
    if cpp:
        L += [
            "",
            "## Google Benchmark (`beamequip_bench`, medians of its repetitions)",
            "",
            "| kernel | real time | CPU time | counters |",
            "|---|---|---|---|",
        ]
        for r in cpp:
            ctr = ", ".join(
                f"{k} {v:.4g}"
                for k, v in r.items()
                if k in ("ns_per_step", "ns_per_oscillator_sample", "active_modes")
            )
            L.append(
                f"| {r['run_name']} | {r['real_time']:.4g} {r['time_unit']} | "
                f"{r['cpu_time']:.4g} {r['time_unit']} | {ctr} |"
            )
    L += ["", "## The targets of issue 12", "", "| target | measured | met? |", "|---|---|---|"]
    L += targets(results, cpp, cpp_native)
    L += ["", HOW]
    L += [
        "",
        "Commands: `python bench/run.py --markdown docs/performance.md --cpp-bench "
        "build/bench/cpp/beamequip_bench --cpp-bench-native build/native/bench/cpp/beamequip_bench`"
        " after `cmake -S . -B build -DBEAMEQUIP_BUILD_BENCH=ON && cmake --build build` and "
        "`cmake -S . -B build/native -DBEAMEQUIP_BUILD_BENCH=ON -DBEAMEQUIP_NATIVE=ON && "
        'cmake --build build/native`; the peers install with `pip install ".[bench]"`.',
        "",
    ]
    # the sections written by hand after KEEP_MARKER (the Monte Carlo run, the instruction
    # counts) are carried over from the file this run replaces
    kept = kept_sections(path)
    if kept:
        L += [kept]
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("\n".join(L))


KEEP_MARKER = "<!-- bench/run.py keeps everything below this line when it rewrites the file -->"


def kept_sections(path: str) -> str:
    """The marker line and all that follows it in the file at `path` ("" if none)."""
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except FileNotFoundError:
        return ""
    at = text.find(KEEP_MARKER)
    return "" if at < 0 else text[at:].rstrip("\n") + "\n"


def targets(results: list[Result], cpp: list[dict], native: list[dict]) -> list[str]:
    """One row per target of issue 12 (and the cost targets of issue 10) that this run
    measures."""
    rows = []

    def row(what: str, measured: str, ok: bool | None) -> None:
        rows.append(
            f"| {what} | {measured} | {'-' if ok is None else ('yes' if ok else '**no**')} |"
        )

    def ns(prefix, counter="ns_per_step", src=cpp):
        return cpp_ns_per(src, prefix, counter)

    s20, d20 = ns("BM_NewmarkPeak/m:1/n:20/dense:0"), ns("BM_NewmarkPeak/m:1/n:20/dense:1")
    s200, d200 = ns("BM_NewmarkPeak/m:1/n:200/dense:0"), ns("BM_NewmarkPeak/m:1/n:200/dense:1")
    if s20 and d20:
        row(
            "Newmark structured step >= 4x the dense step, m=1 n=20",
            f"{fmt_ns(s20)} vs {fmt_ns(d20)}: {d20 / s20:.1f}x",
            d20 / s20 >= 4,
        )
    if s200 and d200:
        row(
            "... >= 20x at n=200",
            f"{fmt_ns(s200)} vs {fmt_ns(d200)}: {d200 / s200:.1f}x",
            d200 / s200 >= 20,
        )
    if s20 and s200:
        row("... cost at n=200 <= 8x the cost at n=20", f"{s200 / s20:.1f}x", s200 / s20 <= 8)
    by = {r.case.strip(): r for r in results}
    for kind in ("white noise", "pulse + 1% noise"):
        one = by.get(f"spectrum, {kind}, 1000 T x 20 000, 1 thread")
        two = by.get(f"spectrum, {kind}, 2 threads")
        eq = by.get(f"eqsig pseudo_response_spectra, {kind}")
        lf = by.get(f"SciPy lfilter (exact FOH recurrence), {kind}")
        if one is None:
            continue
        c = one.core_per_unit
        if kind == "white noise":
            row(
                "spectrum <= 10 ns per oscillator-sample on white noise, 1 thread",
                fmt_time(c),
                c <= 10e-9,
            )
        if two is not None:
            sp, par = two.extra["speedup_2_threads"], two.extra["parallelism"]
            row(
                f"... 2 threads >= 1.8x one ({kind})",
                f"{sp:.2f}x (the machine gave two processes {par:.2f}x one in this run)",
                sp >= 1.8,
            )
        if eq is not None and eq.ref_per_unit is not None:
            row(f"... >= 10x eqsig ({kind})", f"{eq.speedup:.1f}x", eq.speedup >= 10)
        if lf is not None and lf.ref_per_unit is not None:
            row(
                f"... no slower than 1.5x SciPy lfilter ({kind})",
                f"core {fmt_time(c)}, lfilter {fmt_time(lf.ref_per_unit)}: "
                f"{c / lf.ref_per_unit:.2f}x lfilter",
                c <= 1.5 * lf.ref_per_unit,
            )
    early, late = (
        ns("BM_ExactStepEarlyLate/late:0/detuned:1"),
        ns("BM_ExactStepEarlyLate/late:1/detuned:1"),
    )
    if early and late:
        row(
            "exact propagation: flat cost per step over a 4 s window (50 detuned items)",
            f"{fmt_ns(early)} early, {fmt_ns(late)} late",
            late <= 1.2 * early,
        )
    g, st = (
        cpp_row(cpp, "BM_ExactSetup/n:200/general:1"),
        cpp_row(cpp, "BM_ExactSetup/n:200/general:0"),
    )
    if g and st:
        row(
            "exact set-up cheaper than the dense eigen-solve where the structure allows (n=200)",
            f"{st['real_time']:.3g} vs {g['real_time']:.3g} {g['time_unit']}",
            st["real_time"] < g["real_time"],
        )

    def seconds(prefix: str) -> float | None:
        r = cpp_row(cpp, prefix)
        if r is None:
            return None
        return r["real_time"] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[r["time_unit"]]

    sp1, en1 = seconds("BM_SpectrumEstimate/m:1/n:20"), seconds("BM_EnvelopeEstimate/m:1/n:20")
    if sp1:
        row("§4 estimate <= 1.5 us in C++, paper's system", fmt_time(sp1), sp1 <= 1.5e-6)
    if sp1 and en1:
        row(
            "... the envelope estimate within 2x of it (C++)",
            f"{fmt_time(en1)}: {en1 / sp1:.1f}x",
            en1 <= 2 * sp1,
        )
    env = by.get("peak_response envelope (paper, m=1 n=20)")
    if env is not None:
        row(
            "issue 10: envelope <= 10 us from Python, paper's system",
            fmt_time(env.core_per_unit),
            env.core_per_unit <= 10e-6,
        )
        ratio = env.extra["exact_ratio"]
        row("issue 10: ... >= 100x faster than method='exact'", f"{ratio:.0f}x", ratio >= 100)
    grid = [(m, n, seconds(f"BM_EnvelopeEstimate/m:{m}/n:{n}")) for m, n in ((1, 20), (10, 20))]
    grid += [(1, 100, seconds("BM_EnvelopeEstimate/m:1/n:100"))]
    if all(t for _, _, t in grid):
        (_, _, t1), (_, _, t10), (_, _, t100) = grid
        row(
            "issue 10: ... linear in items and modes (C++; m 1 -> 10, n 20 -> 100)",
            f"m x10: {t10 / t1:.1f}x the time, n x5: {t100 / t1:.1f}x",
            t10 / t1 <= 10 * 1.5 and t100 / t1 <= 5 * 1.5,
        )
    if native:
        for prefix, counter in (
            ("BM_NewmarkPeak/m:1/n:20/dense:0", "ns_per_step"),
            ("BM_ResponseSpectrumWhiteNoise/1", "ns_per_oscillator_sample"),
        ):
            a, b = ns(prefix, counter), ns(prefix, counter, native)
            if a and b:
                row(
                    f"BEAMEQUIP_NATIVE=ON (opt-in): {prefix}",
                    f"{fmt_ns(a)} portable, {fmt_ns(b)} native ({a / b:.2f}x)",
                    None,
                )
    return rows


def main(argv: list[str] | None = None) -> int:
    import warnings

    # The m = 10, n = 50 case of issue 5 uses dt = 1e-4 for items up to mode 10, which the
    # AccuracyWarning rightly calls coarse; the benchmark measures speed, not accuracy.
    warnings.simplefilter("ignore", core.AccuracyWarning)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="finish in under a minute")
    ap.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    ap.add_argument("--markdown", metavar="FILE", help="write the report (docs/performance.md)")
    ap.add_argument("--cpp-bench", metavar="EXE", help="the beamequip_bench program to run too")
    ap.add_argument(
        "--cpp-bench-native",
        metavar="EXE",
        help="the same program built with -DBEAMEQUIP_NATIVE=ON",
    )
    ap.add_argument("--only", nargs="*", choices=sorted(CASES), help="run only these cases")
    ap.add_argument(
        "--from-json",
        metavar="FILE",
        help="measure nothing: write --markdown from the JSON of an earlier run",
    )
    args = ap.parse_args(argv)
    if args.from_json:
        return render_from_json(args.from_json, args.markdown)
    t0 = time.perf_counter()
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    results: list[Result] = []
    for name, fn in CASES.items():
        if args.only and name not in args.only:
            continue
        results.extend(fn(args.quick))
    cpp = run_cpp_bench(args.cpp_bench, 3 if args.quick else 5)
    cpp_native = run_cpp_bench(args.cpp_bench_native, 3 if args.quick else 5)
    head = f"{'case':58} {'unit':>17} {'core median':>12} {'core/unit':>10} {'other/unit':>10} {'ratio':>9}"
    print(head)
    print("-" * len(head))
    for r in results:
        sp = "-" if r.speedup is None else f"{r.speedup:.1f}x"
        print(
            f"{r.case:58} {r.unit:>17} {fmt_time(r.core_s):>12} {fmt_time(r.core_per_unit):>10} "
            f"{fmt_time(r.ref_per_unit):>10} {sp:>9}  {r.notes}"
        )
    for r in cpp:
        print(f"C++ {r['run_name']:70} {r['real_time']:10.4g} {r['time_unit']}")
    info = {
        "machine": platform.machine(),
        "processor": platform.processor(),
        "cpu_model": cpu_model(),
        "os": platform.platform(terse=True),
        "cpus": os.cpu_count(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "peers": peer_versions(),
        "build": core.build_info(),
        "quick": args.quick,
        "load": load,
        "date": time.strftime("%Y-%m-%d"),
        "total_s": time.perf_counter() - t0,
        "load_end": " ".join(f"{x:.2f}" for x in os.getloadavg()),
        "cmdline": "python bench/run.py " + " ".join(argv if argv is not None else sys.argv[1:]),
    }
    print(f"\n{machine_line(info)}; {info['total_s']:.1f} s")
    for line in targets(results, cpp, cpp_native):
        print(line)
    if args.json:
        rows = []
        for r in results:
            d = asdict(r)
            d.update(core_per_unit=r.core_per_unit, ref_per_unit=r.ref_per_unit, speedup=r.speedup)
            rows.append(d)
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(
                {"info": info, "results": rows, "cpp": cpp, "cpp_native": cpp_native}, fh, indent=2
            )
    if args.markdown:
        write_markdown(args.markdown, results, info, cpp, cpp_native, info["cmdline"])
    return 0


def render_from_json(path: str, markdown: str | None) -> int:
    """The report of an earlier run (its --json file) as markdown, measuring nothing."""
    if not markdown:
        raise SystemExit("--from-json needs --markdown FILE")
    with open(path, encoding="utf-8") as fh:
        data = json.load(fh)
    fields = {f for f in Result.__dataclass_fields__}
    results = [Result(**{k: v for k, v in row.items() if k in fields}) for row in data["results"]]
    info = data["info"]
    info.setdefault("load_end", "-")
    cmd = info.get("cmdline", "python bench/run.py --json " + path)
    write_markdown(markdown, results, info, data.get("cpp", []), data.get("cpp_native", []), cmd)
    return 0


if __name__ == "__main__":
    sys.exit(main())
