"""The command line: ``python -m beamequip`` (subprocess) and ``beamequip.cli.main`` (in process).

Works from the source tree (PYTHONPATH=python) and with beamequip installed: the subprocess
gets the directory the tests imported beamequip from at the front of its PYTHONPATH.
"""

from __future__ import annotations

import csv
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("beamequip._core")

import beamequip  # noqa: E402
from beamequip import cli, io, paper  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
PAPER_TOML = str(EXAMPLES / "paper.toml")
COMMANDS = ("paper", "modes", "respond", "peak", "sweep", "montecarlo")

# the paper's edge cases (gamma = 0.2 against mode 2, ...) are computed on purpose
pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """``python -m beamequip ARGS`` in a subprocess, with the package the tests imported."""
    env = dict(os.environ)
    pkg_dir = str(Path(beamequip.__file__).resolve().parent.parent)
    env["PYTHONPATH"] = os.pathsep.join([pkg_dir] + [p for p in [env.get("PYTHONPATH")] if p])
    env.setdefault("MPLBACKEND", "Agg")
    return subprocess.run(
        [sys.executable, "-m", "beamequip", *args],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
        timeout=120,
    )


def main(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    rc = cli.main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def read_csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


# -------------------------------------------------------------------------------- help
def test_top_level_help_and_version() -> None:
    r = run("--help")
    assert r.returncode == 0, r.stderr
    for c in COMMANDS:
        assert c in r.stdout
    r = run("--version")
    assert r.returncode == 0 and beamequip.__version__ in r.stdout


@pytest.mark.parametrize("command", COMMANDS)
def test_help_of_every_command(capsys: pytest.CaptureFixture[str], command: str) -> None:
    with pytest.raises(SystemExit) as info:
        cli.main([command, "--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert f"usage: beamequip {command}" in out
    assert "example:" in out


def test_no_command_is_a_usage_error() -> None:
    r = run()
    assert r.returncode == 2
    assert "usage: beamequip" in r.stderr and "Traceback" not in r.stderr


# ------------------------------------------------------------------------------- paper
@pytest.fixture(scope="module")
def paper_quick() -> subprocess.CompletedProcess[str]:
    return run("paper", "--quick")


def test_paper_prints_the_tables(paper_quick: subprocess.CompletedProcess[str]) -> None:
    r = paper_quick
    assert r.returncode == 0, r.stderr
    out = r.stdout
    for head in (
        "== Table 1",
        "== Table 2",
        "== The example",
        "== Peak estimate",
        "== Fig. 2",
        "== Fig. 4",
        "== Summary: largest errors",
    ):
        assert head in out
    # Tables 1-2: every exact and perturbation frequency and error of paper.table1/2
    for rows in (paper.table1(), paper.table2()):
        for r_ in rows:
            assert f"{r_['exact_frequency']:.4f}" in out and f"{r_['shape_error']:.2e}" in out
    # the example rows: exact frequencies and Newmark peaks
    for r_ in paper.example_rows():
        w = r_["frequencies"]
        assert f"{w[0]:.3f}" in out and f"{w[1]:.3f}" in out
        assert f"{r_['newmark_peak']:.6e}" in out
    # the peak table at alpha = -0.1, 0, 0.1 for the three gammas
    rows = paper.peak_table()
    assert len(rows) == 9
    for p in rows:
        assert f"{p['estimate']:.4e}" in out and f"{p['exact']:.4e}" in out
        assert f"{p['envelope']:.4e}" in out and f"{p['bound']:.4e}" in out
    # the two estimates on the random realistic systems, and their error distributions
    assert "== Random realistic systems" in out
    assert "envelope vs exact" in out
    # Fig. 2 check and Fig. 4 beat period
    f2 = paper.fig2_data()
    assert f"max over α = {f2['max_over_alpha'][1, 2]:.4f}" in out
    assert "0.04" in out
    f4 = paper.fig4_data()
    assert f"{f4['beat_period_measured']:.4f}" in out
    assert f"{f4['beat_period_predicted']:.4f}" in out
    # ... and the item's two peak estimates beside its exact peak
    assert f"{f4['spectrum_estimate']:.4e}" in out
    assert f"{f4['envelope_estimate']:.4e}" in out and f"t = {f4['envelope_time']:.4f} s" in out
    # the summary comes last (CI shows the tail)
    tail = out.strip().splitlines()[-25:]
    assert any("Summary" in t for t in tail) or any("largest error" in t for t in tail)
    assert out.strip().splitlines()[-1].startswith("done in")
    assert "Traceback" not in r.stderr


def test_paper_out_writes_csv_report_and_figures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out_dir = tmp_path / "out"
    rc, out, err = main(capsys, "paper", "--quick", "--out", str(out_dir), "--no-progress")
    assert rc == 0, err
    names = {p.name for p in out_dir.iterdir()}
    for n in (
        "table1.csv",
        "table2.csv",
        "example.csv",
        "peak_table.csv",
        "fig2.csv",
        "fig3a.csv",
        "fig3b.csv",
        "fig3c.csv",
        "fig4.csv",
        "random.csv",
        "summary.csv",
        "report.md",
    ):
        assert n in names
    # Fig. 3 CSVs: 13 detunings with --quick, the numbers of paper.fig3_data
    for letter, gamma in (("a", 0.001), ("b", 0.01), ("c", 0.1)):
        rows = read_csv(out_dir / f"fig3{letter}.csv")
        assert len(rows) == 13
        ref = paper.fig3_data(gamma, detuning=np.linspace(-0.3, 0.3, 13))
        np.testing.assert_allclose([float(r["exact"]) for r in rows], ref["exact"], rtol=1e-8)
        np.testing.assert_allclose([float(r["estimate"]) for r in rows], ref["estimate"], rtol=1e-8)
        np.testing.assert_allclose([float(r["envelope"]) for r in rows], ref["envelope"], rtol=1e-8)
        assert [r["formula"] for r in rows] == list(ref["formula"])
    t1 = read_csv(out_dir / "table1.csv")
    assert len(t1) == len(paper.table1())
    assert float(t1[0]["exact_frequency"]) == pytest.approx(paper.table1()[0]["exact_frequency"])
    f4 = read_csv(out_dir / "fig4.csv")
    assert set(f4[0]) == {"t", "exact", "closed_form"} and len(f4) == 20001
    report = (out_dir / "report.md").read_text(encoding="utf-8")
    for head in (
        "## Summary: largest errors",
        "## Table 1",
        "## Table 2",
        "## Fig. 2",
        "## Fig. 3",
        "## Fig. 4",
        "## Random realistic systems",
    ):
        assert head in report
    assert "Fig. 3a" in out and "wrote 11 CSV files" in out
    rnd = read_csv(out_dir / "random.csv")
    assert len(rnd) > 20 and {"spectrum_error", "envelope_error", "bound_ratio"} <= set(rnd[0])
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "figures skipped" in out
    else:
        pngs = {p.name for p in (out_dir / "figures").iterdir()}
        assert {"fig2.png", "fig3a.png", "fig3b.png", "fig3c.png", "fig4.png", "modes.png"} <= pngs
        assert "random_errors.png" in pngs
        assert "](figures/fig3a.png)" in report


def test_paper_out_without_matplotlib(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.delitem(sys.modules, "matplotlib.pyplot", raising=False)
    rc, out, err = main(capsys, "paper", "--quick", "--out", str(tmp_path), "--no-progress")
    assert rc == 0, err
    assert "figures skipped" in out and "matplotlib" in out
    assert (tmp_path / "report.md").exists() and not (tmp_path / "figures").exists()


# ------------------------------------------------------------------------------- modes
def test_modes_exact_and_both(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s, _, _ = io.load_system(PAPER_TOML)
    ex = s.modes()
    pt = s.modes(method="perturbation")
    rc, out, _ = main(capsys, "modes", PAPER_TOML)
    assert rc == 0
    for w in ex.frequencies[:5]:
        assert f"{w:.6g}" in out and f"{w / (2 * math.pi):.5g}" in out
    assert "tuned pairs" in out and "147.541" in out
    csv_path = tmp_path / "modes.csv"
    rc, out, _ = main(capsys, "modes", PAPER_TOML, "--method", "both", "--csv", str(csv_path))
    assert rc == 0
    rows = read_csv(csv_path)
    assert len(rows) == s.n_dof
    np.testing.assert_allclose([float(r["omega_exact"]) for r in rows], ex.frequencies, rtol=1e-9)
    np.testing.assert_allclose(
        [float(r["omega_perturbation"]) for r in rows], pt.frequencies, rtol=1e-9
    )
    np.testing.assert_allclose([float(r["period_exact"]) for r in rows], ex.periods, rtol=1e-9)
    rc, out, _ = main(capsys, "modes", PAPER_TOML, "--method", "perturbation", "--first", "3")
    assert rc == 0 and "first 3 of 21" in out


# ----------------------------------------------------------------------------- respond
@pytest.mark.parametrize("method", ["exact", "newmark", "closed_form"])
def test_respond(tmp_path: Path, capsys: pytest.CaptureFixture[str], method: str) -> None:
    s, load, an = io.load_system(PAPER_TOML)
    csv_path = tmp_path / "u.csv"
    rc, out, err = main(capsys, "respond", PAPER_TOML, "--method", method, "--csv", str(csv_path))
    assert rc == 0, err
    rows = read_csv(csv_path)
    t_end = s.default_t_end(load)
    assert len(rows) == int(math.floor(t_end / an.dt + 1e-9)) + 1
    u = np.array([float(r["u_1"]) for r in rows])
    peak = float(np.max(np.abs(u)))
    assert f"{peak:.5e}" in out
    if method == "newmark":
        assert peak == pytest.approx(
            float(s.peak_response(load, method="newmark")[0]), rel=1e-9, abs=0.0
        )
    if method == "exact":
        assert peak == pytest.approx(
            float(s.peak_response(load, method="exact")[0]), rel=1e-9, abs=0.0
        )
    assert "u_1_relative" in rows[0]


def test_respond_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    png = tmp_path / "u.png"
    rc, out, err = main(
        capsys, "respond", str(EXAMPLES / "steel_floor_si.toml"), "--plot", str(png)
    )
    assert rc == 0, err
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"


# -------------------------------------------------------------------------------- peak
def test_peak(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s, load, _ = io.load_system(PAPER_TOML)
    est = s.peak_estimate(load)[0]
    ex = float(s.peak_response(load, method="exact")[0])
    csv_path = tmp_path / "peak.csv"
    rc, out, _ = main(capsys, "peak", PAPER_TOML, "--csv", str(csv_path))
    assert rc == 0
    assert f"{est.estimate:.5e}" in out and f"{ex:.5e}" in out
    assert "tuned (Eq. 4.1.5)" in out and "Newmark" in out
    row = read_csv(csv_path)[0]
    assert row["formula"] == "tuned" and float(row["relative_error"]) == pytest.approx(
        est.estimate / ex - 1, rel=1e-8, abs=0.0
    )


def test_peak_three_items(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = main(capsys, "peak", str(EXAMPLES / "steel_floor_si.toml"))
    assert rc == 0
    for name in ("rack", "pump", "sensor"):
        assert name in out
    assert "srss (Eq. 4.1.1)" in out and "tuned (Eq. 4.1.5)" in out


# ------------------------------------------------------------------------------- sweep
def test_sweep(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    csv_path = tmp_path / "sweep.csv"
    rc, out, err = main(
        capsys,
        "sweep",
        PAPER_TOML,
        "--mass-ratio",
        "0.001,0.01",
        "--detuning",
        "-0.2:0.2:5",
        "--methods",
        "spectrum,exact",
        "--threads",
        "2",
        "--csv",
        str(csv_path),
        "--no-progress",
    )
    assert rc == 0, err
    rows = read_csv(csv_path)
    assert len(rows) == 10
    assert list(rows[0]) == [
        "mass_ratio",
        "detuning",
        "position",
        "damping_ratio",
        "spectrum",
        "exact",
        "formula",
        "relative_error",
    ]
    np.testing.assert_allclose(
        sorted({float(r["detuning"]) for r in rows}), np.linspace(-0.2, 0.2, 5)
    )
    ref = paper.fig3_data(0.01, detuning=np.linspace(-0.2, 0.2, 5))
    got = [float(r["exact"]) for r in rows if float(r["mass_ratio"]) == 0.01]
    np.testing.assert_allclose(got, ref["exact"], rtol=1e-9)
    assert "largest |estimate/exact − 1|" in out


def test_sweep_position_progress_subprocess(tmp_path: Path) -> None:
    csv_path = tmp_path / "x.csv"
    r = run(
        "sweep",
        PAPER_TOML,
        "--position",
        "20,30,40",
        "--methods",
        "spectrum",
        "--csv",
        str(csv_path),
    )
    assert r.returncode == 0, r.stderr
    rows = read_csv(csv_path)
    assert [float(r_["position"]) for r_ in rows] == [20.0, 30.0, 40.0]
    assert "configurations" in r.stderr or "config" in r.stderr  # the progress bar


@pytest.mark.parametrize(
    "args,fragment",
    [
        (["--position", "60", "--mode", "2"], "--position: x must be away from the nodes"),
        (["--detuning", "3"], "--detuning: detuning must be in (-2, 2)"),
        (["--item", "2"], "--item: must be in 1..1"),
    ],
)
def test_sweep_bad_values(
    capsys: pytest.CaptureFixture[str], args: list[str], fragment: str
) -> None:
    rc, out, err = main(capsys, "sweep", PAPER_TOML, *args, "--no-progress")
    assert rc == 2
    assert err.startswith("beamequip: error: --")
    assert fragment in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("value", ["0.1:0.2", "a,b", "0:1:x", "0.1,,0.2"])
def test_sweep_value_syntax(capsys: pytest.CaptureFixture[str], value: str) -> None:
    with pytest.raises(SystemExit) as info:
        cli.main(["sweep", PAPER_TOML, "--detuning", value])
    assert info.value.code == 2
    assert "argument --detuning" in capsys.readouterr().err


def test_values_parser() -> None:
    assert cli._values("0.001,0.01") == [0.001, 0.01]
    np.testing.assert_allclose(cli._values("-0.3:0.3:61"), np.linspace(-0.3, 0.3, 61))
    assert cli._values("0,1:2:2") == [0.0, 1.0, 2.0]


# --------------------------------------------------------------------------- bad files
def _paper_text() -> str:
    return (EXAMPLES / "paper.toml").read_text(encoding="utf-8")


def _sampled(csv_line: str) -> str:
    text = _paper_text()
    text = text.replace('kind = "rectangular"', 'kind = "sampled"')
    lines = [ln for ln in text.splitlines() if not ln.startswith(("amplitude", "duration"))]
    text = "\n".join(lines) + "\n"
    return text.replace("x = 90.0 ", csv_line + "\nx = 90.0 ")


BAD_FILES = {
    "missing_key": (lambda t: t.replace("rhoA = 0.3729", "#"), "beam.rhoA", "missing"),
    "unknown_key": (
        lambda t: t.replace("L = 120.0", "L = 120.0\nspan = 3"),
        "beam.span",
        "unknown key",
    ),
    # the core's error names the item that needs the modes; the key is still n_modes' own
    "too_few_modes": (
        lambda t: (
            t.replace("mode = 1 ", "mode = 12 ")
            .replace("x = 30.0 ", "x = 35.0 ")
            .replace("n_modes = 20", "n_modes = 10")
        ),
        "analysis.n_modes",
        "must be >= 1",
    ),
    "negative_EI": (lambda t: t.replace("EI = 1.728e10", "EI = -1.728e10"), "beam.EI", "positive"),
    "bad_kind": (
        lambda t: t.replace('kind = "rectangular"', 'kind = "square"'),
        "load.kind",
        "'square'",
    ),
    "missing_csv": (lambda t: _sampled('csv = "missing.csv"'), "load.csv", "cannot read"),
    "non_increasing": (
        lambda t: _sampled("t = [0, 0.02, 0.02]\np = [0, 1, 0]"),
        "load.t",
        "strictly increasing",
    ),
    "non_increasing_csv": (
        lambda t: _sampled('csv = "bad.csv"'),
        "load.csv",
        "bad.csv: line 3: t must be strictly increasing",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_files_exit_2_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], case: str
) -> None:
    edit, key, fragment = BAD_FILES[case]
    (tmp_path / "bad.csv").write_text("0,0\n0.01,1\n0.01,0\n", encoding="utf-8")
    path = tmp_path / f"{case}.toml"
    path.write_text(edit(_paper_text()), encoding="utf-8")
    for command in ("modes", "peak"):
        rc, out, err = main(capsys, command, str(path))
        assert rc == 2
        lines = err.strip().splitlines()
        assert len(lines) == 1, err
        assert lines[0].startswith(f"beamequip: error: {path}: {key}: "), lines[0]
        assert fragment in lines[0]


def test_bad_file_in_a_subprocess_has_no_traceback(tmp_path: Path) -> None:
    path = tmp_path / "neg.toml"
    path.write_text(_paper_text().replace("EI = 1.728e10", "EI = -1"), encoding="utf-8")
    for command in ("modes", "respond", "peak", "sweep"):
        r = run(command, "neg.toml", cwd=tmp_path)
        assert r.returncode == 2
        assert r.stderr.strip() == "beamequip: error: neg.toml: beam.EI: must be positive, got -1"
        assert "Traceback" not in r.stderr


def test_missing_input_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    rc, _, err = main(capsys, "peak", str(tmp_path / "nope.toml"))
    assert rc == 2
    assert (
        err.strip() == f"beamequip: error: {tmp_path / 'nope.toml'}: file: cannot read: "
        "No such file or directory"
    )


def test_unwritable_csv(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    rc, _, err = main(capsys, "modes", PAPER_TOML, "--csv", str(tmp_path / "no" / "dir.csv"))
    assert rc == 2 and "cannot write" in err and len(err.strip().splitlines()) == 1


# ------------------------------------------------------------------------------- plots
def test_plot_functions(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    from beamequip import plot

    inp = io.read_input(EXAMPLES / "steel_floor_si.toml")
    s, load = inp.system, inp.load
    figs = {
        "modes": plot.mode_shapes(s, which=[1, 2, 3, 5], item_names=inp.item_names, units="m"),
        "history": plot.time_history(
            s.response(load, np.arange(0, 0.5, 1e-4)), item_names=inp.item_names, units="m"
        ),
        "detuning": plot.peak_vs_detuning(
            paper.fig3_data(0.01, detuning=np.linspace(-0.2, 0.2, 5))
        ),
        "spectrum": plot.response_spectrum(
            beamequip.response_spectrum(load, np.linspace(10, 1000, 50), 0.02),
            quantity="PSV",
            units="m/N",
            hz=True,
            marks={"f1": 89.6},
        ),
    }
    for name, fig in figs.items():
        assert fig.axes[-1].get_xlabel() and all(ax.get_ylabel() for ax in fig.axes)
        path = plot.save(fig, tmp_path / f"{name}.png")
        assert path.read_bytes()[:4] == b"\x89PNG"
    # the envelope drawn is the closed form's, never below the closed-form history
    h = s.response(load, np.arange(0, 0.5, 1e-4), method="closed_form")
    assert np.all(np.asarray(h.equipment_envelope) >= np.abs(h.equipment_displacement))
    with pytest.raises(ValueError, match="quantity"):
        plot.response_spectrum(beamequip.response_spectrum(load, [10.0], 0.0), quantity="XX")


def test_plot_without_matplotlib(monkeypatch: pytest.MonkeyPatch) -> None:
    from beamequip import plot

    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.delitem(sys.modules, "matplotlib.pyplot", raising=False)
    with pytest.raises(ImportError, match="beamequip\\[plot\\]"):
        plot.pyplot()


def test_peak_of_a_cluster_prints_the_modal_srss_estimate(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # two items tuned to mode 1: one cluster, for which the paper has no formula (§4): the
    # SRSS over the general first-order model's poles, beside the exact peaks
    text = _paper_text().replace(
        "[load]", "[[equipment]]\nmode = 1\nmass_ratio = 0.01\nx = 90.0\ndetuning = 0.01\n\n[load]"
    )
    path = tmp_path / "cluster.toml"
    path.write_text(text, encoding="utf-8")
    rc, out, err = main(capsys, "peak", str(path))
    assert rc == 0, err
    s, load, _ = io.load_system(path)
    for v in s.peak_response(load, method="exact"):
        assert f"{v:.5e}" in out
    assert "modal_srss" in out
    rc, out, err = main(
        capsys, "sweep", str(path), "--item", "2", "--detuning", "0,0.05", "--no-progress"
    )
    assert rc == 0, err


def test_accuracy_warnings_are_one_line_each(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    if not hasattr(beamequip, "AccuracyWarning"):
        pytest.skip("this core has no AccuracyWarning")
    # gamma = 0.3: beyond the mass ratios the validation tables cover
    path = tmp_path / "heavy.toml"
    path.write_text(
        _paper_text().replace("mass_ratio = 0.01 ", "mass_ratio = 0.3 "), encoding="utf-8"
    )
    rc, out, err = main(capsys, "modes", str(path), "--method", "perturbation")
    assert rc == 0
    lines = err.strip().splitlines()
    assert lines, "expected an AccuracyWarning for gamma = 0.3"
    for ln in lines:
        assert ln.startswith(f"beamequip: warning: {path}: item 1 (item) "), ln
    assert len(set(lines)) == len(lines)
    # with the exact modes printed, the perturbation's "compare with method='exact'" is not
    rc, out, err = main(capsys, "modes", str(path), "--method", "exact")
    assert rc == 0 and "compare with" not in err
    # the paper's own edge cases are reported as errors beside the exact values, not warned
    rc, out, err = main(capsys, "paper")
    assert rc == 0 and "warning" not in err.lower()


# ------------------------------------------------------------------- what a new user hit
def test_items_are_counted_from_one_with_their_names_everywhere(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Errors, warnings and tables count items from 1 in file order and name them."""
    text = (EXAMPLES / "steel_floor_si.toml").read_text(encoding="utf-8")
    # the pump (item 2) off the beam: the core's equipment[1].x, the file's equipment[2].x
    bad = tmp_path / "off.toml"
    bad.write_text(text.replace("x = 3.0                   # [m]", "x = 7.0"), encoding="utf-8")
    rc, _, err = main(capsys, "peak", str(bad))
    assert rc == 2
    assert err.strip().startswith(f"beamequip: error: {bad}: equipment[2].x: must be in [0, L]")
    assert "equipment[1]" not in err
    # a warning about the rack (item 1): its name, never the API's 0-based equipment[0]
    heavy = tmp_path / "heavy.toml"
    heavy.write_text(text.replace("mass = 60.0 ", "mass = 200.0 "), encoding="utf-8")
    rc, out, err = main(capsys, "peak", str(heavy))
    assert rc == 0
    assert "item 1 (rack) has the effective mass ratio" in err and "equipment[" not in err
    assert "1 (rack)" in out


def test_modes_explains_zeta_and_peak_labels_its_time(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = main(capsys, "modes", PAPER_TOML)
    assert rc == 0 and "ζ (Eq. 3.1.9)" in out and "not a damping ratio" in out
    rc, out, _ = main(capsys, "peak", PAPER_TOML)
    header = next(ln for ln in out.splitlines() if ln.startswith("peak |u| of each item"))
    assert rc == 0 and re.search(r"; computed in \d+\.\d\d s\)$", header), header


def test_automatic_n_modes_is_described(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "auto.toml"
    path.write_text(_paper_text().replace("n_modes = 20\n", ""), encoding="utf-8")
    rc, out, _ = main(capsys, "modes", str(path))
    assert rc == 0
    assert "2 beam modes (automatic" in out and "of a static deflection" in out


def test_units_inconsistency_is_reported(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """L in mm with SI EI: one line that names the cause."""
    text = (EXAMPLES / "steel_floor_si.toml").read_text(encoding="utf-8")
    for a, b in (
        ("L = 6.0 ", "L = 6000.0 "),
        ("x = 2.0 ", "x = 2000.0 "),
        ("x = 3.0 ", "x = 3000.0 "),
        ("x = 4.5 ", "x = 4500.0 "),
        ("x = 4.0 ", "x = 4000.0 "),
    ):
        text = text.replace(a, b)
    path = tmp_path / "mm.toml"
    path.write_text(text, encoding="utf-8")
    rc, _, err = main(capsys, "modes", str(path))
    assert rc == 2 and len(err.strip().splitlines()) == 1
    assert "the units look inconsistent" in err and "item 3 (sensor)" in err
