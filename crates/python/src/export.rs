//! `sidenotch.export`: an instrument's wire-EDM cut files (DXF, ISO G-code, SVG drawing,
//! cut sheet), each read back and inspected, written into a folder as one transaction.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use sidenotch::cut::cut_files;
use sidenotch::export::{Compensation, CutSettings, Format};
use sidenotch_files::Outputs;

use crate::errors::{input, py_err};
use crate::instrument::PyInstrument;
use crate::json::to_python;

fn settings(o: &Bound<'_, PyDict>) -> PyResult<CutSettings> {
    let mut s = CutSettings::default();
    for (key, value) in o.iter() {
        let k: String = key.extract()?;
        let f = |v: &Bound<'_, PyAny>| v.extract::<f64>().map_err(|e| input(&k, e));
        match k.as_str() {
            "wire_diameter_mm" => s.wire_diameter_mm = f(&value)?,
            "spark_gap_mm" => s.spark_gap_mm = f(&value)?,
            "lead_in_mm" => s.lead_in_mm = f(&value)?,
            "lead_out_mm" => s.lead_out_mm = f(&value)?,
            "clearance_mm" => s.clearance_mm = f(&value)?,
            "clamp_length_mm" => s.clamp_length_mm = f(&value)?,
            "corner_radius_mm" => {
                s.corner_radius_mm = if value.is_none() {
                    None
                } else {
                    Some(f(&value)?)
                }
            }
            "tolerance_mm" => s.tolerance_mm = f(&value)?,
            "offset_register" => s.offset_register = value.extract().map_err(|e| input(&k, e))?,
            "compensation" => {
                let text: String = value.extract().map_err(|e| input(&k, e))?;
                s.compensation = Compensation::parse(&text).map_err(py_err)?;
            }
            _ => {
                return Err(input(
                    &k,
                    "not a cut setting; the settings are wire_diameter_mm, spark_gap_mm, lead_in_mm, lead_out_mm, clearance_mm, clamp_length_mm, corner_radius_mm, compensation, offset_register, tolerance_mm",
                ));
            }
        }
    }
    Ok(s)
}

/// Write the cut files of `inst` into `out_dir` (every file refused, if it must be,
/// before the first is written; `force` replaces regular files). The summary of
/// `sidenotch export --json`.
#[pyfunction]
#[pyo3(signature = (inst, out_dir, *, formats = "all", dialect = "iso", force = false, **settings))]
pub fn export<'py>(
    py: Python<'py>,
    inst: PyRef<'py, PyInstrument>,
    out_dir: PathBuf,
    formats: &str,
    dialect: &str,
    force: bool,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let formats = Format::parse_list(formats).map_err(py_err)?;
    let empty = PyDict::new(py);
    let s = self::settings(settings.unwrap_or(&empty))?;
    let d = sidenotch::cut::dialect(dialect, "dialect").map_err(py_err)?;
    let inner = &inst.inner;
    let summary = crate::pool::detach(py, || -> Result<_, sidenotch::Error> {
        let cut = cut_files(inner, &s, &d, &formats)?;
        let mut out = Outputs::new(force);
        let targets: Vec<PathBuf> = cut.files.iter().map(|f| out_dir.join(&f.name)).collect();
        for t in &targets {
            out.plan(t)?;
        }
        out.create_folder(&out_dir)?;
        for (f, t) in cut.files.iter().zip(&targets) {
            out.write(t, &f.bytes)?;
        }
        out.commit()?;
        let mut summary = cut.summary.clone();
        summary.files = targets.iter().map(|p| p.display().to_string()).collect();
        Ok(summary)
    })
    .map_err(py_err)?;
    to_python(py, &summary)
}

/// `name` as a file stem, as the command-line tools name their output folders and cut
/// files (`sidenotch::cut::file_stem`).
#[pyfunction]
pub fn _file_stem(name: &str) -> String {
    sidenotch::cut::file_stem(name)
}
