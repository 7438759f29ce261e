"""sidenotch: model, check against measurements, and design superelastic (NiTi)
side-notched tube wrists, from Python.

>>> import sidenotch
>>> inst = sidenotch.Instrument.sample("sample-1")
>>> r = inst.simulate([0.0, 0.5, 1.0])
>>> r.theta_deg.shape
(3,)

Every call runs the Rust library with the GIL released; errors are
:class:`InputError` (bad config, table or argument: what the command-line tools
exit 2 on) or :class:`SolveError` (no state found: exit 1), with the same one-line
causes.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _sidenotch as _native
from ._sidenotch import InputError, SidenotchError, SolveError

__version__ = _native.__version__
SAMPLES: List[str] = list(_native.SAMPLES)

__all__ = [
    "Instrument",
    "SimulationResult",
    "Report",
    "Design",
    "InputError",
    "SolveError",
    "SidenotchError",
    "SAMPLES",
    "candidates",
    "calibrate",
    "design",
    "export",
    "Effect",
    "Param",
    "register_effect",
    "design_study",
    "sweep",
    "DesignStudy",
]

PathLike = Union[str, "os.PathLike[str]"]

#: Column of every per-notch quantity in the block a simulation returns (then O0–O3).
_NOTCH_INDEX = {name: k for k, name in enumerate(_native.NOTCH_COLUMNS)}
Progress = Union[None, bool, Callable[..., Any]]


def _progress(progress: Progress, what: str) -> Tuple[Optional[Callable[..., Any]], Callable[[], None]]:
    """A progress callable for the native call and a function that closes it.

    ``True`` shows a tqdm bar where tqdm is installed (nothing otherwise); a callable
    is called as the native code reports.
    """
    if progress is None or progress is False:
        return None, lambda: None
    if progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            return None, lambda: None
        bar = tqdm(desc=what, total=0)

        def update(*args: Any) -> None:
            # (done, total, name) of diagnose, (done, total) of calibrate,
            # (stage, done, total) of design.
            if isinstance(args[0], str):
                stage, done, total = args
                bar.set_description(f"{what}: {stage}")
            else:
                done, total = args[0], args[1]
                if len(args) > 2:
                    bar.set_postfix_str(str(args[2]))
            bar.total = int(total)
            bar.n = int(done)
            bar.refresh()

        return update, bar.close
    if not callable(progress):
        raise InputError(f"progress: expected a callable, True or None, got {type(progress).__name__}")
    return progress, lambda: None


@dataclass(frozen=True)
class SimulationResult:
    """A solved load history: one row per tension (loading rows, then unloading rows).

    Arrays (``n`` = rows, ``m`` = notches, notch 1 = distal first):

    - ``force_n`` (n,), ``phase`` (n,) of ``"load"``/``"unload"``, ``solved`` (n,) bool
      (False only where the sequential solver has no state; ``notes`` says why and the
      row's numbers are NaN);
    - ``theta_deg`` (n,) total bending angle Θ, ``theta_j_deg`` (n, m) every notch's θ_j;
    - ``points`` (n, m, 4, 2): O0, O1, O2, O3 of every notch in the base frame [mm];
    - ``f_app1_n`` (n,) tension at the tip attachment, ``closed`` (n, m) bool,
      ``multiple_equilibria`` (n,) bool, ``stuck`` (n,) bool;
    - per-notch (n, m): ``kappa_per_mm``, ``moment_nmm``, ``beam_moment_nmm``,
      ``contact_moment_nmm``, ``strain``, ``neutral_axis_mm``, ``peak_tension_strain``,
      ``peak_compression_strain``, ``e_eq_mpa``, ``beta_rad``, ``normal_force_n``,
      ``friction_force_n``, ``tension_n``;
    - the per-notch arrays and ``points`` are views into one (n, m, 22) block, filled in
      one pass (``np.ascontiguousarray`` makes a contiguous copy where one is needed);
    - ``stroke_mm`` (n,) for a stroke series; ``snap_throughs``: list of dicts.
    """

    arrays: Dict[str, Any] = field(repr=False)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__") or name == "arrays":
            raise AttributeError(name)
        a = self.arrays
        if name not in a:
            # Made on first access from what the native call returned: the per-notch
            # views of its block, the phase names, the notes by row.
            block = a["notch_values"]
            k = _NOTCH_INDEX.get(name)
            if k is not None:
                a[name] = block[:, :, k]
            elif name == "points":
                a[name] = block[:, :, len(_NOTCH_INDEX) :].reshape(block.shape[0], block.shape[1], 4, 2)
            elif name == "phase":
                a[name] = np.where(a["unloading"], "unload", "load")
            elif name == "notes":
                notes: List[Optional[str]] = [None] * len(a["force_n"])
                for row, why in a["note_rows"]:
                    notes[row] = why
                a[name] = notes
            else:
                raise AttributeError(name)
        return a[name]

    def __getstate__(self) -> Dict[str, Any]:
        return {"arrays": self.arrays}

    def __setstate__(self, state: Dict[str, Any]) -> None:
        object.__setattr__(self, "arrays", state["arrays"])

    def __len__(self) -> int:
        return int(self.arrays["force_n"].shape[0])

    def __repr__(self) -> str:
        n, m = self.arrays["notch_values"].shape[:2]
        return f"SimulationResult({n} tensions, {m} notches)"

    @property
    def n_notches(self) -> int:
        return int(self.arrays["notch_values"].shape[1])

    def to_pandas(self):
        """One row per tension: phase, force_n, (stroke_mm), theta_deg, f_app1_n,
        multiple_equilibria, stuck, theta_j_deg_1 … theta_j_deg_m (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas needs pandas: pip install pandas") from e
        a = self.arrays
        cols: Dict[str, Any] = {"phase": np.asarray(self.phase), "force_n": a["force_n"]}
        if "stroke_mm" in a:
            cols["stroke_mm"] = a["stroke_mm"]
        for k in ("theta_deg", "f_app1_n", "multiple_equilibria", "stuck"):
            cols[k] = a[k]
        for j in range(self.n_notches):
            cols[f"theta_j_deg_{j + 1}"] = self.theta_j_deg[:, j]
        return pd.DataFrame(cols)


class Report(dict):
    """A report with the fields of the command-line tool's JSON, as a dict; ``instrument``
    is the instrument it ends with (the calibrated one, the diagnosis's best)."""

    def __init__(self, fields: Dict[str, Any], instrument: "Instrument"):
        super().__init__(fields)
        self.instrument = instrument


def _data(data: Any) -> Any:
    """A path or a DataFrame, as the native reader takes it. A DataFrame read from CSV
    holds a column with empty cells (``notch`` of the Θ rows) as floats: whole numbers
    there are written back as integers (``1``, not ``1.0``), as the file had them."""
    if isinstance(data, (str, os.PathLike)):
        return os.fspath(data)
    columns = getattr(data, "columns", None)
    if columns is not None and hasattr(data, "copy"):
        fixed = None
        for col in ("notch", "trial"):
            if col in columns and data[col].dtype.kind == "f":
                values = data[col].dropna()
                if (values == values.round()).all():
                    fixed = data.copy() if fixed is None else fixed
                    fixed[col] = data[col].astype("Int64")
        if fixed is not None:
            return fixed
    return data


class Instrument:
    """An instrument: tube, notches, material, wire, effects; validated on creation.

    Create it with :meth:`from_toml`, :meth:`from_toml_str` or :meth:`sample`. It pickles
    (as its config text), so it goes to worker processes and Dask workers.
    """

    __slots__ = ("_native",)

    def __init__(self, native: "_native.Instrument"):
        if not isinstance(native, _native.Instrument):
            raise TypeError("use Instrument.from_toml, from_toml_str or sample")
        self._native = native

    # -- creation and text ------------------------------------------------------------
    @classmethod
    def from_toml(cls, path: PathLike) -> "Instrument":
        """Read and validate a config file (TOML)."""
        return cls(_native.Instrument.from_toml(os.fspath(path)))

    @classmethod
    def from_toml_str(cls, text: str, name: str = "instrument", base_dir: Optional[PathLike] = None) -> "Instrument":
        """Parse and validate config text; ``name`` names it in errors (and is its name
        without a ``name`` key); ``base_dir`` resolves a measured curve's relative path."""
        return cls(_native.Instrument.from_toml_str(text, name, None if base_dir is None else os.fspath(base_dir)))

    @classmethod
    def sample(cls, name: str) -> "Instrument":
        """One of the paper's four samples (``sample-1`` … ``sample-4``)."""
        return cls(_native.Instrument.sample(name))

    def to_toml(self) -> str:
        """The config as TOML text, read back identically by :meth:`from_toml_str`."""
        return self._native.to_toml()

    def to_dict(self) -> Dict[str, Any]:
        """The config as a dict (what :meth:`to_toml` writes)."""
        return self._native.to_dict()

    # -- attributes -------------------------------------------------------------------
    name = property(lambda self: self._native.name, doc="The instrument's name.")
    source = property(lambda self: self._native.source, doc="Where it was read from.")
    outer_diameter_mm = property(lambda self: self._native.outer_diameter_mm, doc="Tube outer diameter [mm].")
    inner_diameter_mm = property(lambda self: self._native.inner_diameter_mm, doc="Tube inner diameter [mm].")
    mu = property(lambda self: self._native.mu, doc="Wire friction coefficient μ.")
    notches = property(
        lambda self: self._native.notches,
        doc="The notches, distal first: dicts of depth_mm, beam_length_mm, tooth_height_mm.",
    )
    material = property(lambda self: self._native.material, doc="The [material] section as a dict.")
    effects = property(lambda self: self._native.effects, doc="The [effects]: {name: {parameter: value}}.")

    def info(self) -> Dict[str, Any]:
        """The derived geometry (``sidenotch info --json``)."""
        return self._native.info()

    # -- the model ----------------------------------------------------------------------
    def simulate(
        self,
        forces: Optional[Iterable[float]] = None,
        unload: bool = False,
        *,
        stroke_mm: Optional[Iterable[float]] = None,
    ) -> SimulationResult:
        """Solve at every tension of ``forces`` [N] (default: 0 to the tension that closes
        every notch, 41 values); ``unload`` appends the series back down (hysteresis);
        ``stroke_mm`` solves at wire strokes instead (position control)."""
        f = None if forces is None else np.ascontiguousarray(forces, dtype=np.float64)
        s = None if stroke_mm is None else np.ascontiguousarray(stroke_mm, dtype=np.float64)
        if f is not None and f.ndim != 1:
            raise InputError(f"forces: expected a 1-D series, got shape {f.shape}")
        if s is not None and s.ndim != 1:
            raise InputError(f"stroke_mm: expected a 1-D series, got shape {s.shape}")
        arrays = _native.simulate(self._native, f, unload=unload, stroke_mm=s)
        arrays["note_rows"] = arrays.pop("notes")
        return SimulationResult(arrays)

    def compare(self, data: Any) -> Dict[str, Any]:
        """The model against measurements (a CSV path or a DataFrame in the measurement
        layout: phase, trial, force_N, quantity, notch, value): ``sidenotch compare --json``."""
        return _native.compare_data(self._native, _data(data))

    def fit(
        self,
        data: Any,
        params: Union[str, Sequence[str]],
        *,
        fit_rest_angles: bool = False,
        predictive: bool = True,
    ) -> Report:
        """Calibrate named parameters (``friction.mu``, ``material.plateau_scale``, …);
        the report of ``sidenotch fit --json`` with the calibrated ``instrument``."""
        names = [params] if isinstance(params, str) else list(params)
        fields, inst = _native.fit(
            self._native, _data(data), names, fit_rest_angles=fit_rest_angles, predictive=predictive
        )
        return Report(fields, Instrument(inst))

    def diagnose(
        self,
        data: Any,
        greedy: bool = False,
        candidates: Optional[Sequence[str]] = None,
        *,
        exclude: Sequence[str] = (),
        refit: Sequence[str] = (),
        bench: Sequence[str] = (),
        fit_rest_angles: bool = False,
        predictive: bool = True,
        progress: Progress = None,
    ) -> Report:
        """Which physical effect is missing: every candidate fitted and ranked; with
        ``greedy`` the error ladder. ``candidates`` limits the candidates tried (default:
        all of :func:`candidates`). The report of ``sidenotch diagnose --json``, with the
        final ``instrument``."""
        excluded = list(exclude)
        if candidates is not None:
            known = _native.candidates()
            wanted = [candidates] if isinstance(candidates, str) else list(candidates)
            for c in wanted:
                if c not in known:
                    raise InputError(f"candidates: `{c}` is not a candidate; the candidates are {', '.join(known)}")
            excluded += [c for c in known if c not in wanted and c not in excluded]
        cb, close = _progress(progress, "diagnose")
        try:
            fields, inst = _native.diagnose(
                self._native,
                _data(data),
                greedy=greedy,
                exclude=excluded,
                refit=list(refit),
                bench=list(bench),
                fit_rest_angles=fit_rest_angles,
                predictive=predictive,
                progress=cb,
            )
        finally:
            close()
        return Report(fields, Instrument(inst))

    # -- Python protocol ----------------------------------------------------------------
    def __len__(self) -> int:
        return len(self._native)

    def __repr__(self) -> str:
        return repr(self._native)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Instrument) and self._native == other._native

    def __hash__(self) -> int:
        import json

        return hash(json.dumps(self.to_dict(), sort_keys=True))

    def __reduce__(self):
        return (Instrument, (self._native,))


def candidates() -> List[str]:
    """Every candidate effect ``diagnose`` knows."""
    return list(_native.candidates())


def calibrate(
    sets: Sequence[Tuple[Instrument, Any]],
    *,
    shared: Sequence[str],
    each: Sequence[str] = (),
    predict: Sequence[Tuple[Instrument, Any]] = (),
    leave_one_out: bool = False,
    pin_each: bool = False,
    progress: Progress = None,
) -> Report:
    """Calibrate a tube stock once over several instruments (``shared`` parameters with
    one value for all, ``each`` per instrument) and predict ``predict`` instruments from
    it: the report of ``sidenotch calibrate --json``; ``report.instrument`` is the list
    of calibrated instruments, ``report.predicted`` the predicted ones."""

    def native(pairs: Sequence[Tuple[Instrument, Any]], what: str):
        out = []
        for k, pair in enumerate(pairs):
            try:
                inst, data = pair
            except (TypeError, ValueError):
                raise InputError(f"{what}[{k}]: expected (Instrument, data)") from None
            if not isinstance(inst, Instrument):
                raise InputError(f"{what}[{k}]: the first item is not an Instrument")
            out.append((inst._native, _data(data)))
        return out

    cb, close = _progress(progress, "calibrate")
    try:
        fields, calibrated, predicted = _native._calibrate(
            native(sets, "sets"),
            shared=list(shared),
            each=list(each),
            predict=native(predict, "predict"),
            leave_one_out=leave_one_out,
            pin_each=pin_each,
            progress=cb,
        )
    finally:
        close()
    r = Report(fields, [Instrument(i) for i in calibrated])  # type: ignore[arg-type]
    r.predicted = [Instrument(i) for i in predicted]
    return r


@dataclass(frozen=True)
class Design:
    """A design: the ``instrument`` (read back from ``config_toml``), its ``summary``
    (summary.json of ``sidenotch-design``), ``evaluations_csv`` and ``pareto_csv`` (text),
    and ``cut_files`` ({name: bytes}; empty with ``cut_error`` saying why)."""

    instrument: Instrument
    summary: Dict[str, Any] = field(repr=False)
    config_toml: str = field(repr=False)
    evaluations_csv: str = field(repr=False)
    pareto_csv: Optional[str] = field(repr=False)
    cut_files: Dict[str, bytes] = field(repr=False)
    cut_error: Optional[str] = None

    def evaluations(self):
        """The evaluations as a DataFrame (needs pandas)."""
        import io

        import pandas as pd

        return pd.read_csv(io.StringIO(self.evaluations_csv))


def design(
    *,
    target_deg: float,
    lumen_mm: float,
    like: Optional[Instrument] = None,
    tube: Tuple[float, float] = (2.3, 2.0),
    material: str = "niti-annealed",
    mu: float = 0.2,
    name: Optional[str] = None,
    reproducible: bool = False,
    progress: Progress = None,
    _check_only: bool = False,
    **options: Any,
) -> Design:
    """Design notch depths, beam lengths and tooth heights that bend ``target_deg``
    inside a lumen of ``lumen_mm`` (what ``sidenotch-design`` does, in memory).

    ``like`` takes tube, material and effects from an instrument; otherwise ``tube``
    (outer, inner diameter [mm]), ``material`` (a preset, ``linear:E_MPa`` or a curve
    CSV) and ``mu``. ``options``: max_force_n, strain_limit, notches=(lo, hi),
    max_length_mm, wire_diameter_mm, spark_gap_mm, min_tooth_mm, min_beam_mm,
    max_opening_mm, max_tooth_mm, envelope, objective, pareto, tip_first,
    max_overbend_deg, tolerance_mm, yield_samples, min_yield, samples, finalists, seed.
    ``progress`` is called as ``progress(stage, done, total)``.
    """
    cb, close = _progress(progress, "design")
    try:
        d = _native._design(
            target_deg=target_deg,
            lumen_mm=lumen_mm,
            like=None if like is None else like._native,
            tube=tube,
            material=material,
            mu=mu,
            name=name,
            reproducible=reproducible,
            progress=cb,
            check_only=_check_only,
            **options,
        )
    finally:
        close()
    if d is None:  # checked only
        return None  # type: ignore[return-value]
    return Design(
        instrument=Instrument(d["instrument"]),
        summary=d["summary"],
        config_toml=d["config_toml"],
        evaluations_csv=d["evaluations_csv"],
        pareto_csv=d["pareto_csv"],
        cut_files=dict(d.get("cut_files", {})),
        cut_error=d.get("cut_error"),
    )


def export(
    inst: Instrument,
    format: str = "all",
    out_dir: Optional[PathLike] = None,
    *,
    dialect: str = "iso",
    force: bool = False,
    **settings: Any,
) -> Dict[str, Any]:
    """Write the wire-EDM cut files of ``inst`` (``format``: dxf, gcode, svg, sheet or
    all, comma-separated) into ``out_dir`` (default ``out/export-<name>``), as one
    transaction: nothing is written if any file is refused. ``settings``:
    wire_diameter_mm, spark_gap_mm, lead_in_mm, lead_out_mm, clearance_mm,
    clamp_length_mm, corner_radius_mm, compensation, offset_register, tolerance_mm.
    Returns the summary of ``sidenotch export --json``."""
    if not isinstance(inst, Instrument):
        raise InputError(f"inst: expected an Instrument, got {type(inst).__name__}")
    if out_dir is None:
        out_dir = os.path.join("out", f"export-{_native._file_stem(inst.name)}")
    return _native.export(inst._native, os.fspath(out_dir), formats=format, dialect=dialect, force=force, **settings)


@dataclass(frozen=True)
class Param:
    """A parameter of a Python effect: its default ``value`` (which must mean "the
    effect does nothing", so that a fit at it credits nothing), the allowed ``range``,
    the ``fit`` range searched, the ``typical`` range of physical values (a fit outside it
    is reported as standing in for something else) and a ``doc`` line with its unit."""

    value: float = 0.0
    range: Tuple[float, float] = (-1e300, 1e300)
    fit: Optional[Tuple[float, float]] = None
    typical: Optional[Tuple[float, float]] = None
    doc: str = ""


class Effect:
    """A physical effect written in Python. Subclass it with a ``name`` (its key in
    ``[effects]``), ``params`` ({name: Param}), optionally ``summary``, ``signature``
    (the residual pattern it explains when missing, shown by diagnose) and ``needs``
    (``"nothing"``, ``"insert"`` or ``"tip_contact"``: what the bench must declare), and
    one or both hooks:

    - ``spec(self, spec)``: edit the geometry and material before the model is built;
      ``spec`` is a dict with ``outer_radius_mm``, ``inner_radius_mm``, ``notches`` (a
      list, notch 1 = distal, of dicts with ``depth_mm``, ``beam_length_mm``,
      ``tooth_height_mm``) and ``plateau_scale`` (1.0: a factor on every stress of the
      material law, plateaus and moduli); edit it in place or return the edited dict;
    - ``external_moments(self, shape)``: the moment on every beam [N·mm] (positive bends
      towards the wire) at a shape: ``theta_rad`` (θ_j), ``beam_top_mm`` (O1_j),
      ``tooth_angle_rad``, ``o2_mm``, ``o3_mm`` (base frame); derivatives are taken by
      central differences.

    The parameters are attributes of the instance (``self.dg_mm``). Then
    :func:`register_effect` makes it an effect of the library for this process.
    """

    name: str = ""
    summary: str = ""
    signature: str = ""
    needs: str = "nothing"
    params: Dict[str, Param] = {}

    def __init__(self, **values: float):
        for key, p in type(self).params.items():
            setattr(self, key, float(values.pop(key, p.value)))
        if values:
            raise InputError(f"{type(self).name}: unknown parameter(s) {', '.join(sorted(values))}")


def register_effect(cls: type) -> type:
    """Register an :class:`Effect` subclass: configs may name it in ``[effects]`` and
    ``fit``, ``diagnose`` and ``calibrate`` treat it as one of the library's (its
    parameters fitted as ``<name>.<param>``). Registering the same name again replaces
    it. Usable as a class decorator. Worker processes must register it too (import the
    module that defines it) before they read a config that names it."""
    if not (isinstance(cls, type) and issubclass(cls, Effect)):
        raise InputError("register_effect: expected a subclass of sidenotch.Effect")
    name = getattr(cls, "name", "")
    if not isinstance(name, str) or not name:
        raise InputError(f"register_effect: {cls.__name__} has no name")
    spec_hook = callable(getattr(cls, "spec", None))
    moments_hook = callable(getattr(cls, "external_moments", None))
    if not (spec_hook or moments_hook):
        raise InputError(f"register_effect: {name}: define spec() or external_moments() (or both)")
    params = []
    for key, p in cls.params.items():
        if not isinstance(p, Param):
            raise InputError(f"register_effect: {name}.{key}: expected a sidenotch.Param")
        lo, hi = (float(p.range[0]), float(p.range[1]))
        flo, fhi = p.fit if p.fit is not None else (lo, hi)
        tlo, thi = p.typical if p.typical is not None else (flo, fhi)
        if not (lo <= p.value <= hi and lo <= flo < fhi <= hi):
            raise InputError(
                f"register_effect: {name}.{key}: need range[0] ≤ value ≤ range[1] and a fit range inside the range"
            )
        params.append((key, float(p.value), lo, hi, float(flo), float(fhi), float(tlo), float(thi), p.doc))
    _native._register_effect(
        name, cls.summary or name, cls.signature or "", cls.needs, params, cls, spec_hook, moments_hook
    )
    return cls


from .study import DesignStudy, design_study, sweep  # noqa: E402  (needs the names above)
