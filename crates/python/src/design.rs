//! `sidenotch.design`: the design search → the design's config → verification → cut
//! files, in memory, with the GIL released and progress reported to a callable.

use std::path::Path;
use std::sync::Mutex;

use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use sidenotch::design::{
    DESIGN_CONFIG, MaterialChoice, SummaryOptions, default_name, design_and_verify,
    evaluations_csv, pareto_csv, summary_json,
};
use sidenotch::optimizer::{
    Axis, BaseMaterial, DesignProblem, EnvelopeCriterion, Objective, Observer, SweepParam,
    base_instrument, sweep,
};

use crate::errors::{input, py_err};
use crate::instrument::PyInstrument;
use crate::json::loads;
use crate::workflows::Callback;

/// Progress of a search as `progress(stage, done, total)`, at most about 100 calls a stage.
struct PyObserver {
    callback: Callback,
    /// (stage, done, total, done at the last call).
    stage: Mutex<(String, u64, u64, u64)>,
}

impl Observer for PyObserver {
    fn stage(&self, name: &str, total: u64) {
        if let Ok(mut s) = self.stage.lock() {
            *s = (name.to_string(), 0, total, 0);
        }
        self.callback.call((name.to_string(), 0u64, total));
    }

    fn advance(&self, count: u64) {
        let call = match self.stage.lock() {
            Ok(mut s) => {
                s.1 += count;
                let step = (s.2 / 100).max(1);
                if s.1 >= s.3 + step {
                    s.3 = s.1;
                    Some((s.0.clone(), s.1, s.2))
                } else {
                    None
                }
            }
            Err(_) => None,
        };
        if let Some(args) = call {
            self.callback.call(args);
        }
    }
}

/// `material=`: a preset, a stress–strain CSV or `linear:E` (MPa or with `MPa`/`GPa`).
fn material(text: &str) -> PyResult<BaseMaterial> {
    let choice: MaterialChoice = text.parse().map_err(|e| input("material", e))?;
    choice.base("material").map_err(py_err)
}

/// The problem the keyword arguments state (a `None` keeps the library's default).
fn problem(
    target_deg: f64,
    lumen_mm: f64,
    base: sidenotch::model::Instrument,
    o: &Bound<'_, PyDict>,
) -> PyResult<DesignProblem> {
    let mut p = DesignProblem::new(target_deg.to_radians(), lumen_mm, base);
    let known = [
        "max_force_n",
        "strain_limit",
        "notches",
        "max_length_mm",
        "wire_diameter_mm",
        "spark_gap_mm",
        "min_tooth_mm",
        "min_beam_mm",
        "max_opening_mm",
        "max_tooth_mm",
        "envelope",
        "objective",
        "pareto",
        "tip_first",
        "max_overbend_deg",
        "tolerance_mm",
        "yield_samples",
        "min_yield",
        "samples",
        "finalists",
        "seed",
    ];
    for key in o.keys() {
        let k: String = key.extract()?;
        if !known.contains(&k.as_str()) {
            return Err(input(
                &k,
                format!(
                    "not an option of design; the options are {}",
                    known.join(", ")
                ),
            ));
        }
    }
    macro_rules! opt {
        ($key:literal, $t:ty) => {
            match o.get_item($key)? {
                Some(v) if !v.is_none() => Some(v.extract::<$t>().map_err(|e| input($key, e))?),
                _ => None,
            }
        };
    }
    if let Some(v) = opt!("max_force_n", f64) {
        p.max_force_n = v;
    }
    if let Some(v) = opt!("strain_limit", f64) {
        p.strain_limit = v;
    }
    if let Some(v) = opt!("notches", (usize, usize)) {
        p.notch_count = v;
    }
    if let Some(v) = opt!("max_length_mm", f64) {
        p.max_length_mm = v;
    }
    let m = &mut p.manufacturing;
    if let Some(v) = opt!("wire_diameter_mm", f64) {
        m.wire_diameter_mm = v;
    }
    if let Some(v) = opt!("spark_gap_mm", f64) {
        m.spark_gap_mm = v;
    }
    if let Some(v) = opt!("min_tooth_mm", f64) {
        m.min_tooth_mm = v;
    }
    if let Some(v) = opt!("min_beam_mm", f64) {
        m.min_beam_mm = v;
    }
    if let Some(v) = opt!("max_opening_mm", f64) {
        m.max_opening_mm = v;
    }
    if let Some(v) = opt!("max_tooth_mm", f64) {
        m.max_tooth_mm = v;
    }
    if let Some(v) = opt!("envelope", String) {
        p.envelope = match v.as_str() {
            "outline" => EnvelopeCriterion::Outline,
            "paper" => EnvelopeCriterion::Paper,
            _ => return Err(input("envelope", format!("`{v}`: outline or paper"))),
        };
    }
    if let Some(v) = opt!("objective", String) {
        p.objective = match v.as_str() {
            "force" => Objective::Force,
            "length" => Objective::Length,
            "strain" => Objective::Strain,
            _ => {
                return Err(input(
                    "objective",
                    format!("`{v}`: force, length or strain"),
                ));
            }
        };
    }
    if let Some(v) = opt!("pareto", bool) {
        p.pareto = v;
    }
    if let Some(v) = opt!("tip_first", bool) {
        p.tip_first = v;
    }
    if let Some(v) = opt!("max_overbend_deg", f64) {
        p.max_overbend_rad = Some(v.to_radians());
    }
    if let Some(v) = opt!("tolerance_mm", f64) {
        p.robustness.tolerance_mm = v;
    }
    if let Some(v) = opt!("yield_samples", usize) {
        p.robustness.samples = v;
    }
    if let Some(v) = opt!("min_yield", f64) {
        p.robustness.min_yield = v;
    }
    if let Some(v) = opt!("samples", usize) {
        p.search.samples_per_count = v;
    }
    if let Some(v) = opt!("finalists", usize) {
        p.search.finalists = v;
    }
    if let Some(v) = opt!("seed", u64) {
        p.search.seed = v;
    }
    Ok(p)
}

/// Design an instrument that bends `target_deg` inside a lumen of `lumen_mm` (what
/// `sidenotch-design` does, without writing files). Returns a dict: `instrument`,
/// `summary` (summary.json), `config_toml`, `evaluations_csv`, `pareto_csv`, `cut_files`
/// ({name: bytes}) or `cut_error`. With `check_only` the problem is checked and nothing
/// searched (None).
#[pyfunction]
#[pyo3(signature = (*, target_deg, lumen_mm, like = None, tube = (2.3, 2.0), material = "niti-annealed", mu = 0.2, name = None, reproducible = false, progress = None, check_only = false, **options))]
#[allow(clippy::too_many_arguments)]
pub fn _design<'py>(
    py: Python<'py>,
    target_deg: f64,
    lumen_mm: f64,
    like: Option<PyRef<'py, PyInstrument>>,
    tube: (f64, f64),
    material: &str,
    mu: f64,
    name: Option<String>,
    reproducible: bool,
    progress: Option<Py<PyAny>>,
    check_only: bool,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    let base = match &like {
        Some(i) => i.inner.clone(),
        None => base_instrument(tube.0, tube.1, &self::material(material)?, mu).map_err(py_err)?,
    };
    let empty = PyDict::new(py);
    let p = problem(target_deg, lumen_mm, base, options.unwrap_or(&empty))?;
    let checked = p.checked().map_err(py_err)?;
    if check_only {
        return Ok(None);
    }
    let name = name.unwrap_or_else(|| default_name(target_deg, lumen_mm));
    let observer = PyObserver {
        callback: Callback(progress),
        stage: Mutex::new((String::new(), 0, 0, 0)),
    };
    let run = crate::pool::detach(py, || {
        design_and_verify(checked, &observer, &name, Path::new(DESIGN_CONFIG))
    })
    .map_err(py_err)?;
    let d = PyDict::new(py);
    let cut = match &run.cut {
        Ok(c) => {
            let files = PyDict::new(py);
            for f in &c.files {
                files.set_item(&f.name, PyBytes::new(py, &f.bytes))?;
            }
            d.set_item("cut_files", files)?;
            serde_json::to_value(&c.summary).unwrap_or_default()
        }
        Err(e) => {
            d.set_item("cut_error", e.to_string())?;
            serde_json::json!({ "error": e.to_string() })
        }
    };
    let options = SummaryOptions {
        base_config: like.as_ref().map(|i| i.inner.source().to_string()),
        reproducible,
    };
    d.set_item(
        "summary",
        loads(py, &summary_json(&run, &p, &options, &cut))?,
    )?;
    d.set_item("config_toml", &run.config_toml)?;
    let text = |b: Vec<u8>| String::from_utf8_lossy(&b).into_owned();
    d.set_item(
        "evaluations_csv",
        text(evaluations_csv(&p, &run.outcome).map_err(py_err)?),
    )?;
    match &run.outcome.pareto {
        Some(front) => d.set_item(
            "pareto_csv",
            text(pareto_csv(&run.outcome, front).map_err(py_err)?),
        )?,
        None => d.set_item("pareto_csv", py.None())?,
    }
    d.set_item("instrument", PyInstrument::new(run.instrument))?;
    Ok(Some(d))
}

/// Every point of the grid of `vary` ([(name, values)], the last varying fastest) solved
/// by the forward model (what `sidenotch sweep --json` reports per point).
#[pyfunction]
#[pyo3(signature = (inst, vary, target_deg, progress = None))]
pub fn _sweep<'py>(
    py: Python<'py>,
    inst: PyRef<'py, PyInstrument>,
    vary: Vec<(String, Vec<f64>)>,
    target_deg: f64,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let base = &inst.inner;
    let mut axes = Vec::with_capacity(vary.len());
    for (name, values) in vary {
        let param = SweepParam::parse(base, &name).map_err(py_err)?;
        if values.is_empty() || values.iter().any(|v| !v.is_finite()) {
            return Err(input(
                &format!("vary {name}"),
                "give finite values, at least one",
            ));
        }
        axes.push(Axis { param, values });
    }
    let observer = PyObserver {
        callback: Callback(progress),
        stage: Mutex::new((String::new(), 0, 0, 0)),
    };
    let points = crate::pool::detach(py, || {
        sweep(base, &axes, target_deg.to_radians(), &observer)
    })
    .map_err(py_err)?;
    crate::json::to_python(py, &points)
}
