"""The TOML input format of docs/toml.md: beamequip.io.load_system / read_input."""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("beamequip._core")

import beamequip as be  # noqa: E402
from beamequip import io, paper  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"

PAPER_TOML = """\
[beam]
EI = 1.728e10
rhoA = 0.3729
L = 120.0

[[equipment]]
mode = 1
mass_ratio = 0.01
x = 30.0
damping_ratio = 0.001

[load]
kind = "rectangular"
amplitude = 1.0
duration = 0.05
x = 90.0
"""


def write(tmp_path: Path, text: str, name: str = "system.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def expect_error(path: Path, key: str, *fragments: str) -> io.InputError:
    with pytest.raises(io.InputError) as info:
        io.load_system(path)
    err = info.value
    assert err.file == str(path)
    assert err.key == key, str(err)
    msg = str(err)
    assert msg.startswith(f"{path}: {key}: "), msg
    assert "\n" not in msg
    for f in fragments:
        assert f in msg, msg
    return err


# ----------------------------------------------------------------------------- examples
def test_paper_example_is_the_papers_system() -> None:
    system, load, analysis = io.load_system(EXAMPLES / "paper.toml")
    ref = paper.system(mass_ratio=0.01)
    np.testing.assert_allclose(system.modes().frequencies, ref.modes().frequencies, rtol=1e-12)
    assert system.n_modes == 20 and system.n_equipment == 1
    e = system.equipment[0]
    assert e.x == 30.0 and e.damping_ratio == pytest.approx(0.001)
    assert load.x == 90.0 and load.duration == pytest.approx(0.05)
    np.testing.assert_array_equal(load.values, [1.0, 1.0])
    assert analysis.dt == 1e-4 and analysis.t_end is None
    assert analysis.methods == ("spectrum", "exact", "newmark")
    assert analysis.window(system, load) == pytest.approx(system.default_t_end(load))


def test_steel_floor_example() -> None:
    inp = io.read_input(EXAMPLES / "steel_floor_si.toml")
    s = inp.system
    assert inp.units["length"] == "m" and inp.units["force"] == "N"
    assert inp.item_names == ("rack", "pump", "sensor")
    assert s.beam.EI == pytest.approx(200e9 * 84.9e-6)
    assert s.beam_damping_ratio == 0.02
    rack, pump, sensor = s.equipment
    assert rack.frequency / (2 * math.pi) == pytest.approx(13.0)
    assert rack.damping_ratio == pytest.approx(0.03)
    assert pump.frequency / (2 * math.pi) == pytest.approx(4.5, rel=1e-3, abs=0.0)
    assert pump.damping_ratio == pytest.approx(0.05, rel=1e-3, abs=0.0)
    assert sensor.mass == 1.5 and sensor.x == 4.5
    # half-sine of 64 segments: zero at both ends, peak = amplitude
    assert inp.load.values.size == 65 and inp.system.n_modes == 30
    assert inp.load.values.max() == pytest.approx(1500.0)


def test_light_item_mode2_example() -> None:
    inp = io.read_input(EXAMPLES / "light_item_mode2.toml")
    e = inp.system.equipment[0]
    b = inp.system.beam
    ref = be.Equipment.tuned(b, 2, 0.002, b.L / 4, 0.02, 0.005)
    assert e.mass == pytest.approx(ref.mass) and e.stiffness == pytest.approx(ref.stiffness)
    pairs = inp.system.modes(method="perturbation").tuned_pairs
    assert [(p.item, p.mode) for p in pairs] == [(0, 2)]
    assert inp.analysis.dt == 5e-5


def test_documented_example_parses(tmp_path: Path) -> None:
    text = (ROOT / "docs" / "toml.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```toml\n(.*?)```", text, flags=re.S)
    full = next(b for b in blocks if "[beam]" in b)
    inp = io.read_input(write(tmp_path, full))
    assert inp.title.startswith("W310x39")
    assert len(inp.system.equipment) == 3
    assert inp.analysis.t_end == 1.5 and inp.analysis.tuning_threshold == 3.0
    assert inp.system.equipment[2].damping_ratio == pytest.approx(0.02)


# ----------------------------------------------------------------------------- forms
def test_defaults_and_minimal_file(tmp_path: Path) -> None:
    inp = io.read_input(write(tmp_path, PAPER_TOML, "minimal.toml"))
    assert inp.title == "minimal"
    assert inp.analysis == io.Analysis()
    assert inp.analysis.methods == ("spectrum", "exact")
    # n_modes left out: the automatic choice from the item and the load (the truncation rule)
    assert inp.analysis.n_modes is None
    assert (
        inp.system.n_modes
        == be.required_n_modes(inp.system.beam, inp.system.equipment, inp.load)
        == 2
    )
    assert inp.analysis.tuning_threshold == be.DEFAULT_TUNING_THRESHOLD
    assert inp.units["length"] == "length"
    assert inp.item_names == ("",)


def test_physical_item_forms(tmp_path: Path) -> None:
    text = PAPER_TOML.replace(
        "mode = 1\nmass_ratio = 0.01\nx = 30.0\ndamping_ratio = 0.001",
        "mass = 2.0\nfrequency = 10.0\ndamping_ratio = 0.05\nx = 30.0\n\n"
        "[[equipment]]\nmass = 2.0\nstiffness = 800\ndamping = 4\nx = 60\n\n"
        "[[equipment]]\nmass = 1\nstiffness = 5\nx = 0",
    )
    s, _, _ = io.load_system(write(tmp_path, text))
    a, b, c = s.equipment
    assert a.stiffness == pytest.approx(2.0 * (2 * math.pi * 10.0) ** 2)
    assert a.damping == pytest.approx(2 * 0.05 * math.sqrt(a.stiffness * 2.0))
    assert (b.mass, b.stiffness, b.damping, b.x) == (2.0, 800.0, 4.0, 60.0)
    assert c.damping == 0.0 and c.x == 0.0


def test_no_equipment_is_allowed(tmp_path: Path) -> None:
    text = PAPER_TOML.split("[[equipment]]")[0] + PAPER_TOML.split("damping_ratio = 0.001\n")[1]
    s, _, _ = io.load_system(write(tmp_path, text))
    assert s.n_equipment == 0


def test_units_labels(tmp_path: Path) -> None:
    for label, length in (("SI", "m"), ("imperial", "in"), ("mm", "mm")):
        text = PAPER_TOML.replace("[beam]\n", f'[beam]\nunits = "{label}"\n')
        assert io.read_input(write(tmp_path, text)).units["length"] == length


def test_sampled_inline_and_scale(tmp_path: Path) -> None:
    text = PAPER_TOML.replace(
        'kind = "rectangular"\namplitude = 1.0\nduration = 0.05',
        'kind = "sampled"\nt = [0, 0.01, 0.02]\np = [0, 2, 0]\nscale = 1.5',
    )
    _, load, _ = io.load_system(write(tmp_path, text))
    np.testing.assert_array_equal(load.times, [0, 0.01, 0.02])
    np.testing.assert_array_equal(load.values, [0, 3, 0])


@pytest.mark.parametrize(
    "content",
    [
        "t,p\n0,0\n0.01,2\n0.02,0\n",
        "# comment\n\n0;0\n0.01;2\n0.02;0\n",
        "0 0\n0.01\t2\n0.02 0\n",
        "\ufefftime [s],force [lb]\n0,0\n0.01,2\n0.02,0\n",
    ],
)
def test_sampled_csv_relative_to_the_file(tmp_path: Path, content: str) -> None:
    sub = tmp_path / "loads"
    sub.mkdir()
    (sub / "pulse.csv").write_text(content, encoding="utf-8")
    text = PAPER_TOML.replace(
        'kind = "rectangular"\namplitude = 1.0\nduration = 0.05',
        'kind = "sampled"\ncsv = "loads/pulse.csv"',
    )
    _, load, _ = io.load_system(write(tmp_path, text))
    np.testing.assert_array_equal(load.times, [0, 0.01, 0.02])
    np.testing.assert_array_equal(load.values, [0, 2, 0])


def test_single_equipment_table_accepted(tmp_path: Path) -> None:
    text = PAPER_TOML.replace("[[equipment]]", "[equipment]")
    s, _, _ = io.load_system(write(tmp_path, text))
    assert s.n_equipment == 1


# ----------------------------------------------------------------------------- errors
BAD = [
    # (old, new, key, fragments)
    ("rhoA = 0.3729\n", "", "beam.rhoA", ["missing"]),
    ("L = 120.0\n", "L = 120.0\nlenght = 3\n", "beam.lenght", ["unknown key"]),
    ("EI = 1.728e10", "EI = -1.0", "beam.EI", ["positive", "-1"]),
    ("EI = 1.728e10", 'EI = "big"', "beam.EI", ["must be a number", "'big'"]),
    ("EI = 1.728e10", "EI = nan", "beam.EI", ["finite"]),
    ("EI = 1.728e10", "EI = true", "beam.EI", ["boolean"]),
    ('kind = "rectangular"', 'kind = "square"', "load.kind", ["'square'", "rectangular"]),
    ('kind = "rectangular"', 'kind = "half-sine"', "load.kind", ["did you mean 'half_sine'"]),
    ("duration = 0.05\n", "", "load.duration", ["missing"]),
    ("duration = 0.05", "duration = 0", "load.duration", ["positive"]),
    ("x = 90.0", "x = 130.0", "load.x", ["[0, L]", "130"]),
    (
        "amplitude = 1.0\n",
        "amplitude = 1.0\nn_segments = 4\n",
        "load.n_segments",
        ["unknown key", "rectangular"],
    ),
    ("x = 30.0", "x = 130.0", "equipment[1].x", ["[0, L]"]),
    (
        "mode = 1\nmass_ratio = 0.01\nx = 30.0",
        "mode = 2\nmass_ratio = 0.01\nx = 60.0",
        "equipment[1].x",
        ["node", "mode 2", "60"],
    ),
    ("mode = 1", "mode = 0", "equipment[1].mode", [">= 1"]),
    ("mode = 1", "mode = 1.5", "equipment[1].mode", ["integer"]),
    ("mass_ratio = 0.01", "mass_ratio = -0.01", "equipment[1].mass_ratio", ["positive"]),
    (
        "damping_ratio = 0.001",
        "damping_ratio = 0.001\ndetuning = 2.5",
        "equipment[1].detuning",
        ["(-2, 2)"],
    ),
    (
        "damping_ratio = 0.001",
        "damping_ratio = 0.001\nstiffness = 5",
        "equipment[1].stiffness",
        ["unknown key", "mode and mass_ratio"],
    ),
    (
        "mass_ratio = 0.01",
        "masratio = 0.01",
        "equipment[1].masratio",
        ["did you mean 'mass_ratio'"],
    ),
    ("[load]", "[analysis]\nn_modes = 0\n\n[load]", "analysis.n_modes", [">= 1"]),
    ("[load]", "[analysis]\ndt = -1\n\n[load]", "analysis.dt", ["positive"]),
    (
        "[load]",
        '[analysis]\nmethods = ["exact", "rk4"]\n\n[load]',
        "analysis.methods[1]",
        ["'rk4'"],
    ),
    ("[load]", "[analysis]\nt_end = 1e-5\n\n[load]", "analysis.t_end", [">= dt"]),
    ("[load]", "[analysis]\nsolver = 1\n\n[load]", "analysis.solver", ["unknown key"]),
    ("[beam]", "colour = 1\n[beam]", "colour", ["unknown key", "top level"]),
]


@pytest.mark.parametrize("old,new,key,fragments", BAD, ids=[b[2] + ":" + b[1][:20] for b in BAD])
def test_bad_values_name_file_and_key(
    tmp_path: Path, old: str, new: str, key: str, fragments: list[str]
) -> None:
    assert old in PAPER_TOML
    expect_error(write(tmp_path, PAPER_TOML.replace(old, new, 1)), key, *fragments)


def test_missing_tables(tmp_path: Path) -> None:
    expect_error(write(tmp_path, PAPER_TOML.split("[load]")[0]), "load", "missing table [load]")
    expect_error(write(tmp_path, "[load]\nkind='rectangular'\n"), "beam", "missing table [beam]")
    expect_error(write(tmp_path, "beam = 3\n"), "beam", "must be a table")


def test_second_item_is_numbered_2(tmp_path: Path) -> None:
    text = PAPER_TOML.replace("[load]", "[[equipment]]\nmass = 1\nstifness = 3\nx = 1\n\n[load]")
    expect_error(write(tmp_path, text), "equipment[2].stifness", "did you mean 'stiffness'")


def test_both_stiffness_and_frequency(tmp_path: Path) -> None:
    text = PAPER_TOML.replace(
        "mode = 1\nmass_ratio = 0.01\n", "mass = 1\nstiffness = 3\nfrequency = 2\n"
    )
    expect_error(write(tmp_path, text), "equipment[1].frequency", "not both")
    text = PAPER_TOML.replace("mode = 1\nmass_ratio = 0.01\n", "mass = 1\n")
    expect_error(write(tmp_path, text), "equipment[1].stiffness", "missing")


def _sampled(extra: str) -> str:
    return PAPER_TOML.replace(
        'kind = "rectangular"\namplitude = 1.0\nduration = 0.05', 'kind = "sampled"\n' + extra
    )


def test_sampled_errors(tmp_path: Path) -> None:
    expect_error(
        write(tmp_path, _sampled('csv = "nope.csv"')),
        "load.csv",
        "cannot read nope.csv",
        "No such file",
    )
    (tmp_path / "dup.csv").write_text("t,p\n0,0\n0.01,1\n0.01,2\n", encoding="utf-8")
    expect_error(
        write(tmp_path, _sampled('csv = "dup.csv"')),
        "load.csv",
        "dup.csv: line 4",
        "strictly increasing",
    )
    (tmp_path / "three.csv").write_text("0,0,1\n", encoding="utf-8")
    expect_error(write(tmp_path, _sampled('csv = "three.csv"')), "load.csv", "2 columns")
    (tmp_path / "text.csv").write_text("t,p\n0,0\n0.1,abc\n", encoding="utf-8")
    expect_error(
        write(tmp_path, _sampled('csv = "text.csv"')), "load.csv", "line 3", "not a number"
    )
    (tmp_path / "one.csv").write_text("t,p\n0,1\n", encoding="utf-8")
    expect_error(write(tmp_path, _sampled('csv = "one.csv"')), "load.csv", "at least 2")
    (tmp_path / "neg.csv").write_text("-1,0\n0,1\n", encoding="utf-8")
    expect_error(write(tmp_path, _sampled('csv = "neg.csv"')), "load.csv", ">= 0")
    expect_error(
        write(tmp_path, _sampled("t = [0, 0.02, 0.01]\np = [0, 1, 0]")),
        "load.t",
        "strictly increasing",
    )
    expect_error(write(tmp_path, _sampled("t = [0, 0.02]\np = [0, 1, 0]")), "load.p", "same length")
    expect_error(write(tmp_path, _sampled("t = [0, 0.02]")), "load.p", "missing")
    expect_error(write(tmp_path, _sampled("")), "load.t", "csv")
    expect_error(write(tmp_path, _sampled('t = [0, "a"]\np = [0, 1]')), "load.t[1]", "number")
    expect_error(
        write(tmp_path, _sampled('csv = "x.csv"\nt = [0, 1]\np = [0, 1]')), "load.csv", "not both"
    )
    expect_error(
        write(tmp_path, _sampled("amplitude = 3\nt = [0, 1]\np = [0, 1]")),
        "load.amplitude",
        "unknown key",
        "sampled",
    )


def test_syntax_and_unreadable_files(tmp_path: Path) -> None:
    err = expect_error(write(tmp_path, "[beam\nEI = 1\n"), "TOML syntax", "line 1")
    assert isinstance(err, ValueError)
    expect_error(tmp_path / "absent.toml", "file", "cannot read")
    p = tmp_path / "binary.toml"
    p.write_bytes(b"\xff\xfe\x00")
    expect_error(p, "file", "UTF-8")


def test_read_load_csv_directly(tmp_path: Path) -> None:
    p = tmp_path / "f.csv"
    p.write_text("t,p\n0,1\n1e-3,2\n", encoding="utf-8")
    assert io.read_load_csv(p) == ([0.0, 1e-3], [1.0, 2.0])
    p.write_text("0,1\n1,2\nfoo,bar\n", encoding="utf-8")
    with pytest.raises(ValueError, match="line 3"):
        io.read_load_csv(p)


def test_python310_without_tomli(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(sys, "version_info", (3, 10, 12, "final", 0))
    monkeypatch.setitem(sys.modules, "tomli", None)
    with pytest.raises(ImportError, match="pip install tomli"):
        io._toml_module()
