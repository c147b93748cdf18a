"""Monte Carlo over uncertain items and loads (beamequip.monte_carlo) on this machine: each
sample's peak is that of its own system, the same seed gives the same numbers whatever the
chunks and threads, the exceedance and quantiles of a case whose distribution is known by
quadrature, Ctrl-C within 1 s, clear errors. The cluster runs are in test_cluster.py."""

from __future__ import annotations

import math
import os
import pickle
import signal
import threading
import time
from typing import Any

import numpy as np
import pytest

pytest.importorskip("beamequip._core")
st = pytest.importorskip("scipy.stats")

import beamequip  # noqa: E402
from beamequip import paper  # noqa: E402
from beamequip._montecarlo import WILSON_Z, wilson_interval  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")

W1 = float(paper.beam().frequencies(1)[0])
L = paper.L


def _base() -> tuple[Any, Any]:
    return paper.system(n_modes=10), paper.load()


# one parameter varied (the item's frequency over a few per cent), for the checks of the others
ONE_VARIED: dict[str, Any] = {"frequency": st.uniform(145.0, 5.0)}


def _every_parameter() -> dict[str, Any]:
    """A distribution for each of the seven parameters, around the paper's system."""
    s, ld = _base()
    e = s.equipment[0]
    return {
        "frequency": st.uniform(0.92 * e.frequency, 0.16 * e.frequency),
        "damping_ratio": st.lognorm(0.4, scale=0.002),
        "mass": st.truncnorm(-2, 2, loc=e.mass, scale=0.1 * e.mass),
        "position": st.uniform(0.2 * L, 0.1 * L),
        "load_amplitude": st.norm(1.0, 0.2),
        "load_duration": st.uniform(0.04, 0.02),
        "load_position": st.uniform(0.7 * L, 0.1 * L),
    }


# ----------------------------------------------------------------------- each sample
@pytest.mark.parametrize("method", ["envelope", "exact", "spectrum"])
def test_every_peak_is_the_peak_response_of_its_own_system(method: str) -> None:
    s, ld = _base()
    r = beamequip.monte_carlo(s, ld, 6, vary=_every_parameter(), methods=(method,), seed=5)
    assert r.complete and r.n == 6 and list(r.index) == list(range(6))
    base = s.equipment[0]
    for k in range(6):
        v = {name: float(col[k]) for name, col in r.samples.items()}
        # the sample's system, built here from the documented rule: the item by
        # Equipment.from_frequency, the rectangular pulse with the sampled amplitude/duration
        item = beamequip.Equipment.from_frequency(
            mass=v["mass"], omega=v["frequency"], damping_ratio=v["damping_ratio"], x=v["position"]
        )
        sample = beamequip.System(s.beam, [item], s.n_modes)
        times = np.asarray(ld.times) * (v["load_duration"] / ld.duration)
        load = beamequip.ImpactLoad.sampled(
            times, np.asarray(ld.values) * v["load_amplitude"], v["load_position"]
        )
        direct = float(sample.peak_response(load, method=method)[0])
        assert r.peaks[method][k] == direct, (k, r.peaks[method][k], direct)  # bit for bit
        # and the result hands out that very system
        s2, l2 = r.configuration(k)
        np.testing.assert_array_equal(s2.K, sample.K)
        np.testing.assert_array_equal(np.asarray(l2.times), times)
    assert base.x == s.equipment[0].x  # the base system is not touched


def test_unvaried_item_keeps_its_own_values() -> None:
    """Only the load varies: the item is the base item, bit for bit."""
    s, ld = _base()
    r = beamequip.monte_carlo(
        s, ld, 4, vary={"load_amplitude": [1.0, 2.0, -1.0, 0.5]}, methods=("exact",)
    )
    single = float(s.peak_response(ld, method="exact")[0])
    # linear in the amplitude: the peaks are single × |A| to round-off of the scaled solution
    np.testing.assert_allclose(r.peaks["exact"], single * np.array([1, 2, 1, 0.5]), rtol=1e-12)
    s2, _ = r.configuration(1)
    assert s2.equipment[0].stiffness == s.equipment[0].stiffness


def test_given_arrays_are_the_samples() -> None:
    s, ld = _base()
    x = np.array([25.0, 28.0, 31.0])
    r = beamequip.monte_carlo(s, ld, 3, vary={"position": x, "frequency": st.norm(W1, 1.0)})
    np.testing.assert_array_equal(r.samples["position"], x)
    assert set(r.samples) == {"frequency", "position"}


# ---------------------------------------------------------------------- reproducible
def _run(**kw: Any) -> Any:
    s, ld = _base()
    d: dict[str, Any] = dict(vary=_every_parameter(), methods=("envelope", "spectrum"), seed=11)
    d.update(kw)
    return beamequip.monte_carlo(s, ld, 23, **d)


def test_same_seed_same_numbers_whatever_the_chunks_and_threads() -> None:
    ref = _run(chunk_size=23, threads=1)
    for kw in (dict(chunk_size=1), dict(chunk_size=7, threads=2), dict(threads=2)):
        r = _run(**kw)
        for name in ref.samples:
            np.testing.assert_array_equal(r.samples[name], ref.samples[name])
        for m in ref.peaks:
            np.testing.assert_array_equal(r.peaks[m], ref.peaks[m])
    other = _run(seed=12)
    assert not np.array_equal(other.samples["frequency"], ref.samples["frequency"])


def test_a_parameters_samples_do_not_depend_on_the_others() -> None:
    s, ld = _base()
    f = st.uniform(0.95 * W1, 0.1 * W1)
    one = beamequip.monte_carlo(s, ld, 3000, vary={"frequency": f}, seed=2)
    two = beamequip.monte_carlo(s, ld, 3000, vary={"frequency": f, "mass": st.uniform(0.02, 0.01)})
    three = beamequip.monte_carlo(
        s, ld, 3000, vary={"mass": st.uniform(0.02, 0.01), "frequency": f}, seed=2
    )
    np.testing.assert_array_equal(one.samples["frequency"], three.samples["frequency"])
    assert not np.array_equal(one.samples["frequency"], two.samples["frequency"])  # seed 0


# ------------------------------------------------------------ a known distribution
def test_exceedance_and_quantiles_of_a_uniform_band_across_the_tuning_peak() -> None:
    """ω ~ U(0.9 ω₀, 1.1 ω₀) across the tuned item's peak: the distribution of the peak is
    P(peak > u) = |{ω: g(ω) > u}| / (0.2 ω₀), integrated on a fine deterministic grid of g,
    each point one direct peak_response. The grid's 4001 points resolve the measure to about
    1/4000, far inside the Monte Carlo intervals of n = 4000 samples (± ~0.01)."""
    s, ld = _base()
    e = s.equipment[0]
    w0 = e.frequency
    lo_w, width = 0.9 * w0, 0.2 * w0
    grid_w = lo_w + width * (np.arange(4001) + 0.5) / 4001  # midpoints: the measure
    g = np.empty_like(grid_w)
    for k, w in enumerate(grid_w):
        item = beamequip.Equipment.from_frequency(
            mass=e.mass, omega=float(w), damping_ratio=e.damping_ratio, x=e.x
        )
        g[k] = beamequip.System(s.beam, [item], s.n_modes).peak_response(ld, method="envelope")[0]
    n = 4000
    r = beamequip.monte_carlo(s, ld, n, vary={"frequency": st.uniform(lo_w, width)}, seed=7)

    def true_exceedance(u: float) -> float:
        return float(np.mean(g > u))

    for q in (0.1, 0.5, 0.9, 0.99):
        level = float(np.quantile(g, q))
        p, (lo, hi) = r.exceedance(level)
        assert lo <= true_exceedance(level) <= hi, (q, p, lo, hi)
        # the sample q-quantile: the true CDF there lies within the binomial interval of q
        est = r.quantile(q)
        qlo, qhi = wilson_interval(q * n, n)
        assert qlo <= 1.0 - true_exceedance(est) <= qhi, (q, est)
    # the interval is the Wilson score interval
    p, (lo, hi) = r.exceedance(float(np.median(g)))
    k = p * n
    centre = (k + WILSON_Z**2 / 2) / (n + WILSON_Z**2)
    assert lo < centre < hi and math.isclose(centre - lo, hi - centre, rel_tol=1e-9)


def test_wilson_interval_known_values() -> None:
    # 0 of 10: (0, z²/(n + z²)); 5 of 10: symmetric about 1/2 (textbook values 0.2366, 0.7634)
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and math.isclose(hi, WILSON_Z**2 / (10 + WILSON_Z**2))
    lo, hi = wilson_interval(5, 10)
    assert math.isclose(lo, 0.23659309, rel_tol=1e-6) and math.isclose(hi, 0.76340691, rel_tol=1e-6)


def test_quantile_and_exceedance_of_arrays() -> None:
    r = _run()
    qs = r.quantile([0.1, 0.9])
    assert qs.shape == (2,) and qs[0] <= qs[1]
    p, (lo, hi) = r.exceedance(np.array([0.0, 1.0]))
    np.testing.assert_array_equal(p, [1.0, 0.0])
    assert np.all(lo <= p) and np.all(p <= hi)
    assert r.quantile(0.5, method="spectrum") == np.quantile(r.peaks["spectrum"], 0.5)


# ---------------------------------------------------------------------- interruption
def _interrupt_after(
    seconds: float, started: threading.Event | None = None
) -> tuple[threading.Thread, list[float]]:
    """SIGINT to this process (Ctrl-C) `seconds` after `started` is set (after the call
    without one); the time it was sent."""
    sent: list[float] = []

    def fire() -> None:
        if started is not None:
            # the run reports its first finished samples within a second on any machine;
            # 120 s only keeps a broken progress report from hanging the test
            assert started.wait(120), "the run never reported a finished sample"
        time.sleep(seconds)
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    t = threading.Thread(target=fire, daemon=True)
    t.start()
    return t, sent


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery to the own process")
def test_ctrl_c_stops_a_long_local_run_within_a_second(progress_event: Any) -> None:
    s, ld = _base()
    # 40 000 exact peaks take ~30 s on two threads: Ctrl-C 0.2 s after the first finished
    t, sent = _interrupt_after(0.2, progress_event(1))
    with pytest.raises(beamequip.MonteCarloInterrupted) as info:
        beamequip.monte_carlo(
            s,
            ld,
            40_000,
            vary={"frequency": st.uniform(0.9 * W1, 0.2 * W1)},
            methods=("exact",),
            threads=2,
        )
    stopped = time.perf_counter()
    t.join()
    assert stopped - sent[0] < 1.0, stopped - sent[0]
    r = info.value.result
    assert not r.complete and 0 < r.n < 40_000 and r.requested == 40_000
    assert np.all(np.isfinite(r.peaks["exact"]))
    assert "samples completed" in str(info.value)
    # the completed samples are the samples of a full run, with their own peaks
    k = int(r.index[-1])
    sk, lk = r.configuration(k)
    assert r.peaks["exact"][-1] == sk.peak_response(lk, method="exact")[0]
    full = beamequip.monte_carlo(
        s, ld, 40_000, vary={"frequency": st.uniform(0.9 * W1, 0.2 * W1)}, methods=("spectrum",)
    )
    np.testing.assert_array_equal(full.samples["frequency"][r.index], r.samples["frequency"])


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery to the own process")
def test_ctrl_c_stops_a_threaded_sweep_within_a_second() -> None:
    s, ld = _base()
    t, sent = _interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        beamequip.sweep(
            s, ld, detuning=np.linspace(-0.3, 0.3, 20_000), methods=("exact",), threads=2
        )
    stopped = time.perf_counter()
    t.join()
    assert stopped - sent[0] < 1.0, stopped - sent[0]


# ------------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    "kw, name, shown",
    [
        (dict(vary={"stiffness": st.norm(1, 1)}), "vary", "'stiffness'"),
        (dict(vary={"frequency": "uniform"}), r"vary\['frequency'\]", "str"),
        (dict(vary={"frequency": 150.0}), r"vary\['frequency'\]", "float"),
        (dict(vary={"frequency": [150.0, 151.0]}), r"vary\['frequency'\]", "shape (2,)"),
        (dict(vary={"mass": st.norm(0.02, 0.05)}), r"mass\[\d+\]", "-"),
        (dict(vary={"damping_ratio": st.norm(0.0, 0.01)}), r"damping_ratio\[\d+\]", "-"),
        (dict(vary={"position": st.uniform(100, 40)}), r"position\[\d+\]", "1"),
        (dict(vary={"load_duration": [0.05, 0.05, 0.0, 0.05, 0.05]}), r"load_duration\[2\]", "0"),
        (dict(vary={}), "vary", "{}"),  # nothing varied: it failed in NumPy after the run
        (dict(vary=ONE_VARIED, samples=0), "samples", "0"),
        (dict(vary=ONE_VARIED, samples=2.5), "samples", "2.5"),
        (dict(vary=ONE_VARIED, seed=-1), "seed", "-1"),
        (dict(vary=ONE_VARIED, item=1), "item", "1"),
        (dict(vary=ONE_VARIED, methods=("foo",)), "methods", "'foo'"),
        (dict(vary=ONE_VARIED, chunk_size=0), "chunk_size", "0"),
        (dict(vary=ONE_VARIED, threads=0), "threads", "0"),
        (dict(vary=ONE_VARIED, dt=0.0, methods=("exact",)), "dt", "0"),
        (dict(vary=[("frequency", 1.0)]), "vary", "[("),
    ],
)
def test_bad_input_is_named(kw: dict[str, Any], name: str, shown: str) -> None:
    s, ld = _base()
    d: dict[str, Any] = dict(samples=5)
    d.update(kw)
    with pytest.raises(ValueError, match=rf"^{name} must be") as info:
        beamequip.monte_carlo(s, ld, d.pop("samples"), **d)
    assert shown in str(info.value), str(info.value)


def test_a_system_or_load_of_another_type_is_a_type_error() -> None:
    """None failed in pybind11's check_variations with its whole signature; sweep's with an
    AttributeError naming nothing (test_errors.py::test_sweep_of_another_type_is_a_type_error)."""
    s, ld = _base()
    with pytest.raises(TypeError, match=r"^system must be a System, got NoneType$"):
        beamequip.monte_carlo(None, ld, 5, vary=ONE_VARIED)
    with pytest.raises(TypeError, match=r"^load must be an ImpactLoad, got System$"):
        beamequip.monte_carlo(s, s, 5, vary=ONE_VARIED)


def test_negative_mass_names_the_first_bad_sample() -> None:
    s, ld = _base()
    masses = np.full(10, 0.03)
    masses[[4, 7]] = -0.01
    with pytest.raises(beamequip.InvalidArgumentError) as info:
        beamequip.monte_carlo(s, ld, 10, vary={"mass": masses})
    assert info.value.parameter == "mass[4]" and info.value.value == -0.01


def test_amplitude_of_a_zero_load_cannot_vary() -> None:
    s, _ = _base()
    zero = beamequip.ImpactLoad.sampled([0.0, 0.1], [0.0, 0.0], 90.0)
    with pytest.raises(ValueError, match="load_amplitude"):
        beamequip.monte_carlo(s, zero, 3, vary={"load_amplitude": st.norm(1, 0.1)})


# ------------------------------------------------------------------------ the rest
def test_model_objects_pickle_bit_for_bit() -> None:
    s, ld = _base()
    for obj in (s, ld, s.beam, s.equipment[0]):
        back = pickle.loads(pickle.dumps(obj))
        assert repr(back) == repr(obj)
    s2 = pickle.loads(pickle.dumps(s))
    np.testing.assert_array_equal(s2.K, s.K)
    np.testing.assert_array_equal(s2.C, s.C)
    l2 = pickle.loads(pickle.dumps(ld))
    np.testing.assert_array_equal(l2.times, ld.times)
    assert l2.kind == ld.kind


def test_advice_of_the_samples_is_warned_once_with_a_count() -> None:
    s, ld = _base()
    # masses up to gamma ~ 0.3: beyond the validated mass ratio for the spectrum estimate
    m = s.equipment[0].mass
    with pytest.warns(beamequip.AccuracyWarning) as rec:
        r = beamequip.monte_carlo(
            s, ld, 50, vary={"mass": st.uniform(m, 30 * m)}, methods=("spectrum",)
        )
    texts = [str(w.message) for w in rec]
    assert r.advised > 1
    assert any(f"{r.advised} of 50 samples drew accuracy advice" in t for t in texts)
    assert len(texts) <= beamequip._core.BATCH_ADVICE_KEPT + 1


def test_figure(tmp_path: Any) -> None:
    pytest.importorskip("matplotlib")
    from beamequip import plot

    r = _run()
    fig = plot.monte_carlo(r, units="in/lb", levels=[float(r.quantile(0.9))])
    assert len(fig.axes) == 2
    assert fig.axes[1].get_yscale() == "log"
    out = plot.save(fig, tmp_path / "mc.png")
    assert out.stat().st_size > 10_000


def test_a_local_run_needs_neither_dask_nor_pandas() -> None:
    import subprocess
    import sys

    code = (
        "import sys, beamequip, numpy as np\n"
        "from beamequip import paper\n"
        "r = beamequip.monte_carlo(paper.system(), paper.load(), 20,"
        " vary={'load_amplitude': np.linspace(1, 2, 20)})\n"
        "assert r.n == 20\n"
        "print(sorted(m for m in ('dask', 'distributed', 'pandas', 'pyarrow') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out
