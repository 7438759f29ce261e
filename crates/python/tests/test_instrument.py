"""Instruments: reading, writing, attributes, pickling and the errors of bad configs."""

import pickle

import pytest
import tomllib

import sidenotch
from conftest import CONFIGS


def test_from_toml_reads_the_config_values():
    inst = sidenotch.Instrument.from_toml(CONFIGS / "sample-1.toml")
    with open(CONFIGS / "sample-1.toml", "rb") as f:
        cfg = tomllib.load(f)
    assert inst.name == "sample-1"
    assert len(inst) == len(cfg["notches"]) == len(inst.notches)
    for got, want in zip(inst.notches, cfg["notches"]):
        assert got["depth_mm"] == want["depth_mm"]
        assert got["beam_length_mm"] == want["beam_length_mm"]
        assert got["tooth_height_mm"] == want["tooth_height_mm"]
    assert inst.outer_diameter_mm == cfg["tube"]["outer_diameter_mm"]
    assert inst.inner_diameter_mm == cfg["tube"]["inner_diameter_mm"]
    assert inst.material["preset"] == "niti-annealed"
    assert inst.effects["friction"]["mu"] == pytest.approx(inst.mu)


@pytest.mark.parametrize("name", sidenotch.SAMPLES)
def test_toml_round_trip_and_pickle(name):
    inst = sidenotch.Instrument.sample(name)
    again = sidenotch.Instrument.from_toml_str(inst.to_toml(), name=name)
    assert again == inst
    assert again.to_dict() == inst.to_dict()
    back = pickle.loads(pickle.dumps(inst))
    assert back == inst and back.name == inst.name
    # The same instrument solves the same.
    a = inst.simulate([0.7]).theta_deg[0]
    b = back.simulate([0.7]).theta_deg[0]
    assert a == b


def test_measured_curve_survives_pickling_from_another_folder(tmp_path, monkeypatch):
    inst = sidenotch.Instrument.from_toml(CONFIGS / "examples" / "measured-curve.toml")
    blob = pickle.dumps(inst)
    monkeypatch.chdir(tmp_path)
    back = pickle.loads(blob)
    assert back.simulate([1.0]).theta_deg[0] == inst.simulate([1.0]).theta_deg[0]


def test_info_is_the_derived_geometry():
    inst = sidenotch.Instrument.sample("sample-3")
    info = inst.info()
    assert info["name"] == "sample-3"
    assert len(info["notches"]) == len(inst)
    total = sum(n["closure_angle_deg"] for n in info["notches"])
    assert total == pytest.approx(info["theta_max_deg"], abs=1e-9)


def test_info_matches_the_cli(cli):
    for name in sidenotch.SAMPLES:
        want = cli.json("info", "--config", CONFIGS / f"{name}.toml", "--json")
        got = sidenotch.Instrument.from_toml(CONFIGS / f"{name}.toml").info()
        assert got == want


@pytest.mark.parametrize(
    "text, cause",
    [
        ("[tube\n", "line 1"),
        ("[tube]\nouter_diameter_mm = 2.3\n", "inner_diameter_mm"),
        ("", "tube"),
    ],
)
def test_bad_config_text_is_an_input_error(text, cause):
    with pytest.raises(sidenotch.InputError) as e:
        sidenotch.Instrument.from_toml_str(text, name="bad.toml")
    msg = str(e.value)
    assert "bad.toml" in msg and cause in msg and "\n" not in msg


def test_bad_config_files_give_the_cli_cause(cli):
    corpus = CONFIGS.parent / "tests" / "corpus"
    for name in ["negative-mu.toml", "negative-beam-length.toml", "nan-depth.toml", "no-notches.toml"]:
        with pytest.raises(sidenotch.InputError) as e:
            sidenotch.Instrument.from_toml(corpus / name)
        # The same one line the CLI prints after `error: `, exit code 2.
        import subprocess

        from conftest import cli_path

        p = subprocess.run([str(cli_path()), "info", "--config", str(corpus / name)], capture_output=True, text=True)
        assert p.returncode == 2
        assert str(e.value) in p.stderr


def test_missing_file_and_unknown_sample():
    with pytest.raises(sidenotch.InputError, match="no-such.toml"):
        sidenotch.Instrument.from_toml("no-such.toml")
    with pytest.raises(sidenotch.InputError, match="sample-1, sample-2"):
        sidenotch.Instrument.sample("sample-9")
    assert issubclass(sidenotch.InputError, sidenotch.SidenotchError)
    assert issubclass(sidenotch.SolveError, sidenotch.SidenotchError)


def test_instrument_cannot_be_made_from_anything_else():
    with pytest.raises(TypeError):
        sidenotch.Instrument("sample-1")
