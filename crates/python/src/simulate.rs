//! `Instrument.simulate`: a load history (or a stroke series) solved with the GIL
//! released, returned as NumPy arrays, one row per tension.

use numpy::{AllowTypeChange, PyArray1, PyArrayLike1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sidenotch::model::{LoadPoint, NotchState, Phase, Solver, SolverKind, State};

use crate::errors::{input, py_err};
use crate::instrument::PyInstrument;

/// The per-notch numbers of a state, in the order of [`NOTCH_COLUMNS`] and then the
/// points O0, O1, O2, O3 (x, y each): one row of the `notch_values` block.
const NOTCH_VALUES: usize = 14 + 8;

/// Names of the first 14 columns of the `notch_values` block (the Python layer makes
/// each a (rows × notches) view; the last 8 columns are `points`).
pub const NOTCH_COLUMNS: [&str; 14] = [
    "theta_j_deg",
    "kappa_per_mm",
    "moment_nmm",
    "beam_moment_nmm",
    "contact_moment_nmm",
    "strain",
    "neutral_axis_mm",
    "peak_tension_strain",
    "peak_compression_strain",
    "e_eq_mpa",
    "beta_rad",
    "normal_force_n",
    "friction_force_n",
    "tension_n",
];

fn notch_values(x: &NotchState) -> [f64; NOTCH_VALUES] {
    [
        x.theta_rad.to_degrees(),
        x.kappa_per_mm,
        x.moment_nmm,
        x.beam_moment_nmm,
        x.contact_moment_nmm,
        x.strain,
        x.neutral_axis_mm,
        x.peak_tension_strain,
        x.peak_compression_strain,
        x.e_eq_mpa,
        x.beta_rad,
        x.normal_force_n,
        x.friction_force_n,
        x.tension_n,
        x.o0[0],
        x.o0[1],
        x.o1[0],
        x.o1[1],
        x.o2[0],
        x.o2[1],
        x.o3[0],
        x.o3[1],
    ]
}

fn series(
    values: Option<PyArrayLike1<'_, f64, AllowTypeChange>>,
    what: &str,
) -> PyResult<Option<Vec<f64>>> {
    let Some(v) = values else { return Ok(None) };
    let v = v.as_slice().map_err(|e| input(what, e))?.to_vec();
    if v.is_empty() {
        return Err(input(what, "give at least one value"));
    }
    if let Some((k, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(input(
            what,
            format!("value {k} is {x}, not a finite number"),
        ));
    }
    Ok(Some(v))
}

fn check_budget(states: usize, notches: usize, what: &str) -> PyResult<()> {
    let cells = states.saturating_mul(notches.max(1));
    let max = sidenotch::forces::MAX_NOTCH_STATES;
    if cells > max {
        return Err(input(
            what,
            format!("{states} states × {notches} notches = {cells} notch states, at most {max}"),
        ));
    }
    Ok(())
}

/// A solved series as columns, one row per tension, filled state by state as the
/// solver hands them over (see `SimulationResult` in the stubs): the per-notch numbers
/// go into one (rows × notches × 22) block, which the Python layer slices into views.
#[derive(Default)]
struct Columns {
    notches: usize,
    unloading: Vec<bool>,
    force_n: Vec<f64>,
    solved: Vec<bool>,
    theta_deg: Vec<f64>,
    f_app1_n: Vec<f64>,
    multiple: Vec<bool>,
    stuck: Vec<bool>,
    block: Vec<f64>,
    closed: Vec<bool>,
    /// (row, why it has no state) of the rows without one.
    notes: Vec<(usize, String)>,
    stroke_mm: Option<Vec<f64>>,
    snaps: Vec<sidenotch::model::SnapThrough>,
}

impl Columns {
    fn new(notches: usize, rows: usize) -> Self {
        let cells = rows * notches;
        Self {
            notches,
            unloading: Vec::with_capacity(rows),
            force_n: Vec::with_capacity(rows),
            solved: Vec::with_capacity(rows),
            theta_deg: Vec::with_capacity(rows),
            f_app1_n: Vec::with_capacity(rows),
            multiple: Vec::with_capacity(rows),
            stuck: Vec::with_capacity(rows),
            block: Vec::with_capacity(cells * NOTCH_VALUES),
            closed: Vec::with_capacity(cells),
            ..Self::default()
        }
    }

    fn push(&mut self, phase: Phase, force_n: f64, state: Option<&State>) {
        self.unloading.push(phase == Phase::Unload);
        self.force_n.push(force_n);
        self.solved.push(state.is_some());
        match state {
            Some(st) => {
                self.theta_deg.push(st.theta_deg());
                self.f_app1_n.push(st.f_app1_n);
                self.multiple.push(st.multiple_equilibria);
                self.stuck.push(st.stuck);
                for x in &st.notches {
                    self.block.extend_from_slice(&notch_values(x));
                    self.closed.push(x.closed);
                }
            }
            None => {
                let n = self.notches;
                self.theta_deg.push(f64::NAN);
                self.f_app1_n.push(f64::NAN);
                self.multiple.push(false);
                self.stuck.push(false);
                self.block
                    .extend(std::iter::repeat_n(f64::NAN, n * NOTCH_VALUES));
                self.closed.extend(std::iter::repeat_n(false, n));
            }
        }
    }

    fn push_points(&mut self, points: &[LoadPoint]) {
        for p in points {
            if let Some(why) = &p.note {
                self.notes.push((self.force_n.len(), why.to_string()));
            }
            self.push(p.phase, p.force_n, p.state.as_ref());
        }
    }

    fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let (rows, n) = (self.force_n.len(), self.notches);
        let d = PyDict::new(py);
        d.set_item("unloading", PyArray1::from_vec(py, self.unloading))?;
        d.set_item("force_n", PyArray1::from_vec(py, self.force_n))?;
        d.set_item("solved", PyArray1::from_vec(py, self.solved))?;
        d.set_item("theta_deg", PyArray1::from_vec(py, self.theta_deg))?;
        d.set_item("f_app1_n", PyArray1::from_vec(py, self.f_app1_n))?;
        d.set_item("multiple_equilibria", PyArray1::from_vec(py, self.multiple))?;
        d.set_item("stuck", PyArray1::from_vec(py, self.stuck))?;
        d.set_item(
            "notch_values",
            PyArray1::from_vec(py, self.block).reshape([rows, n, NOTCH_VALUES])?,
        )?;
        d.set_item(
            "closed",
            PyArray1::from_vec(py, self.closed).reshape([rows, n])?,
        )?;
        d.set_item("notes", self.notes)?;
        if let Some(strokes) = self.stroke_mm {
            d.set_item("stroke_mm", PyArray1::from_vec(py, strokes))?;
        }
        // The fields of `SnapThrough`, built directly (a round trip through JSON costs
        // more than the rest of this dict).
        let snaps = PyList::empty(py);
        for s in &self.snaps {
            let x = PyDict::new(py);
            x.set_item("force_n", s.force_n)?;
            x.set_item("theta_before_rad", s.theta_before_rad)?;
            x.set_item("theta_after_rad", s.theta_after_rad)?;
            snaps.append(x)?;
        }
        d.set_item("snap_throughs", snaps)?;
        Ok(d)
    }
}

fn solve(
    inst: &sidenotch::model::Instrument,
    forces: Option<Vec<f64>>,
    unload: bool,
    strokes: Option<Vec<f64>>,
) -> Result<Columns, sidenotch::Error> {
    let model = inst.model();
    let n = model.len();
    let mut solver = Solver::new(model);
    if let Some(strokes) = strokes {
        let solved = solver.stroke_curve(&strokes)?;
        let mut out = Columns::new(n, strokes.len());
        out.push_points(&sidenotch::forces::stroke_rows(&solved));
        out.snaps = solver.snap_throughs().unwrap_or_default();
        out.stroke_mm = Some(strokes);
        return Ok(out);
    }
    let forces = match forces {
        Some(f) => f,
        None => sidenotch::forces::default_forces(&mut solver)?,
    };
    let rows = forces.len() * if unload { 2 } else { 1 };
    let mut out = Columns::new(n, rows);
    let sequential = model.spec.options.solver == SolverKind::Sequential;
    // A loading run: the states of `Solver::history`, which solves such a run with
    // `loading_curve` too, taken as they are solved, without its bookkeeping of
    // reversals. A run that fails goes through `history`, which names the tension.
    let run = !unload && !sequential && forces.windows(2).all(|w| w[1] >= w[0]);
    let streamed = run && {
        // Each state's force_n is its requested tension.
        let solved =
            solver.loading_curve_each(&forces, |s| out.push(Phase::Load, s.force_n, Some(&s)));
        match solved {
            Ok(()) => true,
            // A failed hook of an external load: its own error (taken from the load).
            Err(e @ sidenotch::model::ModelError::Config { .. }) => return Err(e.into()),
            Err(_) => {
                out = Columns::new(n, rows);
                false
            }
        }
    };
    if !streamed {
        let points = if unload {
            let mut series: Vec<(Phase, f64)> = forces.iter().map(|&f| (Phase::Load, f)).collect();
            series.extend(forces.iter().rev().map(|&f| (Phase::Unload, f)));
            solver.history_phased(&series)?
        } else {
            solver.history(&forces)?
        };
        out.push_points(&points);
    }
    out.snaps = solver.snap_throughs().unwrap_or_default();
    Ok(out)
}

/// Solve the instrument at every tension of `forces` [N] (default: 0 to the tension
/// that closes every notch, 41 values), `unload` appending the series back down; or
/// at every wire stroke of `stroke_mm` (position control). A dict of NumPy arrays.
#[pyfunction]
#[pyo3(signature = (inst, forces = None, *, unload = false, stroke_mm = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    inst: PyRef<'py, PyInstrument>,
    forces: Option<PyArrayLike1<'py, f64, AllowTypeChange>>,
    unload: bool,
    stroke_mm: Option<PyArrayLike1<'py, f64, AllowTypeChange>>,
) -> PyResult<Bound<'py, PyDict>> {
    let forces = series(forces, "forces")?;
    let strokes = series(stroke_mm, "stroke_mm")?;
    let n = inst.inner.notches().len();
    if strokes.is_some() && (forces.is_some() || unload) {
        return Err(input(
            "stroke_mm",
            "give either forces (with unload) or stroke_mm",
        ));
    }
    if let Some(f) = &forces {
        if let Some(k) = f.iter().position(|&x| x < 0.0) {
            return Err(input(
                "forces",
                format!("value {k} is {}: tensions are ≥ 0 N", f[k]),
            ));
        }
        if unload && f.windows(2).any(|w| w[1] < w[0]) {
            return Err(input("forces", "unload=True needs an increasing series"));
        }
        check_budget(f.len() * if unload { 2 } else { 1 }, n, "forces")?;
    }
    if let Some(s) = &strokes {
        check_budget(s.len(), n, "stroke_mm")?;
    }
    let inst = &inst.inner;
    crate::pool::detach(py, || solve(inst, forces, unload, strokes))
        .map_err(py_err)?
        .into_dict(py)
}

/// For the overhead benchmark (`crates/python/bench/simulate_overhead.py`): the time [ns]
/// of the Rust benchmark's work, a new solver and `Solver::loading_curve` over `forces`,
/// measured inside this process so that it can alternate with `simulate` calls (the
/// solve and dropping its states, as the benchmark's iteration does).
#[pyfunction]
pub fn _time_loading_curve(
    py: Python<'_>,
    inst: PyRef<'_, PyInstrument>,
    forces: PyArrayLike1<'_, f64, AllowTypeChange>,
) -> PyResult<u64> {
    let forces = series(Some(forces), "forces")?.unwrap_or_default();
    check_budget(forces.len(), inst.inner.notches().len(), "forces")?;
    let model = inst.inner.model();
    crate::pool::detach(py, || -> Result<u64, sidenotch::model::ModelError> {
        let start = std::time::Instant::now();
        let mut solver = Solver::new(model);
        drop(std::hint::black_box(solver.loading_curve(&forces)?));
        Ok(u64::try_from(start.elapsed().as_nanos()).unwrap_or(u64::MAX))
    })
    .map_err(py_err)
}
