//! compare, fit, diagnose and calibrate: measurements against instruments, with the
//! GIL released, reporting what the command-line tools print with `--json`.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyList;
use sidenotch::diagnosis::{Mode, declare_bench, run_diagnosis};
use sidenotch::fitting::{fit_with_report, param_refs};
use sidenotch::measure::calibrate::{CalibrateSettings, Set, calibrate};
use sidenotch::measure::data::MAX_FILE_BYTES;
use sidenotch::measure::{FitSettings, Measurements};

use crate::errors::{input, py_err};
use crate::instrument::PyInstrument;
use crate::json::to_python;

/// Measurements from a path (a CSV file in the measurement layout) or a pandas DataFrame
/// in that layout (read through its CSV text).
pub fn load_data(data: &Bound<'_, PyAny>) -> PyResult<Measurements> {
    if let Ok(path) = data.extract::<PathBuf>() {
        return Measurements::load(&path).map_err(py_err);
    }
    if data.hasattr("to_csv")? {
        let kwargs = pyo3::types::PyDict::new(data.py());
        kwargs.set_item("index", false)?;
        let text: String = data.call_method("to_csv", (), Some(&kwargs))?.extract()?;
        if text.len() as u64 > MAX_FILE_BYTES {
            return Err(input(
                "data",
                format!(
                    "a table of {} bytes as CSV, at most {MAX_FILE_BYTES}",
                    text.len()
                ),
            ));
        }
        return Measurements::parse("<DataFrame>", &text).map_err(py_err);
    }
    Err(input(
        "data",
        format!(
            "expected a CSV path or a pandas DataFrame, got {}",
            data.get_type().name()?
        ),
    ))
}

fn checked(inst: &PyInstrument, data: &Bound<'_, PyAny>) -> PyResult<Measurements> {
    let m = load_data(data)?;
    m.check_notches(inst.inner.notches().len())
        .map_err(py_err)?;
    Ok(m)
}

/// A Python progress callable, called with the GIL taken from whichever thread reports;
/// an exception it raises is printed and otherwise ignored (the work goes on).
pub struct Callback(pub Option<Py<PyAny>>);

impl Callback {
    /// Call it with `args`, if there is one.
    pub fn call<A>(&self, args: A)
    where
        A: for<'py> pyo3::call::PyCallArgs<'py>,
    {
        if let Some(cb) = &self.0 {
            Python::attach(|py| {
                if let Err(e) = cb.call1(py, args) {
                    e.print(py);
                }
            });
        }
    }
}

/// The model against measured shapes: metrics per phase, residuals, the noise floor
/// (what `sidenotch compare --json` prints).
#[pyfunction]
pub fn compare_data<'py>(
    py: Python<'py>,
    inst: PyRef<'py, PyInstrument>,
    data: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = checked(&inst, data)?;
    let inst = &inst.inner;
    let c = crate::pool::detach(py, || sidenotch::measure::compare(inst, &m)).map_err(py_err)?;
    let v = to_python(py, &c)?;
    v.set_item("ignored", m.ignored_notes())?;
    Ok(v)
}

/// Fit the named parameters (what `sidenotch fit --json` prints, without `config`)
/// and the calibrated instrument.
#[pyfunction]
#[pyo3(signature = (inst, data, params, *, fit_rest_angles = false, predictive = true))]
pub fn fit<'py>(
    py: Python<'py>,
    inst: PyRef<'py, PyInstrument>,
    data: &Bound<'py, PyAny>,
    params: Vec<String>,
    fit_rest_angles: bool,
    predictive: bool,
) -> PyResult<(Bound<'py, PyAny>, PyInstrument)> {
    let m = checked(&inst, data)?;
    let inst = &inst.inner;
    let refs = param_refs(inst, &params, "params").map_err(py_err)?;
    let settings = FitSettings {
        pin_rest_angles: !fit_rest_angles,
        ..FitSettings::default()
    };
    let run = crate::pool::detach(py, || {
        fit_with_report(inst, &m, &refs, settings, predictive)
    })
    .map_err(py_err)?;
    Ok((
        to_python(py, &run.report)?,
        PyInstrument::new(run.instrument),
    ))
}

/// Every candidate effect fitted and ranked (`greedy`: the error ladder), as
/// `sidenotch diagnose --json` prints, and the final instrument.
#[pyfunction]
#[pyo3(signature = (inst, data, *, greedy = false, exclude = Vec::new(), refit = Vec::new(), bench = Vec::new(), fit_rest_angles = false, predictive = true, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn diagnose<'py>(
    py: Python<'py>,
    inst: PyRef<'py, PyInstrument>,
    data: &Bound<'py, PyAny>,
    greedy: bool,
    exclude: Vec<String>,
    refit: Vec<String>,
    bench: Vec<String>,
    fit_rest_angles: bool,
    predictive: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<(Bound<'py, PyAny>, PyInstrument)> {
    let m = checked(&inst, data)?;
    let inst = declare_bench(inst.inner.clone(), &bench, "bench").map_err(py_err)?;
    let mode = Mode {
        greedy,
        fit_rest_angles,
        no_predictive: !predictive,
    };
    let cb = Callback(progress);
    let report = |done: usize, total: usize, name: &str| cb.call((done, total, name.to_string()));
    let t = std::time::Instant::now();
    let g = crate::pool::detach(py, || {
        run_diagnosis(&inst, &m, &exclude, &refit, mode, Some(&report))
    })
    .map_err(py_err)?;
    let seconds = t.elapsed().as_secs_f64();
    let v = if greedy {
        to_python(py, &g)?
    } else {
        to_python(py, &g.first)?
    };
    v.set_item("seconds", seconds)?;
    Ok((v, PyInstrument::new(g.instrument)))
}

/// Every candidate name `diagnose` knows.
#[pyfunction]
pub fn candidates() -> Vec<&'static str> {
    sidenotch::measure::diagnose::names()
}

fn sets(list: &Bound<'_, PyList>, what: &str) -> PyResult<Vec<Set>> {
    let mut out = Vec::new();
    for (k, item) in list.iter().enumerate() {
        let (inst, data): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item
            .extract()
            .map_err(|_| input(&format!("{what}[{k}]"), "expected (Instrument, data)"))?;
        let inst = inst
            .cast::<PyInstrument>()
            .map_err(|_| {
                input(
                    &format!("{what}[{k}]"),
                    "the first item is not an Instrument",
                )
            })?
            .get()
            .clone();
        let data = checked(&inst, &data)?;
        out.push(Set {
            instrument: inst.inner,
            data,
        });
    }
    Ok(out)
}

/// Calibrate a tube stock: `shared` parameters with one value over every set, `each`
/// per instrument; predict `predict` sets from them (what `sidenotch calibrate --json`
/// prints), with the calibrated and predicted instruments.
#[pyfunction]
#[pyo3(signature = (sets_, *, shared, each = Vec::new(), predict = None, leave_one_out = false, pin_each = false, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn _calibrate<'py>(
    py: Python<'py>,
    sets_: &Bound<'py, PyList>,
    shared: Vec<String>,
    each: Vec<String>,
    predict: Option<Bound<'py, PyList>>,
    leave_one_out: bool,
    pin_each: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<(Bound<'py, PyAny>, Vec<PyInstrument>, Vec<PyInstrument>)> {
    let sets_v = sets(sets_, "sets")?;
    let predict_v = match &predict {
        Some(p) => sets(p, "predict")?,
        None => Vec::new(),
    };
    if leave_one_out && sets_v.len() < 2 {
        return Err(input(
            "leave_one_out",
            "needs at least two sets (each is predicted from a calibration on the others)",
        ));
    }
    let settings = CalibrateSettings {
        shared: shared.iter().map(|s| s.trim().to_string()).collect(),
        each: each.iter().map(|s| s.trim().to_string()).collect(),
        fit: FitSettings {
            pin_rest_angles: pin_each,
            ..Default::default()
        },
    };
    let cb = Callback(progress);
    let report = |done: usize, total: usize| cb.call((done, total));
    let t = std::time::Instant::now();
    let c = crate::pool::detach(py, || {
        calibrate(&sets_v, &predict_v, leave_one_out, &settings, Some(&report))
    })
    .map_err(py_err)?;
    let v = to_python(py, &c)?;
    v.set_item("seconds", t.elapsed().as_secs_f64())?;
    let wrap =
        |l: &[sidenotch::model::Instrument]| l.iter().cloned().map(PyInstrument::new).collect();
    Ok((v, wrap(&c.calibrated), wrap(&c.predicted)))
}
