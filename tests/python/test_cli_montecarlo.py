"""``beamequip montecarlo`` and the ``[vary]`` table of the input files (docs/toml.md)."""

from __future__ import annotations

import csv
import math
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("beamequip._core")
pytest.importorskip("scipy.stats")

import beamequip  # noqa: E402
from beamequip import cli, io, summary  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
MC_TOML = ROOT / "examples" / "paper_montecarlo.toml"

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")


def _main(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    rc = cli.main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def _with_vary(tmp_path: Path, vary: str) -> Path:
    """examples/paper_montecarlo.toml with its [vary] table replaced."""
    text = MC_TOML.read_text(encoding="utf-8").split("[vary]")[0]
    p = tmp_path / "mc.toml"
    p.write_text(text + "[vary]\n" + vary + "\n", encoding="utf-8")
    return p


def test_the_example_file_reads_its_distributions() -> None:
    inp = io.read_input(MC_TOML)
    assert set(inp.vary) == set(beamequip._core.VARIATION_PARAMETERS) - {"mass"}
    f = inp.vary["frequency"]
    assert f.dist == "uniform" and f.params == {"low": 19.96, "high": 27.0}
    # [vary] frequency is in Hz, as [[equipment]] frequency; the library's is rad/s
    d = summary.vary_distributions(inp)["frequency"]
    assert math.isclose(d.support()[0], 2 * math.pi * 19.96)
    assert math.isclose(d.support()[1], 2 * math.pi * 27.0)
    tn = summary.vary_distributions(inp)["load_amplitude"]
    assert tn.support() == pytest.approx((0.5, 1.5)) and tn.mean() == pytest.approx(1.0)


def test_montecarlo_prints_quantiles_and_writes_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out_dir = tmp_path / "out"
    rc, out, err = _main(
        capsys,
        "montecarlo",
        str(MC_TOML),
        "--samples",
        "2000",
        "--level",
        "1.1e-5",
        "--methods",
        "envelope,spectrum",
        "--out",
        str(out_dir),
        "--no-progress",
    )
    assert rc == 0, err
    assert "Monte Carlo of item 1 (item): 2000 samples (seed 0)" in out
    assert "samples/s) on" in out
    assert "99%" in out and "99.9%" not in out  # 2000 samples resolve 99 %, not 99.9 %
    assert "P(peak > u), envelope" in out and "P(peak > u), spectrum" in out
    rows = list(csv.DictReader(open(out_dir / "montecarlo.csv", encoding="utf-8")))
    assert len(rows) == 2000
    assert list(rows[0]) == [
        "sample",
        "frequency_hz",
        "damping_ratio",
        "position",
        "load_amplitude",
        "load_duration",
        "load_position",
        "peak_envelope",
        "peak_spectrum",
    ]
    # the file's numbers are the library's, with the same seed
    inp = io.read_input(MC_TOML)
    r = beamequip.monte_carlo(
        inp.system,
        inp.load,
        2000,
        vary=summary.vary_distributions(inp),
        methods=("envelope", "spectrum"),
    )
    # (the CSV cells have 10 significant digits)
    np.testing.assert_allclose(
        [float(x["peak_envelope"]) for x in rows], r.peaks["envelope"], rtol=1e-9
    )
    np.testing.assert_allclose(
        [float(x["frequency_hz"]) for x in rows],
        r.samples["frequency"] / (2 * math.pi),
        rtol=1e-9,
    )
    p, (lo, hi) = r.exceedance(1.1e-5)
    assert f"{p:.4g}" in out and f"[{lo:.4g}, {hi:.4g}]" in out
    if (out_dir / "montecarlo.png").exists():
        assert (out_dir / "montecarlo.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    "vary, key, fragment",
    [
        (
            'mass = { dist = "normal", mean = 0.45, std = 0.5 }',
            "vary.mass",
            "must be positive and finite, got -",
        ),
        ('stiffness = { dist = "uniform", low = 1, high = 2 }', "vary.stiffness", "unknown key"),
        (
            'frequency = { dist = "gauss", mean = 1, std = 2 }',
            "vary.frequency.dist",
            "must be one of 'uniform'",
        ),
        ('frequency = { dist = "uniform", low = 1 }', "vary.frequency.high", "missing"),
        (
            'frequency = { dist = "uniform", low = 3, high = 2 }',
            "vary.frequency",
            "low must be < high",
        ),
        (
            'frequency = { dist = "normal", mean = 3, std = 2, low = 1 }',
            "vary.frequency.low",
            "unknown key for dist = 'normal'",
        ),
        ("frequency = 23.5", "vary.frequency", "must be a table"),
        (
            'position = { dist = "uniform", low = 100, high = 130 }',
            "vary.position",
            "must be in [0, L] = [0, 120]",
        ),
    ],
)
def test_bad_vary_entries_name_their_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], vary: str, key: str, fragment: str
) -> None:
    path = _with_vary(tmp_path, vary)
    rc, out, err = _main(capsys, "montecarlo", str(path), "--samples", "50", "--no-progress")
    assert rc == 2
    assert err.startswith(f"beamequip: error: {path}: {key}: "), err
    assert fragment in err and len(err.strip().splitlines()) == 1


def test_montecarlo_needs_a_vary_table(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, err = _main(
        capsys, "montecarlo", str(ROOT / "examples" / "paper.toml"), "--samples", "5"
    )
    assert rc == 2 and ": vary: missing" in err


def test_the_other_commands_read_a_file_with_vary(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, err = _main(capsys, "peak", str(MC_TOML))
    assert rc == 0, err


@pytest.mark.skipif(os.name != "posix", reason="SIGINT")
def test_ctrl_c_reports_the_completed_samples(tmp_path: Path) -> None:
    env = dict(os.environ)
    pkg_dir = str(Path(beamequip.__file__).resolve().parent.parent)
    env["PYTHONPATH"] = os.pathsep.join([pkg_dir] + [p for p in [env.get("PYTHONPATH")] if p])
    env["MPLBACKEND"] = "Agg"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "beamequip",
            "montecarlo",
            str(MC_TOML),
            "--samples",
            "400000",
            "--methods",
            "exact",
            "--out",
            str(tmp_path),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    # interrupt once the progress bar (stderr) shows samples completed, not after a fixed
    # sleep: a loaded machine may still be importing (400 000 exact peaks take minutes)
    seen: list[str] = []
    reader = threading.Thread(target=lambda: seen.extend(iter(lambda: proc.stderr.read(1), "")))
    reader.start()
    deadline = time.monotonic() + 120.0
    while not re.search(r"(^|[\r\s])[1-9]\d*/400000", "".join(seen)):
        assert proc.poll() is None and time.monotonic() < deadline, "".join(seen)
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    t0 = time.perf_counter()
    out = proc.stdout.read()
    proc.wait(timeout=60)
    reader.join(timeout=60)
    err = "".join(seen)
    assert proc.returncode == 130, (out, err)
    assert time.perf_counter() - t0 < 10  # the summary, a CSV and a figure of the completed
    assert "interrupted:" in out and "of 400000 samples completed" in out
    assert "beamequip: interrupted" in err
    rows = list(csv.DictReader(open(tmp_path / "montecarlo.csv", encoding="utf-8")))
    assert 0 < len(rows) < 400000
