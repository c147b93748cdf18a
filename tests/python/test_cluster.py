"""beamequip.monte_carlo and beamequip.sweep on a Dask cluster: a LocalCluster of 2 worker
processes on this machine. The same numbers as a local run, bit for bit; an error of a chunk
reaches the caller; Ctrl-C cancels the pending tasks and keeps the finished chunks; the
results as a DataFrame and a Parquet file (the extra beamequip[cluster]).

CI installs the extra and runs these (with CI=true a missing extra fails instead of skipping).
"""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

pytest.importorskip("beamequip._core")
if os.environ.get("CI") == "true":  # CI installs the extra: these must run there
    import distributed  # noqa: F401
    import pandas  # noqa: F401
    import scipy.stats as st
else:
    pytest.importorskip("distributed")
    pytest.importorskip("pandas")
    st = pytest.importorskip("scipy.stats")

import beamequip  # noqa: E402
from beamequip import paper  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")

W1 = float(paper.beam().frequencies(1)[0])


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    from distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as c,
    ):
        yield c


def _vary() -> dict[str, Any]:
    return {
        "frequency": st.uniform(0.9 * W1, 0.2 * W1),
        "damping_ratio": st.lognorm(0.5, scale=0.002),
        "load_duration": st.uniform(0.04, 0.02),
    }


def test_same_seed_same_numbers_on_the_cluster(client: Any) -> None:
    s, ld = paper.system(n_modes=10), paper.load()
    kw: dict[str, Any] = dict(vary=_vary(), methods=("envelope", "exact"), seed=4)
    here = beamequip.monte_carlo(s, ld, 30, chunk_size=30, threads=1, **kw)
    for chunk_size in (None, 1, 7):
        there = beamequip.monte_carlo(s, ld, 30, client=client, chunk_size=chunk_size, **kw)
        assert there.complete and there.n == 30
        for m in here.peaks:
            np.testing.assert_array_equal(there.peaks[m], here.peaks[m])
        for p in here.samples:
            np.testing.assert_array_equal(there.samples[p], here.samples[p])


def test_sweep_on_the_cluster(client: Any) -> None:
    s, ld = paper.system(n_modes=10), paper.load()
    kw: dict[str, Any] = dict(
        mass_ratio=[0.005, 0.01], detuning=np.linspace(-0.2, 0.2, 7), methods=("envelope", "exact")
    )
    here = beamequip.sweep(s, ld, threads=1, **kw)
    there = beamequip.sweep(s, ld, client=client, chunk_size=3, **kw)
    for m in here.peaks:
        np.testing.assert_array_equal(there.peaks[m], here.peaks[m])
    np.testing.assert_array_equal(there.formula, here.formula)
    np.testing.assert_array_equal(there.detuning, here.detuning)


def test_an_error_on_a_worker_reaches_the_caller(client: Any) -> None:
    # gamma = 5 makes the perturbation block indefinite: the spectrum estimate fails inside
    # the worker's chunk; its InvalidArgumentError is raised here
    s, ld = paper.system(n_modes=10), paper.load()
    with pytest.raises(beamequip.InvalidArgumentError):
        beamequip.sweep(
            s,
            ld,
            mass_ratio=[0.01, 5.0],
            detuning=[0.0, 0.01],
            methods=("spectrum",),
            client=client,
            chunk_size=1,
        )


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery to the own process")
def test_ctrl_c_cancels_the_pending_tasks_and_keeps_the_finished_chunks(
    client: Any, progress_event: Any
) -> None:
    s, ld = paper.system(n_modes=10), paper.load()
    sent: list[float] = []
    seen = progress_event(100)  # set once 100 samples are gathered

    def fire() -> None:
        seen.wait(60)
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    t = threading.Thread(target=fire, daemon=True)
    t.start()
    # 400 chunks of 50 exact peaks (~0.1 s each): ~20 s on two workers
    with pytest.raises(beamequip.MonteCarloInterrupted) as info:
        beamequip.monte_carlo(
            s, ld, 20_000, vary=_vary(), methods=("exact",), client=client, chunk_size=50
        )
    stopped = time.perf_counter()
    t.join()
    assert stopped - sent[0] < 1.0, stopped - sent[0]
    err = info.value
    r = err.result
    assert not r.complete and 100 <= r.n < 20_000
    assert r.n % 50 == 0  # whole chunks
    assert err.cancelled > 0
    assert np.all(np.isfinite(r.peaks["exact"]))
    # the cluster lets go of the cancelled tasks: nothing left processing soon after (a chunk
    # that was running finishes first, ~0.1 s)
    deadline = time.time() + 10
    while time.time() < deadline and any(client.processing().values()):
        time.sleep(0.1)
    assert not any(client.processing().values())
    # the chunks kept are those of a full run
    k = int(r.index[0])
    sk, lk = r.configuration(k)
    assert r.peaks["exact"][0] == sk.peak_response(lk, method="exact")[0]


def test_to_dataframe_and_parquet(tmp_path: Any) -> None:
    pytest.importorskip("pyarrow")
    import pandas as pd

    s, ld = paper.system(n_modes=10), paper.load()
    r = beamequip.monte_carlo(s, ld, 12, vary=_vary(), methods=("envelope", "spectrum"))
    df = r.to_dataframe()
    assert list(df.columns) == [
        "frequency",
        "damping_ratio",
        "load_duration",
        "peak_envelope",
        "peak_spectrum",
    ]
    assert df.index.name == "sample" and len(df) == 12
    np.testing.assert_array_equal(df["peak_envelope"].to_numpy(), r.peaks["envelope"])
    path = r.to_parquet(tmp_path / "mc.parquet")
    back = pd.read_parquet(path)
    pd.testing.assert_frame_equal(back, df)


def test_the_command_line_on_the_cluster(client: Any, capsys: pytest.CaptureFixture[str]) -> None:
    from pathlib import Path

    from beamequip import cli

    toml = str(Path(__file__).resolve().parents[2] / "examples" / "paper_montecarlo.toml")
    args = ["montecarlo", toml, "--samples", "500", "--no-progress", "--level", "1e-5"]
    assert cli.main(args) == 0
    here = capsys.readouterr().out
    assert cli.main(args + ["--scheduler", client.scheduler.address]) == 0
    there = capsys.readouterr().out
    assert f"on the cluster {client.scheduler.address}" in there
    # the same numbers: every line after the title (the title has the timing)
    assert (
        here.split("samples/s)", 1)[1].split("\n", 1)[1]
        == there.split("samples/s)", 1)[1].split("\n", 1)[1]
    )
