"""compare, fit, diagnose, calibrate: the same fields and numbers as the CLI's JSON, from a
CSV path or a DataFrame, and their errors."""

import numpy as np
import pytest

import sidenotch
from conftest import TUTORIAL

CONFIG = TUTORIAL / "instrument.toml"
DATA = TUTORIAL / "bench-data.csv"


@pytest.fixture(scope="module")
def inst():
    return sidenotch.Instrument.from_toml(CONFIG)


def test_compare_equals_the_cli(cli, inst, tmp_path):
    want = cli.json("compare", "--config", CONFIG, "--data", DATA, "--json", "--no-plot", "--out", tmp_path)
    assert inst.compare(DATA) == want


def test_compare_reads_a_dataframe_like_the_file(inst):
    pd = pytest.importorskip("pandas")
    df = pd.read_csv(DATA)
    a, b = inst.compare(df), inst.compare(DATA)
    for key in ("angle_rmse_deg", "position_rmse_mm", "load", "unload", "noise_floor"):
        assert a[key] == b[key]
    assert a["residual_count"] == b["residual_count"] > 0


def test_compare_of_the_model_with_itself_is_exact():
    pd = pytest.importorskip("pandas")
    inst = sidenotch.Instrument.sample("sample-1")
    r = inst.simulate([0.0, 0.5, 1.0, 1.5])
    rows = []
    for k in range(len(r)):
        rows.append(("load", 1, r.force_n[k], "theta_deg", "", r.theta_deg[k]))
        for j in range(r.n_notches):
            rows.append(("load", 1, r.force_n[k], "x_O3_mm", j + 1, r.points[k, j, 3, 0]))
            rows.append(("load", 1, r.force_n[k], "y_O3_mm", j + 1, r.points[k, j, 3, 1]))
    df = pd.DataFrame(rows, columns=["phase", "trial", "force_N", "quantity", "notch", "value"])
    m = inst.compare(df)
    assert m["angle_rmse_deg"] < 1e-9 and m["position_rmse_mm"] < 1e-9


def test_fit_equals_the_cli(cli, inst, tmp_path):
    out = tmp_path / "fitted.toml"
    want = cli.json("fit", "--config", CONFIG, "--data", DATA, "--params", "friction.mu", "--out", out, "--json", "--no-predictive")
    got = inst.fit(DATA, "friction.mu", predictive=False)
    want.pop("config")
    assert dict(got) == want
    # The calibrated instrument is the config the CLI wrote.
    assert got.instrument == sidenotch.Instrument.from_toml(out)
    assert got["chi2_after"] < got["chi2_before"]


def test_diagnose_equals_the_cli(cli, inst):
    want = cli.json("diagnose", "--config", CONFIG, "--data", DATA, "--json", "--no-predictive")
    # Effects the other tests registered in this process are candidates here, not in the
    # CLI: leave them out (the CLI's are those it tried or skipped), and out of the list
    # of what was skipped.
    cli_names = {c["effect"] for c in want["candidates"]} | {s["effect"] for s in want["skipped"]}
    library = [c for c in sidenotch.candidates() if c in cli_names]
    assert {"depth_offset", "tip_wrench"} <= set(library)
    got = inst.diagnose(DATA, predictive=False, candidates=library)
    got["skipped"] = [s for s in got["skipped"] if s["effect"] in library]
    want.pop("seconds"), got.pop("seconds")
    assert dict(got) == want
    best = [c for c in want["candidates"] if c["eligible"]][0]
    assert best["effect"] in got.instrument.effects


def test_diagnose_candidates_and_progress(inst):
    calls = []
    r = inst.diagnose(DATA, candidates=["friction", "tip_load"], predictive=False, progress=lambda *a: calls.append(a))
    tried = {c["effect"] for c in r["candidates"]}
    assert tried <= {"friction", "tip_load"} and tried
    assert calls and calls[-1][0] == calls[-1][1]
    assert all(isinstance(c[2], str) for c in calls)


def test_calibrate_equals_the_cli(cli, tmp_path):
    want = cli.json("calibrate", "--set", f"{CONFIG}={DATA}", "--shared", "friction.mu", "--json")
    got = sidenotch.calibrate([(sidenotch.Instrument.from_toml(CONFIG), DATA)], shared=["friction.mu"])
    want.pop("seconds"), got.pop("seconds")
    assert dict(got) == want
    assert len(got.instrument) == 1 and got.predicted == []


@pytest.mark.parametrize(
    "call, cause",
    [
        (lambda i: i.compare("no-such.csv"), "no-such.csv"),
        (lambda i: i.compare(42), "expected a CSV path or a pandas DataFrame"),
        (lambda i: i.fit(DATA, "friction.nope"), "friction.nope"),
        (lambda i: i.fit(DATA, ["friction.mu", "friction.mu"]), "params: friction.mu is given twice"),
        (lambda i: i.fit(DATA, []), "params: name at least one parameter"),
        (lambda i: i.diagnose(DATA, candidates=["nope"]), "candidates: `nope` is not a candidate"),
        (lambda i: i.diagnose(DATA, exclude=["nope"]), "^exclude nope: not a candidate"),
        (lambda i: i.fit(DATA, "friction.nope"), "^params friction.nope: friction has friction.mu"),
        (lambda i: sidenotch.calibrate([(i, DATA)], shared=["friction.mu"], each=["friction.mu"]), "^each friction.mu: is also shared"),
        (lambda i: i.diagnose(DATA, bench=["couch"]), "bench couch: the bench items are insert and tip_contact"),
        (lambda i: sidenotch.calibrate([(i,)], shared=["friction.mu"]), r"sets\[0\]: expected \(Instrument, data\)"),
        (lambda i: sidenotch.calibrate([(i, DATA)], shared=["friction.mu"], leave_one_out=True), "at least two sets"),
    ],
)
def test_bad_requests_are_input_errors(inst, call, cause):
    with pytest.raises(sidenotch.InputError, match=cause):
        call(inst)


def test_data_with_other_notches_is_refused(tmp_path):
    path = tmp_path / "nine.csv"
    path.write_text("phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_j_deg,9,3.0\n")
    with pytest.raises(sidenotch.InputError, match="notch 9"):
        sidenotch.Instrument.sample("sample-1").compare(path)


class FakeTqdm:
    """What _progress uses of tqdm, recorded."""

    made = []

    def __init__(self, desc, total):
        self.desc, self.total, self.n, self.postfix, self.closed, self.seen = desc, total, 0, None, False, []
        FakeTqdm.made.append(self)

    def set_description(self, d):
        self.desc = d

    def set_postfix_str(self, s):
        self.postfix = s

    def refresh(self):
        self.seen.append((self.n, self.total))

    def close(self):
        self.closed = True


def test_progress_true_drives_a_tqdm_bar(inst, monkeypatch):
    import sys
    import types

    monkeypatch.setitem(sys.modules, "tqdm", types.ModuleType("tqdm"))
    monkeypatch.setitem(sys.modules, "tqdm.auto", types.SimpleNamespace(tqdm=FakeTqdm))
    FakeTqdm.made.clear()
    inst.diagnose(DATA, candidates=["friction", "tip_load"], predictive=False, progress=True)
    sidenotch.design(target_deg=120, lumen_mm=15, notches=(4, 4), samples=32, finalists=1, yield_samples=10, progress=True)
    diag, des = FakeTqdm.made
    assert diag.closed and des.closed
    assert diag.seen and diag.seen[-1][0] == diag.seen[-1][1] and diag.postfix
    assert des.desc.startswith("design: ") and des.seen
