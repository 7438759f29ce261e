"""simulate: array shapes, the model's invariants, agreement with the CLI to the last
printed digit, errors, the GIL released."""

import csv
import io
import threading
import time

import numpy as np
import pytest

import sidenotch
from conftest import CONFIGS


def num(x):
    """The CLI's number format: 9 decimals, trailing zeros dropped."""
    if not np.isfinite(x):
        return ""
    s = f"{x:.9f}".rstrip("0").rstrip(".")
    return "0" if s == "-0" else s


def test_shapes_and_types():
    inst = sidenotch.Instrument.sample("sample-2")
    n = len(inst)
    r = inst.simulate(np.linspace(0, 1.2, 7), unload=True)
    assert len(r) == 14
    assert r.theta_deg.shape == (14,) and r.theta_j_deg.shape == (14, n)
    assert r.points.shape == (14, n, 4, 2)
    assert r.closed.dtype == bool and r.closed.shape == (14, n)
    assert r.multiple_equilibria.dtype == bool
    assert list(r.phase) == ["load"] * 7 + ["unload"] * 7
    assert np.array_equal(r.force_n[7:], r.force_n[:7][::-1])
    assert r.solved.all()


def test_invariants_of_the_model():
    inst = sidenotch.Instrument.sample("sample-1")
    r = inst.simulate(np.linspace(0, 2.0, 41), unload=True)
    # Θ = Σ θ_j (Eq. 34).
    assert np.allclose(r.theta_deg, r.theta_j_deg.sum(axis=1), atol=1e-9)
    # At rest nothing bends; under tension the tip tension is below the actuator's (friction).
    assert r.theta_deg[0] == 0.0
    assert np.all(r.f_app1_n[1:41] <= r.force_n[1:41] + 1e-12)
    # Loading: Θ does not fall as the tension rises.
    assert np.all(np.diff(r.theta_deg[:41]) >= -1e-9)
    # Hysteresis: unloading bends at least as far as loading at the same tension.
    load, unload = r.theta_deg[:41], r.theta_deg[41:][::-1]
    assert np.all(unload >= load - 1e-9)
    assert np.max(unload - load) > 1.0
    # Each beam's base O0 of notch j is the top of the beam below it (notch j+1 is
    # proximal): the tube is one piece. Base frame: the proximal notch starts at the origin.
    assert np.allclose(r.points[:, -1, 0, :], 0.0, atol=1e-12)
    # A closed notch is at its closure angle.
    theta_max = np.array([n["closure_angle_deg"] for n in inst.info()["notches"]])
    closed = r.closed
    assert closed[-1].any() or closed[40].any()
    assert np.allclose(r.theta_j_deg[closed], np.broadcast_to(theta_max, closed.shape)[closed], atol=1e-6)


@pytest.mark.parametrize("name", sidenotch.SAMPLES)
def test_agrees_with_the_cli_to_the_last_printed_digit(cli, tmp_path, name):
    config = CONFIGS / f"{name}.toml"
    text = cli("simulate", "--config", config, "--forces", "0:2:0.05", "--unload", "--print", "csv", "--no-plot", "--out", tmp_path / "out")
    rows = list(csv.DictReader(io.StringIO(text)))
    inst = sidenotch.Instrument.from_toml(config)
    forces = np.array([float(r["force_N"]) for r in rows[: len(rows) // 2]])
    r = inst.simulate(forces, unload=True)
    assert len(rows) == len(r)
    n = len(inst)
    for k, row in enumerate(rows):
        assert row["phase"] == r.phase[k]
        assert row["theta_deg"] == num(r.theta_deg[k])
        assert row["f_app1_N"] == num(r.f_app1_n[k])
        assert row["multiple_equilibria"] == str(bool(r.multiple_equilibria[k])).lower()
        closed = ";".join(str(j + 1) for j in range(n) if r.closed[k, j])
        assert row["closed"].replace(" ", "") in (closed, closed.replace(";", ","))
        for j in range(n):
            assert row[f"theta_{j + 1}_deg"] == num(r.theta_j_deg[k, j])
            for c, corner in enumerate(["O0", "O1", "O2", "O3"]):
                assert row[f"x_{corner}_{j + 1}_mm"] == num(r.points[k, j, c, 0])
                assert row[f"y_{corner}_{j + 1}_mm"] == num(r.points[k, j, c, 1])


PER_NOTCH = [
    "kappa_per_mm", "moment_nmm", "beam_moment_nmm", "contact_moment_nmm", "strain",
    "neutral_axis_mm", "peak_tension_strain", "peak_compression_strain", "e_eq_mpa",
    "beta_rad", "normal_force_n", "friction_force_n", "tension_n",
]


@pytest.mark.parametrize("name", ["sample-1", "sample-4"])
def test_every_per_notch_quantity_equals_the_cli_json(cli, tmp_path, name):
    # A loading run (solved state by state into the arrays) and a history (through
    # Solver::history): the CLI's JSON prints every number in full.
    config = CONFIGS / f"{name}.toml"
    inst = sidenotch.Instrument.from_toml(config)
    for unload, out in [(False, "load"), (True, "cycle")]:
        args = ["simulate", "--config", config, "--forces", "0:2:0.25", "--print", "json", "--no-plot", "--out", tmp_path / out]
        states = cli.json(*args, *(["--unload"] if unload else []))["states"]
        r = inst.simulate(np.arange(9) * 0.25, unload=unload)
        assert len(states) == len(r)
        for k, st in enumerate(states):
            assert st["theta_deg"] == r.theta_deg[k] and st["f_app1_n"] == r.f_app1_n[k]
            for j, notch in enumerate(st["notches"]):
                assert notch["theta_deg"] == r.theta_j_deg[k, j]
                for field in PER_NOTCH:
                    assert notch[field] == getattr(r, field)[k, j], (k, j, field)


def test_a_loading_run_equals_the_loading_half_of_its_cycle():
    inst = sidenotch.Instrument.sample("sample-3")
    f = np.linspace(0.0, 4.0, 33)
    run, cycle = inst.simulate(f), inst.simulate(f, unload=True)
    for name in ["theta_deg", "f_app1_n", "multiple_equilibria", "stuck", "closed", "points", "theta_j_deg", *PER_NOTCH]:
        assert np.array_equal(getattr(run, name), getattr(cycle, name)[:33]), name
    # The per-notch arrays are views of one block: O0–O3 and θ_j of the same rows.
    assert np.may_share_memory(run.points, run.theta_j_deg)


def test_default_forces_close_every_notch():
    r = sidenotch.Instrument.sample("sample-1").simulate()
    assert len(r) == 41 and r.force_n[0] == 0.0
    assert r.closed[-1].all()


def test_stroke_input():
    inst = sidenotch.Instrument.sample("sample-1")
    r = inst.simulate(stroke_mm=[0.0, 0.2, 0.4])
    assert np.array_equal(r.stroke_mm, [0.0, 0.2, 0.4])
    assert r.theta_deg[0] == 0.0 and np.all(np.diff(r.theta_deg) > 0)
    # The tension a stroke needs, applied as a force, bends the same.
    again = inst.simulate([r.force_n[2]])
    assert again.theta_deg[0] == pytest.approx(r.theta_deg[2], abs=1e-6)


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    r = sidenotch.Instrument.sample("sample-4").simulate([0, 1, 2])
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df["force_n"]) == [0, 1, 2]
    assert np.array_equal(df[[f"theta_j_deg_{j + 1}" for j in range(r.n_notches)]].to_numpy(), r.theta_j_deg)


@pytest.mark.parametrize(
    "kwargs, cause",
    [
        ({"forces": [-1.0]}, "forces: value 0 is -1"),
        ({"forces": [0.0, float("nan")]}, "forces: value 1 is NaN"),
        ({"forces": [1.0, 0.5], "unload": True}, "increasing"),
        ({"forces": [], "unload": False}, "at least one"),
        ({"forces": [[1.0]]}, "1-D"),
        ({"forces": [1.0], "stroke_mm": [0.1]}, "either"),
        ({"forces": np.zeros(2_000_001)}, "at most 2000000"),
    ],
)
def test_bad_series_are_input_errors(kwargs, cause):
    inst = sidenotch.Instrument.sample("sample-1")
    with pytest.raises(sidenotch.InputError, match=cause.replace("(", r"\(")):
        inst.simulate(**kwargs)


def test_the_gil_is_released_while_solving():
    inst = sidenotch.Instrument.sample("sample-3")
    forces = np.linspace(0, 4, 20_000)
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    start = time.perf_counter()
    inst.simulate(forces, unload=True)
    end = time.perf_counter()
    done.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    # The call is long enough to tell (40 000 states), and a thread holding the GIL for
    # the whole of it would let the ticker run 0 times.
    assert end - start > 0.05, end - start
    assert len(during) >= 3, (end - start, len(during))


def test_a_tension_beyond_the_traced_path_carries_the_chains_state():
    # This config's loading path stops early (a corrector failure far above the tensions
    # the bench asks for): a tension beyond it is refused, with the state where it stopped.
    from conftest import ROOT

    inst = sidenotch.Instrument.from_toml(ROOT / "crates" / "model" / "tests" / "regressions" / "tracer-stops-early.toml")
    r = inst.simulate()
    top = r.force_n[-1]
    assert r.solved.all() and top > 1.0
    with pytest.raises(sidenotch.InputError, match="ask for tensions up to") as e:
        inst.simulate([2.0 * top])
    state = e.value.state
    assert len(state["theta_rad"]) == len(inst) == len(state["closed"])
    assert state["f_app1_n"] > 0 and state["phase"] in ("Load", "load")
    # The message names the largest tension the path answers: the end of the default range.
    assert f"up to {np.floor(top * 1000) / 1000:.3f}" in str(e.value)
