"""Studies beyond one process: a design search sharded by seed, a sweep sharded by
ranges of its first axis, run on any executor (anything with ``submit`` or ``map``:
``concurrent.futures``, ``dask.distributed.Client``, Ray's executors) or in this process.

Each shard is a module-level function of picklable arguments, so it crosses to worker
processes and machines; the results are put together in shard order, so a study gives the
same result on any executor as in series.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence

from . import Design, InputError, Instrument, Progress, _native, _progress

#: Most shards one study plans.
MAX_SHARDS = 10_000
#: Most candidates a study may plan (samples per notch count × notch counts).
MAX_CANDIDATES = 10**9


def _run(executor: Any, fn: Callable[..., Any], args: Sequence[tuple], progress: Progress = None, what: str = "") -> List[Any]:
    """``fn(*a)`` for every ``a`` of ``args``, in order, on ``executor`` (None: here);
    ``progress(done, total)`` after each result, in shard order (``True``: a tqdm bar)."""
    if executor is None:
        results = (fn(*a) for a in args)
    elif hasattr(executor, "submit"):
        futures = [executor.submit(fn, *a) for a in args]
        results = (f.result() for f in futures)
    elif hasattr(executor, "map"):
        results = iter(executor.map(fn, *zip(*args)))
    else:
        raise InputError(f"executor: expected something with submit or map, got {type(executor).__name__}")
    report, close = _progress(progress, what)
    out: List[Any] = []
    try:
        if report is not None:
            report(0, len(args))
        for r in results:
            out.append(r)
            if report is not None:
                report(len(out), len(args))
    finally:
        close()
    return out


def _design_shard(kwargs: Dict[str, Any]) -> Dict[str, Any]:
    """One shard of a design study: a design search with its own seed (runs anywhere)."""
    from . import design

    from . import SidenotchError

    try:
        d = design(**kwargs)
    except SidenotchError as e:
        # The problem was checked before the shards went out: what fails here is this
        # shard's search (no feasible design, a design the verification cannot solve),
        # a result of the study, not a reason to lose the others.
        return {"seed": kwargs["seed"], "ok": False, "error": str(e), "candidates": 0}
    s = d.summary
    return {
        "seed": kwargs["seed"],
        "objective": _objective(s, kwargs.get("objective") or "force"),
        "ok": bool(s["verification"]["ok"]),
        "summary": s,
        "config_toml": d.config_toml,
        "candidates": int(s.get("candidates_evaluated", 0)),
    }


def _objective(summary: Dict[str, Any], objective: str) -> float:
    key = {"force": "force_n", "length": "length_mm", "strain": "peak_strain"}[objective]
    return float(summary["objectives"][key])


@dataclass(frozen=True)
class DesignStudy:
    """A sharded design search: ``best`` (the verified design with the best objective over
    every shard), ``shards`` (one record per shard: seed, objective, ok, or error) and
    ``candidates`` (load-curve evaluations over every shard)."""

    best: Optional[Design]
    shards: List[Dict[str, Any]] = field(repr=False)
    candidates: int = 0


def design_study(
    *,
    target_deg: float,
    lumen_mm: float,
    candidates: int = 100_000,
    shards: int = 8,
    executor: Any = None,
    seed: int = 1,
    notches: tuple = (4, 10),
    progress: Progress = None,
    **options: Any,
) -> DesignStudy:
    """Search ``candidates`` space-filling designs (over every notch count of
    ``notches``) for ``target_deg`` in a ``lumen_mm`` lumen, split into ``shards``
    searches of their own seed (``seed``, ``seed + 1``, …), each refined and verified,
    run on ``executor``; the best verified design wins (ties: the lower seed). The other
    options are those of :func:`sidenotch.design`. ``progress`` is called as
    ``progress(shards_done, shards)`` as the shards' results come in, in shard order
    (``True``: a tqdm bar)."""
    if not (isinstance(shards, int) and 1 <= shards <= MAX_SHARDS):
        raise InputError(f"shards: {shards!r}: a whole number from 1 to {MAX_SHARDS}")
    if not (isinstance(candidates, int) and 1 <= candidates <= MAX_CANDIDATES):
        raise InputError(f"candidates: {candidates!r}: a whole number from 1 to {MAX_CANDIDATES}")
    counts = int(notches[1]) - int(notches[0]) + 1
    if counts < 1:
        raise InputError(f"notches: {notches!r}: (low, high) with low ≤ high")
    per = -(-candidates // (shards * counts))  # samples per notch count in each shard
    if per > 65_536:
        raise InputError(f"candidates: {candidates} over {shards} shards needs {per} samples per notch count and shard, at most 65536: use more shards")
    args = [
        (dict(target_deg=target_deg, lumen_mm=lumen_mm, notches=tuple(notches), samples=per, seed=seed + k, reproducible=True, **options),)
        for k in range(shards)
    ]
    # Every shard's problem is the same but for its seed: refuse a bad one here, once.
    from . import design

    design(**args[0][0], _check_only=True)
    results = _run(executor, _design_shard, args, progress, "design study")
    objective = options.get("objective") or "force"
    ok = [r for r in results if r.get("ok")]
    best = None
    if ok:
        win = min(ok, key=lambda r: (r["objective"], r["seed"]))
        inst = Instrument.from_toml_str(win["config_toml"], name="design.toml")
        best = Design(
            instrument=inst,
            summary=win["summary"],
            config_toml=win["config_toml"],
            evaluations_csv="",
            pareto_csv=None,
            cut_files={},
        )
    records = [{k: v for k, v in r.items() if k not in ("summary", "config_toml")} for r in results]
    return DesignStudy(best=best, shards=records, candidates=sum(r.get("candidates", 0) for r in results))


def _sweep_shard(inst: Instrument, vary: List[tuple], target_deg: float) -> List[Dict[str, Any]]:
    """One shard of a sweep: its part of the first axis, every value of the others."""
    return _native._sweep(inst._native, vary, target_deg)


def sweep(
    inst: Instrument,
    vary: Dict[str, Sequence[float]],
    *,
    target_deg: float,
    executor: Any = None,
    shards: Optional[int] = None,
    progress: Progress = None,
) -> List[Dict[str, Any]]:
    """The forward model at every point of the grid of ``vary`` ({parameter: values}, as
    ``sidenotch sweep --vary``; the last varies fastest): one record per point
    (Θ_max, force to the target, closing order, tip-first, strain, …). With an
    ``executor`` the first axis is split into ``shards`` ranges (default: one per value),
    solved there; the records come back in grid order. ``progress(shards_done,
    shards)`` as for :func:`design_study`."""
    if not isinstance(inst, Instrument):
        raise InputError(f"inst: expected an Instrument, got {type(inst).__name__}")
    if not vary:
        raise InputError("vary: give at least one parameter to vary")
    axes = [(str(k), [float(v) for v in vals]) for k, vals in vary.items()]
    first_name, first = axes[0]
    if not first:
        raise InputError(f"vary {first_name}: give at least one value")
    n = len(first) if shards is None else shards
    if not (isinstance(n, int) and 1 <= n <= MAX_SHARDS):
        raise InputError(f"shards: {shards!r}: a whole number from 1 to {MAX_SHARDS}")
    n = min(n, len(first))
    bounds = [round(k * len(first) / n) for k in range(n + 1)]
    args = [(inst, [(first_name, first[bounds[k] : bounds[k + 1]])] + axes[1:], float(target_deg)) for k in range(n)]
    out: List[Dict[str, Any]] = []
    for part in _run(executor, _sweep_shard, args, progress, "sweep"):
        out.extend(part)
    return out
