//! Effects written in Python: a `sidenotch.Effect` subclass registered with
//! `sidenotch.register_effect` becomes an effect of the library for this process. Configs
//! may name it in `[effects]`, and fit, diagnose and calibrate vary its parameters like a
//! built-in one's. Its hooks run with the GIL taken, from whichever thread builds or
//! solves a model:
//!
//! - `spec(self, spec)`: the geometry and material before the model is built (a dict of
//!   the tube radii, every notch's `depth_mm`, `beam_length_mm`, `tooth_height_mm`, and
//!   `plateau_scale`, a factor on every stress of the material law), edited in place or
//!   returned;
//! - `external_moments(self, shape)`: the moment on every beam [N·mm] (positive bends
//!   towards the wire) at a shape (θ_j, the beam tops, the tooth corners); its derivatives
//!   are taken by central differences.

use std::borrow::Cow;
use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sidenotch::model::effects::{self, EffectEntry, Needs};
use sidenotch::model::{Coupling, Effect, ExternalLoad, ModelError, ModelSpec, Param, Shape};

use crate::errors::py_err;

/// What a registered Python effect is.
struct Entry {
    name: &'static str,
    class: Py<PyAny>,
    params: Vec<Param>,
    spec_hook: bool,
    moments_hook: bool,
}

impl std::fmt::Debug for Entry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PythonEffect")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

/// A Python effect with its parameter values.
#[derive(Debug, Clone)]
struct PyEffect {
    entry: Arc<Entry>,
    values: Vec<f64>,
}

/// The Python instance of `entry` with `values`: `cls(**values)`.
fn instance<'py>(py: Python<'py>, entry: &Entry, values: &[f64]) -> PyResult<Bound<'py, PyAny>> {
    let kwargs = PyDict::new(py);
    for (p, v) in entry.params.iter().zip(values) {
        kwargs.set_item(p.name.as_ref(), *v)?;
    }
    entry.class.bind(py).call((), Some(&kwargs))
}

/// A hook's exception as the error of the effect's config key, one line.
fn hook_error(py: Python<'_>, spec_source: &str, name: &str, hook: &str, e: PyErr) -> ModelError {
    let text = e
        .value(py)
        .str()
        .map(|s| s.to_string())
        .unwrap_or_else(|_| "?".into());
    let kind = e
        .get_type(py)
        .name()
        .map(|s| s.to_string())
        .unwrap_or_else(|_| "Exception".into());
    ModelError::Config {
        file: spec_source.to_string(),
        field: format!("effects.{name}"),
        message: format!("{hook}() raised {kind}: {}", text.replace('\n', " ")),
    }
}

fn read_notches(spec: &mut ModelSpec, out: &Bound<'_, PyAny>) -> PyResult<Result<(), String>> {
    let notches = out.get_item("notches")?;
    let list = notches
        .cast::<PyList>()
        .map_err(|_| pyo3::exceptions::PyTypeError::new_err("spec['notches'] must stay a list"))?;
    if list.len() != spec.notches.len() {
        return Ok(Err(format!(
            "spec() returned {} notches for {}",
            list.len(),
            spec.notches.len()
        )));
    }
    for (j, item) in list.iter().enumerate() {
        let n = &mut spec.notches[j];
        for (key, slot) in [
            ("depth_mm", &mut n.depth_mm),
            ("beam_length_mm", &mut n.beam_length_mm),
            ("tooth_height_mm", &mut n.tooth_height_mm),
        ] {
            let v: f64 = item.get_item(key)?.extract()?;
            if !v.is_finite() {
                return Ok(Err(format!("spec() gave notch {} {key} = {v}", j + 1)));
            }
            *slot = v;
        }
    }
    Ok(Ok(()))
}

impl PyEffect {
    fn apply_spec(&self, spec: &mut ModelSpec) -> sidenotch::model::Result<()> {
        let source = spec.source.clone();
        Python::attach(|py| {
            let mut run = || -> PyResult<Result<(), String>> {
                let obj = instance(py, &self.entry, &self.values)?;
                let d = PyDict::new(py);
                d.set_item("name", &spec.name)?;
                d.set_item("outer_radius_mm", spec.outer_radius_mm)?;
                d.set_item("inner_radius_mm", spec.inner_radius_mm)?;
                let notches = PyList::empty(py);
                for n in &spec.notches {
                    let nd = PyDict::new(py);
                    nd.set_item("depth_mm", n.depth_mm)?;
                    nd.set_item("beam_length_mm", n.beam_length_mm)?;
                    nd.set_item("tooth_height_mm", n.tooth_height_mm)?;
                    notches.append(nd)?;
                }
                d.set_item("notches", notches)?;
                d.set_item("plateau_scale", 1.0)?;
                let ret = obj.call_method1("spec", (d.clone(),))?;
                let out = if ret.is_none() { d.into_any() } else { ret };
                if let Err(why) = read_notches(spec, &out)? {
                    return Ok(Err(why));
                }
                let k: f64 = out.get_item("plateau_scale")?.extract()?;
                if !(k.is_finite() && k > 0.0) {
                    return Ok(Err(format!(
                        "spec() gave plateau_scale = {k}: a factor > 0"
                    )));
                }
                if k != 1.0 {
                    spec.material = spec.material.stress_scaled(k);
                    spec.compression = spec.compression.as_ref().map(|c| c.stress_scaled(k));
                }
                Ok(Ok(()))
            };
            match run() {
                Ok(Ok(())) => Ok(()),
                Ok(Err(message)) => Err(ModelError::Config {
                    file: source.clone(),
                    field: format!("effects.{}", self.entry.name),
                    message,
                }),
                Err(e) => Err(hook_error(py, &source, self.entry.name, "spec", e)),
            }
        })
    }
}

impl Effect for PyEffect {
    fn name(&self) -> &'static str {
        self.entry.name
    }

    fn params(&self) -> Vec<Param> {
        self.entry
            .params
            .iter()
            .zip(&self.values)
            .map(|(p, v)| Param {
                value: *v,
                ..p.clone()
            })
            .collect()
    }

    fn set_param(&mut self, name: &str, value: f64) -> bool {
        match self.entry.params.iter().position(|p| p.name == name) {
            Some(k) => {
                self.values[k] = value;
                true
            }
            None => false,
        }
    }

    fn apply(&self, spec: &mut ModelSpec) -> sidenotch::model::Result<()> {
        if self.entry.spec_hook {
            self.apply_spec(spec)?;
        }
        if self.entry.moments_hook {
            // The instance is made once, here: a constructor that fails refuses the
            // config, and the solver's evaluations only call the hook.
            let obj = Python::attach(|py| {
                instance(py, &self.entry, &self.values)
                    .map(|o| o.unbind())
                    .map_err(|e| hook_error(py, &spec.source, self.entry.name, "__init__", e))
            })?;
            spec.loads.0.push(Arc::new(PyLoad {
                name: self.entry.name,
                obj,
                source: spec.source.clone(),
                failure: std::sync::Mutex::new(None),
            }));
        }
        Ok(())
    }

    fn box_clone(&self) -> Box<dyn Effect> {
        Box::new(self.clone())
    }
}

/// The load of an `external_moments` hook.
#[derive(Debug)]
struct PyLoad {
    /// The effect's name.
    name: &'static str,
    /// Its Python instance with the parameter values.
    obj: Py<PyAny>,
    source: String,
    /// The first failure of the hook since the solver last took it.
    failure: std::sync::Mutex<Option<String>>,
}

/// Central-difference step of the moments' derivatives [rad].
const DIFF_STEP_RAD: f64 = 1e-6;

impl PyLoad {
    /// The hook's moments at `shape`, or why there are none.
    fn moments(
        &self,
        py: Python<'_>,
        obj: &Bound<'_, PyAny>,
        shape: &Shape,
    ) -> Result<Vec<f64>, String> {
        let n = shape.len();
        let run = || -> PyResult<Vec<f64>> {
            let d = PyDict::new(py);
            let theta: Vec<f64> = (0..n).map(|j| shape.theta_rad(j)).collect();
            let tops: Vec<[f64; 2]> = (0..n).map(|j| shape.beam_top(j)).collect();
            let angles: Vec<f64> = (0..n).map(|j| shape.tooth_angle(j)).collect();
            let o2: Vec<[f64; 2]> = (0..n).map(|j| shape.corner_o2(j)).collect();
            let o3: Vec<[f64; 2]> = (0..n).map(|j| shape.corner_o3(j)).collect();
            d.set_item("theta_rad", theta)?;
            d.set_item("beam_top_mm", tops)?;
            d.set_item("tooth_angle_rad", angles)?;
            d.set_item("o2_mm", o2)?;
            d.set_item("o3_mm", o3)?;
            obj.call_method1("external_moments", (d,))?.extract()
        };
        match run() {
            Ok(m) if m.len() == n && m.iter().all(|v| v.is_finite()) => Ok(m),
            Ok(m) => Err(format!(
                "external_moments() must return {n} finite moments (N·mm), got {}",
                m.len()
            )),
            Err(e) => Err(
                match hook_error(py, &self.source, self.name, "external_moments", e) {
                    ModelError::Config { message, .. } => message,
                    other => other.to_string(),
                },
            ),
        }
    }
}

impl ExternalLoad for PyLoad {
    fn effect(&self) -> &'static str {
        self.name
    }

    /// Any dependence on the angles: the full Jacobian.
    fn coupling(&self) -> Coupling {
        Coupling::Full
    }

    fn take_failure(&self) -> Option<String> {
        self.failure.lock().ok().and_then(|mut f| f.take())
    }

    fn add_moments(&self, shape: &Shape, moments: &mut [f64], jacobian: &mut [f64]) {
        let n = shape.len();
        Python::attach(|py| {
            let obj = self.obj.bind(py);
            // A hook that fails makes the moments NaN (never a silent zero): the solver
            // stops there, and its error is the failure kept here (`take_failure`).
            let at = |s: &Shape| match self.moments(py, obj, s) {
                Ok(m) => m,
                Err(message) => {
                    if let Ok(mut first) = self.failure.lock() {
                        first.get_or_insert(message);
                    }
                    vec![f64::NAN; n]
                }
            };
            let m0 = at(shape);
            for (m, v) in moments.iter_mut().zip(&m0) {
                *m += v;
            }
            let theta: Vec<f64> = (0..n).map(|j| shape.theta_rad(j)).collect();
            for i in 0..n {
                let mut up = theta.clone();
                let mut down = theta.clone();
                up[i] += DIFF_STEP_RAD;
                down[i] -= DIFF_STEP_RAD;
                let mu = at(&shape.with_angles(&up));
                let md = at(&shape.with_angles(&down));
                for j in 0..n {
                    jacobian[j * n + i] += (mu[j] - md[j]) / (2.0 * DIFF_STEP_RAD);
                }
            }
        });
    }
}

fn needs(text: &str) -> PyResult<Needs> {
    match text {
        "nothing" | "" => Ok(Needs::Nothing),
        "insert" => Ok(Needs::Insert),
        "tip_contact" => Ok(Needs::TipContact),
        other => Err(crate::errors::input(
            "needs",
            format!("`{other}`: nothing, insert or tip_contact"),
        )),
    }
}

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

/// One parameter as the Python layer passes it: (name, value, min, max, fit_low,
/// fit_high, typical_low, typical_high, doc).
type ParamTuple = (String, f64, f64, f64, f64, f64, f64, f64, String);

/// Register a Python effect class (called by `sidenotch.register_effect`, which checks
/// the class first).
#[pyfunction]
#[pyo3(signature = (name, summary, signature, needs_, params, cls, spec_hook, moments_hook))]
#[allow(clippy::too_many_arguments)]
pub fn _register_effect(
    name: String,
    summary: String,
    signature: String,
    needs_: &str,
    params: Vec<ParamTuple>,
    cls: Py<PyAny>,
    spec_hook: bool,
    moments_hook: bool,
) -> PyResult<()> {
    let needs = needs(needs_)?;
    let params: Vec<Param> = params
        .into_iter()
        .map(|(n, value, min, max, lo, hi, tlo, thi, doc)| Param {
            name: Cow::Owned(n),
            value,
            min,
            max,
            fit_range: (lo, hi),
            typical: (tlo, thi),
            doc: leak(doc),
        })
        .collect();
    let entry = Arc::new(Entry {
        name: leak(name),
        class: cls,
        params,
        spec_hook,
        moments_hook,
    });
    let template = entry.clone();
    let make = move |_n: usize| -> Box<dyn Effect> {
        Box::new(PyEffect {
            values: template.params.iter().map(|p| p.value).collect(),
            entry: template.clone(),
        })
    };
    effects::register(EffectEntry {
        name: entry.name,
        summary: leak(summary),
        signature: leak(signature),
        make: Box::leak(Box::new(make)),
        needs,
    })
    .map_err(py_err)
}
