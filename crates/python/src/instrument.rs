//! `sidenotch.Instrument`: a validated instrument config, read from TOML, written back,
//! pickled as its TOML text.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::PyTuple;
use sidenotch::model::{Instrument, samples};

use crate::errors::{input, py_err};
use crate::json::to_python;

/// An instrument: tube, notches, material, wire, effects, bench; validated.
#[pyclass(name = "Instrument", module = "sidenotch._sidenotch", frozen)]
#[derive(Clone)]
pub struct PyInstrument {
    pub inner: Instrument,
}

impl PyInstrument {
    pub fn new(inner: Instrument) -> Self {
        PyInstrument { inner }
    }
}

/// The config text of `inst` with a measured curve's path absolute: it reads back the
/// same from any folder (pickling, `to_toml`).
pub fn portable_toml(inst: &Instrument) -> String {
    sidenotch::config_text::portable_config_text(inst)
}

#[pymethods]
impl PyInstrument {
    /// Read and validate a config file (TOML).
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let inst = crate::pool::detach(py, || Instrument::load(&path)).map_err(py_err)?;
        Ok(PyInstrument::new(inst))
    }

    /// Parse and validate config text; `name` names it in errors and is its name without
    /// a `name` key; `base_dir` resolves a measured curve's relative path.
    #[staticmethod]
    #[pyo3(signature = (text, name = "instrument", base_dir = None))]
    fn from_toml_str(text: &str, name: &str, base_dir: Option<PathBuf>) -> PyResult<Self> {
        if text.len() as u64 > sidenotch::model::config::MAX_CONFIG_BYTES {
            return Err(input(
                name,
                format!(
                    "a config of {} bytes, at most {}",
                    text.len(),
                    sidenotch::model::config::MAX_CONFIG_BYTES
                ),
            ));
        }
        let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
        let inst = Instrument::from_toml_str(text, name, &base, name).map_err(py_err)?;
        Ok(PyInstrument::new(inst))
    }

    /// One of the paper's four samples (`sample-1` … `sample-4`), embedded.
    #[staticmethod]
    fn sample(name: &str) -> PyResult<Self> {
        samples::instrument(name)
            .map(PyInstrument::new)
            .ok_or_else(|| {
                input(
                    "sample",
                    format!(
                        "`{}` is not a sample; the samples are {}",
                        sidenotch_files::escape_bounded(name, 80),
                        samples::SAMPLES.map(|s| s.0).join(", ")
                    ),
                )
            })
    }

    /// The config as TOML text (a measured curve's path absolute), read back identically
    /// by `from_toml_str`.
    fn to_toml(&self) -> String {
        portable_toml(&self.inner)
    }

    /// The instrument's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Where it was read from (a file name, `<sample-1>`, …).
    #[getter]
    fn source(&self) -> &str {
        self.inner.source()
    }

    /// Tube outer diameter [mm].
    #[getter]
    fn outer_diameter_mm(&self) -> f64 {
        self.inner.outer_diameter_mm()
    }

    /// Tube inner diameter [mm].
    #[getter]
    fn inner_diameter_mm(&self) -> f64 {
        self.inner.inner_diameter_mm()
    }

    /// Wire friction coefficient μ (with a `friction` effect, its value).
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.mu()
    }

    /// Number of notches.
    fn __len__(&self) -> usize {
        self.inner.notches().len()
    }

    /// The notches, distal first: a list of dicts (depth_mm, beam_length_mm,
    /// tooth_height_mm).
    #[getter]
    fn notches<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.notches())
    }

    /// The `[material]` section as a dict.
    #[getter]
    fn material<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.to_file().material)
    }

    /// The `[effects]` of the config: {name: {parameter: value}}.
    #[getter]
    fn effects<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.to_file().effects.unwrap_or_default())
    }

    /// The whole config as a dict (what `to_toml` writes).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.to_file())
    }

    /// The derived geometry (what `sidenotch info --json` prints) as a dict.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &sidenotch::info::info(&self.inner))
    }

    fn __repr__(&self) -> String {
        format!(
            "Instrument({:?}, {} notches, {:.3}/{:.3} mm tube)",
            self.inner.name(),
            self.inner.notches().len(),
            self.inner.outer_diameter_mm(),
            self.inner.inner_diameter_mm()
        )
    }

    /// Equal when their configs are (whatever they were read from).
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyInstrument>()
            .is_ok_and(|o| o.get().inner.to_toml_string() == self.inner.to_toml_string())
    }

    /// Pickled as its config text (and its source), read back on unpickling.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let cls = py.get_type::<PyInstrument>();
        let ctor = cls.getattr("_from_state")?;
        let inst = &slf.get().inner;
        let args = (portable_toml(inst), inst.source().to_string());
        PyTuple::new(py, [ctor.into_any(), args.into_pyobject(py)?.into_any()])
    }

    #[staticmethod]
    fn _from_state(text: &str, source: &str) -> PyResult<Self> {
        let inst = Instrument::from_toml_str(text, source, Path::new("/"), "instrument")
            .map_err(py_err)?;
        Ok(PyInstrument::new(inst))
    }
}
