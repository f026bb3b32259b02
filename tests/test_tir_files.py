"""Tyre property files as suppliers deliver them: versions, line ends, unknown keys, and one clear error per bad file."""

import re
from pathlib import Path

import numpy as np
import pytest

from tractionosc.data import tire_path
from tractionosc.errors import UserInputError
from tractionosc.laws import MagicFormulaTire, read_tir
from tractionosc.laws.pacejka.api import tire_table

from .conftest import assert_one_line_error

MF61, MF62 = tire_path("bus_mf61.tir"), tire_path("bus_mf62.tir")


def _edited(tmp_path: Path, source: Path, replace: dict[str, str] | None = None, append: str = "",
            cut: float | None = None, cut_mid_line: bool = False, newline: str | None = None) -> Path:
    text = source.read_bytes().decode().replace("\r\n", "\n")
    for key, line in (replace or {}).items():
        lines = text.split("\n")
        hits = [i for i, ln in enumerate(lines) if ln.split("=")[0].strip() == key]
        assert hits, key
        lines[hits[0]] = line
        text = "\n".join(lines)
    text += append
    if cut is not None:  # a file that ends early: at a line's end, or inside a key's name
        text = text[: int(len(text) * cut)]
        text = text[: text.rfind("\n") + 1] + ("PCX" if cut_mid_line else "")
    if newline:
        text = text.replace("\n", newline)
    path = tmp_path / f"edited{source.suffix}"
    path.write_bytes(text.encode())
    return path


def test_versions_are_read_from_fittyp_or_the_format():
    assert (read_tir(MF61).fittyp, read_tir(MF61).version_label) == (61, "MF 6.1")
    assert (read_tir(MF62).fittyp, read_tir(MF62).version_label) == (62, "MF 6.2")
    pac = MagicFormulaTire("CityBus_Pac02Tire.tir")
    assert pac.fittyp == 6 and not pac.has_pressure and not pac.has_turn_slip
    assert MagicFormulaTire("335_65R22_5_G275MSA_95psi.tir").tir.version_label == "MF 5.x"  # FITTYP = 5


@pytest.mark.parametrize("newline", ["\n", "\r\n", "\r"])
def test_lf_crlf_and_cr_files_give_the_same_tyre(tmp_path, newline):
    base = MagicFormulaTire(MF62).evaluate(fz=30000.0, kappa=0.05, alpha=0.02, gamma=0.01)
    other = MagicFormulaTire(_edited(tmp_path, MF62, newline=newline)).evaluate(fz=30000.0, kappa=0.05, alpha=0.02,
                                                                               gamma=0.01)
    assert all(np.array_equal(base[k], other[k]) for k in base)


def test_unknown_keys_are_kept_and_listed(tmp_path, cli):
    path = _edited(tmp_path, MF61, append="\n[SUPPLIER_DATA]\nPKX01 = 3.5 $misspelt\nBATCH = 'A7'\n")
    tir = read_tir(path)
    assert tir.unknown == ["[SUPPLIER_DATA] PKX01"] and tir.get("SUPPLIER_DATA", "PKX01") == 3.5
    out = cli("tire", "show", str(path))
    assert out.code == 0 and "[SUPPLIER_DATA] PKX01" in out.out


@pytest.mark.parametrize("edit, words", [
    (dict(cut=0.4), "missing or non-numeric required coefficient"),                       # truncated
    (dict(cut=0.4, cut_mid_line=True), "cannot read 'PCX' (expected KEY = value"),
    (dict(replace={"PCX1": "PCX1 = "}), "PCX1 has no value"),
    (dict(replace={"FITTYP": "FITTYP = 52"}), "FITTYP = 52.0 is not a Magic Formula version"),
    (dict(replace={"PDY2": "PDY2 = NaN"}), "not finite"),
    (dict(replace={"PCY1": "PCY1 = 0"}), "PCY1 = 0 makes the model singular"),
    (dict(replace={"PKY2": "PKY2 = 0.0"}), "PKY2 = 0 makes the model singular"),
    (dict(append="\n[LATERAL_COEFFICIENTS]\nPHY3 = 0.02\n"), "PHY3 is an MF 5.x / PAC2002 coefficient"),
    (dict(replace={"FILE_VERSION": "FILE_VERSION = 5"}), "FILE_VERSION = 5.0 is not one this reader knows"),
    (dict(replace={"NOMPRES": "NOMPRES = 0"}), "needs NOMPRES > 0"),
    (dict(replace={"Q_FZ2": "Q_FZ2 = 1e6"}), "Q_FZ2 is too large"),
])
def test_a_bad_file_is_one_clear_error(tmp_path, cli, edit, words):
    path = _edited(tmp_path, MF62, **edit)
    with pytest.raises(UserInputError, match=re.escape(words)):
        read_tir(path)
    result = cli("tire", "show", str(path))
    assert_one_line_error(result)
    assert str(path) in result.err


def test_a_pac2002_file_with_mf6_coefficients_disagrees(tmp_path):
    path = _edited(tmp_path, Path(MagicFormulaTire("CityBus_Pac02Tire.tir").tir.path),
                   replace={"PPX1": "PPX1 = 0.2"})
    with pytest.raises(UserInputError, match=r"PPX1 \(line 111\): PPX1 is an MF 6\.x coefficient but the file is PAC2002"):
        read_tir(path)


@pytest.mark.parametrize("kwargs, words", [
    (dict(pressure=0.0), "inflation pressure must be > 0"),
    (dict(pressure=-2e5), "inflation pressure must be > 0"),
    (dict(phit=2.0), "beyond the file's range"),
    (dict(fz=-1.0), "beyond what the file describes"),
    (dict(alpha=1.6), "beyond ±π/2"),
])
def test_bad_operating_points_are_refused_by_the_api(kwargs, words):
    with pytest.raises(UserInputError, match=words):
        tire_table(MF62, **kwargs)


def test_eval_states_its_modes_and_writes_them_with_the_table(cli, tmp_path):
    text = cli("tire", "eval", str(MF62), "--alpha", "0.05", "--pure", "--no-limit-checks")
    assert text.code == 0 and text.out.splitlines()[0].startswith("# MF 6.2, pure slip, turn slip on, limit checks off")
    out = tmp_path / "t.nc"
    assert cli("tire", "eval", str(MF62), "--alpha", "0:0.1:3", "--no-turn-slip", "--out", str(out)).code == 0
    import xarray as xr

    with xr.open_dataset(out) as ds:
        assert ds.attrs["model"] == "MF 6.2" and ds.attrs["turn_slip"] == "False" and ds.sizes["point"] == 3
        assert ds["mz"].attrs["units"] == "N·m"
        direct = MagicFormulaTire(MF62).evaluate(alpha=np.array([0.0, 0.05, 0.1]), turn_slip=False)
        assert np.allclose(ds["mz"].values, direct["mz"], rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("name", ["bus_mf62.tir", "bus_mf61.tir", "CityBus_Pac02Tire.tir"])
def test_no_load_gives_no_force_and_no_moment(name):
    """F_z = 0 (a wheel off the ground): every force and moment 0 and every output finite, turn slip on or off."""
    tire = MagicFormulaTire(name)
    for turn_slip in ([False, True] if tire.has_turn_slip else [False]):
        for n in (1, 100):  # the NumPy form and the compiled kernel
            out = tire.evaluate(fz=np.zeros(n), kappa=np.full(n, 0.1), alpha=np.full(n, 0.05), gamma=0.02,
                                phit=0.01 if turn_slip else 0.0, turn_slip=turn_slip)
            assert all(np.all(np.isfinite(v)) for v in out.values())
            assert all(np.all(out[k] == 0) for k in ("fx", "fy", "mx", "my", "mz", "trail", "residual_moment"))
