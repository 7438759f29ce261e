"""design and export: a small search whose design verifies, the cut files equal to the
CLI's, the output transaction, and their errors."""

import os

import numpy as np
import pytest

import sidenotch
from conftest import CONFIGS

SMALL = dict(notches=(4, 5), samples=64, finalists=1, yield_samples=20, seed=3)


@pytest.fixture(scope="module")
def small_design():
    calls = []
    d = sidenotch.design(target_deg=120, lumen_mm=15, progress=lambda *a: calls.append(a), **SMALL)
    return d, calls


def test_design_reaches_the_target_inside_its_force(small_design):
    d, calls = small_design
    s = d.summary
    v = s["verification"]
    assert v["ok"] is True and all(c["ok"] for c in v["constraints"])
    force = v["force_n"]
    assert 0 < force <= 5.0
    # The design, solved independently here, bends to the target at that force.
    r = d.instrument.simulate([force])
    assert r.theta_deg[0] == pytest.approx(120.0, abs=0.5)
    assert 4 <= len(d.instrument) <= 5
    assert sidenotch.Instrument.from_toml_str(d.config_toml, name="design.toml") == d.instrument
    assert any(name.endswith(".nc") for name in d.cut_files) and d.cut_error is None
    # Progress: stages with counts that end at their totals.
    stages = {c[0] for c in calls}
    assert "explore" in stages
    assert all(c[1] <= c[2] or c[2] == 0 for c in calls)


def test_design_evaluations_table(small_design):
    pd = pytest.importorskip("pandas")
    d, _ = small_design
    ev = d.evaluations()
    assert len(ev) >= 2 * 64 and "feasible" in " ".join(ev.columns)


@pytest.mark.parametrize(
    "kwargs, cause",
    [
        (dict(colour="red"), "colour: not an option of design"),
        (dict(objective="beauty"), "objective: `beauty`: force, length or strain"),
        (dict(notches="many"), "notches"),
        (dict(tube=(2.0, 2.3)), "diameter"),
        (dict(material="unobtainium"), "unobtainium"),
        (dict(material="linear:stiff"), "material: `stiff` is not a number \\(units: MPa, GPa\\)"),
        (dict(material="no-such-curve.csv"), "material: no-such-curve.csv: "),
    ],
)
def test_bad_design_requests_are_input_errors(kwargs, cause):
    with pytest.raises(sidenotch.InputError, match=cause):
        sidenotch.design(target_deg=120, lumen_mm=15, **{**SMALL, **kwargs})


def test_a_linear_material_takes_its_unit():
    # The CLI's --material reading: linear:34GPa is 34 000 MPa, the same design.
    a = sidenotch.design(target_deg=120, lumen_mm=15, material="linear:34GPa", **SMALL)
    b = sidenotch.design(target_deg=120, lumen_mm=15, material="linear: 34000 MPa", **SMALL)
    assert a.instrument.material == {"kind": "linear", "youngs_modulus_mpa": 34000.0}
    assert a.config_toml == b.config_toml


def test_export_writes_what_the_cli_writes(cli, tmp_path):
    inst = sidenotch.Instrument.from_toml(CONFIGS / "sample-2.toml")
    summary = sidenotch.export(inst, "all", tmp_path / "py")
    cli("export", "--config", CONFIGS / "sample-2.toml", "--out", tmp_path / "cli")
    names = sorted(os.listdir(tmp_path / "py"))
    assert names == sorted(os.listdir(tmp_path / "cli")) and len(names) >= 4
    for n in names:
        assert (tmp_path / "py" / n).read_bytes() == (tmp_path / "cli" / n).read_bytes(), n
    assert summary["notches"] == len(inst)
    assert summary["max_deviation_mm"] < 1e-3
    assert sorted(os.path.basename(f) for f in summary["files"]) == names


def test_export_is_one_transaction(tmp_path):
    inst = sidenotch.Instrument.sample("sample-1")
    out = tmp_path / "cut"
    first = sidenotch.export(inst, "dxf,gcode", out)
    assert len(first["files"]) == 2
    before = {p: (out / p).read_bytes() for p in os.listdir(out)}
    with pytest.raises(sidenotch.InputError, match="exists; pass force=True to overwrite it") as e:
        sidenotch.export(inst, "dxf,gcode", out)
    assert "--" not in str(e.value)
    assert {p: (out / p).read_bytes() for p in os.listdir(out)} == before
    # A folder where a file should go is never replaced, even with force.
    (out / "sample-1.dxf").unlink()
    (out / "sample-1.dxf").mkdir()
    with pytest.raises(sidenotch.InputError):
        sidenotch.export(inst, "dxf", out, force=True)
    assert (out / "sample-1.dxf").is_dir()
    again = sidenotch.export(inst, "gcode", out, force=True)
    assert len(again["files"]) == 1


@pytest.mark.parametrize(
    "kwargs, cause",
    [
        (dict(format="stl"), "stl"),
        (dict(dialect="nope"), "dialect: `nope` is neither a built-in dialect"),
        (dict(wire_diameter_mm="thin"), "wire_diameter_mm"),
        (dict(laser=True), "laser: not a cut setting"),
    ],
)
def test_bad_export_requests_are_input_errors(tmp_path, kwargs, cause):
    inst = sidenotch.Instrument.sample("sample-1")
    with pytest.raises(sidenotch.InputError, match=cause):
        sidenotch.export(inst, out_dir=tmp_path / "x", **kwargs)
    assert not (tmp_path / "x").exists()


def test_export_without_a_folder_writes_where_the_cli_would(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    inst = sidenotch.Instrument.from_toml_str(
        sidenotch.Instrument.sample("sample-1").to_toml().replace('name = "sample-1"', 'name = "wrist a/2"'), name="w.toml"
    )
    summary = sidenotch.export(inst, "dxf")
    assert [os.path.relpath(f) for f in summary["files"]] == [os.path.join("out", "export-wrist_a_2", "wrist_a_2.dxf")]


@pytest.mark.parametrize(
    "call, cause",
    [
        (lambda: sidenotch.design(target_deg=180, lumen_mm=12, spark_gap_mm=-1), "spark_gap_mm: -1 mm must be ≥ 0"),
        (lambda: sidenotch.design(target_deg=180, lumen_mm=-12), "lumen_mm: -12 mm"),
        (lambda: sidenotch.design(target_deg=180, lumen_mm=12, samples=10**9), "samples: 1000000000"),
        (lambda: sidenotch.export(sidenotch.Instrument.sample("sample-1"), "all", "unused", lead_in_mm=1e9), "lead_in_mm: the lead-in"),
    ],
)
def test_messages_name_the_python_arguments(call, cause):
    # The library's messages name the command-line flags (--spark-gap); from Python they
    # name the keyword argument that sets the same thing.
    with pytest.raises(sidenotch.InputError) as e:
        call()
    assert str(e.value).startswith(cause), str(e.value)
    assert "--" not in str(e.value)
