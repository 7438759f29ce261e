//! `Instrument.simulate`: a load history (or a stroke series) solved with the GIL
//! released, returned as NumPy arrays, one row per tension.

use numpy::{AllowTypeChange, PyArray1, PyArrayLike1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sidenotch::model::{LoadPoint, NotchState, Phase, Solver, State};

use crate::errors::{input, py_err};
use crate::instrument::PyInstrument;
use crate::json::to_python;

/// Per-notch quantities returned as (n_forces × n_notches) arrays: name and accessor.
type NotchField = (&'static str, fn(&NotchState) -> f64);

const NOTCH_FIELDS: [NotchField; 13] = [
    ("kappa_per_mm", |n| n.kappa_per_mm),
    ("moment_nmm", |n| n.moment_nmm),
    ("beam_moment_nmm", |n| n.beam_moment_nmm),
    ("contact_moment_nmm", |n| n.contact_moment_nmm),
    ("strain", |n| n.strain),
    ("neutral_axis_mm", |n| n.neutral_axis_mm),
    ("peak_tension_strain", |n| n.peak_tension_strain),
    ("peak_compression_strain", |n| n.peak_compression_strain),
    ("e_eq_mpa", |n| n.e_eq_mpa),
    ("beta_rad", |n| n.beta_rad),
    ("normal_force_n", |n| n.normal_force_n),
    ("friction_force_n", |n| n.friction_force_n),
    ("tension_n", |n| n.tension_n),
];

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

/// What a solved series is: phase and tension of each row, its state if any, its stroke.
struct Solved {
    points: Vec<LoadPoint>,
    strokes: Option<Vec<f64>>,
    snaps: Vec<sidenotch::model::SnapThrough>,
}

fn solve(
    inst: &sidenotch::model::Instrument,
    forces: Option<Vec<f64>>,
    unload: bool,
    strokes: Option<Vec<f64>>,
) -> Result<Solved, sidenotch::Error> {
    let model = inst.model();
    let mut solver = Solver::new(model);
    if let Some(strokes) = strokes {
        let solved = solver.stroke_curve(&strokes)?;
        let points = sidenotch::forces::stroke_rows(&solved);
        let snaps = solver.snap_throughs().unwrap_or_default();
        return Ok(Solved {
            points,
            strokes: Some(strokes),
            snaps,
        });
    }
    let forces = match forces {
        Some(f) => f,
        None => sidenotch::forces::default_forces(&mut solver)?,
    };
    let points = if unload {
        let mut series: Vec<(Phase, f64)> = forces.iter().map(|&f| (Phase::Load, f)).collect();
        series.extend(forces.iter().rev().map(|&f| (Phase::Unload, f)));
        solver.history_phased(&series)?
    } else {
        solver.history(&forces)?
    };
    let snaps = solver.snap_throughs().unwrap_or_default();
    Ok(Solved {
        points,
        strokes: None,
        snaps,
    })
}

/// One (rows × notches) array of `f` over the solved states (NaN where a row has no state).
fn per_notch<'py>(
    py: Python<'py>,
    points: &[LoadPoint],
    n: usize,
    f: impl Fn(&NotchState) -> f64,
) -> PyResult<Bound<'py, PyAny>> {
    let mut v = Vec::with_capacity(points.len() * n);
    for p in points {
        match &p.state {
            Some(s) => v.extend(s.notches.iter().map(&f)),
            None => v.extend(std::iter::repeat_n(f64::NAN, n)),
        }
    }
    Ok(PyArray1::from_vec(py, v)
        .reshape([points.len(), n])?
        .into_any())
}

fn per_row<'py, T: numpy::Element + Copy>(
    py: Python<'py>,
    points: &[LoadPoint],
    missing: T,
    f: impl Fn(&State) -> T,
) -> Bound<'py, PyAny> {
    let v: Vec<T> = points
        .iter()
        .map(|p| p.state.as_ref().map_or(missing, &f))
        .collect();
    PyArray1::from_vec(py, v).into_any()
}

/// The arrays of a solved series (see `SimulationResult` in the stubs).
fn arrays<'py>(py: Python<'py>, n: usize, s: &Solved) -> PyResult<Bound<'py, PyDict>> {
    let points = &s.points;
    let d = PyDict::new(py);
    let rows = points.len();
    let unloading: Vec<bool> = points.iter().map(|p| p.phase == Phase::Unload).collect();
    d.set_item("unloading", PyArray1::from_vec(py, unloading))?;
    d.set_item(
        "force_n",
        PyArray1::from_vec(py, points.iter().map(|p| p.force_n).collect()),
    )?;
    d.set_item("solved", per_row(py, points, false, |_| true))?;
    d.set_item("theta_deg", per_row(py, points, f64::NAN, State::theta_deg))?;
    d.set_item("f_app1_n", per_row(py, points, f64::NAN, |s| s.f_app1_n))?;
    d.set_item(
        "multiple_equilibria",
        per_row(py, points, false, |s| s.multiple_equilibria),
    )?;
    d.set_item("stuck", per_row(py, points, false, |s| s.stuck))?;
    d.set_item(
        "theta_j_deg",
        per_notch(py, points, n, |x| x.theta_rad.to_degrees())?,
    )?;
    for (name, f) in NOTCH_FIELDS {
        d.set_item(name, per_notch(py, points, n, f)?)?;
    }
    let mut closed = Vec::with_capacity(rows * n);
    let mut pts = Vec::with_capacity(rows * n * 8);
    for p in points {
        match &p.state {
            Some(st) => {
                for x in &st.notches {
                    closed.push(x.closed);
                    for o in [x.o0, x.o1, x.o2, x.o3] {
                        pts.extend([o[0], o[1]]);
                    }
                }
            }
            None => {
                closed.extend(std::iter::repeat_n(false, n));
                pts.extend(std::iter::repeat_n(f64::NAN, n * 8));
            }
        }
    }
    d.set_item("closed", PyArray1::from_vec(py, closed).reshape([rows, n])?)?;
    d.set_item(
        "points",
        PyArray1::from_vec(py, pts).reshape([rows, n, 4, 2])?,
    )?;
    // (row, why it has no state) of the rows without one.
    let notes: Vec<(usize, String)> = points
        .iter()
        .enumerate()
        .filter_map(|(k, p)| p.note.as_ref().map(|x| (k, x.to_string())))
        .collect();
    d.set_item("notes", notes)?;
    if let Some(strokes) = &s.strokes {
        d.set_item("stroke_mm", PyArray1::from_vec(py, strokes.clone()))?;
    }
    d.set_item("snap_throughs", to_python(py, &s.snaps)?)?;
    Ok(d)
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
    let solved = py
        .detach(|| solve(inst, forces, unload, strokes))
        .map_err(py_err)?;
    arrays(py, n, &solved)
}
