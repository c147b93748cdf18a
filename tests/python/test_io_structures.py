"""The [structure] table of docs/toml.md (issue 11): a beam on any of its supports, or a
structure given by its modes from a CSV or NPZ file; items and loads at named points."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("beamequip._core")

import beamequip as be  # noqa: E402
from beamequip import io  # noqa: E402
from beamequip.modal_data import read_modal_data, write_modal_csv  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"

MODAL_CSV = """\
# two modes at three points
mode, omega, damping_ratio, A, B, P
1, 50.0, 0.01, 0.03, -0.01, 0.02
2, 180.0, 0.02, 0.01, 0.04, -0.03
"""

MODAL_TOML = """\
[structure]
kind = "modal"
file = "modes.csv"

[[equipment]]
name = "pump"
mass = 2.0
frequency = 8.0
damping_ratio = 0.02
x = "A"

[[equipment]]
mode = 2
mass_ratio = 0.01
x = "B"

[load]
kind = "rectangular"
amplitude = 100.0
duration = 0.01
x = "P"
"""


def write(tmp_path: Path, text: str, name: str = "system.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def error(path: Path) -> io.InputError:
    with pytest.raises(io.InputError) as info:
        io.load_system(path)
    assert "\n" not in str(info.value)
    return info.value


def test_modal_structure_from_csv(tmp_path: Path) -> None:
    write(tmp_path, MODAL_CSV, "modes.csv")
    inp = io.read_input(write(tmp_path, MODAL_TOML))
    st = inp.system.structure
    assert isinstance(st, be.ModalStructure) and st.mode_count == 2
    np.testing.assert_array_equal(st.frequencies(), [50.0, 180.0])
    np.testing.assert_array_equal(inp.system.damping_ratios, [0.01, 0.02])
    assert [e.x for e in inp.system.equipment] == ["A", "B"] and inp.load.x == "P"
    assert inp.system.n_modes == 2  # every mode of the structure
    e = inp.system.equipment[1]
    assert e.mass * 0.04**2 == pytest.approx(0.01, rel=1e-14, abs=0.0)  # gamma = m phi_2(B)^2


def test_modal_structure_from_npz(tmp_path: Path) -> None:
    np.savez(
        tmp_path / "modes.npz",
        frequencies=np.array([50.0, 180.0]),
        point_names=np.array(["A", "B", "P"]),
        shapes=np.array([[0.03, 0.01], [-0.01, 0.04], [0.02, -0.03]]),
    )
    inp = io.read_input(write(tmp_path, MODAL_TOML.replace("modes.csv", "modes.npz")))
    np.testing.assert_array_equal(inp.system.structure.mode_shapes(2, "B"), [-0.01, 0.04])
    np.testing.assert_array_equal(inp.system.damping_ratios, [0.0, 0.0])


def test_uniform_damping_needs_a_file_without_its_own(tmp_path: Path) -> None:
    write(tmp_path, MODAL_CSV, "modes.csv")
    text = MODAL_TOML.replace('file = "modes.csv"', 'file = "modes.csv"\ndamping_ratio = 0.05')
    err = error(write(tmp_path, text))
    assert err.key == "structure.damping_ratio" and "damping ratios of its own" in str(err)
    # the key names the parameter: the text is what it must be, not the core's name for it
    assert err.what.startswith("must be 0 when"), err.what


def test_unknown_point(tmp_path: Path) -> None:
    write(tmp_path, MODAL_CSV, "modes.csv")
    err = error(write(tmp_path, MODAL_TOML.replace('x = "B"', 'x = "Q"')))
    assert err.key == "equipment[2].x" and "'A', 'B', 'P'" in str(err)
    err = error(write(tmp_path, MODAL_TOML.replace('x = "P"', "x = 0.5")))
    assert err.key == "load.x" and "must be a string" in str(err)


@pytest.mark.parametrize(
    ("csv", "fragment"),
    [
        ("mode, omega, A\n1, 50.0, 0.1\n3, 60.0, 0.2\n", "count 1, 2"),
        ("omega, frequency, A\n50.0, 8.0, 0.1\n", "not both"),
        ("omega\n50.0\n", "no point columns"),
        ("omega, A\n50.0, x\n", "line 2: not a number"),
        ("omega, A\n50.0, 0.1\n40.0, 0.2\n", "frequencies[1] must be ascending"),
        ("omega, A, A\n50.0, 0.1, 0.2\n", "appears twice"),
    ],
)
def test_bad_modal_files(tmp_path: Path, csv: str, fragment: str) -> None:
    write(tmp_path, csv, "modes.csv")
    text = MODAL_TOML.replace('x = "B"', 'x = "A"').replace('x = "P"', 'x = "A"')
    err = error(write(tmp_path, text))
    assert err.key == "structure.file" and fragment in str(err), str(err)


def test_missing_file(tmp_path: Path) -> None:
    err = error(write(tmp_path, MODAL_TOML))
    assert err.key == "structure.file" and "cannot read modes.csv" in str(err)


BEAM_TOML = """\
[structure]
kind = "beam"
EI = 1.728e10
rhoA = 0.3729
L = 120.0
supports = "{supports}"

[[equipment]]
mode = 1
mass_ratio = 0.01
x = 30.0

[load]
kind = "rectangular"
amplitude = 1.0
duration = 0.05
x = 90.0
"""


@pytest.mark.parametrize("supports", be.SUPPORTS)
def test_beam_on_its_supports(tmp_path: Path, supports: str) -> None:
    inp = io.read_input(write(tmp_path, BEAM_TOML.format(supports=supports)))
    assert inp.system.structure.supports == supports
    # the same in the [beam] table
    old = BEAM_TOML.format(supports=supports).replace('[structure]\nkind = "beam"', "[beam]")
    assert io.read_input(write(tmp_path, old, "b.toml")).system.structure.supports == supports


def test_structure_errors(tmp_path: Path) -> None:
    err = error(write(tmp_path, BEAM_TOML.format(supports="fixed-free")))
    assert err.key == "structure.supports" and "'clamped-free'" in str(err)
    both = "[beam]\nEI = 1.0\nrhoA = 1.0\nL = 1.0\n" + BEAM_TOML.format(supports="clamped-free")
    assert error(write(tmp_path, both)).key == "structure"
    err = error(write(tmp_path, BEAM_TOML.format(supports="clamped-free").replace("beam", "fe")))
    assert err.key == "structure.kind"


def test_examples_run() -> None:
    """examples/opensees_floor.toml (modal data written by examples/opensees_floor.py) and
    examples/cantilever_bracket.toml read and give their peaks."""
    for name in ("opensees_floor.toml", "cantilever_bracket.toml"):
        inp = io.read_input(EXAMPLES / name)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", be.AccuracyWarning)
            pk = inp.system.peak_response(inp.load, "exact", dt=inp.analysis.dt)
        assert np.all(pk > 0)
    floor = io.read_input(EXAMPLES / "opensees_floor.toml").system.structure
    assert list(floor.points) == ["A", "B", "P"] and floor.mode_count == 16


def test_csv_writer_round_trip(tmp_path: Path) -> None:
    st = be.ModalStructure([1.0, 2.5], {"N1": [0.1, -0.2], "N2": [0.3, 0.4]}, [0.01, 0.02])
    write_modal_csv(tmp_path / "m.csv", st)
    w, pts, z = read_modal_data(tmp_path / "m.csv")
    np.testing.assert_array_equal(w, [1.0, 2.5])
    np.testing.assert_array_equal(pts["N2"], [0.3, 0.4])
    np.testing.assert_array_equal(z, [0.01, 0.02])


@pytest.mark.parametrize("name", ["A,B", "omega", "mode", "frequency", "damping_ratio", " A", " "])
def test_csv_writer_refuses_a_name_that_would_not_read_back(tmp_path: Path, name: str) -> None:
    """'A,B' wrote a file that did not read back (3 columns for 4), 'omega' one with the column
    twice, ' A' came back as 'A': each is refused, naming the point, and nothing is written."""
    st = be.ModalStructure([1.0, 2.5], {name: [0.1, -0.2], "N2": [0.3, 0.4]})
    with pytest.raises(ValueError, match=r"points\[" + repr(name).replace("(", r"\(") + r"\]"):
        write_modal_csv(tmp_path / "m.csv", st)
    assert not (tmp_path / "m.csv").exists()


def test_csv_writer_round_trips_names_with_other_separators(tmp_path: Path) -> None:
    """The reader splits on the first of ',', ';', tab the header holds: the writer's comma
    comes first, so a name with a semicolon, a tab or an inner space reads back as itself."""
    names = ["A;1", "B\t2", "node 3"]
    st = be.ModalStructure([1.0, 2.5], {n: [0.1 * k, -0.2] for k, n in enumerate(names, 1)})
    write_modal_csv(tmp_path / "m.csv", st)
    _, pts, _ = read_modal_data(tmp_path / "m.csv")
    assert list(pts) == names
    np.testing.assert_array_equal(pts["B\t2"], [0.2, -0.2])


def test_cli_on_a_modal_structure(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """beamequip modes / peak / sweep over named points."""
    from beamequip import cli

    write(tmp_path, MODAL_CSV, "modes.csv")
    path = write(tmp_path, MODAL_TOML)
    assert cli.main(["modes", str(path)]) == 0
    out = capsys.readouterr().out
    assert "structure: 2 modes at the points A, B, P (from modes.csv)" in out
    assert cli.main(["sweep", str(path), "--item", "2", "--position", "A,B"]) == 0
    out = capsys.readouterr().out
    rows = [ln.split() for ln in out.splitlines()]
    assert [r[2] for r in rows if len(r) > 4 and r[2] in ("A", "B")] == ["A", "B"]
