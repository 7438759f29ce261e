"""Effects written in Python: registered, read from configs, found by diagnose, fitted
to the noise floor, in calibrate; the external-moments hook against the built-in
tip_wrench; the errors of bad effects and of hooks that fail."""

import numpy as np
import pytest

import sidenotch


@sidenotch.register_effect
class DeepNotch(sidenotch.Effect):
    name = "deep_notch"
    summary = "notch 3 cut dg_mm deeper than drawn"
    signature = "notch 3 bends more than the model"
    params = {"dg_mm": sidenotch.Param(0.0, range=(-0.5, 0.5), fit=(-0.15, 0.15), typical=(-0.15, 0.15), doc="extra depth of notch 3, mm")}

    def spec(self, spec):
        spec["notches"][2]["depth_mm"] += self.dg_mm


@sidenotch.register_effect
class PyWrench(sidenotch.Effect):
    name = "py_wrench"
    params = {
        "fx_n": sidenotch.Param(0.0, range=(-10, 10), fit=(-1, 1)),
        "fy_n": sidenotch.Param(0.0, range=(-10, 10), fit=(-1, 1)),
    }

    def external_moments(self, shape):
        tip = shape["o3_mm"][0]
        return [(tip[0] - o[0]) * self.fy_n - (tip[1] - o[1]) * self.fx_n for o in shape["beam_top_mm"]]


def with_effect(inst, table):
    return sidenotch.Instrument.from_toml_str(inst.to_toml() + "\n" + table, name="with-effect.toml")


def bench_data(inst, seed=7, noise_mm=0.03, noise_deg=0.5):
    pd = pytest.importorskip("pandas")
    rng = np.random.default_rng(seed)
    r = inst.simulate(np.linspace(0, 1.6, 17), unload=True)
    rows = []
    for trial in (1, 2, 3):
        for k in range(len(r)):
            ph, f = r.phase[k], r.force_n[k]
            rows.append((ph, trial, f, "theta_deg", None, r.theta_deg[k] + rng.normal(0, noise_deg)))
            for j in range(r.n_notches):
                for c, corner in ((2, "O2"), (3, "O3")):
                    for axis, xy in ((0, "x"), (1, "y")):
                        rows.append((ph, trial, f, f"{xy}_{corner}_mm", j + 1, r.points[k, j, c, axis] + rng.normal(0, noise_mm)))
    return pd.DataFrame(rows, columns=["phase", "trial", "force_N", "quantity", "notch", "value"])


def test_a_config_names_a_python_effect():
    base = sidenotch.Instrument.sample("sample-1")
    deep = with_effect(base, "[effects.deep_notch]\ndg_mm = 0.08\n")
    assert deep.effects["deep_notch"] == {"dg_mm": 0.08}
    assert "deep_notch" in sidenotch.candidates()
    # Only notch 3 changed: at a small tension notch 3 bends more, the others nearly alike.
    a, b = base.simulate([0.3]), deep.simulate([0.3])
    assert b.theta_j_deg[0, 2] > a.theta_j_deg[0, 2] + 0.5
    assert deep.info()["notches"][2]["depth_mm"] == pytest.approx(base.notches[2]["depth_mm"] + 0.08)
    assert deep.info()["notches"][1]["depth_mm"] == base.notches[1]["depth_mm"]
    # It reads back and pickles (in a process where the effect is registered).
    import pickle

    assert pickle.loads(pickle.dumps(deep)) == deep


def test_diagnose_finds_the_python_effect_and_the_fit_reaches_the_noise_floor():
    base = sidenotch.Instrument.sample("sample-1")
    truth = with_effect(base, "[effects.deep_notch]\ndg_mm = 0.08\n")
    df = bench_data(truth)
    d = base.diagnose(df, predictive=False)
    best = [c for c in d["candidates"] if c["eligible"]][0]
    assert best["effect"] == "deep_notch"
    assert best["params"]["deep_notch.dg_mm"] == pytest.approx(0.08, abs=0.005)
    floor = d["noise_floor"][1]
    assert best["metrics"]["position_rmse_mm"] < 1.5 * floor
    assert "deep_notch" in d.instrument.effects
    f = base.fit(df, ["deep_notch.dg_mm"], predictive=False)
    assert f["params"][0]["value"] == pytest.approx(0.08, abs=0.005)
    assert f["after"]["position_rmse_mm"] < 1.5 * floor < f["before"]["position_rmse_mm"]


def test_calibrate_shares_a_python_effect_parameter():
    base = sidenotch.Instrument.sample("sample-1")
    truth = with_effect(base, "[effects.deep_notch]\ndg_mm = 0.06\n")
    start = with_effect(base, "[effects.deep_notch]\ndg_mm = 0.0\n").to_toml()
    a = sidenotch.Instrument.from_toml_str(start.replace('name = "sample-1"', 'name = "wrist-a"'))
    b = sidenotch.Instrument.from_toml_str(start.replace('name = "sample-1"', 'name = "wrist-b"'))
    assert (a.name, b.name) == ("wrist-a", "wrist-b")
    c = sidenotch.calibrate([(a, bench_data(truth, seed=1)), (b, bench_data(truth, seed=2))], shared=["deep_notch.dg_mm"])
    assert list(c["shared"]) == ["deep_notch.dg_mm"]
    assert c["shared"]["deep_notch.dg_mm"]["value"] == pytest.approx(0.06, abs=0.005)
    assert [i.effects["deep_notch"]["dg_mm"] for i in c.instrument] == [pytest.approx(0.06, abs=0.005)] * 2


def test_external_moments_hook_matches_the_builtin_tip_wrench():
    base = sidenotch.Instrument.sample("sample-2")
    py = with_effect(base, "[effects.py_wrench]\nfx_n = 0.05\nfy_n = -0.08\n")
    rust = with_effect(base, "[effects.tip_wrench]\nfx_n = 0.05\nfy_n = -0.08\nm_nmm = 0.0\n")
    forces = np.linspace(0, 1.2, 13)
    a, b = py.simulate(forces), rust.simulate(forces)
    assert np.allclose(a.theta_j_deg, b.theta_j_deg, atol=1e-6)
    assert np.allclose(a.points, b.points, atol=1e-6)
    # The load bends the tube at rest.
    assert abs(a.theta_deg[0]) > 0.01


class Broken(sidenotch.Effect):
    name = "broken_hook"
    params = {"k": sidenotch.Param(0.0, range=(-1, 1))}

    def spec(self, spec):
        raise ValueError("no geometry today")


def test_a_hook_that_raises_is_an_input_error_naming_the_effect():
    sidenotch.register_effect(Broken)
    base = sidenotch.Instrument.sample("sample-1")
    with pytest.raises(sidenotch.InputError, match=r"effects\.broken_hook: spec\(\) raised ValueError: no geometry today"):
        with_effect(base, "[effects.broken_hook]\nk = 0.1\n")


class Brittle(sidenotch.Effect):
    """A tip force that raises once notch 1 bends past a limit."""

    name = "brittle_hook"
    params = {"limit_rad": sidenotch.Param(0.2, range=(0, 3))}

    def external_moments(self, shape):
        if shape["theta_rad"][0] > self.limit_rad:
            raise RuntimeError(f"notch 1 past {self.limit_rad} rad")
        return [0.0] * len(shape["theta_rad"])


def test_a_moments_hook_that_raises_mid_solve_is_that_effects_error(capfd):
    sidenotch.register_effect(Brittle)
    inst = with_effect(sidenotch.Instrument.sample("sample-1"), "[effects.brittle_hook]\nlimit_rad = 0.2\n")
    # Below the limit it is a load like any other (here none).
    small = inst.simulate([0.0, 0.05])
    assert np.array_equal(small.theta_j_deg, sidenotch.Instrument.sample("sample-1").simulate([0.0, 0.05]).theta_j_deg)
    with pytest.raises(sidenotch.InputError) as e:
        inst.simulate([0.0, 2.0])
    assert "effects.brittle_hook: external_moments() raised RuntimeError: notch 1 past 0.2 rad" in str(e.value)
    # Said once, in the error: nothing printed at every evaluation.
    assert capfd.readouterr().err == ""
    # The next solve starts afresh: below the limit again, no stale failure.
    assert np.array_equal(inst.simulate([0.0, 0.05]).theta_j_deg, small.theta_j_deg)


@pytest.mark.parametrize(
    "make, cause",
    [
        (lambda: type("X", (), {}), "subclass of sidenotch.Effect"),
        (lambda: type("X", (sidenotch.Effect,), {"spec": lambda s, x: x}), "has no name"),
        (lambda: type("X", (sidenotch.Effect,), {"name": "no_hooks"}), "define spec"),
        (lambda: type("X", (sidenotch.Effect,), {"name": "friction", "spec": lambda s, x: x}), "is an effect of the library"),
        (lambda: type("X", (sidenotch.Effect,), {"name": "Bad Name", "spec": lambda s, x: x}), "lower-case letters"),
        (
            lambda: type("X", (sidenotch.Effect,), {"name": "bad_range", "spec": lambda s, x: x, "params": {"a": sidenotch.Param(5.0, range=(0, 1))}}),
            "bad_range.a",
        ),
    ],
)
def test_bad_effects_are_refused(make, cause):
    with pytest.raises(sidenotch.InputError, match=cause):
        sidenotch.register_effect(make())


def test_unknown_parameter_of_an_effect_instance():
    with pytest.raises(sidenotch.InputError, match="unknown parameter"):
        DeepNotch(dg_mm=0.1, colour=1.0)


@sidenotch.register_effect
class SoftStock(sidenotch.Effect):
    name = "soft_stock"
    params = {"ds": sidenotch.Param(0.0, range=(-0.5, 0.5), fit=(-0.3, 0.3))}

    def spec(self, spec):
        spec["plateau_scale"] = 1.0 + self.ds
        return spec


def test_the_spec_hook_scales_the_material_as_plateau_scale_does():
    base = sidenotch.Instrument.sample("sample-3")
    hook = with_effect(base, "[effects.soft_stock]\nds = -0.2\n")
    text = base.to_toml().replace('preset = "niti-annealed"', 'preset = "niti-annealed"\nplateau_scale = 0.8')
    scaled = sidenotch.Instrument.from_toml_str(text, name="scaled.toml")
    assert scaled.material.get("plateau_scale") == 0.8
    forces = np.linspace(0, 3, 16)
    a, b = hook.simulate(forces), scaled.simulate(forces)
    assert np.allclose(a.theta_j_deg, b.theta_j_deg, atol=1e-9)
    assert not np.allclose(a.theta_j_deg, base.simulate(forces).theta_j_deg, atol=1e-3)
