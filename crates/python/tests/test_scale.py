"""Studies on executors: a design study sharded by seed and a sweep sharded by ranges
give the same result in series, on threads, on spawned and forked processes and on a Dask
LocalCluster of two workers."""

import multiprocessing
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import pytest

import sidenotch

STUDY = dict(target_deg=120, lumen_mm=15, candidates=2000, shards=4, notches=(4, 5), finalists=1, yield_samples=20)
GRID = {"notches.depth_mm": [2.0, 2.05, 2.1], "notch.tooth_gradient": [-0.5, 0.0, 0.5]}


@pytest.fixture(scope="module")
def serial():
    inst = sidenotch.Instrument.sample("sample-1")
    return sidenotch.design_study(**STUDY), sidenotch.sweep(inst, GRID, target_deg=90), inst


def test_the_study_picks_the_best_verified_shard(serial):
    study, _, _ = serial
    assert len(study.shards) == 4 and [s["seed"] for s in study.shards] == [1, 2, 3, 4]
    ok = [s for s in study.shards if s["ok"]]
    assert study.best is not None
    assert study.best.summary["objectives"]["force_n"] == min(s["objective"] for s in ok)
    assert study.candidates >= 2000
    # The best design bends to the target at its force.
    r = study.best.instrument.simulate([study.best.summary["verification"]["force_n"]])
    assert r.theta_deg[0] == pytest.approx(120, abs=0.5)


def test_the_sweep_is_the_grid_in_order(serial):
    _, points, _ = serial
    assert [p["values"] for p in points] == [[d, g] for d in GRID["notches.depth_mm"] for g in GRID["notch.tooth_gradient"]]
    # Θ_max = Σ L_j / l_c,j (Eq. 44): a deeper cut has a longer chord l_c, so it falls
    # with the depth, and the tooth heights do not enter it.
    tmax = [p["theta_max_deg"] for p in points if p["values"][1] == 0.0]
    assert tmax == sorted(tmax, reverse=True) and tmax[0] > tmax[-1] + 1.0
    for d in GRID["notches.depth_mm"]:
        same = {round(p["theta_max_deg"], 9) for p in points if p["values"][0] == d}
        assert len(same) == 1


def check_same(serial, executor):
    study, points, inst = serial
    other = sidenotch.design_study(executor=executor, **STUDY)
    assert other.best == study.best and other.best.summary == study.best.summary
    assert other.shards == study.shards
    assert sidenotch.sweep(inst, GRID, target_deg=90, executor=executor, shards=2) == points


def test_threads(serial):
    with ThreadPoolExecutor(2) as ex:
        check_same(serial, ex)


def test_progress_counts_the_shards_as_they_come_in(serial):
    study, points, inst = serial
    calls = []
    with ThreadPoolExecutor(2) as ex:
        other = sidenotch.design_study(executor=ex, progress=lambda *a: calls.append(a), **STUDY)
        assert other.best == study.best
        assert calls == [(0, 4), (1, 4), (2, 4), (3, 4), (4, 4)]
        calls.clear()
        assert sidenotch.sweep(inst, GRID, target_deg=90, executor=ex, shards=2, progress=lambda *a: calls.append(a)) == points
        assert calls == [(0, 2), (1, 2), (2, 2)]
    with pytest.raises(sidenotch.InputError, match="progress"):
        sidenotch.sweep(inst, GRID, target_deg=90, progress="yes")


def test_spawned_processes(serial):
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as ex:
        check_same(serial, ex)


@pytest.mark.skipif("fork" not in multiprocessing.get_all_start_methods(), reason="no fork here")
def test_forked_processes_after_parallel_work_here(serial):
    # `serial` ran the design searches' parallel work in this process: a forked worker
    # inherits that thread pool without its threads and must not wait on it.
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("fork")) as ex:
        check_same(serial, ex)


def test_dask_local_cluster_of_two_workers(serial):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            check_same(serial, client)
            assert len(client.scheduler_info()["workers"]) == 2


@pytest.mark.parametrize(
    "call, cause",
    [
        (lambda: sidenotch.design_study(**{**STUDY, "shards": 0}), "shards: 0"),
        (lambda: sidenotch.design_study(**{**STUDY, "candidates": 10**10}), "candidates"),
        (lambda: sidenotch.design_study(**{**STUDY, "shards": 1, "candidates": 10**6}), "at most 65536"),
        (lambda: sidenotch.design_study(**{**STUDY, "executor": object()}), "submit or map"),
        (lambda: sidenotch.sweep(sidenotch.Instrument.sample("sample-1"), {}, target_deg=90), "at least one parameter"),
        (lambda: sidenotch.sweep(sidenotch.Instrument.sample("sample-1"), {"nope": [1.0]}, target_deg=90), "nope"),
    ],
)
def test_bad_studies_are_input_errors(call, cause):
    with pytest.raises(sidenotch.InputError, match=cause):
        call()
